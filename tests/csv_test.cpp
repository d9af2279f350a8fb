#include "mocap/io/csv.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "mocap/io/atomic_file.h"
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
      if (a.tracks[k].IsValid(i)) EXPECT_EQ(a.tracks[k].positions_mm.row(i), b.tracks[k].positions_mm.row(i));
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
      {"frame,time,A_x,A_y,A_z\n", "bad.csv:1: expected the header to start with 'frame,time_s'"},
      {"frame,time_s,A_x,A_z,A_y\n", "bad.csv:1: header field 4: expected 'A_y' after 'A_x', found 'A_z'"},
      {"frame,time_s,A\n", "header field 3: expected a marker column NAME_x, found 'A'"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2\n", "bad.csv:3: expected 5 fields"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3mm\n", "bad.csv:3: field 5 ('A_z'): expected a number in mm"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n2,0.02,1,2,3\n", "bad.csv:3: field 1 ('frame'): expected frame 1"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3\n2,0.5,1,2,3\n3,0.03,1,2,3\n",
       "bad.csv:4: field 2 ('time_s'): expected frame/rate = 0.020000 s at 100.000000 Hz, found 0.500000"},
      {"# frame_rate_hz: 50\nframe,time_s,A_x,A_y,A_z\n0,0,1,2,3\n1,0.01,1,2,3\n", "bad.csv:4: field 2 ('time_s')"},
      {"frame,time_s,A_x,A_y,A_z\n0,0,1,2,3\n", "cannot tell the frame rate from fewer than two rows"},
      {"# frame_rate_hz: fast\nframe,time_s\n", "bad.csv:1: expected a positive frame rate"},
      {"frame,time_s,A_x,A_y,A_z\nx,0,1,2,3\n", "bad.csv:2: field 1 ('frame'): expected a whole frame number, found 'x'"},
      {"frame,time_s,A_x,A_y,A_z,A_residual\n0,0,1,2,3,low\n1,0.1,1,2,3,1\n", "field 6 ('A_residual')"},
  };
  for (const BadCase& c : cases) {
    Result<TakeRead> r = ParseCsv(c.text, "bad.csv");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
    EXPECT_NE(r.status().message().find(c.expected), std::string::npos)
        << "message: " << r.status().message() << "\nexpected to contain: " << c.expected;
  }
}

TEST(Csv, OneRowNeedsTheRateComment) {
  Result<TakeRead> r = ParseCsv("# frame_rate_hz: 250\nframe,time_s,A_x,A_y,A_z\n5,0.02,1,2,3\n", "one.csv");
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

}  // namespace
}  // namespace mocap
