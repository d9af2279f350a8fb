// Whatever a writer writes, mocap reads back: a take at each bound of take/limits.h (the
// lowest and the highest frame rate, the largest first frame either way, the largest
// coordinate either sign, 0 and 1 frames) written as CSV, TRC, C3D (float and integer) and
// BVH reads back equal, exactly or to the format's precision; just past each bound the
// writer refuses with a message naming the field, its value and the bound, and writes
// nothing. And the commands: a BVH whose rate no writer could keep is refused at read, the
// slowest one converts to a CSV that `info` reads, and `plot --rotation` of a slow take is
// bounded in time and memory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "mocap/io/bvh.h"
#include "mocap/io/c3d.h"
#include "mocap/io/take_file.h"
#include "mocap/take/limits.h"
#include "tool_runner.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDirTest;
using testing::Shell;
using testing::ToolRun;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int64_t kC3dLastFrame = 16777216;  // C3D numbers frames 1 to 2^24

// A take of two markers: A at (c, -c, c/2) in every row, B the same halved with a gap in
// row 1 (when there is one).
Take MarkerTake(double rate, int64_t first, int64_t frames, double c) {
  Take take;
  take.frame_rate_hz = rate;
  take.first_frame = first;
  for (const char* name : {"A", "B"}) {
    Track t;
    t.name = name;
    t.positions_mm.resize(frames, 3);
    for (int64_t i = 0; i < frames; ++i) t.positions_mm.row(i) << c, -c, 0.5 * c;
    if (t.name == "B") {
      t.positions_mm *= 0.5;
      if (frames > 1) t.positions_mm.row(1).setConstant(std::nan(""));
    }
    take.tracks.push_back(std::move(t));
  }
  return take;
}

// A skeleton of a root with 6 channels, a joint 100 mm above it and an end site 50 mm above
// that (cm units): every joint lies within 150 mm of the root.
std::string BvhText(int64_t frames) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Chest\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 "
      "Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 5 0\n    }\n  }\n}\n"
      "MOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: 0.0333333\n";
  for (int64_t f = 0; f < frames; ++f) text += "1 2 3 0 " + std::to_string(f) + " 0 0 0 10\n";
  return text;
}

constexpr double kBvhReachMm = 150.0;

// The BVH take with its rate and its root at (c, -c, c/2).
Take BvhTake(double rate, int64_t frames, double c) {
  Take take = ParseBvh(BvhText(frames), "t.bvh").value().take;
  take.frame_rate_hz = rate;
  Track& root = const_cast<Track&>(*take.FindTrack("Hips"));
  for (int64_t i = 0; i < frames; ++i) root.positions_mm.row(i) << c, -c, 0.5 * c;
  return take;
}

// How a format keeps numbers: exact, or within a relative error (float32), or within an
// absolute step (an integer C3D's scale).
struct Precision {
  double rate_rel = 0.0;
  double value_rel = 0.0;
  double value_abs = 0.0;
};

class RoundTrip : public ScratchDirTest {
 protected:
  // `take` written to `name` and read back.
  Take WriteAndRead(const Take& take, const std::string& name, bool integer_c3d = false) {
    const std::string path = dir_ + "/" + name;
    Status written =
        integer_c3d ? WriteC3d(take, path, {std::nullopt, false}) : WriteTake(take, path);
    EXPECT_TRUE(written.ok()) << name << ": " << written.message();
    Result<TakeRead> read = ReadTake(path);
    EXPECT_TRUE(read.ok()) << name << ": " << read.status().message();
    if (!read.ok()) return Take{};
    EXPECT_TRUE(read->warnings.empty()) << name << ": " << read->warnings.front();
    return read->take;
  }
  // The take read back is the one written (its first frame when it has frames, and the
  // tracks `compared`, by name).
  void ExpectSame(const Take& in, const Take& out, const Precision& p,
                  const std::vector<std::string>& compared, const std::string& what) {
    EXPECT_NEAR(out.frame_rate_hz, in.frame_rate_hz, p.rate_rel * in.frame_rate_hz) << what;
    ASSERT_EQ(out.FrameCount(), in.FrameCount()) << what;
    if (in.FrameCount() > 0) EXPECT_EQ(out.first_frame, in.first_frame) << what;
    for (const std::string& name : compared) {
      const Track* a = in.FindTrack(name);
      const Track* b = out.FindTrack(name);
      ASSERT_TRUE(a != nullptr && b != nullptr) << what << ": " << name;
      for (int64_t i = 0; i < in.FrameCount(); ++i) {
        ASSERT_EQ(a->IsValid(i), b->IsValid(i)) << what << ": " << name << " row " << i;
        if (!a->IsValid(i)) continue;
        for (int c = 0; c < 3; ++c) {
          const double x = a->positions_mm(i, c), y = b->positions_mm(i, c);
          EXPECT_NEAR(y, x, p.value_abs + p.value_rel * std::abs(x))
              << what << ": " << name << " row " << i << " axis " << c;
        }
      }
    }
  }
  // Writing `take` to `name` is refused with a message holding every part; nothing appears.
  void ExpectRefused(const Take& take, const std::string& name,
                     const std::vector<std::string>& parts, bool integer_c3d = false) {
    const std::string path = dir_ + "/" + name;
    Status s = integer_c3d ? WriteC3d(take, path, {std::nullopt, false}) : WriteTake(take, path);
    ASSERT_FALSE(s.ok()) << name;
    for (const std::string& part : parts)
      EXPECT_NE(s.message().find(part), std::string::npos)
          << name << ": no '" << part << "' in " << s.message();
    EXPECT_TRUE(fs::is_empty(dir_)) << name << ": a file was left";
  }
};

const std::vector<std::string> kMarkers = {"A", "B"};
const Precision kExact{};
const Precision kFloat32{1e-7, 1e-7, 0.0};

// --- The frame rate: 0.001 to 1e6 Hz ---------------------------------------------------------

TEST_F(RoundTrip, EveryFormatKeepsTheLowestAndTheHighestRate) {
  for (const double rate : {kMinFrameRateHz, kMaxFrameRateHz}) {
    const Take take = MarkerTake(rate, 7, 3, 250.5);
    const std::string r = std::to_string(rate);
    ExpectSame(take, WriteAndRead(take, "a.csv"), kExact, kMarkers, "CSV at " + r);
    ExpectSame(take, WriteAndRead(take, "a.trc"), kExact, kMarkers, "TRC at " + r);
    ExpectSame(take, WriteAndRead(take, "a.c3d"), kFloat32, kMarkers, "C3D at " + r);
    const Take bvh = BvhTake(rate, 3, 250.5);
    ExpectSame(bvh, WriteAndRead(bvh, "a.bvh"), {1e-15, 1e-15, 0.0}, {"Hips"}, "BVH at " + r);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
}

TEST_F(RoundTrip, EveryFormatRefusesARateJustPastEitherEnd) {
  for (const double rate :
       {std::nextafter(kMinFrameRateHz, 0.0), std::nextafter(kMaxFrameRateHz, kInf), 1e-300, 0.0}) {
    const Take take = MarkerTake(rate, 0, 3, 1.0);
    for (const char* name : {"a.csv", "a.trc", "a.c3d"}) {
      ExpectRefused(take, name,
                    {std::string(name) + ": cannot write: the frame rate ",
                     " Hz is outside the accepted 0.001 to 1000000 Hz"});
    }
    ExpectRefused(BvhTake(rate, 3, 1.0), "a.bvh",
                  {"a.bvh: cannot write: the frame rate ", "0.001 to 1000000 Hz"});
  }
}

// --- The first frame: +-1e9 (C3D: frames 1 to 2^24, BVH: none) ------------------------------

TEST_F(RoundTrip, TextFormatsKeepTheLargestFirstFrameEitherWay) {
  for (const double rate : {kMinFrameRateHz, 120.0, kMaxFrameRateHz}) {
    for (const int64_t first : {kMaxFirstFrame, -kMaxFirstFrame}) {
      const Take take = MarkerTake(rate, first, 3, 12.25);
      const std::string what = std::to_string(first) + " at " + std::to_string(rate);
      ExpectSame(take, WriteAndRead(take, "a.csv"), kExact, kMarkers, "CSV " + what);
      ExpectSame(take, WriteAndRead(take, "a.trc"), kExact, kMarkers, "TRC " + what);
    }
  }
}

TEST_F(RoundTrip, C3dKeepsItsLargestFrameNumbers) {
  for (const int64_t frames : {1, 3}) {
    const Take take = MarkerTake(100.0, kC3dLastFrame - frames, frames, 12.25);
    ExpectSame(take, WriteAndRead(take, "a.c3d"), kFloat32, kMarkers, "C3D");
    ExpectSame(take, WriteAndRead(take, "i.c3d", true), {1e-7, 0.0, 12.25 / 32000}, kMarkers,
               "integer C3D");
  }
}

TEST_F(RoundTrip, AFirstFramePastWhatTheFormatHoldsIsRefused) {
  const Take far = MarkerTake(100.0, kMaxFirstFrame + 1, 3, 1.0);
  for (const char* name : {"a.csv", "a.trc", "a.c3d"}) {
    ExpectRefused(far, name,
                  {"cannot write: the first frame 1000000001 is beyond the accepted -1000000000 to "
                   "1000000000"});
  }
  ExpectRefused(MarkerTake(100.0, -kMaxFirstFrame - 1, 3, 1.0), "a.csv",
                {"the first frame -1000000001 is beyond"});
  ExpectRefused(MarkerTake(100.0, kC3dLastFrame, 1, 1.0), "a.c3d",
                {"a.c3d: cannot write: frames 16777217-16777217 do not fit a C3D file's frame "
                 "numbers (1 to 16777216)"});
  ExpectRefused(MarkerTake(100.0, -1, 1, 1.0), "a.c3d", {"frames 0-0 do not fit"});
  Take bvh = BvhTake(30.0, 2, 1.0);
  bvh.first_frame = 1;
  ExpectRefused(bvh, "a.bvh",
                {"a.bvh: cannot write: the first frame is 1; a BVH file has no first frame"});
}

// --- Coordinates: +-1e15 mm ------------------------------------------------------------------

TEST_F(RoundTrip, EveryFormatKeepsTheLargestCoordinate) {
  for (const double c : {kMaxCoordinateMm, -kMaxCoordinateMm}) {
    const Take take = MarkerTake(120.0, 0, 3, c);
    ExpectSame(take, WriteAndRead(take, "a.csv"), kExact, kMarkers, "CSV");
    ExpectSame(take, WriteAndRead(take, "a.trc"), kExact, kMarkers, "TRC");
    ExpectSame(take, WriteAndRead(take, "a.c3d"), kFloat32, kMarkers, "C3D");
    // An integer C3D: 16 bits at a scale of the largest coordinate / 32000.
    ExpectSame(take, WriteAndRead(take, "i.c3d", true), {1e-7, 1e-7, 1e15 / 64000}, kMarkers,
               "integer C3D");
    // BVH: the root as far out as leaves its joints within the bound.
    const Take bvh = BvhTake(120.0, 3, c - std::copysign(kBvhReachMm, c));
    ExpectSame(bvh, WriteAndRead(bvh, "a.bvh"), {0.0, 1e-15, 0.0}, {"Hips"}, "BVH");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
}

TEST_F(RoundTrip, TinyCoordinatesKeepAC3dScaleAReaderTakes) {
  // A scale of largest / 32000 would be 0 in float32; the scale is float32's least normal.
  const Take take = MarkerTake(120.0, 0, 3, 1e-300);
  for (const bool integer : {false, true}) {
    const Take back = WriteAndRead(take, integer ? "i.c3d" : "a.c3d", integer);
    ASSERT_EQ(back.FrameCount(), 3);
    EXPECT_EQ(back.tracks[0].positions_mm.row(0).norm(), 0.0);  // below float32's precision
  }
}

TEST_F(RoundTrip, ACoordinateJustPastTheBoundIsRefusedByEveryWriter) {
  const double past = std::nextafter(kMaxCoordinateMm, kInf);
  for (const double c : {past, -past, 1e300}) {
    const Take take = MarkerTake(120.0, 0, 3, c);
    for (const char* name : {"a.csv", "a.trc", "a.c3d"}) {
      ExpectRefused(take, name,
                    {std::string(name) + ": cannot write: marker 'A', frame 0: coordinate ",
                     " mm is beyond +-1e+15 mm"});
    }
    ExpectRefused(take, "i.c3d", {"marker 'A', frame 0: coordinate"}, true);
  }
  // BVH: a root whose joints would land beyond the bound.
  ExpectRefused(BvhTake(120.0, 3, kMaxCoordinateMm - 100.0), "a.bvh",
                {"a.bvh: cannot write: root 'Hips', frame 1: coordinate 1e+15 mm with the "
                 "skeleton's reach of 150 mm puts joints beyond +-1e+15 mm"});
}

// --- 0 and 1 frames --------------------------------------------------------------------------

TEST_F(RoundTrip, EveryFormatKeepsATakeOfOneFrameAndOfNone) {
  for (const int64_t frames : {0, 1}) {
    const Take take = MarkerTake(250.0, frames > 0 ? 41 : 0, frames, 3.5);
    const std::string what = std::to_string(frames) + " frames";
    ExpectSame(take, WriteAndRead(take, "a.csv"), kExact, kMarkers, "CSV, " + what);
    ExpectSame(take, WriteAndRead(take, "a.trc"), kExact, kMarkers, "TRC, " + what);
    ExpectSame(take, WriteAndRead(take, "a.c3d"), kFloat32, kMarkers, "C3D, " + what);
    const Take bvh = BvhTake(250.0, frames, 3.5);
    ExpectSame(bvh, WriteAndRead(bvh, "a.bvh"), {1e-15, 1e-15, 0.0}, {"Hips"}, "BVH, " + what);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
}

TEST_F(RoundTrip, InfoOfATakeWithoutFramesSaysSo) {
  // It said "0 frames (0--1)", a range that ends before it starts.
  ASSERT_TRUE(WriteTake(MarkerTake(250.0, 0, 0, 1.0), dir_ + "/none.csv").ok());
  const ToolRun r = Shell(MOCAP_BIN_DIR "/mocap info " + dir_ + "/none.csv 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("none.csv: CSV take, 2 markers, no frames at 250 Hz, 0.000 s"),
            std::string::npos)
      << r.output;
}

// --- Readers hold files to the same bounds ---------------------------------------------------

TEST_F(RoundTrip, ReadersRefuseARateNoWriterCouldKeep) {
  Write("slow.bvh", [] {
    std::string text = BvhText(2);
    return text.replace(text.find("0.0333333"), 9, "10000");
  }());
  Result<TakeRead> r = ReadTake(dir_ + "/slow.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            dir_ +
                "/slow.bvh:18: 'Frame Time: 10000' s is 1e-04 Hz; expected a frame rate of "
                "0.001 to 1000000 Hz");
  Write("slow.trc",
        "PathFileType\t4\t(X/Y/Z)\tslow.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\t"
        "OrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n0.0001\t0.0001\t2\t1\tmm\t0.0001\t1\t2\n"
        "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n1\t0\t1\t2\t3\n2\t10000\t1\t2\t3\n");
  r = ReadTake(dir_ + "/slow.trc");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("expected a DataRate of 0.001 to 1000000 Hz, found '1e-04'"),
            std::string::npos)
      << r.status().message();
}

// Offsets that are each finite can put a joint past the coordinate bound (fuzz/bvh_fuzz found
// an End Site 5e36 units out): ParseBvh refuses the file, as ReadTake does, and a BVH just
// inside the bound reads and writes back.
TEST_F(RoundTrip, ParseBvhRefusesAJointNoWriterCouldKeep) {
  std::string text = BvhText(2);
  text.replace(text.find("OFFSET 0 5 0"), 12, "OFFSET 0 5e36 0");
  Result<TakeRead> r = ParseBvh(text, "far.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
  EXPECT_EQ(r.status().message().rfind("far.bvh: marker 'Chest_End', frame 1: coordinate ", 0), 0u)
      << r.status().message();
  text = BvhText(2);
  text.replace(text.find("OFFSET 0 5 0"), 12, "OFFSET 0 9e13 0");  // 9e14 mm, inside 1e15
  r = ParseBvh(text, "near.bvh");
  ASSERT_TRUE(r.ok()) << r.status().message();
  Result<std::string> written = FormatBvh(r->take);
  ASSERT_TRUE(written.ok()) << written.status().message();
  EXPECT_TRUE(ParseBvh(*written, "again.bvh").ok());
}

// --- The commands ----------------------------------------------------------------------------

TEST_F(RoundTrip, ConvertWritesOnlyWhatInfoReads) {
  // Frame Time 10000 (1e-4 Hz) was read, and converted to a CSV that info refused.
  std::string text = BvhText(30);
  Write("slow.bvh", std::string(text).replace(text.find("0.0333333"), 9, "10000"));
  const auto in_dir = [&](const std::string& args) {
    return Shell("cd " + dir_ + " && " MOCAP_BIN_DIR "/mocap " + args + " 2>&1");
  };
  ToolRun r = in_dir("convert slow.bvh slow.csv");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("slow.bvh:18: 'Frame Time: 10000' s is 1e-04 Hz; expected a frame "
                          "rate of 0.001 to 1000000 Hz"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ + "/slow.csv"));
  // The slowest rate converts, and what convert wrote info reads, as do the other formats.
  Write("slowest.bvh", std::string(text).replace(text.find("0.0333333"), 9, "1000"));
  for (const char* out : {"slowest.csv", "slowest.trc", "slowest.c3d", "again.bvh"}) {
    r = in_dir(std::string("convert slowest.bvh ") + out);
    ASSERT_EQ(r.exit_code, 0) << out << "\n" << r.output;
    r = in_dir(std::string("info ") + out + " --json");
    ASSERT_EQ(r.exit_code, 0) << out << "\n" << r.output;
    EXPECT_NE(r.output.find("\"frame_count\": 30"), std::string::npos) << out << "\n" << r.output;
  }
}

TEST_F(RoundTrip, PlotOfASlowTakesRotationIsBoundedByItsPicture) {
  // 30 frames, a frame every 1000 s: the rotation's trace and the graphs were sized by the
  // take's seconds (480 and 240 samples each: 14 and 7 million points, 0.7 GB; at 1e-4 Hz
  // 79 s and 7.5 GB). Sized by the picture, the plot fits the 400 MB of address space that
  // the same plot of a 30 Hz take needs (80 MB resident).
  std::string text = BvhText(30);
  Write("slow.bvh", text.replace(text.find("0.0333333"), 9, "1000"));
  const std::string limit = testing::AddressSpaceCap(400000);
  const ToolRun r =
      Shell("cd " + dir_ + " && " + limit +
            "timeout 60 " MOCAP_BIN_DIR "/mocap plot slow.bvh --out pics --rotation Chest 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ + "/pics/slow_rotation_Chest.png")) << r.output;
}

}  // namespace
}  // namespace mocap
