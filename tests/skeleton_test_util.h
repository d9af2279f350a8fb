// Small BVH skeletons for the IK and skeleton-edit tests: written as BVH text and read with
// the project's reader (unit 1 mm), and the checks every edited skeleton must pass.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <charconv>
#include <functional>
#include <string>
#include <vector>

#include "mocap/io/bvh.h"
#include "mocap/take/take.h"

namespace mocap::testing {

// One joint of a test skeleton: its parent (index, -1 for the root), offset in mm, and its
// rotation channels (a prefix of "ZYX" or another order); an End Site has none.
struct TestJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();
  std::string rotations = "ZYX";
  bool end_site = false;
};

inline std::string Shortest(double v) {
  char b[32];
  return std::string(b, std::to_chars(b, b + sizeof(b), v).ptr);
}

// The BVH text of the joints (parents before children, the root with position channels)
// and the motion rows (degrees; the root's three positions first).
inline std::string BvhText(const std::vector<TestJoint>& joints, const Eigen::MatrixXd& motion) {
  std::string text = "HIERARCHY\n";
  // Writes joint j and its children, depth-first; the file's order must be the joints'.
  std::vector<int> order;
  std::function<void(int, int)> write = [&](int j, int depth) {
    const TestJoint& t = joints[static_cast<size_t>(j)];
    const std::string pad(static_cast<size_t>(depth), ' ');
    order.push_back(j);
    text += pad + (t.end_site ? "End Site" : (t.parent < 0 ? "ROOT " : "JOINT ") + t.name) + "\n" +
            pad + "{\n" + pad + " OFFSET " + Shortest(t.offset_mm.x()) + " " +
            Shortest(t.offset_mm.y()) + " " + Shortest(t.offset_mm.z()) + "\n";
    if (!t.end_site) {
      const size_t n = t.rotations.size() + (t.parent < 0 ? 3 : 0);
      text += pad + " CHANNELS " + std::to_string(n);
      if (t.parent < 0) text += " Xposition Yposition Zposition";
      for (char c : t.rotations) text += std::string(" ") + c + "rotation";
      text += "\n";
    }
    for (size_t c = 0; c < joints.size(); ++c) {
      if (joints[c].parent == j) write(static_cast<int>(c), depth + 1);
    }
    text += pad + "}\n";
  };
  write(0, 0);
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], static_cast<int>(i));
  text += "MOTION\nFrames: " + std::to_string(motion.rows()) + "\nFrame Time: 0.01\n";
  for (Eigen::Index r = 0; r < motion.rows(); ++r) {
    for (Eigen::Index c = 0; c < motion.cols(); ++c)
      text += (c > 0 ? " " : "") + Shortest(motion(r, c));
    text += "\n";
  }
  return text;
}

inline Take ParseTestBvh(const std::string& text) {
  BvhReadOptions o;
  o.unit_mm = 1.0;
  Result<TakeRead> read = ParseBvh(text, "test.bvh", o);
  EXPECT_TRUE(read.ok()) << read.status().ToString();
  return read.ok() ? read->take : Take{};
}

// The largest change of a bone's length over every frame of a take read from BVH (each
// joint's distance from its parent against its offset; the roots' children included).
inline double WorstBoneChangeMm(const Take& take) {
  double worst = 0.0;
  const BvhRecord& r = *take.bvh;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    if (r.joints[j].parent < 0) continue;
    const double length = r.joints[j].offset.norm() * r.unit_mm;
    const auto& child = take.tracks[j].positions_mm;
    const auto& parent = take.tracks[static_cast<size_t>(r.joints[j].parent)].positions_mm;
    for (int64_t f = 0; f < take.FrameCount(); ++f)
      worst = std::max(worst, std::abs((child.row(f) - parent.row(f)).norm() - length));
  }
  return worst;
}

}  // namespace mocap::testing
