// The mocap program as a user runs it: exit codes, messages, and files written (or not).
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "capture_data.h"
#include "file_util.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/c3d.h"
#include "mocap/io/csv.h"
#include "mocap/io/take_file.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::Shell;
using testing::ToolRun;

void WriteFile(const std::string& path, const std::string& text) {
  mocap::testing::WriteBytes(path, text);
}

class ToolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/tool_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string dir_;
  const std::string sample_ = MOCAP_SOURCE_DIR "/data/sample_take.csv";
};

TEST_F(ToolTest, ResampleUpsamplesTheSampleTake) {
  const ToolRun r = Mocap("resample " + sample_ + " -o " + dir_ + "/out.csv --rate 240");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1200 frames at 120 Hz -> 2399 frames at 240 Hz"), std::string::npos)
      << r.output;
  const Take in = ReadCsv(sample_).value().take;
  const Take out = ReadCsv(dir_ + "/out.csv").value().take;
  EXPECT_EQ(out.frame_rate_hz, 240.0);
  ASSERT_EQ(out.tracks.size(), in.tracks.size());
  for (size_t k = 0; k < in.tracks.size(); ++k) {
    for (int i = 0; i < in.FrameCount(); ++i) {
      // Every other output frame is an input frame: the same point, or a gap where it was one.
      ASSERT_EQ(out.tracks[k].IsValid(2 * i), in.tracks[k].IsValid(i))
          << in.tracks[k].name << " " << i;
      if (in.tracks[k].IsValid(i)) {
        EXPECT_LT((out.tracks[k].positions_mm.row(2 * i) - in.tracks[k].positions_mm.row(i)).norm(),
                  1e-6);
      }
    }
  }
}

TEST_F(ToolTest, ResampleSelectsMarkers) {
  const ToolRun r =
      Mocap("resample " + sample_ + " -o " + dir_ + "/two.csv --marker TOOL --marker FLOOR");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take out = ReadCsv(dir_ + "/two.csv").value().take;
  ASSERT_EQ(out.tracks.size(), 2u);
  EXPECT_EQ(out.tracks[0].name, "TOOL");
  const ToolRun bad = Mocap("resample " + sample_ + " -o " + dir_ + "/none.csv --marker NOPE");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("no marker named 'NOPE'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/none.csv"));
}

TEST_F(ToolTest, BadInputFailsWithAMessageAndWritesNothing) {
  std::FILE* f = std::fopen((dir_ + "/broken.csv").c_str(), "w");
  std::fputs("frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,two,3\n", f);
  std::fclose(f);
  const ToolRun r = Mocap("resample " + dir_ + "/broken.csv -o " + dir_ + "/out.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("broken.csv:3: field 4 ('A_y')"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/out.csv"));

  const ToolRun missing = Mocap("resample " + dir_ + "/absent.csv -o " + dir_ + "/out.csv");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("absent.csv: cannot open"), std::string::npos) << missing.output;

  const ToolRun format = Mocap("resample " + sample_ + " -o " + dir_ + "/out.xyz");
  EXPECT_EQ(format.exit_code, 1);
  EXPECT_NE(format.output.find("cannot tell the format from the extension '.xyz'"),
            std::string::npos)
      << format.output;
}

TEST_F(ToolTest, InfoDescribesATakeInTextAndJson) {
  const ToolRun text = Mocap("info " + sample_);
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(
      text.output.find("CSV take, 5 markers, 1200 frames (0-1199) at 120 Hz, 10.000 s, units mm"),
      std::string::npos)
      << text.output;
  const ToolRun json = Mocap("info --json " + sample_);
  ASSERT_EQ(json.exit_code, 0) << json.output;
  for (const char* field : {"\"format\": \"CSV\"", "\"frame_rate_hz\": 120.0",
                            "\"frame_count\": 1200", "\"marker_count\": 5", "\"name\": \"RHAND\"",
                            "\"longest_gap_frames\": 90", "\"analog_channels\": 0"}) {
    EXPECT_NE(json.output.find(field), std::string::npos) << field << "\n" << json.output;
  }
}

// One rule for a take's duration in every report: frames / rate (the edit report gave
// (frames - 1) / rate while info and the batch summary gave frames / rate).
TEST_F(ToolTest, EveryReportGivesTheDurationAsFramesOverTheRate) {
  const auto duration = [&](const std::string& path) {
    return nlohmann::json::parse(ReadFileToString(path).value()).at("duration_s").get<double>();
  };
  const std::string empty = dir_ + "/none.json";
  mocap::testing::WriteBytes(empty, "{\"edits\": []}");
  ASSERT_EQ(Mocap("edit " + sample_ + " --edits " + empty + " -o " + dir_ + "/e.csv --report " +
                  dir_ + "/e.json")
                .exit_code,
            0);
  ASSERT_EQ(
      Mocap("clean " + sample_ + " -o " + dir_ + "/c.csv --report " + dir_ + "/c.json").exit_code,
      0);
  const ToolRun info = Mocap("info --json " + sample_);
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const double info_s = nlohmann::json::parse(info.output).at("duration_s").get<double>();
  EXPECT_EQ(info_s, 1200 / 120.0);
  EXPECT_EQ(duration(dir_ + "/e.json"), info_s);
}

TEST_F(ToolTest, UnitsFlagSetsACsvInputsUnitsOnEveryCommand) {
  // A Time/NAME_X spreadsheet without units: mm unless --units says otherwise.
  std::FILE* f = std::fopen((dir_ + "/sheet.csv").c_str(), "w");
  std::fputs("Time,A_X,A_Y,A_Z\n0,1,2,3\n0.01,1.5,2,3\n0.02,2,2.5,3\n", f);
  std::fclose(f);
  ToolRun r = Mocap("info " + dir_ + "/sheet.csv --units m");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 frames (0-2) at 100 Hz, 0.030 s, units m"), std::string::npos)
      << r.output;
  r = Mocap("convert " + dir_ + "/sheet.csv " + dir_ + "/mm.csv --units cm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take mm = ReadCsv(dir_ + "/mm.csv").value().take;
  EXPECT_EQ(mm.tracks[0].positions_mm.row(2), Eigen::RowVector3d(20, 25, 30));
  for (const char* command :
       {"fit X -o OUT.json", "clean X -o OUT.csv", "resample X -o OUT.csv", "plot X --out OUT"}) {
    std::string c = command;
    c.replace(c.find('X'), 1, dir_ + "/sheet.csv");
    c.replace(c.find("OUT"), 3, dir_ + "/out");
    EXPECT_EQ(Mocap(c + " --units mm").exit_code, 0) << c;
    const ToolRun bad = Mocap(c + " --units furlong");
    EXPECT_EQ(bad.exit_code, 2) << c;
    EXPECT_NE(bad.output.find("'furlong' is not a unit: expected m, cm or mm"), std::string::npos)
        << bad.output;
  }
}

TEST_F(ToolTest, InfoOnARealC3dCountsGapsAndAnalog) {
  MOCAP_NEED_CAPTURE_DATA();
  const ToolRun r = Mocap("info --json " + testing::CapturePath("ezc3d_Vicon.c3d"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"analog_channels\": 38"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"analog_rate_hz\": 2000.0"), std::string::npos);
  EXPECT_NE(r.output.find("\"frame_count\": 580"), std::string::npos);
}

TEST_F(ToolTest, ConvertBetweenFormatsKeepsTheSamples) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string c3d = testing::CapturePath("ezc3d_Vicon.c3d");
  ASSERT_EQ(Mocap("convert " + c3d + " " + dir_ + "/v.trc").exit_code, 0);
  ASSERT_EQ(Mocap("convert " + dir_ + "/v.trc " + dir_ + "/v.csv").exit_code, 0);
  const ToolRun back = Mocap("convert " + dir_ + "/v.csv " + dir_ + "/v.c3d");
  ASSERT_EQ(back.exit_code, 0) << back.output;
  const Take a = ReadC3d(c3d).value().take;
  const Take b = ReadC3d(dir_ + "/v.c3d").value().take;
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  EXPECT_EQ(a.first_frame, b.first_frame);
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    EXPECT_EQ(a.tracks[k].name, b.tracks[k].name);
    for (int64_t i = 0; i < a.FrameCount(); ++i) {
      ASSERT_EQ(a.tracks[k].IsValid(i), b.tracks[k].IsValid(i));
      // C3D floats through shortest-form text and back: the same floats.
      if (a.tracks[k].IsValid(i))
        ASSERT_EQ(a.tracks[k].positions_mm.row(i), b.tracks[k].positions_mm.row(i));
    }
  }
  // BVH joints to a marker format; a marker take cannot become BVH.
  const std::string bvh = testing::CapturePath("cmu_131_01.bvh");
  ASSERT_EQ(Mocap("convert " + bvh + " " + dir_ + "/joints.c3d").exit_code, 0);
  EXPECT_EQ(ReadC3d(dir_ + "/joints.c3d").value().take.tracks.size(), 38u);
  const ToolRun refused = Mocap("convert " + c3d + " " + dir_ + "/no.bvh");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("only takes read from BVH can be written as BVH"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/no.bvh"));
}

TEST_F(ToolTest, ConvertRefusesABrokenFileAndWritesNothing) {
  MOCAP_NEED_CAPTURE_DATA();
  std::string bytes = ReadFileToString(testing::CapturePath("c3dorg_s01_Eb015pi.c3d")).value();
  bytes[512 + 3] = 7;  // processor type
  ASSERT_TRUE(WriteFileAtomically(dir_ + "/bad.c3d", bytes).ok());
  const ToolRun r = Mocap("convert " + dir_ + "/bad.c3d " + dir_ + "/out.trc");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.c3d: byte 515: processor type 7"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/out.trc"));
}

TEST_F(ToolTest, FitWritesCurvesAndTheResampledTake) {
  const ToolRun r =
      Mocap("fit " + sample_ + " -o " + dir_ + "/fit.json --resampled " + dir_ + "/fit.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = ReadFileToString(dir_ + "/fit.json").value();
  for (const char* field :
       {"\"noise_sigma_mm\"", "\"tolerance_mm\"", "\"segments\"", "\"graph_keys\"",
        "\"outlier_frames\": [\n    450\n   ]", "\"control_points_mm\"", "\"knots_s\""}) {
    EXPECT_NE(json.find(field), std::string::npos) << field;
  }
  const Take in = ReadCsv(sample_).value().take;
  const Take out = ReadCsv(dir_ + "/fit.csv").value().take;
  ASSERT_EQ(out.FrameCount(), in.FrameCount());
  ASSERT_EQ(out.tracks.size(), in.tracks.size());
  // LASI's 12-frame gap is bridged; RHAND's 0.75 s gap stays a gap.
  EXPECT_TRUE(out.FindTrack("LASI")->IsValid(305));
  EXPECT_FALSE(out.FindTrack("RHAND")->IsValid(520));
  const ToolRun bad = Mocap("fit " + sample_ + " -o " + dir_ + "/x.json --marker NOPE");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/x.json"));
}

TEST_F(ToolTest, UsageErrorsExitTwo) {
  EXPECT_EQ(Mocap("").exit_code, 2);
  EXPECT_EQ(Mocap("resample").exit_code, 2);
  EXPECT_EQ(Mocap("resample a.csv -o b.csv --rate -5").exit_code, 2);
  EXPECT_EQ(Mocap("frobnicate").exit_code, 2);
  EXPECT_EQ(Mocap("--help").exit_code, 0);
}

// An empty list gives the capture itself (every sample as read), or with --from-fit the
// fitted take.
TEST_F(ToolTest, EditWithAnEmptyListGivesTheCaptureOrWithFromFitTheFittedTake) {
  {
    std::FILE* f = std::fopen((dir_ + "/empty.json").c_str(), "w");
    std::fputs("{\"edits\": []}\n", f);
    std::fclose(f);
  }
  const ToolRun fit =
      Mocap("fit " + sample_ + " -o " + dir_ + "/fit.json --resampled " + dir_ + "/fitted.csv");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const ToolRun kept =
      Mocap("edit " + sample_ + " --edits " + dir_ + "/empty.json -o " + dir_ + "/kept.csv");
  ASSERT_EQ(kept.exit_code, 0) << kept.output;
  const Take in = ReadCsv(sample_).value().take;
  const Take k = ReadCsv(dir_ + "/kept.csv").value().take;
  ASSERT_EQ(in.FrameCount(), k.FrameCount());
  for (size_t t = 0; t < in.tracks.size(); ++t) {
    EXPECT_TRUE(
        in.tracks[t].positions_mm.cwiseEqual(k.tracks[t].positions_mm).count() +
            (in.tracks[t].positions_mm.array().isNaN() && k.tracks[t].positions_mm.array().isNaN())
                .count() ==
        in.tracks[t].positions_mm.size())
        << in.tracks[t].name;
  }
  const ToolRun edit = Mocap("edit " + sample_ + " --edits " + dir_ + "/empty.json --from-fit -o " +
                             dir_ + "/edited.csv");
  ASSERT_EQ(edit.exit_code, 0) << edit.output;
  const Take a = ReadCsv(dir_ + "/fitted.csv").value().take;
  const Take b = ReadCsv(dir_ + "/edited.csv").value().take;
  ASSERT_EQ(a.FrameCount(), b.FrameCount());
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    for (int64_t i = 0; i < a.FrameCount(); ++i) {
      ASSERT_EQ(a.tracks[k].IsValid(i), b.tracks[k].IsValid(i)) << k << " " << i;
      if (a.tracks[k].IsValid(i))
        EXPECT_LT((a.tracks[k].positions_mm.row(i) - b.tracks[k].positions_mm.row(i)).norm(), 1e-9);
    }
  }
}

TEST_F(ToolTest, EditAppliesTheSampleEditList) {
  const ToolRun r = Mocap("edit " + sample_ +
                          " --edits " MOCAP_SOURCE_DIR "/data/sample_edits.json --from-fit -o " +
                          dir_ + "/edited.csv --report " + dir_ + "/report.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take in = ReadCsv(sample_).value().take;
  const Take out = ReadCsv(dir_ + "/edited.csv").value().take;
  // The time scale of 1.5 s by 1.5 lengthens the take by 0.75 s: 90 frames at 120 Hz.
  EXPECT_EQ(out.FrameCount(), in.FrameCount() + 90);
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/report.json"));
  // Against the fitted take (what an empty list gives): nothing moves before the first
  // range (1 s; to 1e-6 mm, the arc-length table's accuracy on the edited path), RHAND is 30 mm
  // higher at 1.5 s (its spatial move's goal), and LASI and RASI have moved along their paths at 2
  // s (40 mm along a curving path: a chord of nearly 40 mm).
  const ToolRun fit =
      Mocap("fit " + sample_ + " -o " + dir_ + "/fit.json --resampled " + dir_ + "/fitted.csv");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const Take fitted = ReadCsv(dir_ + "/fitted.csv").value().take;
  ASSERT_EQ(fitted.first_frame, 0);
  auto at = [](const Take& t, const std::string& name, int64_t row) {
    return Eigen::Vector3d(t.FindTrack(name)->positions_mm.row(row).transpose());
  };
  for (const Track& t : fitted.tracks) {
    for (int64_t row = 0; row < 120; ++row) {
      if (!t.IsValid(row)) continue;
      EXPECT_LT((at(out, t.name, row) - at(fitted, t.name, row)).norm(), 1e-6)
          << t.name << " " << row;
    }
  }
  EXPECT_LT((at(out, "RHAND", 180) - at(fitted, "RHAND", 180) - Eigen::Vector3d(0, 0, 30)).norm(),
            1e-4);
  for (const char* name : {"LASI", "RASI"}) {
    const double moved = (at(out, name, 240) - at(fitted, name, 240)).norm();
    EXPECT_GT(moved, 35.0) << name;
    EXPECT_LE(moved, 40.0 + 1e-6) << name;
  }
}

// Untouched is untouched (issue 32): one spatial move of one marker over 1 s of a real gait
// take. Every other marker, and every frame outside the range, is the input's sample bit for
// bit in C3D, TRC and CSV outputs; inside the range the output less the edited fit
// (--from-fit) is the capture less the unedited fit (an empty list, --from-fit), to 1e-6 mm:
// the capture's detail rides along with the move.
bool SameSample(const Take& a, size_t k, int64_t i, const Take& b, int64_t j) {
  const Eigen::RowVector3d x = a.tracks[k].positions_mm.row(i), y = b.tracks[k].positions_mm.row(j);
  return (x.array() == y.array() || (x.array().isNaN() && y.array().isNaN())).all();
}

TEST_F(ToolTest, EditKeepsEveryUntouchedSampleAndCarriesTheCapturesDetail) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string in_path = testing::CapturePath("btk_Gait.c3d");
  const Take in = ReadTake(in_path).value().take;
  size_t moved = 0;  // the marker seen longest
  for (size_t k = 0; k < in.tracks.size(); ++k) {
    if (in.tracks[k].IsMarker() && in.tracks[k].ValidCount() > in.tracks[moved].ValidCount())
      moved = k;
  }
  const std::string name = in.tracks[moved].name;
  const double rate = in.frame_rate_hz, t0 = in.StartTime();
  // 1 s in the middle of the marker's longest run of valid frames.
  int64_t run_first = 0, run_length = 0;
  for (int64_t i = 0, start = -1; i <= in.FrameCount(); ++i) {
    const bool valid = i < in.FrameCount() && in.tracks[moved].IsValid(i);
    if (valid && start < 0) start = i;
    if (!valid && start >= 0) {
      if (i - start > run_length) run_first = start, run_length = i - start;
      start = -1;
    }
  }
  ASSERT_GT(run_length, 1.2 * rate);
  const double mid =
      t0 + (static_cast<double>(run_first) + 0.5 * static_cast<double>(run_length)) / rate;
  const double lo = mid - 0.5, hi = mid + 0.5;
  WriteFile(dir_ + "/one.json",
            fmt::format(R"({{"edits": [{{"op": "spatial_translate", "markers": ["{}"], "time_s": )"
                        R"({}, "range_s": [{}, {}], "delta_mm": [0, 30, 0]}}]}})",
                        name, 0.5 * (lo + hi), lo, hi));
  WriteFile(dir_ + "/none.json", R"({"edits": []})");
  for (const char* ext : {"c3d", "trc", "csv"}) {
    const std::string out_path = dir_ + "/out." + ext;
    const ToolRun r = Mocap("edit " + in_path + " --edits " + dir_ + "/one.json -o " + out_path);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Take out = ReadTake(out_path).value().take;
    ASSERT_EQ(out.FrameCount(), in.FrameCount()) << ext;
    int64_t inside = 0;
    for (size_t k = 0; k < in.tracks.size(); ++k) {
      for (int64_t i = 0; i < in.FrameCount(); ++i) {
        const double t = t0 + static_cast<double>(i) / rate;
        if (k == moved && t > lo && t < hi) {
          ++inside;
          continue;
        }
        ASSERT_TRUE(SameSample(in, k, i, out, i)) << ext << " " << in.tracks[k].name << " " << i;
      }
    }
    EXPECT_GE(inside, 0.9 * rate) << ext;
  }
  // The detail, in CSV (every double written so that it reads back exactly).
  ASSERT_EQ(Mocap("edit " + in_path + " --edits " + dir_ + "/one.json --from-fit -o " + dir_ +
                  "/edited_fit.csv")
                .exit_code,
            0);
  ASSERT_EQ(Mocap("edit " + in_path + " --edits " + dir_ + "/none.json --from-fit -o " + dir_ +
                  "/fit.csv")
                .exit_code,
            0);
  const Take out = ReadTake(dir_ + "/out.csv").value().take;
  const Take edited_fit = ReadTake(dir_ + "/edited_fit.csv").value().take;
  const Take fit = ReadTake(dir_ + "/fit.csv").value().take;
  int64_t checked = 0;
  double largest_detail = 0.0;
  for (int64_t i = 0; i < in.FrameCount(); ++i) {
    const double t = t0 + static_cast<double>(i) / rate;
    if (!(t > lo && t < hi) || !in.tracks[moved].IsValid(i) || !fit.tracks[moved].IsValid(i))
      continue;
    const Eigen::RowVector3d detail =
        in.tracks[moved].positions_mm.row(i) - fit.tracks[moved].positions_mm.row(i);
    const Eigen::RowVector3d carried =
        out.tracks[moved].positions_mm.row(i) - edited_fit.tracks[moved].positions_mm.row(i);
    EXPECT_LT((carried - detail).norm(), 1e-6) << i;
    largest_detail = std::max(largest_detail, detail.norm());
    ++checked;
  }
  EXPECT_GE(checked, 0.9 * rate);
  EXPECT_GT(largest_detail, 0.01);  // there was detail to carry
}

// A time scale by 2 of every marker over [1, 2] s of the sample (120 Hz): before the range
// every frame is the capture's; after it, output frame i shows capture frame i - 120 (the
// range lasts 1 s longer), bit for bit.
TEST_F(ToolTest, EditKeepsTheCaptureShiftedByATimeScale) {
  WriteFile(dir_ + "/scale.json",
            R"({"edits": [{"op": "time_scale", "range_s": [1, 2], "factor": 2}]})");
  const ToolRun r =
      Mocap("edit " + sample_ + " --edits " + dir_ + "/scale.json -o " + dir_ + "/out.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take in = ReadCsv(sample_).value().take;
  const Take out = ReadCsv(dir_ + "/out.csv").value().take;
  ASSERT_EQ(out.FrameCount(), in.FrameCount() + 120);
  for (size_t k = 0; k < in.tracks.size(); ++k) {
    for (int64_t i = 0; i <= 120; ++i) ASSERT_TRUE(SameSample(in, k, i, out, i)) << k << " " << i;
    for (int64_t i = 360; i < out.FrameCount(); ++i)
      ASSERT_TRUE(SameSample(in, k, i - 120, out, i)) << k << " " << i;
  }
}

// remove_samples through the commands: `mocap edit` takes RHAND's frames 300..309 out and
// refills them (the report says how), every other marker is written as the fitted take has
// it, RHAND stays within the refit's 0.05 mm elsewhere; `mocap plot --edits` draws it.
TEST_F(ToolTest, EditRemovesSamplesAndRefillsThemAndPlotDrawsIt) {
  {
    std::ofstream list(dir_ + "/remove.json");
    list << R"({"edits": [{"op": "remove_samples", "markers": ["RHAND"], "frames": [300, 309]}]})";
  }
  const ToolRun none = Mocap("edit " + sample_ +
                             " --edits " MOCAP_SOURCE_DIR "/data/sample_edits.json --first 0 -o " +
                             dir_ + "/fitted.csv");
  ASSERT_EQ(none.exit_code, 0) << none.output;
  const ToolRun r = Mocap("edit " + sample_ + " --edits " + dir_ + "/remove.json -o " + dir_ +
                          "/removed.csv --report " + dir_ + "/report.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take fitted = ReadCsv(dir_ + "/fitted.csv").value().take;
  const Take out = ReadCsv(dir_ + "/removed.csv").value().take;
  ASSERT_EQ(out.FrameCount(), fitted.FrameCount());
  for (const Track& t : fitted.tracks) {
    const Track& o = *out.FindTrack(t.name);
    for (int64_t row = 0; row < t.FrameCount(); ++row) {
      ASSERT_EQ(o.IsValid(row), t.IsValid(row)) << t.name << " " << row;
      if (!t.IsValid(row)) continue;
      const double moved = (o.positions_mm.row(row) - t.positions_mm.row(row)).norm();
      if (t.name != "RHAND") {
        EXPECT_EQ(moved, 0.0) << t.name << " " << row;
      } else if (row < 300 || row > 309) {
        EXPECT_LE(moved, 0.05 + 1e-6) << row;  // the CSV's digits on top of the refit's
      }
    }
  }
  const nlohmann::json report =
      nlohmann::json::parse(ReadFileToString(dir_ + "/report.json").value());
  const nlohmann::json& removed = report["edits"][0]["removed"][0];
  EXPECT_EQ(removed["marker"], "RHAND");
  EXPECT_EQ(removed["frames_removed"], 10);
  EXPECT_TRUE(removed["filled_by"] == "rigid" || removed["filled_by"] == "space_time")
      << removed.dump();
  EXPECT_EQ(report["edits"][0]["frames"], nlohmann::json({300, 309}));
  const ToolRun plot =
      Mocap("plot " + sample_ + " --edits " + dir_ + "/remove.json --out " + dir_ + "/plots");
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/plots/sample_take.html")) << plot.output;
}

// `mocap plot --rotation JOINT`: a BVH joint's rotation path on its sphere, listed on the
// page; a joint that is not there, or a take that is not BVH, is an error naming it.
TEST_F(ToolTest, PlotDrawsABvhJointsRotationOnItsSphere) {
  ToolRun r = Mocap("plot " + sample_ + " --out " + dir_ + "/csv --rotation LASI");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--rotation LASI: rotation paths need a BVH take"), std::string::npos)
      << r.output;
  MOCAP_NEED_CAPTURE_DATA();
  const std::string bvh = testing::CapturePath("cmu_131_01.bvh");
  r = Mocap("plot " + bvh + " --out " + dir_ + "/bad --rotation Tail");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--rotation Tail: no joint of that name"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/bad/cmu_131_01.html"));
  r = Mocap("plot " + bvh + " --out " + dir_ + "/good --rotation LeftHip --rotation RightElbow");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* joint : {"LeftHip", "RightElbow"}) {
    EXPECT_TRUE(std::filesystem::exists(dir_ + "/good/cmu_131_01_rotation_" + joint + ".png"))
        << joint;
  }
  const std::string page = ReadFileToString(dir_ + "/good/cmu_131_01.html").value();
  EXPECT_NE(page.find("cmu_131_01_rotation_LeftHip.png"), std::string::npos);
  EXPECT_NE(page.find("The rotation of LeftHip"), std::string::npos);
}

// Undo without touching the list: --first N gives exactly what a list of its first N
// edits gives, and the edit list file is left as it was.
TEST_F(ToolTest, EditFirstUndoesTheLaterEdits) {
  const std::string list = MOCAP_SOURCE_DIR "/data/sample_edits.json";
  const std::string before = ReadFileToString(list).value();
  const ToolRun undone =
      Mocap("edit " + sample_ + " --edits " + list + " --first 3 -o " + dir_ + "/undone.csv");
  ASSERT_EQ(undone.exit_code, 0) << undone.output;
  // The same list cut by hand after its third edit.
  {
    const std::string three = before.substr(0, before.find("{\"op\": \"time_scale\""));
    std::string cut = three.substr(0, three.find_last_of(',')) + "\n]}\n";
    std::FILE* f = std::fopen((dir_ + "/three.json").c_str(), "w");
    std::fputs(cut.c_str(), f);
    std::fclose(f);
  }
  const ToolRun three =
      Mocap("edit " + sample_ + " --edits " + dir_ + "/three.json -o " + dir_ + "/three.csv");
  ASSERT_EQ(three.exit_code, 0) << three.output;
  EXPECT_EQ(ReadFileToString(dir_ + "/undone.csv").value(),
            ReadFileToString(dir_ + "/three.csv").value());
  EXPECT_EQ(ReadFileToString(list).value(), before);
  // Undoing the time scale keeps the take's length.
  EXPECT_EQ(ReadCsv(dir_ + "/undone.csv").value().take.FrameCount(),
            ReadCsv(sample_).value().take.FrameCount());
  const ToolRun too_many =
      Mocap("edit " + sample_ + " --edits " + list + " --first 9 -o " + dir_ + "/x.csv");
  EXPECT_EQ(too_many.exit_code, 2);
  EXPECT_NE(too_many.output.find("holds only 4 edits"), std::string::npos) << too_many.output;
}

TEST_F(ToolTest, EditErrorsNameTheEditAndTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"edits": [{"op": "temporal_translate", "time_s": 2, "range_s": [1, 3]}]})",
       "edit 0: field 'delta_mm': missing"},
      {R"({"edits": [{"op": "time_scale", "factor": 2, "range_s": [1, 3]}, {"op": "spin", "range_s": [1, 2]}]})",
       "edit 1: field 'op'"},
      {R"({"edits": [{"op": "velocity", "time_s": 2, "detla_mm_per_s": 5, "range_s": [1, 3]}]})",
       "field 'detla_mm_per_s': not a field of velocity"},
      {R"({"edits": [{"op": "temporal_translate", "time_s": 5, "delta_mm": 1, "range_s": [1, 3]}]})",
       "field 'time_s': 5 is not inside range_s"},
      {R"({"edits": [{"op": "spatial_translate", "time_s": 2, "delta_mm": [1, 2], "range_s": [1, 3]}]})",
       "field 'delta_mm': expected [x, y, z]"},
      {R"({"edits": [{"op": "temporal_translate", "markers": ["NOPE"], "time_s": 2, "delta_mm": 1, "range_s": [1, 3]}]})",
       "edit 0 (temporal_translate): no marker named 'NOPE'"},
      {R"({"edits": [{"op": "temporal_translate", "markers": ["LASI"], "time_s": 2, "delta_mm": 90000, "range_s": [1.5, 2.5]}]})",
       "allowed: ["},
      {R"({"edits": 3})", "expected an object with an \"edits\" array"},
  };
  for (const auto& [json, expected] : cases) {
    std::FILE* f = std::fopen((dir_ + "/bad.json").c_str(), "w");
    std::fputs(json, f);
    std::fclose(f);
    const ToolRun r =
        Mocap("edit " + sample_ + " --edits " + dir_ + "/bad.json -o " + dir_ + "/out.csv");
    EXPECT_EQ(r.exit_code, 1) << json;
    EXPECT_NE(r.output.find(expected), std::string::npos) << json << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir_ + "/out.csv"));
  }
}

TEST_F(ToolTest, EditWritesARealC3dThatReadsBack) {
  MOCAP_NEED_CAPTURE_DATA();
  {
    std::FILE* f = std::fopen((dir_ + "/edits.json").c_str(), "w");
    std::fputs(R"({"edits": [{"op": "time_scale", "factor": 1.2, "range_s": [2.0, 3.0]},
                             {"op": "temporal_translate", "markers": "all", "time_s": 1.5, "delta_mm": 15, "range_s": [1.0, 1.9]}]})",
               f);
    std::fclose(f);
  }
  const std::string input = testing::CapturePath("opensim_walking5.c3d");
  const ToolRun r =
      Mocap("edit " + input + " --edits " + dir_ + "/edits.json -o " + dir_ + "/edited.c3d");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Take in = ReadTake(input).value().take;
  const TakeRead out = ReadTake(dir_ + "/edited.c3d").value();
  EXPECT_TRUE(out.warnings.empty());
  EXPECT_EQ(out.take.tracks.size(), in.tracks.size());
  EXPECT_NEAR(out.take.FrameCount(), in.FrameCount() + 50, 2);  // 0.2 s longer at 250 Hz
  EXPECT_EQ(out.take.tracks[0].name, in.tracks[0].name);
  // The analog channels no longer fit the frames and are left out; the header still says
  // what ANALOG:RATE says (analog samples per frame), as other readers check.
  ASSERT_TRUE(out.take.c3d.has_value());
  EXPECT_EQ(out.take.c3d->analog.cols(), 0);
  const std::string bytes = ReadFileToString(dir_ + "/edited.c3d").value();
  const int header_samples =
      static_cast<uint8_t>(bytes[18]) | (static_cast<uint8_t>(bytes[19]) << 8);
  const std::vector<double> analog_rate = out.take.c3d->Find("ANALOG", "RATE")->Numbers();
  EXPECT_EQ(header_samples, std::lround(analog_rate.at(0) / out.take.frame_rate_hz));
  EXPECT_EQ(out.take.c3d->Find("ANALOG", "USED")->Numbers().at(0), 0.0);
}

// A take whose markers all end in a gap (btk_mocap36: the last 229 frames): a time scale
// makes the take longer by as much as the range, even though no marker's motion reaches
// the new end, so nothing after the range is cut off.
TEST_F(ToolTest, EditLengthensATakeThatEndsInAGap) {
  MOCAP_NEED_CAPTURE_DATA();
  {
    std::FILE* f = std::fopen((dir_ + "/edits.json").c_str(), "w");
    std::fputs(
        R"({"edits": [{"op": "time_scale", "markers": "all", "factor": 1.2, "range_s": [4.14, 8.28]}]})",
        f);
    std::fclose(f);
  }
  {
    std::FILE* f = std::fopen((dir_ + "/empty.json").c_str(), "w");
    std::fputs("{\"edits\": []}\n", f);
    std::fclose(f);
  }
  const std::string input = testing::CapturePath("btk_mocap36.c3d");
  const ToolRun r =
      Mocap("edit " + input + " --edits " + dir_ + "/edits.json -o " + dir_ + "/edited.c3d");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ToolRun fitted_run =
      Mocap("edit " + input + " --edits " + dir_ + "/empty.json -o " + dir_ + "/fitted.c3d");
  ASSERT_EQ(fitted_run.exit_code, 0) << fitted_run.output;
  const Take in = ReadTake(input).value().take;
  const Take fitted = ReadTake(dir_ + "/fitted.c3d").value().take;
  const Take out = ReadTake(dir_ + "/edited.c3d").value().take;
  EXPECT_EQ(fitted.FrameCount(), in.FrameCount());
  EXPECT_EQ(out.FrameCount(),
            in.FrameCount() + 82);  // 0.828 s at 100 Hz, on the input's frame grid
  // The motion's last frame comes 0.828 s later (to the frame the grid rounds), and the
  // trailing gap keeps its length.
  auto last_valid = [](const Track& t) {
    int64_t last = -1;
    for (int64_t f = 0; f < t.FrameCount(); ++f) last = t.IsValid(f) ? f : last;
    return last;
  };
  for (size_t k = 0; k < in.tracks.size(); ++k) {
    EXPECT_NEAR(static_cast<double>(last_valid(out.tracks[k])),
                static_cast<double>(last_valid(fitted.tracks[k])) + 82.8, 1.0)
        << in.tracks[k].name;
  }
}

// The issue's rigid set: three markers of one rigid body (a triangle that turns and
// travels, exact samples), the first with a 0.2 s gap that --max-gap-s 0.1 does not
// bridge. A time scale by 2 of [1, 3] s on "all" retimes them all on one clock, so the
// triangle stays rigid in the output file and the gap moves with the clock. By hand: the
// reference's scaled S is S(1 + (t - 1) / 2) over the middle [2, 4] s of the new range
// (the end corrections act over a quarter at each end), so output row i there is the
// fitted take's row (i + 120) / 2 for even i, the gap (1.9, 2.1) s is now (2.8, 3.2) s
// (rows 337 to 383), and from 5 s on row i is the fitted row i - 240.
TEST_F(ToolTest, EditTimeScaleOnAllKeepsARigidSetWithAGapRigid) {
  const double rate = 120.0;
  const std::vector<Eigen::Vector3d> body = {{-90, -60, 0}, {110, -50, 10}, {-20, 110, -10}};
  auto at = [&](size_t k, double t) -> Eigen::Vector3d {
    const double a = 0.8 * t + 0.2 * std::sin(1.3 * t);
    const Eigen::Vector3d c(500 * t, 150 * std::sin(0.5 * t), 1000 + 30 * std::sin(t));
    const Eigen::Vector3d b = body[k];
    return c + Eigen::Vector3d(std::cos(a) * b.x() - std::sin(a) * b.y(),
                               std::sin(a) * b.x() + std::cos(a) * b.y(), b.z());
  };
  Take take;
  take.frame_rate_hz = rate;
  for (size_t k = 0; k < body.size(); ++k) {
    Track track;
    track.name = "P" + std::to_string(k);
    track.positions_mm.resize(480, 3);
    for (Eigen::Index i = 0; i < 480; ++i) {
      const bool gap = k == 0 && i >= 229 && i <= 251;  // (1.9, 2.1) s
      track.positions_mm.row(i) = gap ? Eigen::RowVector3d::Constant(std::nan(""))
                                      : Eigen::RowVector3d(at(k, i / rate).transpose());
    }
    take.tracks.push_back(std::move(track));
  }
  ASSERT_TRUE(WriteCsv(take, dir_ + "/rigid.csv").ok());
  {
    std::FILE* f = std::fopen((dir_ + "/scale.json").c_str(), "w");
    std::fputs(
        R"({"edits": [{"op": "time_scale", "markers": "all", "factor": 2, "range_s": [1.0, 3.0]}]})",
        f);
    std::fclose(f);
    f = std::fopen((dir_ + "/empty.json").c_str(), "w");
    std::fputs("{\"edits\": []}\n", f);
    std::fclose(f);
  }
  const std::string flags = " --max-gap-s 0.1 --tolerance-mm 0.05";
  const ToolRun r = Mocap("edit " + dir_ + "/rigid.csv --edits " + dir_ + "/scale.json -o " + dir_ +
                          "/scaled.csv" + flags);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("left unedited"), std::string::npos) << r.output;
  const ToolRun fit = Mocap("edit " + dir_ + "/rigid.csv --edits " + dir_ + "/empty.json -o " +
                            dir_ + "/fitted.csv" + flags);
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const Take out = ReadCsv(dir_ + "/scaled.csv").value().take;
  const Take fitted = ReadCsv(dir_ + "/fitted.csv").value().take;
  ASSERT_EQ(out.FrameCount(), 480 + 240);
  ASSERT_EQ(fitted.FrameCount(), 480);
  // The gap of P0 at the warped times, and nowhere else; the others have none.
  for (int64_t i = 0; i < out.FrameCount(); ++i) {
    EXPECT_EQ(out.tracks[0].IsValid(i), i < 337 || i > 383) << "P0 row " << i;
    EXPECT_TRUE(out.tracks[1].IsValid(i) && out.tracks[2].IsValid(i)) << "row " << i;
  }
  // Every marker at the fitted take's row of the same old time, where that is a row.
  double worst = 0.0;
  int compared = 0;
  for (int64_t i = 0; i < out.FrameCount(); ++i) {
    int64_t old_row = -1;
    if (i <= 120)
      old_row = i;
    else if (i >= 240 && i <= 480 && i % 2 == 0)
      old_row = (i + 120) / 2;
    else if (i >= 600)
      old_row = i - 240;
    if (old_row < 0) continue;
    for (size_t k = 0; k < 3; ++k) {
      ASSERT_EQ(out.tracks[k].IsValid(i), fitted.tracks[k].IsValid(old_row)) << k << " " << i;
      if (!out.tracks[k].IsValid(i)) continue;
      worst = std::max(
          worst,
          (out.tracks[k].positions_mm.row(i) - fitted.tracks[k].positions_mm.row(old_row)).norm());
      ++compared;
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(compared, 1000);  // 362 rows of three markers, less the gap's 23
  // The body stays rigid at every output frame: each distance is the true one, to twice the
  // fit's tolerance (a marker left on the old clock would be off by a second's travel, 500 mm).
  double worst_distance = 0.0;
  for (int64_t i = 0; i < out.FrameCount(); ++i) {
    for (size_t j = 0; j < 3; ++j) {
      for (size_t k = j + 1; k < 3; ++k) {
        if (!out.tracks[j].IsValid(i) || !out.tracks[k].IsValid(i)) continue;
        const double d =
            (out.tracks[j].positions_mm.row(i) - out.tracks[k].positions_mm.row(i)).norm();
        worst_distance = std::max(worst_distance, std::abs(d - (body[j] - body[k]).norm()));
      }
    }
  }
  EXPECT_LT(worst_distance, 0.1);
}

// A marker whose samples make no motion: no edit can move it, so it is written as captured
// where no edit acts and as gaps elsewhere (with --from-fit, as gaps throughout), with a
// warning that says so.
TEST_F(ToolTest, EditWritesAMarkerWithoutAFittedMotionAsGapsAndSaysSo) {
  Take take;
  take.frame_rate_hz = 100.0;
  for (const char* name : {"MOVING", "LONE"}) {
    Track track;
    track.name = name;
    track.positions_mm = Eigen::MatrixX3d::Constant(300, 3, std::nan(""));
    for (Eigen::Index i = 0; i < 300; ++i) {
      if (track.name == "MOVING")
        track.positions_mm.row(i) = Eigen::RowVector3d(4.0 * i, 100 * std::sin(0.02 * i), 900);
    }
    if (track.name == "LONE") {
      track.positions_mm.row(50) = Eigen::RowVector3d(10, 20, 30);
      track.positions_mm.row(250) = Eigen::RowVector3d(40, 50, 60);
    }
    take.tracks.push_back(std::move(track));
  }
  ASSERT_TRUE(WriteCsv(take, dir_ + "/lone.csv").ok());
  {
    std::FILE* f = std::fopen((dir_ + "/scale.json").c_str(), "w");
    std::fputs(R"({"edits": [{"op": "time_scale", "factor": 1.5, "range_s": [0.5, 1.5]}]})", f);
    std::fclose(f);
  }
  const ToolRun r = Mocap("edit " + dir_ + "/lone.csv --edits " + dir_ + "/scale.json -o " + dir_ +
                          "/out.csv --report " + dir_ + "/r.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: marker 'LONE' has no fitted motion (2 valid samples"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("it is written as captured where no edit acts, as gaps elsewhere"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("'MOVING'"), std::string::npos) << r.output;
  const Take out = ReadCsv(dir_ + "/out.csv").value().take;
  EXPECT_EQ(out.FrameCount(), 350);
  // Frame 50 (0.5 s, where the range starts) as captured; frame 250 (2.5 s) 0.5 s later, at
  // frame 300, after the range took 0.5 s longer.
  ASSERT_EQ(out.tracks[1].ValidCount(), 2);
  EXPECT_EQ(out.tracks[1].positions_mm.row(50), Eigen::RowVector3d(10, 20, 30));
  EXPECT_EQ(out.tracks[1].positions_mm.row(300), Eigen::RowVector3d(40, 50, 60));
  EXPECT_EQ(out.tracks[0].ValidCount(), 350);
  const ToolRun smooth = Mocap("edit " + dir_ + "/lone.csv --edits " + dir_ +
                               "/scale.json --from-fit -o " + dir_ + "/smooth.csv");
  ASSERT_EQ(smooth.exit_code, 0) << smooth.output;
  EXPECT_NE(smooth.output.find("it is written as gaps, whatever the edits"), std::string::npos)
      << smooth.output;
  EXPECT_EQ(ReadCsv(dir_ + "/smooth.csv").value().take.tracks[1].ValidCount(), 0);
  const nlohmann::json report = nlohmann::json::parse(ReadFileToString(dir_ + "/r.json").value());
  ASSERT_EQ(report["warnings"].size(), 1u);
  EXPECT_NE(report["warnings"][0].get<std::string>().find("'LONE'"), std::string::npos);
}

// mocap clean on a real C3D: the cleaned take in the same format, the report with its
// schema's fields, and a summary on stderr; a missing input fails naming the file.
TEST_F(ToolTest, CleanWritesTheTakeAndItsReport) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string input = testing::CapturePath("opensim_walking5.c3d");
  const ToolRun r = Mocap("clean " + input + " -o " + dir_ + "/clean.c3d --report " + dir_ +
                          "/report.json --plots " + dir_ + "/plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* file :
       {"opensim_walking5.html", "opensim_walking5_gaps.png", "opensim_walking5_paths_front.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir_ + "/plots/" + file)) << file;
  }
  const ToolRun edited =
      Mocap("edit " + sample_ + " --edits " MOCAP_SOURCE_DIR "/data/sample_edits.json -o " + dir_ +
            "/edited.csv --plots " + dir_ + "/edit_plots");
  ASSERT_EQ(edited.exit_code, 0) << edited.output;
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/edit_plots/edited.html"));
  EXPECT_NE(r.output.find("gaps:"), std::string::npos) << r.output;
  const TakeRead out = ReadTake(dir_ + "/clean.c3d").value();
  EXPECT_TRUE(out.warnings.empty());
  EXPECT_EQ(out.take.FrameCount(), 1103);
  ASSERT_TRUE(out.take.c3d.has_value());
  EXPECT_EQ(out.take.c3d->analog.cols(), 12);  // the same frames: analog kept
  const nlohmann::json j = nlohmann::json::parse(ReadFileToString(dir_ + "/report.json").value());
  for (const char* key : {"input", "output", "format", "options", "totals", "warnings", "markers"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["markers"].size(), 40u);
  for (const char* key : {"name", "noise_sigma_mm", "tolerance_mm", "gaps_found", "gaps_filled",
                          "gaps_left", "outlier_frames", "segment_move_frames", "segments",
                          "graph_keys", "rms_change_mm", "max_change_mm"}) {
    EXPECT_TRUE(j["markers"][0].contains(key)) << key;
  }
  // Samples kept because their rigid partners moved with them are counted, listed per
  // marker and named in the summary.
  int64_t listed = 0;
  for (const auto& m : j["markers"])
    listed += static_cast<int64_t>(m["segment_move_frames"].size());
  EXPECT_GT(listed, 0);
  EXPECT_EQ(j["totals"]["segment_moves"].get<int64_t>(), listed);
  EXPECT_NE(r.output.find(std::to_string(listed) +
                          " samples stood off like spikes but moved with their rigid partners"),
            std::string::npos)
      << r.output;
  // The output records each fitted marker's capture noise (MOCAP:CAPTURE_SIGMA), as the
  // report gives it.
  for (size_t k = 0; k < j["markers"].size(); ++k) {
    if (!j["markers"][k]["fitted"].get<bool>()) continue;
    const double sigma = j["markers"][k]["noise_sigma_mm"].get<double>();
    EXPECT_NEAR(out.take.tracks[k].capture_sigma_mm, sigma, 1e-7 * sigma) << k;
  }
  const ToolRun missing = Mocap("clean " + dir_ + "/nope.c3d -o " + dir_ + "/x.c3d");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("nope.c3d"), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/x.c3d"));
}

// A folder of takes for the batch tests: real takes (copied into the test's own folder),
// the sample take in a subfolder, and optionally a corrupted and a truncated C3D.
void MakeBatchFolder(const std::string& dir, int copies, bool bad_files) {
  namespace fs = std::filesystem;
  fs::create_directories(dir + "/sub");
  const char* real[] = {"opensim_walking5.c3d", "ezc3d_Vicon.c3d", "btk_Knee.trc",
                        "c3dorg_s26_Walking_Hybrid_1_1.c3d"};
  for (int i = 0; i < copies; ++i) {
    const std::string file = real[i % 4];
    fs::copy_file(testing::CapturePath(file), dir + "/" + std::to_string(i) + "_" + file);
  }
  fs::copy_file(MOCAP_SOURCE_DIR "/data/sample_take.csv", dir + "/sub/sample_take.csv");
  if (bad_files) {
    std::string bytes = ReadFileToString(testing::CapturePath("ezc3d_Qualisys.c3d")).value();
    WriteFileAtomically(dir + "/truncated.c3d", bytes.substr(0, 3000)).ok();
    bytes[1] = 0x11;  // the C3D key
    WriteFileAtomically(dir + "/corrupted.c3d", bytes).ok();
  }
}

std::string SummaryStatus(const nlohmann::json& summary, const std::string& file_part) {
  for (const nlohmann::json& row : summary["takes"]) {
    if (row["file"].get<std::string>().find(file_part) != std::string::npos) return row["status"];
  }
  return "absent";
}

TEST_F(ToolTest, BatchCleansTheGoodTakesReportsTheBadOnesAndResumes) {
  MOCAP_NEED_CAPTURE_DATA();
  MakeBatchFolder(dir_ + "/in", 4, true);
  const std::string out = dir_ + "/out";
  const ToolRun first =
      Mocap("batch " + dir_ + "/in -o " + out + " -j 2 --plots " + dir_ + "/plots");
  EXPECT_EQ(first.exit_code, 1) << first.output;
  // The index of the pictures: the failed takes first, every cleaned one linked to its page.
  const std::string index = ReadFileToString(dir_ + "/plots/index.html").value();
  EXPECT_LT(index.find("class=\"failed\""), index.find("class=\"cleaned\""));
  EXPECT_NE(index.find("href=\"sub/sample_take.csv/sample_take.html\""), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/plots/sub/sample_take.csv/sample_take_gaps.png"));
  const nlohmann::json s1 =
      nlohmann::json::parse(ReadFileToString(out + "/batch_summary.json").value());
  EXPECT_EQ(s1["cleaned"], 5);
  EXPECT_EQ(s1["failed"], 2);
  EXPECT_EQ(SummaryStatus(s1, "corrupted.c3d"), "failed");
  for (const nlohmann::json& row : s1["takes"]) {
    if (row["status"] == "failed") {
      // The error names the file and what was expected.
      EXPECT_NE(row["error"].get<std::string>().find(
                    std::filesystem::path(row["file"].get<std::string>()).filename().string()),
                std::string::npos)
          << row["error"];
      continue;
    }
    const Result<TakeRead> cleaned = ReadTake(row["output"].get<std::string>());
    EXPECT_TRUE(cleaned.ok()) << row["output"];
    EXPECT_TRUE(std::filesystem::exists(row["output"].get<std::string>() + ".report.json"));
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/sub/sample_take.csv"));  // the folder's layout kept
  const std::string csv = ReadFileToString(out + "/batch_summary.csv").value();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8);  // a header and a row per take
  // Again: the done takes are skipped, the bad ones fail again.
  const auto stamp = std::filesystem::last_write_time(out + "/sub/sample_take.csv");
  const ToolRun second =
      Mocap("batch " + dir_ + "/in -o " + out + " -j 2 --plots " + dir_ + "/plots");
  EXPECT_EQ(second.exit_code, 1) << second.output;
  const nlohmann::json s2 =
      nlohmann::json::parse(ReadFileToString(out + "/batch_summary.json").value());
  EXPECT_EQ(s2["skipped"], 5);
  EXPECT_EQ(s2["cleaned"], 0);
  EXPECT_EQ(std::filesystem::last_write_time(out + "/sub/sample_take.csv"), stamp);
  // --force cleans again; --shard takes every N-th; a bad shard is a usage error.
  EXPECT_EQ(Mocap("batch " + dir_ + "/in -o " + out + " -q --force --shard 2/3").exit_code, 0);
  const nlohmann::json s3 =
      nlohmann::json::parse(ReadFileToString(out + "/batch_summary.shard-2-of-3.json").value());
  EXPECT_EQ(s3["takes"].size(), 2u);  // takes 2 and 5 of 7 (btk_Knee.trc, sub/sample_take.csv)
  EXPECT_EQ(s3["cleaned"], 2);
  EXPECT_EQ(Mocap("batch " + dir_ + "/in -o " + out + " --shard 3/3").exit_code, 2);
  // A manifest with per-take options.
  {
    std::FILE* f = std::fopen((dir_ + "/in/manifest.json").c_str(), "w");
    std::fputs(
        R"({"takes": [{"file": "sub/sample_take.csv", "options": {"max_gap_s": 1.0}}, "0_opensim_walking5.c3d"]})",
        f);
    std::fclose(f);
  }
  EXPECT_EQ(Mocap("batch " + dir_ + "/in/manifest.json -o " + dir_ + "/m -q").exit_code, 0);
  const nlohmann::json report =
      nlohmann::json::parse(ReadFileToString(dir_ + "/m/sub/sample_take.csv.report.json").value());
  EXPECT_EQ(report["options"]["max_gap_s"], 1.0);
  // The 0.75 s gap of RHAND is filled (by donors even at 0.5 s), and so is its gap at the
  // take's start (by a PCA model: donors fill the ends).
  EXPECT_EQ(report["totals"]["gaps_left"], 0);
}

// Every file a batch leaves in its output folder is whole: cleaned takes read back, reports
// parse. Hidden temporaries are not outputs (a rerun removes them).
void ExpectWholeOutputs(const std::string& out) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name[0] == '.') continue;
    if (e.path().extension() == ".json") {
      EXPECT_FALSE(
          nlohmann::json::parse(ReadFileToString(e.path().string()).value(), nullptr, false)
              .is_discarded())
          << name;
    } else if (e.path().extension() != ".csv" || name.find("batch_summary") == std::string::npos) {
      EXPECT_TRUE(ReadTake(e.path().string()).ok()) << name;
    }
  }
}

TEST_F(ToolTest, BatchKilledOrInterruptedMidwayLeavesWholeOutputsAndARerunFinishes) {
  MOCAP_NEED_CAPTURE_DATA();
  MakeBatchFolder(dir_ + "/in", 24, false);
  const std::string out = dir_ + "/out";
  const std::string batch =
      std::string(MOCAP_BIN_DIR "/mocap batch ") + dir_ + "/in -o " + out + " -j 1 -q";
  // Killed (SIGKILL) once the first takes are done.
  ASSERT_EQ(std::system(("(" + batch + " > /dev/null 2>&1 & echo $! > " + dir_ + "/pid) ").c_str()),
            0);
  const std::string pid = ReadFileToString(dir_ + "/pid").value();
  for (int i = 0; i < 200 && !std::filesystem::exists(out + "/1_ezc3d_Vicon.c3d.report.json");
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(std::system(("kill -9 " + pid).c_str()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ExpectWholeOutputs(out);
  // Interrupted (Ctrl-C): it stops after the current take, says so, and exits 130.
  const ToolRun interrupted = [&] {
    // Once the first take is done (its line is on stderr, so the handler is in place; a
    // background job's SIGINT is otherwise ignored until then), Ctrl-C.
    const std::string err = dir_ + "/interrupted.err";
    const std::string loud =
        std::string(MOCAP_BIN_DIR "/mocap batch ") + dir_ + "/in -o " + out + " -j 1 --force";
    const std::string script = "(" + loud + " 2> " + err + " & p=$!; i=0; until grep -q '\\[1/' " +
                               err +
                               " || [ $i -gt 1200 ]; do sleep 0.1; i=$((i+1)); done; kill -INT $p; "
                               "wait $p; echo \"exit $?\"; cat " +
                               err + ") 2>&1";
    return Shell(script);
  }();
  EXPECT_NE(interrupted.output.find("exit 130"), std::string::npos) << interrupted.output;
  EXPECT_NE(interrupted.output.find("interrupted"), std::string::npos) << interrupted.output;
  ExpectWholeOutputs(out);
  // The rerun finishes the rest and skips what is done.
  const ToolRun rerun = Mocap("batch " + dir_ + "/in -o " + out + " -j 2 -q");
  EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
  const nlohmann::json s =
      nlohmann::json::parse(ReadFileToString(out + "/batch_summary.json").value());
  EXPECT_EQ(s["cleaned"].get<int>() + s["skipped"].get<int>(), 25);
  EXPECT_GE(s["skipped"].get<int>(), 2);
  ExpectWholeOutputs(out);
  for (const auto& e : std::filesystem::recursive_directory_iterator(out)) {
    EXPECT_NE(e.path().filename().string()[0], '.') << "a temporary was left: " << e.path();
  }
}

// The take's HTML page in a real browser: headless Chromium loads it and every picture on
// it. Skips where Chromium is not installed, unless MOCAP_REQUIRE_CHROMIUM is set (CI
// installs it and sets it).
TEST_F(ToolTest, PlotPageLoadsEveryPictureInHeadlessChromium) {
  const char* chromium = "/usr/bin/chromium";
  if (!std::filesystem::exists(chromium)) {
    if (std::getenv("MOCAP_REQUIRE_CHROMIUM") != nullptr)
      FAIL() << "Chromium is missing at " << chromium;
    GTEST_SKIP() << "no Chromium at " << chromium << " (Debian package chromium; CI installs it)";
  }
  const ToolRun plot = Mocap("plot " + sample_ + " --out " + dir_ +
                             "/plots --edits " MOCAP_SOURCE_DIR "/data/sample_edits.json");
  ASSERT_EQ(plot.exit_code, 0) << plot.output;
  // The page with a probe that counts the pictures the browser decoded, beside it.
  std::string page = ReadFileToString(dir_ + "/plots/sample_take.html").value();
  size_t images = 0;
  for (size_t at = page.find("<img "); at != std::string::npos; at = page.find("<img ", at + 1))
    ++images;
  ASSERT_GE(images, 10u);
  const std::string probe =
      "<script>window.addEventListener('load', () => { const all = [...document.images];"
      " const ok = all.filter(i => i.complete && i.naturalWidth > 0).length;"
      " document.body.setAttribute('data-loaded', ok + '/' + all.length); });</script>";
  page.insert(page.rfind("</body>"), probe);
  ASSERT_TRUE(WriteFileAtomically(dir_ + "/plots/probe.html", page).ok());
  const std::string command = std::string(chromium) +
                              " --headless --no-sandbox --disable-gpu --user-data-dir=" + dir_ +
                              "/profile --virtual-time-budget=10000 --dump-dom file://" + dir_ +
                              "/plots/probe.html 2>/dev/null";
  const std::string dom = Shell(command).output;
  const std::string expected =
      "data-loaded=\"" + std::to_string(images) + "/" + std::to_string(images) + "\"";
  EXPECT_NE(dom.find(expected), std::string::npos)
      << "expected " << expected << " in the DOM Chromium dumped:\n"
      << dom.substr(0, 600);
}

}  // namespace
}  // namespace mocap
