// `mocap edit X.bvh` with skeleton edits (bvh_edit.h over edit/skeleton_edit.h) on the CMU
// captures: a reach of the left ankle 5 cm away over 1 s, written as BVH and as TRC —
// every bone's length constant to 1e-9 mm at every frame (from the files read back), the
// ankle at the target at time_s to 1e-6 mm, FK of the written BVH equal to the TRC's
// positions, rows outside the range and joints outside the chain unchanged as text, the
// report's IK fields; a rotate; and the command's refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "capture_data.h"
#include "mocap/io/bvh.h"
#include "mocap/io/trc.h"
#include "mocap/skeleton/forward_kinematics.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"
#include "skeleton_test_util.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::ToolRun;

constexpr double kLengthTolMm = 1e-9;
constexpr double kGoalTolMm = 1e-6;

class BvhIkTest : public testing::ScratchDirTest {};

// The CMU files' unit: 1/0.45 inch (their ASF's length unit), so a leg is about 80 cm long.
constexpr double kCmuUnitMm = 56.444;

Take Read(const std::string& path, double unit_mm = 10.0) {
  BvhReadOptions options;
  options.unit_mm = unit_mm;
  Result<TakeRead> read = ReadBvh(path, options);
  EXPECT_TRUE(read.ok()) << read.status().ToString();
  return read.ok() ? read->take : Take{};
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + testing::Shortest(v.x()) + ", " + testing::Shortest(v.y()) + ", " +
         testing::Shortest(v.z()) + "]";
}

// The largest change of a bone's length in marker positions (a TRC), the skeleton's.
double WorstBoneChangeMm(const Take& positions, const BvhRecord& skeleton) {
  double worst = 0.0;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int p = skeleton.joints[j].parent;
    if (p < 0) continue;
    const double length = skeleton.joints[j].offset.norm() * skeleton.unit_mm;
    const Track* child = positions.FindTrack(skeleton.joints[j].name);
    const Track* parent = positions.FindTrack(skeleton.joints[static_cast<size_t>(p)].name);
    EXPECT_TRUE(child != nullptr && parent != nullptr) << skeleton.joints[j].name;
    if (child == nullptr || parent == nullptr) continue;
    for (int64_t f = 0; f < positions.FrameCount(); ++f) {
      worst = std::max(
          worst,
          std::abs((child->positions_mm.row(f) - parent->positions_mm.row(f)).norm() - length));
    }
  }
  return worst;
}

TEST_F(BvhIkTest, AReachOfTheLeftAnkleKeepsBonesRigidAndMeetsTheGoal) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const char* file : {"cmu_131_01.bvh", "cmu_131_03.bvh"}) {
    const std::string in = testing::CapturePath(file);
    const Take a = Read(in, kCmuUnitMm);
    const Track* ankle = a.FindTrack("LeftAnkle");
    ASSERT_NE(ankle, nullptr);
    const int64_t time_row = 240;  // 2.0 s
    // 5 cm away: 4 cm towards the hip and 3 cm across (within the leg's reach).
    const Eigen::Vector3d p = ankle->positions_mm.row(time_row).transpose();
    const Eigen::Vector3d up =
        (Eigen::Vector3d(a.FindTrack("LeftHip")->positions_mm.row(time_row)) - p).normalized();
    const Eigen::Vector3d across = up.cross(Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d target = p + 40 * up + 30 * across;
    const std::string edits =
        Write("reach.json",
              "{\"edits\": [{\"op\": \"reach\", \"markers\": [\"LeftAnkle\"], "
              "\"time_s\": 2.0, \"target_mm\": " +
                  Vec(target) + ", \"range_s\": [1.5, 2.5]}]}");
    const std::string out = dir_ + "/reach.bvh", trc = dir_ + "/reach.trc",
                      report = dir_ + "/report.json";
    const std::string unit = " --bvh-unit-mm " + testing::Shortest(kCmuUnitMm);
    ToolRun r =
        Mocap("edit " + in + " --edits " + edits + " -o " + out + " --report " + report + unit);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = Mocap("edit " + in + " --edits " + edits + " -o " + trc + unit);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Take b = Read(out, kCmuUnitMm);
    ASSERT_EQ(b.FrameCount(), a.FrameCount());
    const double bones = testing::WorstBoneChangeMm(b);
    EXPECT_LT(bones, kLengthTolMm) << file;
    const Track* moved = b.FindTrack("LeftAnkle");
    const double miss = (moved->positions_mm.row(time_row).transpose() - target).norm();
    EXPECT_LT(miss, kGoalTolMm) << file;
    // Outside [1.5, 2.5] s every row as read; inside, only the chain's rotation columns.
    const BvhRecord& rec = *a.bvh;
    std::vector<int> chain_columns;
    for (const char* joint : {"LeftHip", "LeftKnee"}) {
      for (const BvhJoint& j : rec.joints) {
        if (j.name != joint) continue;
        for (int c = 0; c < 3; ++c) chain_columns.push_back(j.first_channel + c);
      }
    }
    int64_t changed = 0;
    for (int64_t k = 0; k < a.FrameCount(); ++k) {
      const auto& x = rec.motion_text[static_cast<size_t>(k)];
      const auto& y = b.bvh->motion_text[static_cast<size_t>(k)];
      if (a.Time(k) <= 1.5 || a.Time(k) >= 2.5) {
        ASSERT_EQ(x, y) << file << ": row " << k << " outside the range changed";
        continue;
      }
      changed += x != y ? 1 : 0;
      for (size_t c = 0; c < x.size(); ++c) {
        if (std::find(chain_columns.begin(), chain_columns.end(), static_cast<int>(c)) ==
            chain_columns.end())
          ASSERT_EQ(x[c], y[c]) << file << ": row " << k << " column " << c;
      }
    }
    EXPECT_EQ(changed, 119) << file;
    // Smooth in time: no chain angle bends faster (its second difference per frame) than
    // 1 degree beyond the fastest the capture bends any of them over the range. (Before the
    // continuity term a CMU knee twisted by 20 degrees within 6 frames: 6.5 degrees.)
    double captured = 0.0, edited = 0.0;
    for (int c : chain_columns) {
      for (int64_t k = 180; k <= 300; ++k) {  // [1.5, 2.5] s
        const auto d2 = [&](const Eigen::MatrixXd& m) {
          return std::abs(m(k + 1, c) - 2 * m(k, c) + m(k - 1, c));
        };
        captured = std::max(captured, d2(rec.motion));
        edited = std::max(edited, d2(b.bvh->motion));
      }
    }
    EXPECT_LT(edited, captured + 1.0) << file;
    // The hip socket stays: the chain starts there (LHipJoint, the pelvis bone, is not in it).
    const double socket =
        (a.FindTrack("LeftHip")->positions_mm - b.FindTrack("LeftHip")->positions_mm)
            .rowwise()
            .norm()
            .maxCoeff();
    EXPECT_EQ(socket, 0.0) << file;
    // The TRC of the same edit: the FK of the same rotations, bones rigid (the bug of a
    // joint's track moved as a free marker, which stretched the shin, is gone).
    Result<TakeRead> t = ReadTrc(trc);
    ASSERT_TRUE(t.ok()) << t.status().ToString();
    const double trc_bones = WorstBoneChangeMm(t->take, rec);
    EXPECT_LT(trc_bones, kLengthTolMm) << file;
    double fk_vs_trc = 0.0;
    for (const Track& track : b.tracks) {
      const Track* other = t->take.FindTrack(track.name);
      ASSERT_NE(other, nullptr) << track.name;
      fk_vs_trc =
          std::max(fk_vs_trc, (track.positions_mm - other->positions_mm).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(fk_vs_trc, kGoalTolMm) << file;
    // The report says what the IK did.
    std::ifstream report_file(report);
    const nlohmann::json j = nlohmann::json::parse(report_file);
    const nlohmann::json& ik = j.at("edits").at(0).at("ik");
    EXPECT_EQ(ik.at("joint"), "LeftAnkle");
    EXPECT_EQ(ik.at("chain"), nlohmann::json({"LeftHip", "LeftKnee"}));
    EXPECT_EQ(ik.at("frames_solved"), 119);
    EXPECT_LT(ik.at("worst_goal_miss_mm").get<double>(), kGoalTolMm);
    EXPECT_LT(ik.at("goal_miss_at_time_mm").get<double>(), kGoalTolMm);
    EXPECT_GT(ik.at("max_rotation_change_deg").get<double>(), 0.5);
    EXPECT_LT(ik.at("max_rotation_change_deg").get<double>(), 60.0);  // no joint spun
    std::cout << file << ": bones " << bones << " mm (TRC " << trc_bones << "), goal miss " << miss
              << " mm, second differences " << edited << " deg (captured " << captured
              << "), FK vs TRC " << fk_vs_trc << " mm, hip socket moved " << socket << " mm, "
              << ik.dump() << "\n";
  }
}

// A time scale after the reach, over a range before it, makes the take 0.25 s longer before
// the reach (30 frames at 120 Hz): the reach's time_s and range are on the clock before
// that edit, so the ankle is at the target at output frame 270 (2.25 s), bones rigid.
TEST_F(BvhIkTest, ATimingEditAfterAReachMovesItWithTheClock) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string in = testing::CapturePath("cmu_131_01.bvh");
  const Take a = Read(in, kCmuUnitMm);
  const Eigen::Vector3d target =
      a.FindTrack("LeftAnkle")->positions_mm.row(240).transpose() + Eigen::Vector3d(0, 30, 20);
  const std::string edits =
      Write("later.json",
            "{\"edits\": [{\"op\": \"reach\", \"markers\": [\"LeftAnkle\"], \"time_s\": 2.0, "
            "\"target_mm\": " +
                Vec(target) +
                ", \"range_s\": [1.5, 2.5]}, {\"op\": \"time_scale\", \"factor\": 1.5, "
                "\"range_s\": [0.5, 1.0]}]}");
  const std::string out = dir_ + "/later.bvh";
  const ToolRun r = Mocap("edit " + in + " --edits " + edits + " -o " + out + " --bvh-unit-mm " +
                          testing::Shortest(kCmuUnitMm));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take b = Read(out, kCmuUnitMm);
  ASSERT_EQ(b.FrameCount(), a.FrameCount() + 30);
  EXPECT_LT(testing::WorstBoneChangeMm(b), kLengthTolMm);
  const double miss = (b.FindTrack("LeftAnkle")->positions_mm.row(270).transpose() - target).norm();
  EXPECT_LT(miss, kGoalTolMm) << miss;
  // After the scale's end corrections and before the reach's range: the input, 30 rows on.
  for (int64_t k = 160; k <= 210; ++k) {
    ASSERT_EQ(b.bvh->motion_text[static_cast<size_t>(k)],
              a.bvh->motion_text[static_cast<size_t>(k - 30)])
        << k;
  }
}

// A target out of the leg's reach: the ankle goes as close as it can, the output is
// written, and the warning (stderr and the report) names the joint, the target, the miss
// and the chain's reach; bones stay rigid.
TEST_F(BvhIkTest, AnUnreachableTargetIsReachedAsCloseAsPossibleAndSaid) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string in = testing::CapturePath("cmu_131_01.bvh");
  const std::string edits = Write("far.json", R"({"edits": [{"op": "reach",
      "markers": ["LeftAnkle"], "time_s": 2.0, "target_mm": [0, 5000, 0], "range_s": [1.5, 2.5]}]})");
  const std::string out = dir_ + "/far.bvh", report = dir_ + "/report.json";
  const ToolRun r =
      Mocap("edit " + in + " --edits " + edits + " -o " + out + " --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: edit 0: 'LeftAnkle' cannot reach [0, 5000, 0] mm at 2 s: it "
                          "stops "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("(the chain from 'LeftHip' reaches at most "), std::string::npos)
      << r.output;
  std::ifstream report_file(report);
  const nlohmann::json j = nlohmann::json::parse(report_file);
  const nlohmann::json& edit = j.at("edits").at(0);
  ASSERT_EQ(edit.at("warnings").size(), 1u) << edit.dump();
  EXPECT_TRUE(j.at("warnings").empty()) << j.dump();  // the edit's, not the take's
  EXPECT_GT(edit.at("ik").at("goal_miss_at_time_mm").get<double>(), 1000.0);
  EXPECT_LT(testing::WorstBoneChangeMm(Read(out)), kLengthTolMm);
}

// A rotate of the left knee by 30 degrees about its parent's x axis at 2 s: bones rigid in
// both outputs, the rows outside untouched, the report's "rotate" entry.
TEST_F(BvhIkTest, ARotateTurnsAJointAndItsChildrenFollow) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string in = testing::CapturePath("cmu_131_01.bvh");
  const std::string edits = Write("rotate.json", R"({"edits": [{"op": "rotate",
      "markers": ["LeftKnee"], "time_s": 2.0, "axis": [1, 0, 0], "angle_deg": 30,
      "range_s": [1.5, 2.5]}]})");
  const std::string out = dir_ + "/rotate.bvh", report = dir_ + "/report.json";
  ToolRun r = Mocap("edit " + in + " --edits " + edits + " -o " + out + " --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Mocap("edit " + in + " --edits " + edits + " -o " + dir_ + "/rotate.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take a = Read(in), b = Read(out);
  EXPECT_LT(testing::WorstBoneChangeMm(b), kLengthTolMm);
  for (int64_t k = 0; k < a.FrameCount(); ++k) {
    if (a.Time(k) <= 1.5 || a.Time(k) >= 2.5)
      ASSERT_EQ(a.bvh->motion_text[static_cast<size_t>(k)],
                b.bvh->motion_text[static_cast<size_t>(k)]);
  }
  // At 2 s the shin has turned 30 degrees about the x axis of the knee's parent (the thigh,
  // LeftHip), carried into the world by the thigh's orientation; the knee stays.
  const auto at = [](const Take& t, const char* name) {
    return Eigen::Vector3d(t.FindTrack(name)->positions_mm.row(240));
  };
  Result<Skeleton> s = SkeletonFromBvh(*a.bvh);
  ASSERT_TRUE(s.ok());
  const JointFrames frames =
      ForwardKinematics(*s, PoseFromChannels(*s, a.bvh->motion.row(240).transpose()));
  const Eigen::Vector3d axis =
      frames.orientations[static_cast<size_t>(s->Find("LeftHip"))] * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d before = at(a, "LeftAnkle") - at(a, "LeftKnee");
  const Eigen::Vector3d after = at(b, "LeftAnkle") - at(b, "LeftKnee");
  EXPECT_LT((at(a, "LeftKnee") - at(b, "LeftKnee")).norm(), 1e-9);
  EXPECT_LT((Eigen::AngleAxisd(30 * M_PI / 180, axis) * before - after).norm(), 1e-9)
      << after.transpose();
  std::ifstream report_file(report);
  const nlohmann::json j = nlohmann::json::parse(report_file);
  EXPECT_EQ(j.at("edits").at(0).at("rotate").at("joint"), "LeftKnee");
  EXPECT_NEAR(j.at("edits").at(0).at("rotate").at("max_rotation_change_deg").get<double>(), 30.0,
              1e-12);
}

// The command's refusals, each naming the edit and what is wrong; nothing written.
TEST_F(BvhIkTest, Refusals) {
  const std::string sample = MOCAP_SOURCE_DIR "/data/sample_take.csv";
  const auto refused = [&](const std::string& in, const std::string& edit,
                           const std::string& want) {
    const std::string edits = Write("e.json", "{\"edits\": [" + edit + "]}");
    const std::string out = dir_ + "/out.bvh";
    const ToolRun r = Mocap("edit " + in + " --edits " + edits + " -o " + out);
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(want), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  };
  refused(sample, R"({"op": "rotate", "markers": ["RHAND"], "time_s": 2, "axis": [0, 0, 1],
      "angle_deg": 10, "range_s": [1.5, 2.5]})",
          "e.json: edit 0 (rotate): rotate turns a joint: it names a joint of a skeleton, but this "
          "take has markers, not joints (a BVH take has them)");
  refused(sample, R"({"op": "rotate", "markers": ["RHAND"], "time_s": 2, "axis": [0, 0, 0],
      "angle_deg": 10, "range_s": [1.5, 2.5]})",
          "e.json: edit 0: field 'axis': [0,0,0] has no direction (expected a non-zero vector "
          "[x, y, z] of finite numbers; its length does not matter)");
  refused(sample, R"({"op": "rotate", "time_s": 2, "axis": [0, 0, 1], "angle_deg": 10,
      "range_s": [1.5, 2.5]})",
          "e.json: edit 0: field 'markers': expected the one joint to turn");
  MOCAP_NEED_CAPTURE_DATA();
  const std::string cmu = testing::CapturePath("cmu_131_01.bvh");
  refused(cmu, R"({"op": "spatial_translate", "markers": ["LeftAnkle"], "time_s": 2,
      "delta_mm": [0, 0, 50], "range_s": [1.5, 2.5], "chain_root": "LeftThigh"})",
          "e.json: edit 0 (spatial_translate): chain_root 'LeftThigh' is not a joint of the "
          "skeleton");
  refused(cmu, R"({"op": "spatial_translate", "markers": ["LeftAnkle"], "time_s": 2,
      "delta_mm": [0, 0, 50], "range_s": [1.5, 2.5], "chain_root": "RightHip"})",
          "e.json: edit 0 (spatial_translate): inverse kinematics: chain_root 'RightHip' is not "
          "above 'LeftAnkle' (above it: LeftKnee, LeftHip, LHipJoint, Hips)");
  refused(cmu, R"({"op": "spatial_translate", "markers": "all", "time_s": 2,
      "delta_mm": [0, 0, 50], "range_s": [1.5, 2.5], "chain_root": "LeftHip"})",
          "e.json: edit 0 (spatial_translate): chain_root 'LeftHip' names the chain of a move of "
          "one joint by inverse kinematics, but this edit moves the whole skeleton (\"all\")");
  // mocap plot --edits draws a rotate where it shows: on the skeleton written as BVH, the
  // edited skeleton over the input's (the markers' fits do not turn).
  const std::string rotate = Write("rotate.json", R"({"edits": [{"op": "rotate",
      "markers": ["LeftKnee"], "time_s": 2, "axis": [1, 0, 0], "angle_deg": 20,
      "range_s": [1.5, 2.5]}]})");
  const ToolRun plot = Mocap("plot " + cmu + " --edits " + rotate + " --out " + dir_ + "/plots");
  EXPECT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_EQ(plot.output.find("not drawn"), std::string::npos) << plot.output;
  std::ifstream page(dir_ + "/plots/cmu_131_01.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("Skeleton after the edits (black)"), std::string::npos);
  // A move of the root after a reach: the reach's target would not move with it.
  const std::string later = Write("later.json", R"({"edits": [
      {"op": "spatial_translate", "markers": ["LeftAnkle"], "time_s": 2, "delta_mm": [0, 0, 10],
       "range_s": [1.5, 2.5]},
      {"op": "reach", "markers": ["LeftAnkle"], "time_s": 2, "target_mm": [0, 0, 0],
       "range_s": [1.5, 2.5]},
      {"op": "spatial_translate", "markers": ["Hips"], "time_s": 2, "delta_mm": [0, 0, 10],
       "range_s": [1.5, 2.5]}]})");
  const ToolRun r = Mocap("edit " + cmu + " --edits " + later + " -o " + dir_ + "/later.bvh");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("edit 2 (spatial_translate): it moves the skeleton by its root after "
                          "the reach of edit 1"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace mocap
