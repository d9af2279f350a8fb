// The camera: a point projects where the ray through that pixel passes, the screen axes
// are where the camera's frame puts them, and the focal length is the one the field of
// view gives (hand-derived: 360 px / tan(22.5°) for the default 45° over 720 px).
#include "mocap/scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Camera, RaysPassThroughWhatTheyProject) {
  const Camera camera;
  testing::Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = camera.target + rng.Point(1500.0);
    const Ray ray = camera.RayThrough(camera.Project(p));
    const Eigen::Vector3d v = p - ray.origin;
    EXPECT_LT((v - v.dot(ray.direction) * ray.direction).norm(), 1e-9);
    EXPECT_NEAR(ray.direction.norm(), 1.0, 1e-12);
  }
}

TEST(Camera, PixelsComeBackFromTheirRays) {
  const Camera camera;
  testing::Rng rng(12);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d px(rng.Uniform(0, camera.width_px), rng.Uniform(0, camera.height_px));
    const Ray ray = camera.RayThrough(px);
    EXPECT_LT((camera.Project(ray.origin + 2500.0 * ray.direction) - px).norm(), 1e-9);
  }
}

TEST(Camera, TheFrameAndTheFocalLengthAreTheFieldOfViewsOnes) {
  const Camera camera;  // eye (0, -3000, 1000) looking along +y at (0, 0, 1000), z up
  EXPECT_NEAR((camera.Forward() - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((camera.Right() - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((camera.Down() - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  const double focal = 360.0 / std::tan(22.5 * kPi / 180.0);
  EXPECT_NEAR(camera.FocalPx(), focal, 1e-9);
  EXPECT_NEAR((camera.Project(camera.target) - Eigen::Vector2d(640, 360)).norm(), 0.0, 1e-9);
  // 100 mm right of and above the target, 3000 mm away: 100 / 3000 of the focal length.
  const Eigen::Vector2d p = camera.Project(camera.target + Eigen::Vector3d(100, 0, 100));
  EXPECT_NEAR(p.x(), 640 + focal * 100 / 3000, 1e-9);
  EXPECT_NEAR(p.y(), 360 - focal * 100 / 3000, 1e-9);
}

}  // namespace
}  // namespace mocap
