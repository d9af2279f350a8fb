// The bundled sample take: regenerating it gives the committed bytes, and it has the
// properties docs/testing.md promises (markers, rate, noise, gaps and spikes where listed).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mocap/io/atomic_file.h"
#include "mocap/io/csv.h"

namespace mocap {
namespace {

const std::string kData = MOCAP_SOURCE_DIR "/data";

struct Defect {
  std::string marker, kind;
  int first, last;
};

std::vector<Defect> ReadDefects() {
  std::ifstream in(kData + "/sample_take_defects.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Defect> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Defect d;
    std::string first, last;
    std::getline(ss, d.marker, ',');
    std::getline(ss, d.kind, ',');
    std::getline(ss, first, ',');
    std::getline(ss, last, ',');
    d.first = std::stoi(first);
    d.last = std::stoi(last);
    out.push_back(d);
  }
  return out;
}

TEST(SampleTake, RegeneratingGivesTheCommittedFiles) {
  const std::string dir = ::testing::TempDir() + "/sample_regen";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string command = std::string(MOCAP_BIN_DIR "/generate_sample_take ") + dir;
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const char* f : {"sample_take.csv", "sample_take_truth.csv", "sample_take_defects.csv"}) {
    EXPECT_EQ(ReadFileToString(dir + "/" + f).value(), ReadFileToString(kData + "/" + f).value())
        << f
        << " differs from its generator's output: run the generator (see docs/testing.md) and "
           "commit";
  }
}

TEST(SampleTake, HasTheDescribedMotionNoiseGapsAndSpikes) {
  const Take raw = ReadCsv(kData + "/sample_take.csv").value().take;
  const Take truth = ReadCsv(kData + "/sample_take_truth.csv").value().take;
  EXPECT_EQ(raw.frame_rate_hz, 120.0);
  EXPECT_EQ(raw.FrameCount(), 1200);
  ASSERT_EQ(raw.tracks.size(), 5u);
  const std::vector<Defect> defects = ReadDefects();
  ASSERT_EQ(defects.size(), 10u);
  double sum_sq = 0;
  int64_t count = 0;
  for (size_t k = 0; k < raw.tracks.size(); ++k) {
    const Track& r = raw.tracks[k];
    const Track& t = truth.tracks[k];
    ASSERT_EQ(r.name, t.name);
    EXPECT_EQ(t.ValidCount(), 1200) << t.name;
    for (int i = 0; i < 1200; ++i) {
      bool gap = false, spike = false;
      for (const Defect& d : defects) {
        if (d.marker == r.name && i >= d.first && i <= d.last)
          (d.kind == "gap" ? gap : spike) = true;
      }
      EXPECT_EQ(r.IsValid(i), !gap) << r.name << " frame " << i;
      if (gap) continue;
      const double err = (r.positions_mm.row(i) - t.positions_mm.row(i)).norm();
      if (spike) {
        EXPECT_GT(err, 35.0) << r.name << " frame " << i;
      } else {
        EXPECT_LT(err, 3.5) << r.name << " frame " << i;  // 7 sigma of the 3D error
        sum_sq += (r.positions_mm.row(i) - t.positions_mm.row(i)).squaredNorm();
        count += 3;
      }
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / count), 0.5, 0.02);  // sigma per axis
  // LASI and RASI: a rigid pair 240 mm apart (to the 0.1 µm rounding).
  for (int i = 0; i < 1200; ++i) {
    EXPECT_NEAR((truth.tracks[0].positions_mm.row(i) - truth.tracks[1].positions_mm.row(i)).norm(),
                240.0, 2e-4);
  }
  // RHAND stands still from 3 s to 5 s; TOOL stays on one line; FLOOR never moves.
  const Track& hand = *truth.FindTrack("RHAND");
  for (int i = 360; i <= 600; ++i)
    EXPECT_LT((hand.positions_mm.row(i) - hand.positions_mm.row(480)).norm(), 1e-3);
  EXPECT_GT((hand.positions_mm.row(0) - hand.positions_mm.row(360)).norm(), 100.0);
  const Track& tool = *truth.FindTrack("TOOL");
  const Eigen::RowVector3d dir = Eigen::RowVector3d(2, 1, 0.5).normalized();
  for (int i = 0; i < 1200; ++i) {
    const Eigen::RowVector3d d = tool.positions_mm.row(i) - Eigen::RowVector3d(-300, 500, 800);
    EXPECT_LT((d - d.dot(dir) * dir).norm(), 1e-3);
  }
  const Track& floor = *truth.FindTrack("FLOOR");
  EXPECT_EQ((floor.positions_mm.rowwise() - floor.positions_mm.row(0)).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace mocap
