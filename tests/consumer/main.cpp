// Builds a motion along a straight 100 mm path and checks P at its midpoint time.
#include <mocap/mocap.h>

#include <cmath>
#include <cstdio>

int main() {
  const Eigen::Vector3d d(100, 0, 0);
  const mocap::MotionPath path(mocap::PiecewiseBezier3(
      std::vector<mocap::Bezier3>{mocap::Bezier3{{Eigen::Vector3d::Zero(), d / 3, 2 * d / 3, d}}}));
  const auto graph = mocap::MotionGraph::FromFrameSamples(0.0, 10.0, {0.0, 50.0, 100.0});
  const auto motion = mocap::Motion::Create(path, graph.value());
  const double x = motion.value().Position(0.1).x();
  std::printf("P(0.1 s).x = %.9f mm\n", x);
  return std::abs(x - 50.0) < 1e-9 ? 0 : 1;
}
