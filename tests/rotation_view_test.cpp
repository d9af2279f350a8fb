// A joint's rotation path on its sphere (plot/rotation_view.h), probed on the pixels: each
// tick lies where the picture's projection puts R(t) a at its time, near-side ticks in black
// and far-side ones in grey, the start green and the end red, the sphere's outline at its
// radius; bad options are refused by name.
#include "mocap/plot/rotation_view.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "mocap/fit/fit_rotation.h"
#include "mocap/plot/palette.h"

namespace mocap::plot {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A turn about the vertical (y) by 180 degrees over 2 s, with a nod about x: a joint whose
// bone (along x) sweeps round the sphere's front and back.
RotationMotion Turn() {
  std::vector<double> times;
  Eigen::MatrixX4d q(241, 4);
  for (int i = 0; i <= 240; ++i) {
    const double t = i / 120.0;
    times.push_back(t);
    const Eigen::Quaterniond r =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * kPi * t, Eigen::Vector3d::UnitY())) *
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * std::sin(2.0 * t), Eigen::Vector3d::UnitZ()));
    q.row(i) << r.w(), r.x(), r.y(), r.z();
  }
  RotationFitOptions o;
  o.tolerance_deg = 0.05;
  return FitRotation(times, q, o).value().motion;
}

// The darkest pixel within `r` px of p (its sum of channels), and whether a pixel there has
// the colour c (to 40 per channel).
int DarkestNear(const cv::Mat& img, cv::Point2d p, int r) {
  int best = 3 * 255;
  for (int y = static_cast<int>(p.y) - r; y <= static_cast<int>(p.y) + r; ++y) {
    for (int x = static_cast<int>(p.x) - r; x <= static_cast<int>(p.x) + r; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      best = std::min(best, v[0] + v[1] + v[2]);
    }
  }
  return best;
}
bool HasColourNear(const cv::Mat& img, cv::Point2d p, int r, const cv::Scalar& c) {
  for (int y = static_cast<int>(p.y) - r; y <= static_cast<int>(p.y) + r; ++y) {
    for (int x = static_cast<int>(p.x) - r; x <= static_cast<int>(p.x) + r; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      if (std::abs(v[0] - c[0]) < 40 && std::abs(v[1] - c[1]) < 40 && std::abs(v[2] - c[2]) < 40)
        return true;
    }
  }
  return false;
}

TEST(RotationView, TicksSitAtTheProjectedRotationsOnTheirSideOfTheSphere) {
  const RotationMotion m = Turn();
  RotationViewOptions o;
  o.axis = Eigen::Vector3d::UnitX();
  o.tick_interval_s = 0.25;
  o.samples_per_s = 240;
  o.title = "a turn";
  o.face_the_trace = false;  // the default viewpoint: the trace on both sides
  const RotationView v = DrawRotationView(m, o).value();
  ASSERT_EQ(v.image.cols, 640);
  ASSERT_EQ(v.image.rows, 640);
  int near = 0, far = 0;
  for (int k = 1; k < 8; ++k) {
    const double t = 0.25 * k;
    const Eigen::Vector3d p = m.Orientation(t) * o.axis;
    const cv::Point2d at = v.ToPixel(p);
    if (p.dot(v.toward_viewer) >= 0.05) {
      ++near;
      EXPECT_LT(DarkestNear(v.image, at, 1), 120) << "near tick at " << t;  // black
    } else if (p.dot(v.toward_viewer) <= -0.05) {
      ++far;
      // Grey, and not black: drawn pale on the far side.
      const int d = DarkestNear(v.image, at, 1);
      EXPECT_LT(d, 3 * 200) << "far tick at " << t;
      EXPECT_GT(d, 3 * 100) << "far tick at " << t;
    }
  }
  EXPECT_GT(near, 0);
  EXPECT_GT(far, 0);
  EXPECT_TRUE(
      HasColourNear(v.image, v.ToPixel(m.Orientation(m.StartTime()) * o.axis), 1, kBluishGreen));
  EXPECT_TRUE(
      HasColourNear(v.image, v.ToPixel(m.Orientation(m.EndTime()) * o.axis), 1, kVermillion));
  // The outline: the sphere's rim to the right of the centre, the background beyond it.
  const cv::Point2d rim(v.centre.x + v.radius_px, v.centre.y);
  EXPECT_LT(DarkestNear(v.image, rim, 1), 3 * 240);
  EXPECT_EQ(v.image.at<cv::Vec3b>(static_cast<int>(v.centre.y),
                                  static_cast<int>(v.centre.x + v.radius_px + 12)),
            cv::Vec3b(255, 255, 255));
  // Away from the trace, well inside the sphere, no tick: the probes above are not luck.
  const cv::Point2d empty = v.ToPixel(Eigen::Vector3d(0, 1, 0).normalized());
  EXPECT_GT(DarkestNear(v.image, empty, 1), 3 * 150);
}

// By default the viewer stands where the trace is: its mean direction faces the viewer.
TEST(RotationView, TheDefaultViewFacesTheTrace) {
  const RotationMotion m = Turn();
  RotationViewOptions o;
  o.axis = Eigen::Vector3d(0, -1, 0.3);  // a bone hanging down, as a thigh's
  const RotationView v = DrawRotationView(m, o).value();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i <= 100; ++i)
    mean += m.Orientation(m.StartTime() + (m.EndTime() - m.StartTime()) * i / 100.0) *
            o.axis.normalized();
  EXPECT_GT(mean.normalized().dot(v.toward_viewer), 0.99);
  o.face_the_trace = false;
  EXPECT_LT(mean.normalized().dot(DrawRotationView(m, o).value().toward_viewer), 0.9);
}

TEST(RotationView, BadOptionsAreRefusedByName) {
  const RotationMotion m = Turn();
  RotationViewOptions o;
  o.axis = Eigen::Vector3d::Zero();
  EXPECT_NE(DrawRotationView(m, o).status().message().find("axis"), std::string::npos);
  o = {};
  o.elevation_deg = 90.0;
  EXPECT_NE(DrawRotationView(m, o).status().message().find("elevation_deg"), std::string::npos);
  o = {};
  o.tick_interval_s = 0.0;
  EXPECT_NE(DrawRotationView(m, o).status().message().find("tick_interval_s"), std::string::npos);
  o = {};
  o.width_px = 10;
  EXPECT_NE(DrawRotationView(m, o).status().message().find("width_px"), std::string::npos);
  // Thousands of ticks asked: the interval doubles until there are at most max_ticks.
  o = {};
  o.tick_interval_s = 1e-6;
  o.max_ticks = 50;
  EXPECT_TRUE(DrawRotationView(m, o).ok());
}

}  // namespace
}  // namespace mocap::plot
