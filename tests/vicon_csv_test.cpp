#include "mocap/io/vicon_csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "capture_data.h"
#include "mocap/io/c3d.h"
#include "mocap/io/take_file.h"

namespace mocap {
namespace {

TEST(ViconCsv, TheNexusExportIsTheSameTrialAsItsC3d) {
  MOCAP_NEED_CAPTURE_DATA();
  // Read through ReadTake: a .csv that starts with "Trajectories" is a Nexus export.
  Result<TakeRead> csv = ReadTake(testing::CapturePath("pyomeca_markers.csv"));
  ASSERT_TRUE(csv.ok()) << csv.status().ToString();
  const Take& a = csv->take;
  const Take b = ReadC3d(testing::CapturePath("ezc3d_Vicon.c3d")).value().take;
  EXPECT_EQ(a.source_format, "Vicon CSV");
  EXPECT_EQ(a.frame_rate_hz, 100.0);
  ASSERT_EQ(a.tracks.size(), 51u);
  ASSERT_EQ(a.FrameCount(), 580);
  ASSERT_EQ(b.tracks.size(), a.tracks.size());
  int missing = 0;
  double worst = 0;
  for (size_t k = 0; k < a.tracks.size(); ++k) {
    EXPECT_EQ(a.tracks[k].name, b.tracks[k].name);
    for (int64_t i = 0; i < a.FrameCount(); ++i) {
      ASSERT_EQ(a.tracks[k].IsValid(i), b.tracks[k].IsValid(i)) << a.tracks[k].name << " " << i;
      missing += a.tracks[k].IsValid(i) ? 0 : 1;
      if (a.tracks[k].IsValid(i)) {
        // The CSV prints six significant digits of Nexus's value, the C3D holds it as a
        // float32: within half a unit of the sixth digit plus one float32 step.
        for (int c = 0; c < 3; ++c) {
          const double x = b.tracks[k].positions_mm(i, c);
          const double digit =
              std::pow(10.0, std::floor(std::log10(std::max(std::abs(x), 1e-3))) - 5);
          const double bound = 0.5 * digit + std::abs(x) * 0x1.0p-23;
          worst = std::max(worst, std::abs(a.tracks[k].positions_mm(i, c) - x) / bound);
        }
      }
    }
  }
  EXPECT_EQ(missing, 305);
  EXPECT_LE(worst, 1.0);
}

TEST(ViconCsv, ErrorsNameTheLine) {
  EXPECT_FALSE(LooksLikeViconCsv("frame,time_s\n"));
  EXPECT_TRUE(LooksLikeViconCsv("Trajectories,,,\n"));
  const std::string head = "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n";
  Result<TakeRead> ok = ParseViconCsv(head + "1,0,1,2,3\n2,0,4,5\n\nDevices\n", "v.csv");
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_EQ(ok->take.FrameCount(), 2);
  EXPECT_FALSE(ok->take.tracks[0].IsValid(1));  // a row that stops early
  Result<TakeRead> bad = ParseViconCsv(head + "1,0,1,2,3\n3,0,1,2,3\n", "v.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("v.csv:7: field 1 (Frame): expected frame 2"),
            std::string::npos)
      << bad.status().message();
  Result<TakeRead> word = ParseViconCsv(head + "1,0,1,x,3\n", "v.csv");
  ASSERT_FALSE(word.ok());
  EXPECT_NE(word.status().message().find("v.csv:6: field 4 (S:A Y)"), std::string::npos)
      << word.status().message();
}

}  // namespace
}  // namespace mocap
