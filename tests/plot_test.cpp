// The pictures, probed pixel by pixel: ticks where the same camera projects P(t) at the tick
// times (and none between), the green bar at P(t_alpha) and the red one at P(t_beta), ghosts
// fading with their time distance, a non-decreasing S drawn without a decreasing run, and
// the gap map's cells at the frames the report lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "mocap/clean/clean.h"
#include "mocap/io/csv.h"
#include "mocap/plot/gap_map.h"
#include "mocap/plot/graph_view.h"
#include "mocap/plot/palette.h"
#include "mocap/plot/path_view.h"
#include "mocap/plot/residual_view.h"
#include "mocap/plot/skeleton_view.h"
#include "random_motion.h"

namespace mocap::plot {
namespace {

using mocap::testing::RandomMotion;

cv::Vec3b At(const cv::Mat& img, const Eigen::Vector2d& p) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())),
                           static_cast<int>(std::lround(p.x())));
}

// A picture that must have been drawn (the options are valid).
template <typename Picture>
Picture Drawn(Result<Picture> drawn) {
  EXPECT_TRUE(drawn.ok()) << drawn.status().ToString();
  return std::move(drawn).value();
}

double Darkness(const cv::Vec3b& c) { return 255.0 - (c[0] + c[1] + c[2]) / 3.0; }
double FromWhite(const cv::Vec3b& c) {
  return std::sqrt(std::pow(255.0 - c[0], 2) + std::pow(255.0 - c[1], 2) +
                   std::pow(255.0 - c[2], 2));
}
double ColourDistance(const cv::Vec3b& c, const cv::Scalar& s) {
  return std::sqrt(std::pow(c[0] - s[0], 2) + std::pow(c[1] - s[1], 2) + std::pow(c[2] - s[2], 2));
}

// The screen normal of the path at time t, as the view draws ticks.
Eigen::Vector2d ScreenNormal(const View& view, const Motion& m, double t) {
  const Eigen::Vector2d d =
      view.ScreenDirection(m.Position(t), 1e-3 * view.MmPerPixel() * m.Velocity(t).normalized());
  return {-d.y(), d.x()};
}

TEST(PathView, TicksSitWhereTheCameraProjectsPAtTheTickTimes) {
  const Motion m = RandomMotion(3);
  for (ViewKind kind : {ViewKind::kFront, ViewKind::kTop, ViewKind::kPerspective}) {
    SCOPED_TRACE(ViewKindName(kind));
    PathViewOptions o;
    o.view.kind = kind;
    o.tick_interval_s = 0.5;
    o.tick_length_px = 14.0;
    PathLayer layer{"M", {&m}, nullptr, 120.0, 0.0, {}, {}, false, kBlue};
    const PathView v = Drawn(DrawPathView({layer}, o));
    EXPECT_EQ(v.tick_interval_s, 0.5);
    int ticks = 0, gaps = 0, between = 0;
    for (double t = 1.0; t <= 9.0; t += 0.5) {
      const Eigen::Vector2d p = v.view.Project(m.Position(t)), n = ScreenNormal(v.view, m, t);
      // 5 px off the path, across it: the tick's ink (the path is 2 px wide).
      if (Darkness(At(v.image, p + 5.0 * n)) > 80 && Darkness(At(v.image, p - 5.0 * n)) > 80)
        ++ticks;
      // Half-way to the next tick, no ink there (where the path does not pass near itself).
      const double h = t + 0.25;
      const Eigen::Vector2d q = v.view.Project(m.Position(h)), nq = ScreenNormal(v.view, m, h);
      if ((v.view.Project(m.Position(h - 0.25)) - q).norm() > 12.0) {
        ++between;
        if (Darkness(At(v.image, q + 5.0 * nq)) < 60) ++gaps;
      }
    }
    EXPECT_GE(ticks, 15) << "of 17 tick times";
    EXPECT_GE(between, 5);
    EXPECT_GE(gaps, between - 1) << "ink half-way between ticks";
  }
}

TEST(PathView, RangeBarsGreenAtTheStartRedAtTheEnd) {
  const Motion m = RandomMotion(5);
  PathViewOptions o;
  o.tick_interval_s = 100.0;  // no ticks in the way
  o.edit_range = TimeRange{3.0, 6.5};
  PathLayer layer{"M", {&m}, nullptr, 120.0, 0.0, {}, {}, false, kBlue};
  const PathView v = Drawn(DrawPathView({layer}, o));
  for (auto [t, colour] : {std::pair{3.0, kBluishGreen}, std::pair{6.5, kVermillion}}) {
    const Eigen::Vector2d p = v.view.Project(m.Position(t)), n = ScreenNormal(v.view, m, t);
    for (double off : {-12.0, -8.0, 8.0, 12.0}) {
      EXPECT_LT(ColourDistance(At(v.image, p + off * n), colour), 60.0)
          << "bar at " << t << " offset " << off;
    }
  }
}

TEST(PathView, GhostsFadeWithTheirTimeDistance) {
  const Motion m = RandomMotion(8);
  PathViewOptions o;
  o.tick_interval_s = 100.0;
  o.current_time_s = 7.0;
  o.ghost_interval_s = 0.5;
  o.ghost_span_s = 2.5;
  o.ghost_radius_px = 7.0;
  PathLayer layer{"M", {&m}, nullptr, 120.0, 0.0, {}, {}, false, kOrange};
  const PathView v = Drawn(DrawPathView({layer}, o));
  double previous = 1e9;
  for (double back : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    const double t = 7.0 - back;
    const Eigen::Vector2d p = v.view.Project(m.Position(t)), n = ScreenNormal(v.view, m, t);
    const double ink = FromWhite(At(v.image, p + 4.0 * n));  // inside the disc, off the path line
    EXPECT_LT(ink, previous) << "ghost at " << t;
    previous = ink;
  }
  EXPECT_LT(previous, 0.5 * FromWhite(At(v.image, v.view.Project(m.Position(7.0)) +
                                                      4.0 * ScreenNormal(v.view, m, 7.0))));
}

TEST(GraphView, ANonDecreasingSHasNoDecreasingRunOfPixels) {
  for (uint64_t seed : {1, 2, 3}) {
    const Motion m = RandomMotion(seed);
    GraphViewOptions o;
    const GraphView g = Drawn(DrawGraphView({{"M", {&m}, false, kBlue}}, o));
    const cv::Rect a = g.distance.area;
    double last = 1e9;
    int columns = 0;
    for (int x = a.x + 2; x < a.x + a.width - 2; ++x) {
      double sum = 0.0;
      int count = 0;
      for (int y = a.y + 1; y < a.y + a.height - 1; ++y) {
        if (ColourDistance(g.image.at<cv::Vec3b>(y, x), kBlue) < 90) sum += y, ++count;
      }
      if (count == 0) continue;
      const double row = sum / count;
      EXPECT_LE(row, last + 1.0) << "column " << x << ": S drawn going down";  // y grows downwards
      last = std::min(last, row);
      ++columns;
    }
    EXPECT_GT(columns, a.width / 2);
  }
}

TEST(GapMap, CellsSitAtTheFramesTheReportLists) {
  const Take raw = ReadCsv(MOCAP_SOURCE_DIR "/data/sample_take.csv").value().take;
  const CleanResult r = CleanTake(raw).value();
  std::vector<GapMapRow> rows;
  for (const MarkerCleanReport& m : r.report.markers) {
    GapMapRow row{m.name,
                  std::vector<CellState>(static_cast<size_t>(raw.FrameCount()), CellState::kValid)};
    for (const FrameRange& g : m.gaps_found) {
      for (int64_t i = g.first; i <= g.last; ++i)
        row.cells[static_cast<size_t>(i)] = CellState::kGap;
    }
    for (const FrameRange& g : m.gaps_filled) {
      for (int64_t i = g.first; i <= g.last; ++i)
        row.cells[static_cast<size_t>(i)] = CellState::kFilled;
    }
    for (int64_t i : m.outliers) row.cells[static_cast<size_t>(i)] = CellState::kOutlier;
    rows.push_back(row);
  }
  GapMapOptions o;
  o.rate_hz = raw.frame_rate_hz;
  const GapMap map = Drawn(DrawGapMap(rows, o));
  ASSERT_LT(map.area.width, raw.FrameCount());  // several frames per column
  int checked = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const MarkerCleanReport& m = r.report.markers[k];
    for (const FrameRange& g : m.gaps_left) {
      for (int64_t f = g.first; f <= g.last; ++f) {
        EXPECT_LT(
            ColourDistance(map.image.at<cv::Vec3b>(map.Row(static_cast<int>(k)), map.Column(f)),
                           CellColour(CellState::kGap)),
            10.0)
            << m.name << " frame " << f;
        ++checked;
      }
    }
    // A one-frame spike still shows, though its column covers more than a frame.
    for (int64_t f : m.outliers) {
      EXPECT_LT(ColourDistance(map.image.at<cv::Vec3b>(map.Row(static_cast<int>(k)), map.Column(f)),
                               CellColour(CellState::kOutlier)),
                10.0)
          << m.name << " spike at " << f;
      ++checked;
    }
  }
  // The filled stretches (RHAND's 90-frame gap, filled from its donors) are drawn filled,
  // away from their ends, where a column may also cover a valid frame.
  for (size_t k = 0; k < rows.size(); ++k) {
    const MarkerCleanReport& m = r.report.markers[k];
    for (const FrameRange& g : m.gaps_filled) {
      for (int64_t f = g.first + 3; f <= g.last - 3; ++f) {
        if (std::find(m.outliers.begin(), m.outliers.end(), f) != m.outliers.end()) continue;
        EXPECT_LT(
            ColourDistance(map.image.at<cv::Vec3b>(map.Row(static_cast<int>(k)), map.Column(f)),
                           CellColour(CellState::kFilled)),
            10.0)
            << m.name << " filled frame " << f;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 90);  // RHAND's 90-frame gap and the spikes
  // A valid stretch is drawn valid.
  EXPECT_LT(ColourDistance(map.image.at<cv::Vec3b>(map.Row(4), map.Column(1100)),
                           CellColour(CellState::kValid)),
            10.0);
}

TEST(ResidualView, TheToleranceLineSitsAtItsValue) {
  Eigen::VectorXd d = Eigen::VectorXd::LinSpaced(600, 0.0, 1.0);
  const ResidualView v = Drawn(DrawResidualView(d, 120.0, 0.0, 0.8, {100}, {}));
  const cv::Point2d p = v.chart.ToPixel(2.0, 0.8);
  int red = 0;
  for (int dx = -20; dx <= 20; ++dx) {
    red += ColourDistance(v.image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)),
                                                static_cast<int>(p.x) + dx),
                          kVermillion) < 80
               ? 1
               : 0;
  }
  EXPECT_GT(red, 15);  // dashed: over half of it inked
}

// A two-joint skeleton walking along x: each pose's bone is drawn where the view projects
// its joints, and older poses are fainter.
TEST(SkeletonView, BonesAtTheirJointsOlderPosesFainter) {
  Take take;
  take.frame_rate_hz = 100.0;
  Track root{"root", Eigen::MatrixX3d(401, 3), {}}, head{"head", Eigen::MatrixX3d(401, 3), {}};
  for (int f = 0; f <= 400; ++f) {
    root.positions_mm.row(f) << 2.0 * f, 0.0, 0.0;
    head.positions_mm.row(f) << 2.0 * f, 500.0, 0.0;
  }
  take.tracks = {root, head};
  SkeletonViewOptions o;
  o.view.kind = ViewKind::kTop;
  o.ghost_times_s = {0.0, 1.0, 2.0, 3.0};
  o.current_time_s = 4.0;
  o.ghost_span_s = 4.0;
  const SkeletonView v = Drawn(DrawSkeletonView(take, {-1, 0}, o));
  double previous = 0.0;
  for (int f : {0, 100, 200, 300, 400}) {
    const Eigen::Vector2d mid = v.view.Project(Eigen::Vector3d(2.0 * f, 250.0, 0.0));
    const double ink = Darkness(At(v.image, mid));
    EXPECT_GT(ink, previous) << "pose at frame " << f;
    previous = ink;
  }
  EXPECT_GT(previous, 150.0);  // the current pose, solid
}

// After an edit the skeleton before it is drawn in grey under the edited one, at the same
// times: a body moved 300 mm up in the second half shows grey bones where it was and black
// ones where it is, and where the edit left it alone the black covers the grey.
TEST(SkeletonView, TheSkeletonBeforeTheEditIsGreyUnderTheEditedOne) {
  Take before;
  before.frame_rate_hz = 100.0;
  Track root{"root", Eigen::MatrixX3d(401, 3), {}}, head{"head", Eigen::MatrixX3d(401, 3), {}};
  for (int f = 0; f <= 400; ++f) {
    root.positions_mm.row(f) << 2.0 * f, 0.0, 0.0;
    head.positions_mm.row(f) << 2.0 * f, 500.0, 0.0;
  }
  before.tracks = {root, head};
  Take after = before;
  for (Track& t : after.tracks) t.positions_mm.bottomRows(200).col(1).array() += 300.0;
  SkeletonViewOptions o;
  o.view.kind = ViewKind::kTop;
  o.ghost_times_s = {0.0, 3.0};
  o.current_time_s = 4.0;
  o.ghost_span_s = 1e9;  // every pose solid
  o.before = &before;
  const SkeletonView v = Drawn(DrawSkeletonView(after, {-1, 0}, o));
  const auto probe = [&](double x, double y) {
    return At(v.image, v.view.Project(Eigen::Vector3d(x, y, 0.0)));
  };
  for (int f : {300, 400}) {  // moved: grey where it was (below 300 mm), black where it is
    EXPECT_LT(ColourDistance(probe(2.0 * f, 150.0), kGrey), 30.0) << "frame " << f;
    EXPECT_LT(ColourDistance(probe(2.0 * f, 650.0), kBlack), 30.0) << "frame " << f;
  }
  EXPECT_LT(ColourDistance(probe(0.0, 250.0), kBlack), 30.0);  // unmoved: black over grey
  // A before with other joints is refused by name.
  Take other = before;
  other.tracks.pop_back();
  o.before = &other;
  const Result<SkeletonView> refused = DrawSkeletonView(after, {-1, 0}, o);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("SkeletonViewOptions::before"), std::string::npos);
}

// The options' checks: the defaults pass, and each field out of its range is refused by
// name, with the argument error; the Draw functions hand that error back.
template <typename Options, typename Change>
void ExpectRefused(const std::string& field, Change change) {
  Options o;
  change(o);
  const Status s = o.Validate();
  EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument) << field;
  EXPECT_NE(s.message().find(field), std::string::npos) << field << ": " << s.message();
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(PlotOptions, DefaultsAreValid) {
  EXPECT_TRUE(ViewOptions{}.Validate().ok());
  EXPECT_TRUE(PathViewOptions{}.Validate().ok());
  EXPECT_TRUE(GapMapOptions{}.Validate().ok());
  EXPECT_TRUE(SkeletonViewOptions{}.Validate().ok());
  EXPECT_TRUE(ResidualViewOptions{}.Validate().ok());
  EXPECT_TRUE(GraphViewOptions{}.Validate().ok());
}

TEST(PlotOptions, TheLimitsThemselvesAreValid) {
  ViewOptions v;
  v.width_px = 16384, v.height_px = 1, v.margin_px = 0, v.distance_mm = 1e-3;
  EXPECT_TRUE(v.Validate().ok()) << v.Validate().ToString();
  v.height_px = 121, v.margin_px = 60;
  EXPECT_TRUE(v.Validate().ok()) << v.Validate().ToString();
  PathViewOptions p;
  p.tick_interval_s = 1e-6, p.max_ticks = 1, p.ghost_interval_s = 0.0, p.ghost_span_s = 0.0;
  p.current_time_s = kNaN, p.edit_range = TimeRange{2.0, 2.0};
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().ToString();
  GapMapOptions g;
  g.label_width_px = 0, g.width_px = 21, g.row_height_px = 2, g.rate_hz = 1e-3;
  EXPECT_TRUE(g.Validate().ok()) << g.Validate().ToString();
  GraphViewOptions gv;
  gv.width_px = 111, gv.height_px = 202, gv.samples_per_s = 1e4, gv.edited_time_s = kInf;
  EXPECT_TRUE(gv.Validate().ok()) << gv.Validate().ToString();
  ResidualViewOptions r;
  r.width_px = 111, r.height_px = 121;
  EXPECT_TRUE(r.Validate().ok()) << r.Validate().ToString();
}

TEST(PlotOptions, ViewOptionsRefuseEachBadField) {
  using O = ViewOptions;
  ExpectRefused<O>("ViewOptions::width_px", [](O& o) { o.width_px = 0; });
  ExpectRefused<O>("ViewOptions::width_px", [](O& o) { o.width_px = 16385; });
  ExpectRefused<O>("ViewOptions::height_px", [](O& o) { o.height_px = -1; });
  ExpectRefused<O>("ViewOptions::height_px", [](O& o) { o.height_px = 1 << 20; });
  ExpectRefused<O>("ViewOptions::margin_px", [](O& o) { o.margin_px = -1; });
  ExpectRefused<O>("ViewOptions::margin_px", [](O& o) { o.margin_px = 320; });  // half of 640
  ExpectRefused<O>("ViewOptions::azimuth_deg", [](O& o) { o.azimuth_deg = kNaN; });
  ExpectRefused<O>("ViewOptions::elevation_deg", [](O& o) { o.elevation_deg = -kInf; });
  ExpectRefused<O>("ViewOptions::distance_mm", [](O& o) { o.distance_mm = 0.0; });
  ExpectRefused<O>("ViewOptions::distance_mm", [](O& o) { o.distance_mm = -5.0; });
  ExpectRefused<O>("ViewOptions::distance_mm", [](O& o) { o.distance_mm = kInf; });
  // A caller's camera: only in perspective, of the view's size, not degenerate.
  const auto with_camera = [](O& o) {
    o.kind = ViewKind::kPerspective;
    o.camera = Camera{};
    o.camera->width_px = o.width_px;
    o.camera->height_px = o.height_px;
  };
  O ok;
  with_camera(ok);
  EXPECT_TRUE(ok.Validate().ok()) << ok.Validate().message();
  ExpectRefused<O>("ViewOptions::camera", [&](O& o) { with_camera(o), o.kind = ViewKind::kTop; });
  ExpectRefused<O>("ViewOptions::camera", [&](O& o) { with_camera(o), o.camera->width_px = 10; });
  ExpectRefused<O>("ViewOptions::camera.vertical_fov_deg",
                   [&](O& o) { with_camera(o), o.camera->vertical_fov_deg = 180.0; });
  ExpectRefused<O>("ViewOptions::camera",
                   [&](O& o) { with_camera(o), o.camera->eye = o.camera->target; });
  ExpectRefused<O>("ViewOptions::camera",
                   [&](O& o) { with_camera(o), o.camera->up = o.camera->target - o.camera->eye; });
}

TEST(PlotOptions, PathViewOptionsRefuseEachBadField) {
  using O = PathViewOptions;
  ExpectRefused<O>("PathViewOptions::view: ViewOptions::width_px",
                   [](O& o) { o.view.width_px = 0; });
  ExpectRefused<O>("PathViewOptions::tick_interval_s", [](O& o) { o.tick_interval_s = 0.0; });
  ExpectRefused<O>("PathViewOptions::tick_interval_s", [](O& o) { o.tick_interval_s = kNaN; });
  ExpectRefused<O>("PathViewOptions::max_ticks", [](O& o) { o.max_ticks = 0; });
  ExpectRefused<O>("PathViewOptions::tick_length_px", [](O& o) { o.tick_length_px = -1.0; });
  ExpectRefused<O>("PathViewOptions::tick_length_px", [](O& o) { o.tick_length_px = kNaN; });
  ExpectRefused<O>("PathViewOptions::ghost_interval_s", [](O& o) { o.ghost_interval_s = -0.1; });
  ExpectRefused<O>("PathViewOptions::ghost_interval_s", [](O& o) { o.ghost_interval_s = 1e-9; });
  ExpectRefused<O>("PathViewOptions::ghost_span_s", [](O& o) { o.ghost_span_s = kInf; });
  ExpectRefused<O>("PathViewOptions::ghost_radius_px", [](O& o) { o.ghost_radius_px = 1e6; });
  ExpectRefused<O>("PathViewOptions::edit_range", [](O& o) { o.edit_range = TimeRange{2, 1}; });
  ExpectRefused<O>("PathViewOptions::edit_range", [](O& o) { o.edit_range = TimeRange{0, kNaN}; });
  ExpectRefused<O>("PathViewOptions::range_bar_length_px",
                   [](O& o) { o.range_bar_length_px = -kInf; });
  ExpectRefused<O>("PathViewOptions::background",
                   [](O& o) { o.background = cv::Mat(3, 3, CV_8UC3); });
  ExpectRefused<O>("PathViewOptions::background", [](O& o) {
    o.background = cv::Mat(o.view.height_px, o.view.width_px, CV_8UC1);
  });
}

TEST(PlotOptions, GapMapOptionsRefuseEachBadField) {
  using O = GapMapOptions;
  ExpectRefused<O>("GapMapOptions::label_width_px", [](O& o) { o.label_width_px = -1; });
  ExpectRefused<O>("GapMapOptions::width_px", [](O& o) { o.width_px = 190; });  // no column
  ExpectRefused<O>("GapMapOptions::width_px", [](O& o) { o.width_px = 20000; });
  ExpectRefused<O>("GapMapOptions::row_height_px", [](O& o) { o.row_height_px = 1; });
  ExpectRefused<O>("GapMapOptions::rate_hz", [](O& o) { o.rate_hz = 0.0; });
  ExpectRefused<O>("GapMapOptions::rate_hz", [](O& o) { o.rate_hz = kNaN; });
}

TEST(PlotOptions, SkeletonViewOptionsRefuseEachBadField) {
  using O = SkeletonViewOptions;
  ExpectRefused<O>("SkeletonViewOptions::view: ViewOptions::margin_px",
                   [](O& o) { o.view.margin_px = -3; });
  ExpectRefused<O>("SkeletonViewOptions::ghost_times_s[1]", [](O& o) {
    o.ghost_times_s = {0.0, kNaN};
  });
  ExpectRefused<O>("SkeletonViewOptions::current_time_s", [](O& o) { o.current_time_s = kInf; });
  ExpectRefused<O>("SkeletonViewOptions::ghost_span_s", [](O& o) { o.ghost_span_s = -1.0; });
}

TEST(PlotOptions, ResidualViewOptionsRefuseEachBadField) {
  using O = ResidualViewOptions;
  ExpectRefused<O>("ResidualViewOptions::width_px", [](O& o) { o.width_px = 110; });
  ExpectRefused<O>("ResidualViewOptions::height_px", [](O& o) { o.height_px = 120; });
  ExpectRefused<O>("ResidualViewOptions::height_px", [](O& o) { o.height_px = 16385; });
}

TEST(PlotOptions, GraphViewOptionsRefuseEachBadField) {
  using O = GraphViewOptions;
  ExpectRefused<O>("GraphViewOptions::width_px", [](O& o) { o.width_px = 110; });
  ExpectRefused<O>("GraphViewOptions::height_px", [](O& o) { o.height_px = 201; });
  ExpectRefused<O>("GraphViewOptions::samples_per_s", [](O& o) { o.samples_per_s = 0.0; });
  ExpectRefused<O>("GraphViewOptions::samples_per_s", [](O& o) { o.samples_per_s = 1e5; });
  ExpectRefused<O>("GraphViewOptions::range", [](O& o) { o.range = TimeRange{kInf, kInf}; });
}

TEST(PlotOptions, TheDrawFunctionsHandBackTheError) {
  const Motion m = RandomMotion(2);
  PathViewOptions p;
  p.max_ticks = 0;
  const Result<PathView> path =
      DrawPathView({{"M", {&m}, nullptr, 120.0, 0.0, {}, {}, false, kBlue}}, p);
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.status().code(), ErrorCode::kInvalidArgument);
  GraphViewOptions g;
  g.samples_per_s = kNaN;
  EXPECT_EQ(DrawGraphView({{"M", {&m}, false, kBlue}}, g).status().code(),
            ErrorCode::kInvalidArgument);
  GapMapOptions gap;
  gap.row_height_px = 0;
  EXPECT_EQ(DrawGapMap({}, gap).status().code(), ErrorCode::kInvalidArgument);
  ResidualViewOptions r;
  r.width_px = 0;
  EXPECT_EQ(DrawResidualView(Eigen::VectorXd::Zero(10), 120.0, 0.0, 1.0, {}, r).status().code(),
            ErrorCode::kInvalidArgument);
  SkeletonViewOptions sk;
  sk.current_time_s = kNaN;
  EXPECT_EQ(DrawSkeletonView(Take{}, {}, sk).status().code(), ErrorCode::kInvalidArgument);
}

// An empty distance fits the scene; a given one places the camera there (further: smaller).
TEST(PlotOptions, APerspectiveDistanceIsUsedWhenGiven) {
  const Motion m = RandomMotion(4);
  PathViewOptions o;
  o.view.kind = ViewKind::kPerspective;
  const PathLayer layer{"M", {&m}, nullptr, 120.0, 0.0, {}, {}, false, kBlue};
  const PathView fit = Drawn(DrawPathView({layer}, o));
  o.view.distance_mm = 10.0 * fit.view.MmPerPixel() * fit.view.options().width_px;
  const PathView far = Drawn(DrawPathView({layer}, o));
  EXPECT_GT(far.view.MmPerPixel(), 2.0 * fit.view.MmPerPixel());
}

// A viewer's camera is used as it is (no fitting), and the picture is drawn on its background.
TEST(PathView, ACallersCameraProjectsAsItselfOnTheBackground) {
  const Motion m = RandomMotion(6);
  PathViewOptions o;
  o.view.kind = ViewKind::kPerspective;
  Camera c;
  c.width_px = o.view.width_px;
  c.height_px = o.view.height_px;
  c.target = m.Position(5.0);
  c.eye = c.target + Eigen::Vector3d(400, -2500, 600);
  o.view.camera = c;
  o.background = cv::Mat(o.view.height_px, o.view.width_px, CV_8UC3, kYellow);
  const PathLayer layer{"M", {&m}, nullptr, 120.0, 0.0, {}, {}, false, kBlue};
  const PathView v = Drawn(DrawPathView({layer}, o));
  for (double t : {2.0, 5.0, 8.0}) {
    const Eigen::Vector3d p = m.Position(t);
    EXPECT_LT((v.view.Project(p) - c.Project(p)).norm(), 1e-9);
  }
  EXPECT_LT(ColourDistance(At(v.image, Eigen::Vector2d(2, o.view.height_px - 2)), kYellow), 1.0);
  EXPECT_EQ(o.background.at<cv::Vec3b>(o.view.height_px / 2, o.view.width_px / 2),
            cv::Vec3b(66, 228, 240));  // the caller's image is not drawn on
  // Looking away from the motion, from a point on it: what is behind the eye is not drawn
  // (mirrored through it), so the middle of the picture stays the background.
  o.view.camera->eye = m.Position(5.0);
  o.view.camera->target = 2.0 * m.Position(5.0) - m.Position(2.0);
  o.current_time_s = 5.0;
  o.edit_range = TimeRange{4.0, 6.0};
  const PathView away = Drawn(DrawPathView({layer}, o));
  EXPECT_TRUE(std::isnan(away.view.Project(m.Position(2.0)).x()));
  const cv::Rect middle(o.view.width_px / 4, o.view.height_px / 4, o.view.width_px / 2,
                        o.view.height_px / 2);
  int ink = 0;
  for (int y = middle.y; y < middle.y + middle.height; ++y) {
    for (int x = middle.x; x < middle.x + middle.width; ++x)
      ink += ColourDistance(away.image.at<cv::Vec3b>(y, x), kYellow) > 1.0;
  }
  // Only the half of the path ahead of the eye may show.
  EXPECT_LT(ink, middle.area() / 4);
}

}  // namespace
}  // namespace mocap::plot
