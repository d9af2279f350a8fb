// `mocap edit` writing BVH (tools/mocap/bvh_edit.h) on the CMU captures: an empty list gives
// the same poses back, timing edits retime every channel (bones rigid, each output frame the
// input at the clock's time, nothing before the range changed), a spatial edit on the root
// moves the whole skeleton, one on another joint is refused; and --bvh-unit-mm.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "capture_data.h"
#include "mocap/io/bvh.h"
#include "mocap/io/csv.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"
#include "skeleton_test_util.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::ToolRun;

constexpr double kPoseTolMm = 1e-6;
constexpr double kLengthTolMm = 1e-9;
constexpr double kRotationTol = 1e-9;

double RotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
}

class BvhEditTest : public testing::ScratchDirTest {};

Take Read(const std::string& path) {
  Result<TakeRead> read = ReadBvh(path);
  EXPECT_TRUE(read.ok()) << read.status().ToString();
  return read.ok() ? read->take : Take{};
}

using testing::WorstBoneChangeMm;

// The largest rotation difference, over every joint, between output frame k and the input
// at fractional frame u (slerp of the two frames around it).
double WorstRotation(const Skeleton& s, const Take& in, const Take& out, int64_t k, double u) {
  const Eigen::Index i =
      std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(u)), in.bvh->motion.rows() - 2);
  const Pose a = PoseFromChannels(s, in.bvh->motion.row(i).transpose());
  const Pose b = PoseFromChannels(s, in.bvh->motion.row(i + 1).transpose());
  const Pose got = PoseFromChannels(s, out.bvh->motion.row(k).transpose());
  double worst = 0.0;
  for (size_t j = 0; j < s.joints.size(); ++j) {
    if (s.joints[j].rotation_axes.empty()) continue;
    worst = std::max(
        worst, RotationDistance(got.rotations[j],
                                a.rotations[j].slerp(u - static_cast<double>(i), b.rotations[j])));
  }
  return worst;
}

TEST_F(BvhEditTest, AnEmptyListGivesThePosesBack) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string edits = Write("empty.json", R"({"edits": []})");
  for (const char* file : {"cmu_131_01.bvh", "cmu_131_03.bvh"}) {
    const std::string in = testing::CapturePath(file), out = dir_ + "/" + file;
    const ToolRun r = Mocap("edit " + in + " --edits " + edits + " -o " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Take a = Read(in), b = Read(out);
    ASSERT_EQ(a.FrameCount(), b.FrameCount()) << file;
    ASSERT_EQ(a.tracks.size(), b.tracks.size());
    double worst = 0.0;
    for (size_t j = 0; j < a.tracks.size(); ++j)
      worst = std::max(worst,
                       (a.tracks[j].positions_mm - b.tracks[j].positions_mm).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, kPoseTolMm) << file;
    EXPECT_EQ(a.bvh->motion_text, b.bvh->motion_text) << file;
  }
}

// A timing edit on "all", written as BVH: the frame count as the edit says, bones rigid,
// every output frame the input at the reported source frame, nothing before the range
// changed, and after it the input shifted by the change of duration.
void CheckTimingEdit(const std::string& in, const std::string& out, const std::string& report,
                     double range_start_s, double range_end_s, int64_t extra_frames) {
  std::ifstream report_file(report);
  const nlohmann::json j = nlohmann::json::parse(report_file);
  const std::vector<double> source = j.at("bvh_source_frames").get<std::vector<double>>();
  const Take a = Read(in), b = Read(out);
  ASSERT_EQ(b.FrameCount(), a.FrameCount() + extra_frames);
  ASSERT_EQ(static_cast<int64_t>(source.size()), b.FrameCount());
  EXPECT_LT(WorstBoneChangeMm(b), kLengthTolMm);
  Result<Skeleton> s = SkeletonFromBvh(*a.bvh);
  ASSERT_TRUE(s.ok());
  const double rate = a.frame_rate_hz;
  double worst_inside = 0.0, worst_whole = 0.0;
  int64_t inside = 0;
  for (int64_t k = 0; k < b.FrameCount(); ++k) {
    const double t = b.Time(k), u = source[static_cast<size_t>(k)];
    if (k > 0) EXPECT_GE(u, source[static_cast<size_t>(k - 1)]) << k;
    if (t < range_start_s) {
      EXPECT_NEAR(u, static_cast<double>(k), 1e-9);  // the clock is not touched before the range
      EXPECT_EQ(b.bvh->motion_text[static_cast<size_t>(k)],
                a.bvh->motion_text[static_cast<size_t>(k)])
          << "frame " << k << " before the range changed";
      continue;
    }
    if (t > range_end_s + 1e-9 + static_cast<double>(extra_frames) / rate) {
      EXPECT_NEAR(u, static_cast<double>(k - extra_frames), 1e-6) << k;
    }
    if (std::abs(u - std::round(u)) < 1e-9) {
      worst_whole = std::max(worst_whole, WorstRotation(*s, a, b, k, std::round(u)));
    } else {
      ++inside;
      worst_inside = std::max(worst_inside, WorstRotation(*s, a, b, k, u));
    }
  }
  EXPECT_GT(inside, 20) << "the edit should put frames between the input's";
  EXPECT_LT(worst_whole, kRotationTol);
  EXPECT_LT(worst_inside, kRotationTol);
}

TEST_F(BvhEditTest, ATimeScaleOfTheSkeletonRetimesEveryChannel) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string edits =
      Write("scale.json", R"({"edits": [{"op": "time_scale", "factor": 1.5, "range_s": [2, 3]}]})");
  const std::string in = testing::CapturePath("cmu_131_01.bvh"), out = dir_ + "/scaled.bvh",
                    report = dir_ + "/report.json";
  const ToolRun r =
      Mocap("edit " + in + " --edits " + edits + " -o " + out + " --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckTimingEdit(in, out, report, 2.0, 3.0, 60);  // 0.5 s longer at 120 Hz
}

TEST_F(BvhEditTest, ATemporalTranslateOfTheSkeletonRetimesEveryChannel) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string edits = Write("translate.json", R"({"edits": [{"op": "temporal_translate",
      "time_s": 2.0, "delta_mm": 20, "range_s": [1.5, 2.5]}]})");
  const std::string in = testing::CapturePath("cmu_131_03.bvh"), out = dir_ + "/moved.bvh",
                    report = dir_ + "/report.json";
  const ToolRun r =
      Mocap("edit " + in + " --edits " + edits + " -o " + out + " --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CheckTimingEdit(in, out, report, 1.5, 2.5, 0);
}

// A timing edit that names joints still retimes the whole skeleton (one clock), and says so
// on stderr and in the report's warnings.
TEST_F(BvhEditTest, ATimingEditNamingJointsSaysTheWholeSkeletonIsRetimed) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string edits = Write("named.json", R"({"edits": [{"op": "time_scale",
      "markers": ["Hips"], "factor": 1.5, "range_s": [2, 3]}]})");
  const std::string in = testing::CapturePath("cmu_131_01.bvh"), out = dir_ + "/named.bvh",
                    report = dir_ + "/report.json";
  const ToolRun r =
      Mocap("edit " + in + " --edits " + edits + " -o " + out + " --report " + report);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the whole skeleton is retimed"), std::string::npos) << r.output;
  std::ifstream report_file(report);
  const nlohmann::json j = nlohmann::json::parse(report_file);
  ASSERT_EQ(j["warnings"].size(), 1u) << j["warnings"].dump();
  EXPECT_NE(j["warnings"][0].get<std::string>().find("the whole skeleton is retimed"),
            std::string::npos);
}

TEST_F(BvhEditTest, ASpatialEditOfTheRootMovesTheWholeSkeleton) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string edits = Write("root.json", R"({"edits": [{"op": "spatial_translate",
      "markers": ["Hips"], "time_s": 2.0, "delta_mm": [0, 0, 30], "range_s": [1.5, 2.5]}]})");
  const std::string in = testing::CapturePath("cmu_131_01.bvh"), out = dir_ + "/root.bvh";
  const ToolRun r = Mocap("edit " + in + " --edits " + edits + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take a = Read(in), b = Read(out);
  ASSERT_EQ(a.FrameCount(), b.FrameCount());
  EXPECT_LT(WorstBoneChangeMm(b), kLengthTolMm);
  for (int64_t f = 0; f < a.FrameCount(); ++f) {
    const Eigen::RowVector3d move =
        b.tracks[0].positions_mm.row(f) - a.tracks[0].positions_mm.row(f);
    for (size_t j = 0; j < a.tracks.size(); ++j) {
      const Eigen::RowVector3d d =
          b.tracks[j].positions_mm.row(f) - a.tracks[j].positions_mm.row(f);
      ASSERT_LT((d - move).norm(), kPoseTolMm) << a.tracks[j].name << " frame " << f;
    }
    if (a.Time(f) < 1.5 || a.Time(f) > 2.5) {
      EXPECT_EQ(b.bvh->motion_text[static_cast<size_t>(f)],
                a.bvh->motion_text[static_cast<size_t>(f)])
          << f;
    }
    if (f == 240) {  // 2.0 s: the move itself
      EXPECT_LT((move - Eigen::RowVector3d(0, 0, 30)).norm(), kPoseTolMm) << move;
    }
  }
}

// A path scale of a joint that is not a root cannot be written as rotations (a reach or a
// move of one joint is solved by IK: bvh_ik_test); a marker format takes it.
TEST_F(BvhEditTest, AScaleOfAJointTheRotationsPlaceIsRefused) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string in = testing::CapturePath("cmu_131_01.bvh");
  const std::string edits = Write("scale.json", R"({"edits": [{"op": "arc_length_scale",
      "markers": ["LeftAnkle"], "factor": 0.8, "range_s": [1.5, 2.5]}]})");
  const std::string out = dir_ + "/scale.bvh";
  const ToolRun r = Mocap("edit " + in + " --edits " + edits + " -o " + out);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("edit 0 (arc_length_scale): an arc_length_scale on 'LeftAnkle' would "
                          "move a joint that the BVH's rotations place, and only a "
                          "spatial_translate or reach of one joint (by inverse kinematics) or a "
                          "rotate turns them; write a marker format (.trc, .csv) to get the moved "
                          "positions"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  // A marker format takes the moved positions.
  const ToolRun trc = Mocap("edit " + in + " --edits " + edits + " -o " + dir_ + "/scale.trc");
  EXPECT_EQ(trc.exit_code, 0) << trc.output;
}

TEST_F(BvhEditTest, TheBvhUnitScalesThePositions) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string in = testing::CapturePath("cmu_131_01.bvh");
  ToolRun r = Mocap("convert " + in + " " + dir_ + "/cm.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Mocap("convert " + in + " " + dir_ + "/cmu.csv --bvh-unit-mm 56.444");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take a = ReadCsv(dir_ + "/cm.csv").value().take;
  const Take b = ReadCsv(dir_ + "/cmu.csv").value().take;
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  double worst = 0.0;
  for (size_t j = 0; j < a.tracks.size(); ++j) {
    worst = std::max(
        worst,
        (a.tracks[j].positions_mm * 5.6444 - b.tracks[j].positions_mm).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  r = Mocap("info " + in + " --bvh-unit-mm 56.444");
  EXPECT_NE(r.output.find("BVH units of 56.444 mm"), std::string::npos) << r.output;
  for (const char* bad : {"0", "-3", "nan", "inf", "abc", "1e999", "1e-308", "1e7"}) {
    r = Mocap("info " + in + " --bvh-unit-mm " + bad);
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_NE(r.output.find("--bvh-unit-mm"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("is not a BVH unit: expected a finite number of mm above 0"),
              std::string::npos)
        << r.output;
  }
}

}  // namespace
}  // namespace mocap
