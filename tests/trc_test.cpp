// TRC: the facts of every real TRC (PROVENANCE.md), lossless round trips, and errors.
#include "mocap/io/trc.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "capture_data.h"
#include "mocap/io/c3d.h"
#include "test_util.h"

namespace mocap {
namespace {

using testing::CapturePath;

struct TrcFacts {
  const char* file;
  int markers, frames, first_frame;  // first frame as the file numbers it (Frame#)
  double rate_hz;
  int missing, markers_affected;
  const char* warning;  // part of a warning the file must raise, or ""
};

const TrcFacts kTrcFacts[] = {
    {"btk_Gait.trc", 33, 487, 1, 100, 7306, 33, "NumMarkers says 66 but 33 markers are labelled"},
    {"btk_Knee.trc", 71, 200, 1, 200, 3462, 22, "labels had surrounding spaces"},
    {"btk_MOTEK_ballet_reduced.trc", 41, 100, 1, 30, 0, 0, ""},
    {"opensim_dataWithBlanksForMissingMarkers.trc", 40, 464, 1, 250, 15005, 40, ""},
    {"opensim_dataWithNaNsOfDifferentCases.trc", 14, 5, 1, 250, 5, 1, ""},
    // 112 rows at 0.04 s although DataRate says 250; the last row (4.408 s, 39 of its 40
    // markers missing) falls between frames and is skipped: 2077 - 39 missing.
    {"opensim_std_walking5_markers.trc", 40, 111, 1, 25, 2077 - 39, 40,
     "following the Time column"},
    {"opensim_walk_free_01.trc", 41, 73, 185, 60, 0, 0,
     "NumFrames says 900 but the file holds 73 rows"},
    {"pyomeca_markers.trc", 51, 93, 1, 100, 0, 0, "NumFrames says 652 but the file holds 93 rows"},
};

TEST(TrcRealFiles, EveryFileHasItsProvenanceFacts) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const TrcFacts& f : kTrcFacts) {
    SCOPED_TRACE(f.file);
    Result<TakeRead> r = ReadTrc(CapturePath(f.file));
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const Take& t = r->take;
    EXPECT_EQ(static_cast<int>(t.tracks.size()), f.markers);
    EXPECT_EQ(t.FrameCount(), f.frames);
    EXPECT_EQ(t.first_frame + t.frame_number_base, f.first_frame);
    EXPECT_DOUBLE_EQ(t.frame_rate_hz, f.rate_hz);
    int missing = 0, affected = 0;
    for (const Track& tr : t.tracks) {
      const int64_t m = SummarizeGaps(tr).missing_frames;
      missing += static_cast<int>(m);
      affected += m > 0 ? 1 : 0;
    }
    EXPECT_EQ(missing, f.missing);
    EXPECT_EQ(affected, f.markers_affected);
    if (*f.warning != '\0') {
      bool found = false;
      for (const std::string& w : r->warnings)
        found = found || w.find(f.warning) != std::string::npos;
      EXPECT_TRUE(found) << "no warning containing: " << f.warning;
    }
  }
}

TEST(TrcRealFiles, SpecificQuirks) {
  MOCAP_NEED_CAPTURE_DATA();
  // Knee: stray spaces around a label are trimmed, the one inside is kept.
  const Take knee = ReadTrc(CapturePath("btk_Knee.trc")).value().take;
  EXPECT_NE(knee.FindTrack("genou1_NewMarker3"), nullptr);
  EXPECT_NE(knee.FindTrack("genou1_ NewMarker"), nullptr);
  // Five spellings of NaN, all gaps: one marker missing in all five frames.
  const Take nans = ReadTrc(CapturePath("opensim_dataWithNaNsOfDifferentCases.trc")).value().take;
  int wholly = 0;
  for (const Track& t : nans.tracks) wholly += t.ValidCount() == 0 ? 1 : 0;
  EXPECT_EQ(wholly, 1);
  // walk_free: cropped at frame 185 / 3.067 s.
  const Take walk = ReadTrc(CapturePath("opensim_walk_free_01.trc")).value().take;
  EXPECT_NEAR(walk.StartTime(), 3.067, 1e-3);
  // The walking5 TRC exports share the C3D's 40 labels.
  const Take c3d = ReadC3d(CapturePath("opensim_walking5.c3d")).value().take;
  for (const char* f :
       {"opensim_dataWithBlanksForMissingMarkers.trc", "opensim_std_walking5_markers.trc"}) {
    const Take t = ReadTrc(CapturePath(f)).value().take;
    ASSERT_EQ(t.tracks.size(), c3d.tracks.size()) << f;
    for (const Track& tr : c3d.tracks)
      EXPECT_NE(t.FindTrack(tr.name), nullptr) << f << " " << tr.name;
  }
}

TEST(TrcRealFiles, GaitTrcAndC3dAreTheSameTrial) {
  MOCAP_NEED_CAPTURE_DATA();
  // BTK's merged-reference pair: same 487 frames at 100 Hz, 33 markers (labels renamed).
  const Take trc = ReadTrc(CapturePath("btk_Gait.trc")).value().take;
  const Take c3d = ReadC3d(CapturePath("btk_Gait.c3d")).value().take;
  EXPECT_EQ(trc.FrameCount(), c3d.FrameCount());
  EXPECT_EQ(trc.tracks.size(), c3d.tracks.size());
  EXPECT_EQ(trc.frame_rate_hz, c3d.frame_rate_hz);
}

TEST(TrcRealFiles, RoundTripIsLosslessToThePrintedPrecision) {
  MOCAP_NEED_CAPTURE_DATA();
  for (const TrcFacts& f : kTrcFacts) {
    SCOPED_TRACE(f.file);
    const Take a = ReadTrc(CapturePath(f.file)).value().take;
    const std::string text = FormatTrc(a, "x.trc");
    Result<TakeRead> b = ParseTrc(text, "x.trc");
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    EXPECT_TRUE(b->warnings.empty()) << b->warnings.front();
    ASSERT_EQ(b->take.tracks.size(), a.tracks.size());
    EXPECT_EQ(b->take.first_frame, a.first_frame);
    EXPECT_EQ(b->take.frame_rate_hz, a.frame_rate_hz);
    for (size_t k = 0; k < a.tracks.size(); ++k) {
      EXPECT_EQ(b->take.tracks[k].name, a.tracks[k].name);
      for (int64_t i = 0; i < a.FrameCount(); ++i) {
        ASSERT_EQ(b->take.tracks[k].IsValid(i), a.tracks[k].IsValid(i));
        if (a.tracks[k].IsValid(i))
          ASSERT_EQ(b->take.tracks[k].positions_mm.row(i), a.tracks[k].positions_mm.row(i));
      }
    }
    EXPECT_EQ(FormatTrc(b->take, "x.trc"), text);
    EXPECT_EQ(b->take.Property("trc.OrigDataStartFrame"), a.Property("trc.OrigDataStartFrame"));
  }
}

TEST(Trc, MetresConvertToMillimetresAndBack) {
  const std::string text =
      "PathFileType\t4\t(X/Y/Z)\tm.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNu"
      "mFrames\n"
      "50\t50\t2\t1\tm\t50\t1\t2\n"
      "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n"
      "1\t0\t0.5\t-1.25\t2\n2\t0.02\t0.5\t-1.25\t2.001\n";
  const Take t = ParseTrc(text, "m.trc").value().take;
  EXPECT_EQ(t.tracks[0].positions_mm.row(1), Eigen::RowVector3d(500, -1250, 2001));
  EXPECT_NE(FormatTrc(t, "m.trc").find("\t0.5\t-1.25\t2.001\n"), std::string::npos);
}

// Track::capture_sigma_mm (set by a cleanup) is one more header field after the eight
// standard ones, one number per marker, read back exactly; a capture gets no such field.
TEST(Trc, TheCaptureSigmaACleanupRecordsComesBackExactly) {
  const std::string text =
      "PathFileType\t4\t(X/Y/Z)\ts.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNu"
      "mFrames\n"
      "50\t50\t2\t2\tmm\t50\t1\t2\n"
      "Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n"
      "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.02\t1\t2\t3\t4\t5\t6\n";
  Take t = ParseTrc(text, "s.trc").value().take;
  EXPECT_EQ(FormatTrc(t, "s.trc"), text);
  t.tracks[1].capture_sigma_mm = 0.1234567890123;
  const std::string written = FormatTrc(t, "s.trc");
  EXPECT_NE(
      written.find(
          "\tOrigNumFrames\tMocapCaptureSigmaMm\n50\t50\t2\t2\tmm\t50\t1\t2\t0 0.1234567890123\n"),
      std::string::npos)
      << written;
  const TakeRead back = ParseTrc(written, "s.trc").value();
  EXPECT_TRUE(back.warnings.empty());
  EXPECT_EQ(back.take.tracks[0].capture_sigma_mm, 0.0);
  EXPECT_EQ(back.take.tracks[1].capture_sigma_mm, 0.1234567890123);
  EXPECT_EQ(FormatTrc(back.take, "s.trc"), written);
  // One number too few (another tool dropped a marker): ignored, with a warning.
  std::string short_list = written;
  short_list.replace(short_list.find("\t0 0.1234567890123"), 18, "\t0.5");
  const TakeRead odd = ParseTrc(short_list, "odd.trc").value();
  EXPECT_EQ(odd.take.tracks[0].capture_sigma_mm, 0.0);
  ASSERT_EQ(odd.warnings.size(), 1u);
  EXPECT_NE(odd.warnings[0].find("odd.trc:3: MocapCaptureSigmaMm should hold one sigma"),
            std::string::npos)
      << odd.warnings[0];
}

TEST(Trc, ErrorsNameTheLine) {
  const std::string head =
      "PathFileType\t4\t(X/Y/Z)\tb.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
      "100\t100\t2\t1\tmm\n"
      "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n";
  struct Case {
    std::string text;
    const char* expected;
  } cases[] = {
      {"DataRate\n", "b.trc:1: expected a TRC file starting with 'PathFileType'"},
      {"PathFileType\t4\nDataRate\tNumFrames\nfast\t2\nFrame#\tTime\n\n",
       "b.trc:3: expected a DataRate of 0.001 to 1000000 Hz"},
      {head + "1\t0\t1\t2\t3\n2\t0.01\t1\tabc\t3\n", "b.trc:7: field 4 (A Y): expected a number"},
      {head + "1\t0\t1\t2\t3\n2\t-0.01\t1\t2\t3\n", "b.trc:7: field 2 (Time): times must increase"},
      {head + "1\t0\t1\t2\t3\n2\t0.01\t1\t2\t3\n3\t0.02\t1\t2\t3\n4\t0.015\t1\t2\t3\n",
       "b.trc:9: field 2 (Time): 0.015000 s does not come after the previous row's 0.020000 s"},
      {head + "1\tnoon\t1\t2\t3\n", "b.trc:6: field 2 (Time): expected a time in seconds"},
  };
  for (const Case& c : cases) {
    Result<TakeRead> r = ParseTrc(c.text, "b.trc");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
  }
}

TEST(Trc, RatesOutsideTheSaneRangeAreErrorsPrintedReadably) {
  auto file = [](const std::string& rate, const std::string& rows) {
    return "PathFileType\t4\t(X/Y/Z)\tr.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n" +
           rate + "\t100\t3\t1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n" + rows;
  };
  const std::string rows = "1\t0\t1\t2\t3\n2\t0.01\t1\t2\t3\n";
  struct Case {
    std::string text;
    const char* expected;
  } cases[] = {
      {file("0", rows), "r.trc:3: expected a DataRate of 0.001 to 1000000 Hz, found '0'"},
      {file("-100", rows), "r.trc:3: expected a DataRate of 0.001 to 1000000 Hz, found '-100'"},
      {file("1e9", rows), "r.trc:3: expected a DataRate of 0.001 to 1000000 Hz, found '1e+09'"},
      {file(std::string(400, '9'), rows),
       "r.trc:3: expected a DataRate of 0.001 to 1000000 Hz, found "
       "'9999999999999999999999999999999999999999...'"},
      {file("nan", rows), "r.trc:3: expected a DataRate of 0.001 to 1000000 Hz, found 'nan'"},
      // A time column stepping 1e-12 s would make a 1e12 Hz take.
      {file("100", "1\t0\t1\t2\t3\n2\t1e-12\t1\t2\t3\n3\t2e-12\t1\t2\t3\n"),
       "r.trc:7: field 2 (Time): the Time column steps 1e-12 s (1e+12 Hz); expected a frame rate "
       "of 0.001 to 1000000 Hz"},
  };
  for (const Case& c : cases) {
    Result<TakeRead> r = ParseTrc(c.text, "r.trc");
    ASSERT_FALSE(r.ok()) << c.text.substr(0, 200);
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos) << r.status().message();
  }
}

TEST(Trc, HeaderCountsNeverSizeTheTakeAndGapsAreBounded) {
  // NumFrames and NumMarkers are only compared with the rows and labels.
  const std::string text =
      "PathFileType\t4\t(X/Y/Z)\tc.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
      "100\t100\t1e300\t-5\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0."
      "01\t1\t2\t3\n";
  const TakeRead r = ParseTrc(text, "c.trc").value();
  EXPECT_EQ(r.take.FrameCount(), 2);
  EXPECT_EQ(r.take.tracks.size(), 1u);
  // 2,000 markers and rows at 0, 0.01 and 999.99 s: 100,000 frames of the 100 Hz grid, 200
  // million gap samples (4.8 GB), refused; the same three rows for one marker are read.
  std::string wide =
      "PathFileType\t4\t(X/Y/Z)\tw.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
      "100\t100\t2\t2000\tmm\nFrame#\tTime";
  for (int m = 0; m < 2000; ++m) wide += "\tM" + std::to_string(m) + "\t\t";
  wide += "\n\t\n";
  for (const char* t : {"0", "0.01", "999.99"}) {
    wide += std::string("1\t") + t;
    for (int m = 0; m < 2000; ++m) wide += "\t1\t2\t3";
    wide += "\n";
  }
  Result<TakeRead> w = ParseTrc(wide, "w.trc");
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.status().message().find(
                "w.trc:8: field 2 (Time): the 3 rows span 100000 frames of the 100 Hz grid; "
                "the Time column jumps"),
            std::string::npos)
      << w.status().message();
  const std::string narrow =
      "PathFileType\t4\t(X/Y/Z)\tn.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
      "100\t100\t2\t1\tmm\nFrame#\tTime\tM\t\t\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n2\t0.01\t1\t2\t3\n"
      "3\t999.99\t1\t2\t3\n";
  const Take n = ParseTrc(narrow, "n.trc").value().take;
  EXPECT_EQ(n.FrameCount(), 100000);
  EXPECT_EQ(n.tracks[0].ValidCount(), 3);
}

TEST(Trc, AFrameRateTheReaderWouldRefuseIsNotWritten) {
  Take t;
  t.frame_rate_hz = 2e6;
  Track tr;
  tr.name = "A";
  tr.positions_mm.setZero(2, 3);
  t.tracks.push_back(tr);
  const std::string path =
      ::testing::TempDir() + "/trc_test_fast_" + std::to_string(::getpid()) + ".trc";
  const Status s = WriteTrc(t, path);
  EXPECT_EQ(
      s.message(),
      path + ": cannot write: the frame rate 2e+06 Hz is outside the accepted 0.001 to 1000000 Hz");
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Trc, NonUtf8LabelsAreKeptByteForByteAndABomIsSkipped) {
  // Latin-1 labels: 0xE9 and 0xFB are not UTF-8 on their own.
  const std::string text =
      "\xEF\xBB\xBFPathFileType\t4\t(X/Y/Z)\tl.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t2\tmm\n"
      "Frame#\tTime\t\xE9paule\t\t\tGen\xFB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n"
      "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n";
  const Take t = ParseTrc(text, "l.trc").value().take;
  ASSERT_EQ(t.tracks.size(), 2u);
  EXPECT_EQ(t.tracks[0].name, "\xE9paule");
  EXPECT_EQ(t.tracks[1].name, "Gen\xFB");
  const std::string written = FormatTrc(t, "l.trc");
  EXPECT_NE(written.find("Frame#\tTime\t\xE9paule\t\t\tGen\xFB\t\t\n"), std::string::npos)
      << written;
  const Take back = ParseTrc(written, "l.trc").value().take;
  EXPECT_EQ(back.tracks[0].name, t.tracks[0].name);
  EXPECT_EQ(back.tracks[1].name, t.tracks[1].name);
  EXPECT_EQ(back.tracks[1].positions_mm, t.tracks[1].positions_mm);
}

}  // namespace
}  // namespace mocap
