// `mocap plot X.bvh --edits E.json` on a CMU capture: the skeleton picture after an edit
// shows the edited skeleton in black over the input's in grey (the poses differ where the
// edit changed them, so both inks are there), and an edit list that cannot be written as
// BVH still gets its pictures, with a note that the edited skeleton is not drawn.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "capture_data.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::ToolRun;

class BvhPlotTest : public testing::ScratchDirTest {};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Pixels within `tol` of a colour on every channel.
int CountInk(const cv::Mat& image, int b, int g, int r, int tol) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b c = image.at<cv::Vec3b>(y, x);
      n += std::abs(c[0] - b) <= tol && std::abs(c[1] - g) <= tol && std::abs(c[2] - r) <= tol;
    }
  }
  return n;
}

TEST_F(BvhPlotTest, TheSkeletonAfterATimeScaleIsDrawnOverTheInputsInGrey) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string edits =
      Write("scale.json", R"({"edits": [{"op": "time_scale", "factor": 1.6, "range_s": [2, 4]}]})");
  const ToolRun r = Mocap("plot " + testing::CapturePath("cmu_131_01.bvh") + " --out " + dir_ +
                          "/p --edits " + edits);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("not drawn"), std::string::npos) << r.output;
  EXPECT_NE(Slurp(dir_ + "/p/cmu_131_01.html").find("Skeleton after the edits (black)"),
            std::string::npos);
  const cv::Mat image = cv::imread(dir_ + "/p/cmu_131_01_skeleton.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  // The palette's grey (150) of the poses before, and black ones after: the scale moved
  // the body after its range's start, so the two differ in three panels of four.
  EXPECT_GT(CountInk(image, 150, 150, 150, 12), 500);
  EXPECT_GT(CountInk(image, 0, 0, 0, 30), 1500);
}

TEST_F(BvhPlotTest, AnEditListThatBvhCannotHoldStillGetsItsPicturesWithANote) {
  MOCAP_NEED_CAPTURE_DATA();
  // An arc-length scale of a joint the rotations place: not writable as BVH.
  const std::string edits = Write("scale.json", R"({"edits": [{"op": "arc_length_scale",
      "markers": ["LeftAnkle"], "factor": 0.8, "range_s": [2, 3]}]})");
  const ToolRun r = Mocap("plot " + testing::CapturePath("cmu_131_01.bvh") + " --out " + dir_ +
                          "/p --edits " + edits);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the skeleton after the edits is not drawn"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("LeftAnkle"), std::string::npos) << r.output;
  EXPECT_NE(Slurp(dir_ + "/p/cmu_131_01.html").find("Skeleton at nine times"), std::string::npos);
}

}  // namespace
}  // namespace mocap
