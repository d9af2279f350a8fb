// Points that are not markers, through every command as a user runs them: info lists them
// apart, fit does not fit them, edit does not move them (and refuses one named), resample
// carries them linearly, plot does not draw them, convert keeps them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "capture_data.h"
#include "mocap/io/c3d.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::ToolRun;

class PointToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/point_tool_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    // The sample take's first 3 s (5 markers at 120 Hz), with a joint angle in degrees and a
    // hip moment in Nmm that swings by 40000 within a few frames: as a marker it would be a
    // spike hundreds of metres long.
    Take take = ReadCsv(MOCAP_SOURCE_DIR "/data/sample_take.csv").value().take;
    for (Track& t : take.tracks) t.positions_mm.conservativeResize(360, 3);
    Track angle, moment;
    angle.name = "LHipAngles";
    angle.kind = PointKind::kAngle;
    moment.name = "LHipMoment";
    moment.kind = PointKind::kMoment;
    angle.positions_mm.resize(360, 3);
    moment.positions_mm.resize(360, 3);
    for (int i = 0; i < 360; ++i) {
      const double t = i / 120.0;
      angle.positions_mm.row(i) << 20.0 * std::sin(3.0 * t), -5.0 + t, 90.0;
      moment.positions_mm.row(i) << (i % 60 < 3 ? 45000.0 : 5000.0) + i, -300.0 * t, 12.5;
    }
    angle.positions_mm.row(100).setConstant(NAN);  // a gap stays a gap
    take.tracks.insert(take.tracks.begin() + 2, angle);
    take.tracks.push_back(moment);
    take_ = dir_ + "/take.c3d";
    ASSERT_TRUE(WriteC3d(take, take_).ok());
    input_ = ReadC3d(take_).value().take;
  }

  // The input's track of that name.
  const Track& In(const std::string& name) const { return *input_.FindTrack(name); }

  static void ExpectSameValues(const Track& a, const Track& b) {
    ASSERT_EQ(a.FrameCount(), b.FrameCount()) << a.name;
    for (int64_t i = 0; i < a.FrameCount(); ++i) {
      ASSERT_EQ(a.IsValid(i), b.IsValid(i)) << a.name << " row " << i;
      if (a.IsValid(i))
        ASSERT_EQ(a.positions_mm.row(i), b.positions_mm.row(i)) << a.name << " row " << i;
    }
  }

  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ + "/" + name) << text;
  }

  std::string dir_, take_;
  Take input_;
};

TEST_F(PointToolTest, InfoListsThemApartFromTheMarkers) {
  const ToolRun text = Mocap("info " + take_);
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("C3D take, 5 markers, 360 frames"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("not markers: 2 points (1 angle, 1 moment), carried through as read"),
            std::string::npos)
      << text.output;
  EXPECT_NE(text.output.find("LHipMoment"), std::string::npos);
  const ToolRun json = Mocap("info --json " + take_);
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const nlohmann::json j = nlohmann::json::parse(json.output);
  EXPECT_EQ(j["marker_count"], 5);
  EXPECT_EQ(j["non_marker_count"], 2);
  EXPECT_EQ(j["non_marker_kinds"], nlohmann::json({{"angle", 1}, {"moment", 1}}));
  ASSERT_EQ(j["markers"].size(), 5u);
  for (const auto& m : j["markers"]) EXPECT_FALSE(m.contains("kind")) << m;
  ASSERT_EQ(j["non_marker_points"].size(), 2u);
  EXPECT_EQ(j["non_marker_points"][0]["name"], "LHipAngles");
  EXPECT_EQ(j["non_marker_points"][0]["kind"], "angle");
  EXPECT_EQ(j["non_marker_points"][0]["gaps"], 1);
  EXPECT_EQ(j["non_marker_points"][1]["name"], "LHipMoment");
  EXPECT_EQ(j["non_marker_points"][1]["kind"], "moment");
  EXPECT_EQ(j["non_marker_points"][1]["valid_frames"], 360);
}

TEST_F(PointToolTest, FitListsThemAndCarriesThemIntoTheResampledTake) {
  const ToolRun r =
      Mocap("fit " + take_ + " -o " + dir_ + "/fit.json --resampled " + dir_ + "/fitted.c3d");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not fitted, not markers: 1 angle, 1 moment"), std::string::npos)
      << r.output;
  std::ifstream in(dir_ + "/fit.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["markers"].size(), 5u);
  for (const auto& m : j["markers"]) EXPECT_NE(m["name"], "LHipMoment");
  EXPECT_EQ(j["non_marker_points"],
            nlohmann::json::parse(R"([{"name": "LHipAngles", "kind": "angle"},
                                                              {"name": "LHipMoment", "kind": "moment"}])"));
  const Take fitted = ReadC3d(dir_ + "/fitted.c3d").value().take;
  ASSERT_EQ(fitted.tracks.size(), 7u);
  EXPECT_EQ(fitted.tracks[2].name, "LHipAngles");  // in its place among the markers
  EXPECT_EQ(fitted.tracks[2].kind, PointKind::kAngle);
  EXPECT_EQ(fitted.tracks[6].kind, PointKind::kMoment);
  ExpectSameValues(fitted.tracks[2], In("LHipAngles"));
  ExpectSameValues(fitted.tracks[6], In("LHipMoment"));

  const ToolRun named = Mocap("fit " + take_ + " -o " + dir_ + "/one.json --marker LHipMoment");
  EXPECT_EQ(named.exit_code, 1);
  EXPECT_NE(named.output.find(
                "take.c3d: --marker: 'LHipMoment' is a moment, not a marker; fit fits markers"),
            std::string::npos)
      << named.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/one.json"));
}

TEST_F(PointToolTest, EditMovesOnlyMarkersAndRefusesANamedMoment) {
  // A time scale of every marker lengthens the take: the other points are padded with gaps.
  Write(
      "all.json",
      R"({"edits": [{"op": "time_scale", "markers": "all", "factor": 1.5, "range_s": [1.0, 2.0]}]})");
  const ToolRun r = Mocap("edit " + take_ + " --edits " + dir_ + "/all.json -o " + dir_ +
                          "/edited.c3d --report " + dir_ + "/edits_report.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(
      r.output.find(
          "the points that are not markers (1 angle, 1 moment) are kept as read, padded with gaps"),
      std::string::npos)
      << r.output;
  const Take edited = ReadC3d(dir_ + "/edited.c3d").value().take;
  ASSERT_EQ(edited.tracks.size(), 7u);
  EXPECT_GT(edited.FrameCount(), 360);
  const Track& moment = *edited.FindTrack("LHipMoment");
  EXPECT_EQ(moment.kind, PointKind::kMoment);
  for (int64_t i = 0; i < edited.FrameCount(); ++i) {
    if (i < 360) {
      ASSERT_EQ(moment.positions_mm.row(i), In("LHipMoment").positions_mm.row(i)) << i;
    } else {
      ASSERT_FALSE(moment.IsValid(i)) << i;
    }
  }
  std::ifstream report(dir_ + "/edits_report.json");
  EXPECT_EQ(nlohmann::json::parse(report)["non_marker_points"].size(), 2u);

  Write("named.json",
        R"({"edits": [{"op": "spatial_translate", "markers": ["LASI", "LHipMoment"], "time_s": 1.5,
                          "delta_mm": [0, 0, 30], "range_s": [1.0, 2.0]}]})");
  const ToolRun named =
      Mocap("edit " + take_ + " --edits " + dir_ + "/named.json -o " + dir_ + "/named.c3d");
  EXPECT_EQ(named.exit_code, 1);
  EXPECT_NE(
      named.output.find(
          "named.json: edit 0 (spatial_translate): 'LHipMoment' is a moment, not a marker; edits "
          "move markers"),
      std::string::npos)
      << named.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/named.c3d"));
}

TEST_F(PointToolTest, ResampleCarriesThemLinearlyInTime) {
  const ToolRun r = Mocap("resample " + take_ + " -o " + dir_ + "/240.c3d --rate 240");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("LHipMoment   moment (not a marker), linear in time"), std::string::npos)
      << r.output;
  const Take out = ReadC3d(dir_ + "/240.c3d").value().take;
  ASSERT_EQ(out.tracks.size(), 7u);
  ASSERT_EQ(out.FrameCount(), 2 * 360 - 1);
  const Track& moment = *out.FindTrack("LHipMoment");
  const Track& angle = *out.FindTrack("LHipAngles");
  EXPECT_EQ(moment.kind, PointKind::kMoment);
  EXPECT_EQ(angle.kind, PointKind::kAngle);
  // The output's lists name them, so they read back as what they are.
  EXPECT_EQ(out.c3d->Find("POINT", "MOMENTS")->Strings(), std::vector<std::string>{"LHipMoment"});
  const Track& m = In("LHipMoment");
  for (int i = 0; i + 1 < 360; ++i) {
    ASSERT_EQ(moment.positions_mm.row(2 * i), m.positions_mm.row(i)) << i;  // on a sample: as read
    const Eigen::RowVector3d half = 0.5 * (m.positions_mm.row(i) + m.positions_mm.row(i + 1));
    // Between: on the line (to a float's precision, as C3D stores it).
    ASSERT_LT((moment.positions_mm.row(2 * i + 1) - half).norm(), 1e-2) << i;
  }
  // Beside the angle's gap (input row 100), the output has gaps too.
  EXPECT_FALSE(angle.IsValid(199));
  EXPECT_FALSE(angle.IsValid(200));
  EXPECT_FALSE(angle.IsValid(201));
  EXPECT_TRUE(angle.IsValid(198));

  const ToolRun same = Mocap("resample " + take_ + " -o " + dir_ + "/same.csv");
  ASSERT_EQ(same.exit_code, 0) << same.output;
  const Take csv = ReadCsv(dir_ + "/same.csv").value().take;
  ExpectSameValues(*csv.FindTrack("LHipMoment"), m);
  EXPECT_EQ(csv.FindTrack("LHipMoment")->kind, PointKind::kMoment);  // the CSV's point_kind line

  const ToolRun named =
      Mocap("resample " + take_ + " -o " + dir_ + "/named.c3d --marker LHipAngles");
  EXPECT_EQ(named.exit_code, 1);
  EXPECT_NE(
      named.output.find("'LHipAngles' is an angle, not a marker; resample interpolates markers"),
      std::string::npos)
      << named.output;
}

TEST_F(PointToolTest, PlotDrawsOnlyMarkersAndListsTheOthers) {
  const ToolRun r = Mocap("plot " + take_ + " --out " + dir_ + "/plots --width 320");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream page_file(dir_ + "/plots/take.html");
  const std::string page((std::istreambuf_iterator<char>(page_file)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("<h2>Points that are not markers</h2>"), std::string::npos);
  EXPECT_NE(page.find("<tr><td>LHipMoment</td><td>moment</td><td>360</td><td>0</td></tr>"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("<p>5 markers, 360 frames"), std::string::npos);
  int pictures = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_ + "/plots")) {
    EXPECT_EQ(e.path().filename().string().find("LHip"), std::string::npos) << e.path();
    pictures += e.path().extension() == ".png" ? 1 : 0;
  }
  EXPECT_GE(pictures, 5);

  const ToolRun named = Mocap("plot " + take_ + " --out " + dir_ + "/named --marker LHipMoment");
  EXPECT_EQ(named.exit_code, 1);
  EXPECT_NE(named.output.find("'LHipMoment' is a moment, not a marker; the pictures draw markers"),
            std::string::npos)
      << named.output;
}

TEST_F(PointToolTest, ConvertKeepsThemThroughCsvAndWarnsForTrc) {
  const ToolRun csv = Mocap("convert " + take_ + " " + dir_ + "/take.csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  EXPECT_NE(csv.output.find("5 markers and 1 angle, 1 moment (kept as read)"), std::string::npos)
      << csv.output;
  const ToolRun back = Mocap("convert " + dir_ + "/take.csv " + dir_ + "/back.c3d");
  ASSERT_EQ(back.exit_code, 0) << back.output;
  const Take again = ReadC3d(dir_ + "/back.c3d").value().take;
  ASSERT_EQ(again.tracks.size(), input_.tracks.size());
  for (size_t k = 0; k < again.tracks.size(); ++k) {
    EXPECT_EQ(again.tracks[k].kind, input_.tracks[k].kind) << again.tracks[k].name;
    ExpectSameValues(again.tracks[k], input_.tracks[k]);
  }
  const ToolRun trc = Mocap("convert " + take_ + " " + dir_ + "/take.trc");
  ASSERT_EQ(trc.exit_code, 0) << trc.output;
  EXPECT_NE(trc.output.find("2 points that are not markers ('LHipAngles' (angle), 'LHipMoment' "
                            "(moment)) are written as "
                            "marker columns"),
            std::string::npos)
      << trc.output;
}

TEST(PointToolRealFiles, InfoCountsPyCgm2ModelOutputsByKind) {
  MOCAP_NEED_CAPTURE_DATA();
  const ToolRun r =
      Mocap("info --json " + testing::CapturePath("c3dorg_s00_Vicon_pyCGM2_Walking01.c3d"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["marker_count"], 108);
  EXPECT_EQ(j["non_marker_count"], 63);
  EXPECT_EQ(j["non_marker_kinds"],
            nlohmann::json({{"angle", 24}, {"force", 14}, {"moment", 13}, {"power", 12}}));
  EXPECT_EQ(j["markers"].size(), 108u);
  EXPECT_EQ(j["non_marker_points"].size(), 63u);
}

}  // namespace
}  // namespace mocap
