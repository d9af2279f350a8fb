#include "mocap/io/csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "capture_data.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/take_bounds.h"
#include "mocap/io/take_file.h"
#include "mocap/io/vicon_csv.h"
#include "test_util.h"

namespace mocap {
namespace {

Take RandomTake(uint64_t seed) {
  testing::Rng rng(seed);
  Take take;
  take.frame_rate_hz = 119.88;
  take.first_frame = 7;
  take.properties = {{"subject", "S01"}, {"note", "two words: and a colon"}};
  for (const char* name : {"LASI", "R_KNEE", "x"}) {
    Track t;
    t.name = name;
    t.positions_mm.resize(50, 3);
    for (int i = 0; i < 50; ++i) t.positions_mm.row(i) = rng.Point(2000).transpose();
    t.positions_mm.row(rng.Uniform() < 0.5 ? 3 : 4).setConstant(NAN);
    take.tracks.push_back(t);
  }
  take.tracks[1].residuals = Eigen::VectorXd::LinSpaced(50, -1, 3);
  take.tracks[1].residuals[9] = NAN;
  return take;
}

void ExpectSameTake(const Take& a, const Take& b) {
  EXPECT_EQ(a.frame_rate_hz, b.frame_rate_hz);
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.properties, b.properties);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    EXPECT_EQ(a.tracks[k].name, b.tracks[k].name);
    ASSERT_EQ(a.tracks[k].FrameCount(), b.tracks[k].FrameCount());
    for (int64_t i = 0; i < a.tracks[k].FrameCount(); ++i) {
      EXPECT_EQ(a.tracks[k].IsValid(i), b.tracks[k].IsValid(i));
      if (a.tracks[k].IsValid(i))
        EXPECT_EQ(a.tracks[k].positions_mm.row(i), b.tracks[k].positions_mm.row(i));
    }
    EXPECT_EQ(a.tracks[k].residuals.size(), b.tracks[k].residuals.size());
    for (Eigen::Index i = 0; i < a.tracks[k].residuals.size(); ++i) {
      const double x = a.tracks[k].residuals[i], y = b.tracks[k].residuals[i];
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << i;
    }
  }
}

TEST(Csv, RoundTripIsExact) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Take take = RandomTake(seed);
    const std::string text = FormatCsv(take);
    Result<TakeRead> back = ParseCsv(text, "mem.csv");
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    EXPECT_TRUE(back->warnings.empty());
    ExpectSameTake(take, back->take);
    EXPECT_EQ(FormatCsv(back->take), text);  // byte for byte
  }
}

TEST(Csv, ReadsForeignSpellingsOfGapsAndLineEndings) {
  const std::string text =
      "\xEF\xBB\xBF"
      "frame,time_s,A_x,A_y,A_z\r\n"
      "0,0,1,2,3\r\n"
      "1,0.01,NaN,nan,NAN\r\n"
      "2,0.02,,,\r\n"
      "3,0.03, 4 ,5,+6\r\n"
      "4,0.04,1,,3\r\n"
      "\r\n";
  Result<TakeRead> r = ParseCsv(text, "foreign.csv");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const Take& t = r->take;
  EXPECT_EQ(t.frame_rate_hz, 100.0);  // from the frame and time columns
  EXPECT_EQ(t.FrameCount(), 5);
  EXPECT_TRUE(t.tracks[0].IsValid(0));
  EXPECT_FALSE(t.tracks[0].IsValid(1));
  EXPECT_FALSE(t.tracks[0].IsValid(2));
  EXPECT_EQ(t.tracks[0].positions_mm.row(3), Eigen::RowVector3d(4, 5, 6));
  EXPECT_FALSE(t.tracks[0].IsValid(4));  // only x and z: a gap, with a warning
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("foreign.csv:6"), std::string::npos) << r->warnings[0];
}

struct BadCase {
  const char* text;
  const char* expected;  // part of the message
};

TEST(Csv, ErrorsNameTheLineTheFieldAndWhatWasExpected) {
  const BadCase cases[] = {
      {"", "bad.csv:0: expected a header row"},
      {"frame,clock,A_x,A_y,A_z\n", "bad.csv:1: cannot tell the columns apart; accepted layouts: "},
      {"frame,time_s,A_x,A_z,A_y\n",
       "bad.csv:1: header field 4: expected 'A_y' after 'A_x', found 'A_z'"},
      {"frame,time_s,A\n", "header field 3: expected a marker column NAME_x, found 'A'"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2\n", "bad.csv:3: expected 5 fields"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3mm\n",
       "bad.csv:3: field 5 ('A_z'): expected a number in mm"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n2,0.02,1,2,3\n",
       "bad.csv:3: field 1 ('frame'): expected frame 1"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3\n2,0.5,1,2,3\n3,0.03,1,2,3\n",
       "bad.csv:4: field 2 ('time_s'): expected 0.02 s (a uniform step of 0.01 s, 100 Hz, from 0 "
       "s), found 0.5"},
      {"# frame_rate_hz: 50\nframe,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3\n",
       "bad.csv:4: field 2 ('time_s')"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n",
       "cannot tell the frame rate from fewer than two rows"},
      {"# frame_rate_hz: fast\nframe,time_s\n", "bad.csv:1: expected a positive frame rate"},
      {"frame,time_s,A_x,A_y,A_z\nx,0,1,2,3\n",
       "bad.csv:2: field 1 ('frame'): expected a whole frame number, found 'x'"},
      {"frame,time_s,A_x,A_y,A_z,A_residual\n0,0,1,2,3,low\n1,0.1,1,2,3,1\n",
       "field 6 ('A_residual')"},
  };
  for (const BadCase& c : cases) {
    Result<TakeRead> r = ParseCsv(c.text, "bad.csv");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos)
        << "message: " << r.status().message() << "\nexpected to contain: " << c.expected;
  }
}

// Track::capture_sigma_mm (set by a cleanup) is a comment line per marker, read back
// exactly; a bad one is an error naming the line.
TEST(Csv, TheCaptureSigmaACleanupRecordsComesBackExactly) {
  const std::string text =
      "# frame_rate_hz: "
      "100\nframe,time_s,A_x,A_y,A_z,B_x,B_y,B_z\n0,0,1,2,3,4,5,6\n1,0.01,1,2,3,4,5,6\n";
  TakeRead read = ParseCsv(text, "m.csv").value();
  EXPECT_EQ(FormatCsv(read.take).find("capture_sigma"), std::string::npos);
  read.take.tracks[1].capture_sigma_mm = 0.1234567890123;
  const std::string written = FormatCsv(read.take);
  EXPECT_NE(written.find("# capture_sigma_mm: 0.1234567890123 B\n"), std::string::npos) << written;
  const TakeRead back = ParseCsv(written, "m.csv").value();
  EXPECT_EQ(back.take.tracks[0].capture_sigma_mm, 0.0);
  EXPECT_EQ(back.take.tracks[1].capture_sigma_mm, 0.1234567890123);
  EXPECT_EQ(FormatCsv(back.take), written);
  // A line that does not parse is ignored, with a warning naming it.
  for (const char* bad : {"-0.1 B", "x B", "0.1", "2000 B"}) {
    const TakeRead r =
        ParseCsv(std::string("# capture_sigma_mm: ") + bad + "\n" + text, "bad.csv").value();
    EXPECT_EQ(r.take.tracks[1].capture_sigma_mm, 0.0) << bad;
    ASSERT_EQ(r.warnings.size(), 1u) << bad;
    EXPECT_NE(
        r.warnings[0].find("bad.csv:1: expected a noise sigma in mm (0 to 1000) and a marker name"),
        std::string::npos)
        << r.warnings[0];
  }
  // Two markers of one name: the lines go to them in order.
  const std::string twins =
      "# frame_rate_hz: "
      "100\nframe,time_s,A_x,A_y,A_z,A_x,A_y,A_z\n0,0,1,2,3,4,5,6\n1,0.01,1,2,3,4,5,6\n";
  Result<TakeRead> two = ParseCsv(twins, "twins.csv");
  ASSERT_TRUE(two.ok()) << two.status().ToString();
  two->take.tracks[0].capture_sigma_mm = 0.3;
  two->take.tracks[1].capture_sigma_mm = 0.5;
  const TakeRead again = ParseCsv(FormatCsv(two->take), "twins.csv").value();
  EXPECT_EQ(again.take.tracks[0].capture_sigma_mm, 0.3);
  EXPECT_EQ(again.take.tracks[1].capture_sigma_mm, 0.5);
  // A name that is no marker column is a warning, not an error.
  const TakeRead stray = ParseCsv("# capture_sigma_mm: 0.2 C\n" + text, "s.csv").value();
  ASSERT_EQ(stray.warnings.size(), 1u);
  EXPECT_NE(stray.warnings[0].find("s.csv:1: '# capture_sigma_mm:' names 'C'"), std::string::npos)
      << stray.warnings[0];
}

TEST(Csv, OneRowNeedsTheRateComment) {
  Result<TakeRead> r =
      ParseCsv("# frame_rate_hz: 250\nframe,time_s,A_x,A_y,A_z\n5,0.02,1,2,3\n", "one.csv");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->take.frame_rate_hz, 250.0);
  EXPECT_EQ(r->take.first_frame, 5);
}

TEST(Csv, FilesAreWrittenAtomicallyAndReadBack) {
  const std::string dir = ::testing::TempDir() + "/csv_test";
  std::filesystem::create_directories(dir);
  const Take take = RandomTake(9);
  ASSERT_TRUE(WriteCsv(take, dir + "/take.csv").ok());
  Result<TakeRead> back = ReadCsv(dir + "/take.csv");
  ASSERT_TRUE(back.ok());
  ExpectSameTake(take, back->take);
  // Nothing but the file itself is left in the folder.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  const Status missing = WriteCsv(take, dir + "/no/such/folder/take.csv");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("no/such/folder/take.csv"), std::string::npos);
  Result<TakeRead> absent = ReadCsv(dir + "/absent.csv");
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.status().code(), ErrorCode::kIoError);
  EXPECT_NE(absent.status().message().find("absent.csv"), std::string::npos);
}

// The first `count` fields of every row after the header (the first line that is not a
// comment), as text.
std::vector<std::string> LeadingFields(const std::string& csv, size_t count) {
  std::vector<std::string> rows;
  size_t pos = 0;
  bool header_seen = false;
  while (pos < csv.size()) {
    size_t end = csv.find('\n', pos);
    if (end == std::string::npos) end = csv.size();
    std::string line = csv.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    size_t cut = 0;
    for (size_t k = 0; k < count && cut != std::string::npos; ++k)
      cut = line.find(',', cut + (k ? 1 : 0));
    rows.push_back(line.substr(0, cut));
  }
  return rows;
}

// Rows `frame,time` from frame `first` at `rate`, time from `t0_frames` / rate, each time the
// shortest text of its double (as mocap and spreadsheets write them), and one marker.
std::string NumberedCsv(int64_t first, int64_t t0_frames, double rate, int rows,
                        const std::string& header) {
  std::string text = header + "\n";
  for (int i = 0; i < rows; ++i) {
    char time[32];
    const auto end =
        std::to_chars(time, time + sizeof(time), static_cast<double>(t0_frames + i) / rate).ptr;
    text += std::to_string(first + i) + "," + std::string(time, end) + "," + std::to_string(i) +
            ",2,3\n";
  }
  return text;
}

Result<TakeRead> ParseOk(const std::string& text, const CsvReadOptions& options = {}) {
  Result<TakeRead> r = ParseCsv(text, "take.csv", options);
  EXPECT_TRUE(r.ok()) << r.status().ToString() << "\n" << text;
  return r;
}

void ExpectError(const std::string& text, const std::vector<std::string>& parts,
                 const CsvReadOptions& options = {}) {
  Result<TakeRead> r = ParseCsv(text, "take.csv", options);
  ASSERT_FALSE(r.ok()) << text;
  EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
  for (const std::string& part : parts) {
    EXPECT_NE(r.status().message().find(part), std::string::npos)
        << "message: " << r.status().message() << "\nexpected to contain: " << part;
  }
}

TEST(Csv, TheTimeColumnIsTheClockAndTheNumberingIsKept) {
  struct Case {
    int64_t first_frame_in_file;
    int64_t time_origin_frames;  // the first time, in frames
    double rate;
  };
  const Case cases[] = {
      {0, 0, 100},     // mocap's own
      {1, 0, 100},     // TRC's convention, what spreadsheets produce
      {1, 0, 120},     //
      {100, 50, 100},  // any first frame, any time origin on the grid
      {-5, 200, 250},  //
      {705, 0, 200},   //
      {0, 37, 119.88},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "first frame " << c.first_frame_in_file << ", t0 "
                                      << c.time_origin_frames << " frames, " << c.rate << " Hz");
    const std::string text = NumberedCsv(c.first_frame_in_file, c.time_origin_frames, c.rate, 40,
                                         "frame,time_s,A_x,A_y,A_z");
    Result<TakeRead> r = ParseOk(text);
    ASSERT_TRUE(r.ok());
    const Take& t = r->take;
    EXPECT_EQ(t.frame_rate_hz, c.rate);
    // Inside the library row i is at (first_frame + i) / rate, the file's time.
    EXPECT_EQ(t.first_frame, c.time_origin_frames);
    EXPECT_EQ(t.first_frame + t.frame_number_base, c.first_frame_in_file);
    EXPECT_EQ(t.Property("csv.time_offset_s"), "");
    EXPECT_TRUE(r->warnings.empty());
    // Written again: the same frame and time columns, exactly.
    EXPECT_EQ(LeadingFields(FormatCsv(t), 2), LeadingFields(text, 2));
  }
}

TEST(Csv, OneBasedSpreadsheetTimesFromZeroRoundTrip) {
  const std::string text =
      "Frame,Time,A_X,A_Y,A_Z\n"
      "1,0,1,2,3\n"
      "2,0.01,1,2,3\n"
      "3,0.02,1,2,3\n"
      "4,0.03,1,2,3\n";
  Result<TakeRead> r = ParseOk(text);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->take.frame_rate_hz, 100.0);
  EXPECT_EQ(r->take.first_frame, 0);
  EXPECT_EQ(r->take.frame_number_base, 1);
  EXPECT_EQ(r->take.StartTime(), 0.0);
  const std::vector<std::string> expected = {"1,0", "2,0.01", "3,0.02", "4,0.03"};
  EXPECT_EQ(LeadingFields(FormatCsv(r->take), 2), expected);
}

TEST(Csv, AnOriginOffTheFrameGridIsKeptAsAnOffset) {
  // Half a frame late at 100 Hz: 0.005, 0.015, ...
  std::string text = "frame,time_s,A_x,A_y,A_z\n";
  for (int i = 0; i < 10; ++i)
    text += std::to_string(3 + i) + "," + std::to_string(0.005 + 0.01 * i) + ",1,2,3\n";
  Result<TakeRead> r = ParseOk(text);
  ASSERT_TRUE(r.ok());
  const Take& t = r->take;
  EXPECT_EQ(t.frame_rate_hz, 100.0);
  ASSERT_NE(t.Property("csv.time_offset_s"), "");
  const double offset = std::stod(t.Property("csv.time_offset_s"));
  EXPECT_NEAR(t.StartTime() + offset, 0.005, 1e-15);
  const std::string written = FormatCsv(t);
  EXPECT_EQ(written.find("csv.time_offset_s"), std::string::npos)
      << written;  // it is the time column's
  Result<TakeRead> back = ParseOk(written);
  ASSERT_TRUE(back.ok());
  const std::vector<std::string> a = LeadingFields(text, 1), b = LeadingFields(written, 1);
  EXPECT_EQ(a, b);  // the frame numbers exactly
  for (int64_t i = 0; i < t.FrameCount(); ++i) {
    EXPECT_NEAR(back->take.Time(i) + std::stod(back->take.Property("csv.time_offset_s")),
                0.005 + 0.01 * i, 1e-12);
  }
}

TEST(Csv, RoundedTimesSnapToTheRate) {
  // 1/120 s printed to six decimals, from t = 2.5 s, frames from 1: 120 Hz exactly.
  std::string text = "# subject: S01\nTime (s),A:X,A:Y,A:Z\n";
  for (int i = 0; i < 500; ++i) {
    char t[32];
    std::snprintf(t, sizeof(t), "%.6f", 2.5 + i / 120.0);
    text += std::string(t) + ",1,2,3\n";
  }
  Result<TakeRead> r = ParseOk(text);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->take.frame_rate_hz, 120.0);
  EXPECT_EQ(r->take.first_frame, 300);
  EXPECT_EQ(r->take.frame_number_base, 0);  // no frame column: frames count as times
  EXPECT_EQ(r->take.Property("csv.time_offset_s"), "");
  EXPECT_EQ(r->take.Property("subject"), "S01");
}

TEST(Csv, ReadsTheTimeLayoutInEverySpelling) {
  const char* const times[] = {"Time", "time", "time_s", "Time (s)", "TIME"};
  const char* const axes[][3] = {{"_x", "_y", "_z"}, {"_X", "_Y", "_Z"}, {".x", ".y", ".z"},
                                 {".X", ".Y", ".Z"}, {":x", ":y", ":z"}, {":X", ":Y", ":Z"}};
  for (const char* time : times) {
    for (const auto& axis : axes) {
      std::string header = time;
      for (const char* name : {"LASI", "R.KNEE"}) {
        for (int a = 0; a < 3; ++a) header += std::string(",") + name + axis[a];
      }
      SCOPED_TRACE(header);
      Result<TakeRead> r = ParseOk(header + "\n0,1,2,3,4,5,6\n0.02,7,8,9,,,\n0.04,1,2,3,4,5,6\n");
      ASSERT_TRUE(r.ok());
      const Take& t = r->take;
      EXPECT_EQ(t.frame_rate_hz, 50.0);
      ASSERT_EQ(t.tracks.size(), 2u);
      EXPECT_EQ(t.tracks[0].name, "LASI");
      EXPECT_EQ(t.tracks[1].name, "R.KNEE");
      EXPECT_EQ(t.tracks[0].positions_mm.row(1), Eigen::RowVector3d(7, 8, 9));
      EXPECT_EQ(t.tracks[1].positions_mm.row(0), Eigen::RowVector3d(4, 5, 6));
      EXPECT_FALSE(t.tracks[1].IsValid(1));
      EXPECT_EQ(t.Property("units"), "");  // mm by default, not stated
    }
  }
}

TEST(Csv, ReadsQuotedHeadersARowIndexAndTrailingCommas) {
  Result<TakeRead> r = ParseOk(
      "\"\",\"Time\",\"A_X\",\"A_Y\",\"A_Z\",\n"
      "0,\"0.5\",1,2,3,\n"
      "1,0.51,4,5,6,\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->take.frame_rate_hz, 100.0);
  EXPECT_EQ(r->take.first_frame, 50);
  ASSERT_EQ(r->take.tracks.size(), 1u);
  EXPECT_EQ(r->take.tracks[0].name, "A");
  EXPECT_EQ(r->take.tracks[0].positions_mm.row(1), Eigen::RowVector3d(4, 5, 6));
}

TEST(Csv, ReadsKineticsToolkitsExportInMetres) {
  const std::string text =
      "Time,LASI[0],LASI[1],LASI[2],LASI[3],RASI[0],RASI[1],RASI[2]\n"
      "0,0.125,-1.5,2,1,0.001,0,0\n"
      "0.01,nan,nan,nan,nan,0.002,0,0\n"
      "0.02,0.25,-1.5,2,,0.003,0,0\n";
  Result<TakeRead> r = ParseOk(text);
  ASSERT_TRUE(r.ok());
  const Take& t = r->take;
  ASSERT_EQ(t.tracks.size(), 2u);
  EXPECT_EQ(t.tracks[0].name, "LASI");
  EXPECT_EQ(t.tracks[0].positions_mm.row(0), Eigen::RowVector3d(125, -1500, 2000));
  EXPECT_FALSE(t.tracks[0].IsValid(1));
  EXPECT_EQ(t.tracks[0].positions_mm.row(2), Eigen::RowVector3d(250, -1500, 2000));
  EXPECT_EQ(t.tracks[1].positions_mm(0, 0), 1.0);
  EXPECT_EQ(t.Property("units"), "m");
  // The caller can say otherwise.
  CsvReadOptions mm;
  mm.units = CsvUnits::kMillimetres;
  Result<TakeRead> as_mm = ParseOk(text, mm);
  ASSERT_TRUE(as_mm.ok());
  EXPECT_EQ(as_mm->take.tracks[0].positions_mm.row(0), Eigen::RowVector3d(0.125, -1.5, 2));
  EXPECT_EQ(as_mm->take.Property("units"), "mm");
  ASSERT_EQ(as_mm->warnings.size(), 1u);
  EXPECT_NE(
      as_mm->warnings[0].find("take.csv:1: the file's coordinates are in m but were read as mm"),
      std::string::npos)
      << as_mm->warnings[0];
  // The fourth coordinate must be 1 (or missing).
  ExpectError("Time,A[0],A[1],A[2],A[3]\n0,1,2,3,1\n0.01,1,2,3,0.5\n",
              {"take.csv:3: field 5 ('A[3]'): expected 1 (the homogeneous coordinate), an empty "
               "field or NaN, found '0.5'"});
  ExpectError("Time,A[0],A[1],A[2],A[3]\n0,1,2,3,one\n",
              {"take.csv:2: field 5 ('A[3]')", "found 'one'"});
  ExpectError("Time,A[0],A[1],B_x,B_y,B_z\n",
              {"take.csv:1: header field 4: expected 'A[2]' after 'A[1]', found 'B_x'"});
  ExpectError("Time,A[0],A[1],A[2],B_x,B_y,B_z\n",
              {"take.csv:1: the header mixes NAME[0] columns"});
}

TEST(Csv, UnitsFromTheCommentOrTheCallerConvertExactlyToMm) {
  struct Case {
    const char* comment;
    std::optional<CsvUnits> override_units;
    double expected_mm;  // of the coordinate 1.5
    const char* property;
  };
  const Case cases[] = {
      {"", std::nullopt, 1.5, ""},
      {"# units: mm\n", std::nullopt, 1.5, "mm"},
      {"# units: cm\n", std::nullopt, 15, "cm"},
      {"# units: m\n", std::nullopt, 1500, "m"},
      {"# units: M\n", std::nullopt, 1500, "m"},
      {"", CsvUnits::kMetres, 1500, "m"},
      {"", CsvUnits::kCentimetres, 15, "cm"},
      {"# units: m\n", CsvUnits::kMillimetres, 1.5, "mm"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.comment);
    CsvReadOptions options;
    options.units = c.override_units;
    const std::string text =
        std::string(c.comment) + "frame,time_s,A_x,A_y,A_z\n0,0,1.5,-1.5,0\n1,0.01,,,\n";
    Result<TakeRead> r = ParseOk(text, options);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->take.tracks[0].positions_mm.row(0),
              Eigen::RowVector3d(c.expected_mm, -c.expected_mm, 0));
    EXPECT_EQ(r->take.Property("units"), c.property);
    // mocap's CSV is always written in mm, and says so when the take has a unit.
    const std::string written = FormatCsv(r->take);
    EXPECT_EQ(written.find("# units: m\n"), std::string::npos);
    EXPECT_EQ(written.find("# units: cm\n"), std::string::npos);
    Result<TakeRead> back = ParseOk(written);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->take.tracks[0].positions_mm.row(0), r->take.tracks[0].positions_mm.row(0));
  }
  ExpectError("# units: ft\nframe,time_s,A_x,A_y,A_z\n",
              {"take.csv:1: expected mm, cm or m after '# units:', found 'ft'"});
  EXPECT_EQ(ParseCsvUnits(" cm "), CsvUnits::kCentimetres);
  EXPECT_EQ(ParseCsvUnits("inch"), std::nullopt);
  EXPECT_EQ(MmPerUnit(CsvUnits::kMetres), 1000.0);
  EXPECT_STREQ(CsvUnitsName(CsvUnits::kCentimetres), "cm");
}

TEST(Csv, ReadCsvTakesTheOptionsToo) {
  const std::string dir = ::testing::TempDir() + "/csv_options_test";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteFileAtomically(dir + "/m.csv", "Time,A_x,A_y,A_z\n0,1,2,3\n0.1,1,2,3\n").ok());
  CsvReadOptions options;
  options.units = CsvUnits::kMetres;
  Result<TakeRead> r = ReadCsv(dir + "/m.csv", options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->take.tracks[0].positions_mm(0, 2), 3000.0);
  EXPECT_EQ(r->take.frame_rate_hz, 10.0);
  CsvReadOptions bad;
  bad.time_tolerance_steps = 0.5;
  EXPECT_EQ(bad.Validate().code(), ErrorCode::kInvalidArgument);
  Result<TakeRead> refused = ReadCsv(dir + "/m.csv", bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("time_tolerance_steps"), std::string::npos);
}

TEST(Csv, ReadTakeOptionsValidateTheUnits) {
  EXPECT_TRUE(ReadTakeOptions().Validate().ok());
  for (const CsvUnits u : {CsvUnits::kMillimetres, CsvUnits::kCentimetres, CsvUnits::kMetres}) {
    ReadTakeOptions o;
    o.csv_units = u;
    EXPECT_TRUE(o.Validate().ok()) << CsvUnitsName(u);
  }
  ReadTakeOptions bad;
  bad.csv_units = static_cast<CsvUnits>(7);
  const Status s = bad.Validate();
  EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "ReadTakeOptions::csv_units is 7; expected one of CsvUnits: mm, cm or m");
  // ReadTake checks them before it opens the file.
  const std::string dir = ::testing::TempDir() + "/read_take_options_test";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteFileAtomically(dir + "/m.csv", "Time,A_x,A_y,A_z\n0,1,2,3\n0.1,1,2,3\n").ok());
  ReadTakeOptions metres;
  metres.csv_units = CsvUnits::kMetres;
  Result<TakeRead> read = ReadTake(dir + "/m.csv", metres);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->take.tracks[0].positions_mm(0, 2), 3000.0);
  Result<TakeRead> refused = ReadTake(dir + "/m.csv", bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().message(), s.message());
}

TEST(Csv, AnUnknownLayoutListsTheLayoutsAccepted) {
  for (const auto& [text, line] : std::vector<std::pair<std::string, std::string>>{
           {"Clock,A_x,A_y,A_z\n0,1,2,3\n", "take.csv:1:"},
           {"# subject: S01\n\nframe,A_x,A_y,A_z\n0,1,2,3\n", "take.csv:3:"},
           {"X,Y,Z\n", "take.csv:1:"}}) {
    ExpectError(text, {line + " cannot tell the columns apart; accepted layouts: ",
                       "frame,time_s,NAME_x,NAME_y,NAME_z[,NAME_residual] (mocap)",
                       "Time,NAME_X,NAME_Y,NAME_Z (also NAME_x, NAME.x, NAME:X",
                       "Time,NAME[0],NAME[1],NAME[2][,NAME[3]] (Kinetics Toolkit, metres)",
                       "a Vicon Nexus export"});
  }
}

TEST(Csv, AbsurdTimesAndNumbersAreClearErrors) {
  const std::string head = "frame,time_s,A_x,A_y,A_z\n";
  // The rate: 1e12 Hz, a step of zero, a negative step, a rate comment out of range.
  ExpectError(head + "0,0,1,2,3\n1,1e-12,1,2,3\n2,2e-12,1,2,3\n",
              {"take.csv:3: field 2 ('time_s'): a time step of 1e-12 s is a rate of 1e+12 Hz; "
               "rates from 0.001 Hz to 1e6 Hz"});
  ExpectError(head + "0,5,1,2,3\n1,5,1,2,3\n2,5,1,2,3\n",
              {"take.csv:3: field 2 ('time_s'): times must increase"});
  ExpectError(head + "0,0.2,1,2,3\n1,0.1,1,2,3\n2,0,1,2,3\n",
              {"take.csv:3: field 2 ('time_s'): times must increase"});
  ExpectError("# frame_rate_hz: 1e12\n" + head,
              {"take.csv:1: expected a frame rate from 0.001 Hz to 1e6 Hz"});
  ExpectError("# frame_rate_hz: -5\n" + head, {"take.csv:1: expected a positive frame rate"});
  // Not uniform: a missing row, a row out of step; the line named is the odd row's.
  ExpectError(head + "0,0,1,2,3\n1,0.01,1,2,3\n2,0.02,1,2,3\n3,0.04,1,2,3\n4,0.05,1,2,3\n",
              {"take.csv:5: field 2 ('time_s'): expected 0.03 s",
               "found 0.04 (rows must be one frame apart)"});
  ExpectError("Time,A_x,A_y,A_z\n0,1,2,3\n0.011,1,2,3\n0.02,1,2,3\n0.03,1,2,3\n",
              {"take.csv:3: field 1 ('Time'): expected 0.01 s"});
  ExpectError("Time,A_x,A_y,A_z\n7,1,2,3\n0.01,1,2,3\n0.02,1,2,3\n0.03,1,2,3\n",
              {"take.csv:2: field 1 ('Time'): expected 0 s"});
  // NaN, inf and huge values in the frame and time columns.
  ExpectError(head + "0,nan,1,2,3\n",
              {"take.csv:2: field 2 ('time_s'): expected a time in seconds, found 'nan'"});
  ExpectError(head + "0,inf,1,2,3\n",
              {"take.csv:2: field 2 ('time_s'): expected a time in seconds, found 'inf'"});
  ExpectError(head + "0,1e400,1,2,3\n",
              {"take.csv:2: field 2 ('time_s'): expected a time in seconds, found '1e400'"});
  ExpectError(head + "nan,0,1,2,3\n",
              {"take.csv:2: field 1 ('frame'): expected a whole frame number, found 'nan'"});
  ExpectError(head + "1.5,0,1,2,3\n",
              {"take.csv:2: field 1 ('frame'): expected a whole frame number, found '1.5'"});
  ExpectError(head + "99999999999999999999,0,1,2,3\n",
              {"take.csv:2: field 1 ('frame'): expected a whole frame number"});
  ExpectError(head + "10000000000,0,1,2,3\n10000000001,0.01,1,2,3\n",
              {"take.csv:2: field 1 ('frame'): frame number 10000000000 is out of range"});
  ExpectError(head + "0,1e300,1,2,3\n1,1e300,1,2,3\n",
              {"take.csv:3: field 2 ('time_s'): times must increase"});
  ExpectError("# frame_rate_hz: 100\n" + head + "0,1e300,1,2,3\n",
              {"take.csv:3: field 2 ('time_s'): 1e+300 s is 1e+302 frames from 0"});
  ExpectError(head + "0,-1e308,1,2,3\n1,1e308,1,2,3\n2,1e308,1,2,3\n",
              {"take.csv:", "field 2 ('time_s')"});
  ExpectError(
      head + "0,1e8,1,2,3\n1,100000000.01,1,2,3\n",
      {"take.csv:2: field 2 ('time_s'): 100000000 s is 1e+10 frames from 0 at 100 Hz; up to 1e9"});
  // A huge coordinate is data (cleanup calls it an outlier), unless it overflows in mm.
  Result<TakeRead> huge = ParseOk(head + "0,0,1e308,2,3\n1,0.01,-1e308,2,3\n");
  ASSERT_TRUE(huge.ok());
  EXPECT_EQ(huge->take.tracks[0].positions_mm(1, 0), -1e308);
  Result<TakeRead> again = ParseOk(FormatCsv(huge->take));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->take.tracks[0].positions_mm(0, 0), 1e308);
  ExpectError("# units: m\n" + head + "0,0,1e308,2,3\n",
              {"take.csv:3: field 3 ('A_x'): 1e308 m is out of range in mm"});
  ExpectError(head + "0,0,1e309,2,3\n",
              {"take.csv:2: field 3 ('A_x'): expected a number in mm, an empty field or NaN"});
}

TEST(Csv, LabelsAreBytes) {
  // A Latin-1 name (0xE9, not UTF-8) is kept and written back exactly.
  const std::string name = "Caf\xE9";
  const std::string text =
      "frame,time_s," + name + "_x," + name + "_y," + name + "_z\n0,0,1,2,3\n1,0.01,4,5,6\n";
  Result<TakeRead> r = ParseOk(text);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->take.tracks.size(), 1u);
  EXPECT_EQ(r->take.tracks[0].name, name);
  const std::string written = FormatCsv(r->take);
  EXPECT_NE(written.find("\n" + text), std::string::npos)
      << written;  // after the rate comment, byte for byte
  Result<TakeRead> back = ParseOk(written);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->take.tracks[0].name, name);
  EXPECT_EQ(FormatCsv(back->take), written);
}

TEST(Csv, EveryLayoutReadWritesAndReadsBackTheSame) {
  const std::string texts[] = {
      "Frame,Time,A_X,A_Y,A_Z\n1,0,1,2,3\n2,0.01,,,\n3,0.02,7,8,9\n",
      "Time "
      "(s),A.x,A.y,A.z,B:X,B:Y,B:Z\n10.004,1,2,3,4,5,6\n10.014,1,2,3,4,5,6\n10.024,1,2,3,4,5,6\n",
      "# units: cm\nTime,A[0],A[1],A[2],A[3]\n0.5,1,2,3,1\n0.75,1,2,3,1\n",
      "Time,A[0],A[1],A[2]\n-2,1,2,3\n-1.5,1,2,3\n-1,1,2,3\n",
      "# frame_rate_hz: 1000000\nframe,time_s,A_x,A_y,A_z\n1000000000,1000,1,2,3\n",
      "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,m,m,m\n-999999999,0,1,2,3\n",
  };
  for (const std::string& text : texts) {
    SCOPED_TRACE(text);
    Result<TakeRead> r = ParseOk(text);
    ASSERT_TRUE(r.ok());
    const std::string written = FormatCsv(r->take);
    Result<TakeRead> back = ParseOk(written);
    ASSERT_TRUE(back.ok());
    const Take& a = r->take;
    const Take& b = back->take;
    EXPECT_EQ(a.frame_rate_hz, b.frame_rate_hz);
    EXPECT_EQ(a.first_frame + a.frame_number_base, b.first_frame + b.frame_number_base);
    ASSERT_EQ(a.tracks.size(), b.tracks.size());
    for (size_t k = 0; k < a.tracks.size(); ++k) {
      for (int64_t i = 0; i < a.FrameCount(); ++i) {
        EXPECT_EQ(a.tracks[k].IsValid(i), b.tracks[k].IsValid(i));
        if (a.tracks[k].IsValid(i))
          EXPECT_EQ(a.tracks[k].positions_mm.row(i), b.tracks[k].positions_mm.row(i));
      }
    }
    EXPECT_EQ(FormatCsv(b), written);
  }
}

TEST(Csv, ViconNexusExportsReadThroughParseCsv) {
  const std::string text =
      "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3\n2,0,4,5,6\n";
  Result<TakeRead> r = ParseOk(text);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->take.source_format, "Vicon CSV");
  EXPECT_EQ(r->take.tracks[0].positions_mm.row(1), Eigen::RowVector3d(4, 5, 6));
  // Written as mocap's CSV: Nexus's numbering from 1, time from 0.
  const std::vector<std::string> expected = {"1,0", "2,0.01"};
  EXPECT_EQ(LeadingFields(FormatCsv(r->take), 2), expected);
  CsvReadOptions m;
  m.units = CsvUnits::kMetres;
  Result<TakeRead> metres = ParseOk(text, m);
  ASSERT_TRUE(metres.ok());
  EXPECT_EQ(metres->take.tracks[0].positions_mm.row(1), Eigen::RowVector3d(4000, 5000, 6000));
  EXPECT_EQ(metres->take.Property("units"), "m");
  ASSERT_EQ(metres->warnings.size(), 1u);
  EXPECT_NE(metres->warnings[0].find("take.csv:5: the units row says 'mm'"), std::string::npos);
  Result<TakeRead> fast = ParseViconCsv("Trajectories\n1e12\n", "v.csv");
  ASSERT_FALSE(fast.ok());
  EXPECT_NE(fast.status().message().find("v.csv:2: expected a frame rate from 0.001 Hz to 1e6 Hz"),
            std::string::npos);
}

TEST(Csv, ARealNexusExportKeepsItsNumberingWhenWrittenAgain) {
  MOCAP_NEED_CAPTURE_DATA();
  Result<TakeRead> r = ReadCsv(testing::CapturePath("pyomeca_markers.csv"));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const Take& t = r->take;
  ASSERT_EQ(t.FrameCount(), 580);
  ASSERT_EQ(t.tracks.size(), 51u);
  const std::string written = FormatCsv(t);
  const std::vector<std::string> rows = LeadingFields(written, 2);
  ASSERT_EQ(rows.size(), 580u);
  EXPECT_EQ(rows.front(), "1,0");
  EXPECT_EQ(rows.back(), "580,5.79");
  Result<TakeRead> back = ParseOk(written);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->take.first_frame, t.first_frame);
  EXPECT_EQ(back->take.frame_number_base, 1);
  EXPECT_EQ(back->take.Property("units"), "mm");
  EXPECT_EQ(FormatCsv(back->take), written);
}

// A take made in memory is held to the readers' coordinate bound by the same function, with
// the same message as a file holding that value.
TEST(Csv, TheCoordinateBoundIsOneFunctionForFilesAndTakesInMemory) {
  const std::string dir = ::testing::TempDir() + "/csv_bound_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/wild.csv";
  ASSERT_TRUE(WriteFileAtomically(path,
                                  "# frame_rate_hz: 100\nframe,time,A_x,A_y,A_z\n"
                                  "0,0,1,2,3\n1,0.01,1,2e16,3\n")
                  .ok());
  const Result<TakeRead> read = ReadTake(path);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().message(), path +
                                         ": marker 'A', frame 1: coordinate 2e+16 mm is beyond "
                                         "+-1e+15 mm, larger than any capture volume");
  Take take;
  take.frame_rate_hz = 100.0;
  take.tracks.resize(1);
  take.tracks[0].name = "A";
  take.tracks[0].positions_mm = Eigen::MatrixX3d::Zero(2, 3);
  EXPECT_TRUE(CheckTakeCoordinates(take, "x").ok());
  take.tracks[0].positions_mm(1, 1) = 1e15;  // the bound itself is data
  take.tracks[0].positions_mm(0, 1) = std::numeric_limits<double>::quiet_NaN();  // a gap
  EXPECT_TRUE(CheckTakeCoordinates(take, "x").ok());
  take.tracks[0].positions_mm(1, 1) = 2e16;
  EXPECT_EQ(CheckTakeCoordinates(take, path).message(), read.status().message());
}

}  // namespace
}  // namespace mocap
