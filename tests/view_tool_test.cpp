// `mocap view` as a user runs it, headless (--script): a scripted drag saved as an edit
// list that `mocap edit` turns into the very take the viewer writes, pixel probes on the
// screenshot at the state's screen_px, the frame's size, and the refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "capture_data.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/take_file.h"
#include "tool_runner.h"

namespace mocap {
namespace {

using testing::Mocap;
using testing::ToolRun;
using Json = nlohmann::json;

class ViewToolTest : public ::testing::Test {
 public:  // for the checks that are functions of their own
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/view_tool_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ + "/" + name) << text;
  }
  Json ReadJson(const std::string& name) const {
    return Json::parse(ReadFileToString(dir_ + "/" + name).value());
  }
  // `mocap edit` of the sample with the saved list `edits` writes `viewed` byte for byte.
  void ExpectEditReproduces(const std::string& edits, const std::string& viewed) const {
    const std::string out = dir_ + "/edit_of_" + edits + ".csv";
    const ToolRun r = Mocap("edit " + sample_ + " --edits " + dir_ + "/" + edits + " -o " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(ReadFileToString(dir_ + "/" + viewed).value(), ReadFileToString(out).value())
        << edits << " against " << viewed;
  }
  // The screen position of a marker in a state file.
  static std::pair<double, double> ScreenPx(const Json& state, const std::string& name) {
    for (const Json& m : state["markers"]) {
      if (m["name"] == name)
        return {m["screen_px"][0].get<double>(), m["screen_px"][1].get<double>()};
    }
    ADD_FAILURE() << "no marker " << name;
    return {0, 0};
  }
  std::string dir_;
  const std::string sample_ = MOCAP_SOURCE_DIR "/data/sample_take.csv";
  const std::string view_ =
      "view " + sample_ + " --marker RHAND --time 1.5 --width 960 --height 720";
};

// "down X Y [mods]", moves in four steps to X+dx, Y+dy, "up".
std::string DragScript(double x, double y, double dx, double dy, const std::string& mods) {
  std::string script =
      "# a drag\ndown " + std::to_string(x) + " " + std::to_string(y) + mods + "\n";
  for (int i = 1; i <= 4; ++i) {
    script += "move " + std::to_string(x + dx * i / 4) + " " + std::to_string(y + dy * i / 4) +
              mods + "\n";
  }
  return script + "up " + std::to_string(x + dx) + " " + std::to_string(y + dy) + mods + "\n";
}

TEST_F(ViewToolTest, ScriptedDragsSaveAnEditListThatMocapEditReproducesBitForBit) {
  Write("empty.txt", "");
  ToolRun r = Mocap(view_ + " --script " + dir_ + "/empty.txt --state-json " + dir_ + "/s0.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // A temporal drag (no modifier), committed on release.
  auto [x, y] = ScreenPx(ReadJson("s0.json"), "RHAND");
  Write("drag.txt", DragScript(x, y, 12, -4, ""));
  r = Mocap(view_ + " --script " + dir_ + "/drag.txt --save-edits " + dir_ + "/saved.json -o " +
            dir_ + "/view.csv --state-json " + dir_ + "/s1.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json saved = ReadJson("saved.json");
  ASSERT_EQ(saved["edits"].size(), 1u) << saved.dump();
  EXPECT_EQ(saved["edits"][0]["op"], "temporal_translate");
  EXPECT_EQ(ReadJson("s1.json")["edits"], saved["edits"]);
  ExpectEditReproduces("saved.json", "view.csv");
  const std::string viewed = ReadFileToString(dir_ + "/view.csv").value();
  r = Mocap("edit " + sample_ + " --edits " + dir_ + "/saved.json --first 0 -o " + dir_ +
            "/fit.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(viewed, ReadFileToString(dir_ + "/fit.csv").value());  // the drag changed the take
  // On from that list: a spatial drag (ctrl) where the object now is.
  std::tie(x, y) = ScreenPx(ReadJson("s1.json"), "RHAND");
  Write("drag2.txt", DragScript(x, y, 0, -15, " ctrl"));
  r = Mocap(view_ + " --edits " + dir_ + "/saved.json --script " + dir_ +
            "/drag2.txt --save-edits " + dir_ + "/saved2.json -o " + dir_ + "/view2.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json saved2 = ReadJson("saved2.json");
  ASSERT_EQ(saved2["edits"].size(), 2u) << saved2.dump();
  EXPECT_EQ(saved2["edits"][0], saved["edits"][0]);
  EXPECT_EQ(saved2["edits"][1]["op"], "spatial_translate");
  ExpectEditReproduces("saved2.json", "view2.csv");
}

TEST_F(ViewToolTest, UndoInTheScriptLeavesTheSavedListEmpty) {
  Write("empty.txt", "");
  ToolRun r = Mocap(view_ + " --script " + dir_ + "/empty.txt --state-json " + dir_ + "/s0.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto [x, y] = ScreenPx(ReadJson("s0.json"), "RHAND");
  Write("drag.txt", DragScript(x, y, 12, -4, "") + "key z\n");
  r = Mocap(view_ + " --script " + dir_ + "/drag.txt --save-edits " + dir_ + "/saved.json -o " +
            dir_ + "/view.csv --state-json " + dir_ + "/s1.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(ReadJson("saved.json")["edits"].empty());
  const Json state = ReadJson("s1.json");
  EXPECT_EQ(state["edits_applied"], 0);
  EXPECT_EQ(state["edits_total"], 1);
  ExpectEditReproduces("saved.json", "view.csv");
}

TEST_F(ViewToolTest, TheScreenshotIsTheAskedSizeWithEachMarkerAtItsScreenPx) {
  Write("empty.txt", "");
  const ToolRun r = Mocap(
      "view " + sample_ + " --time 2 --view front --width 1000 --height 700 --script " + dir_ +
      "/empty.txt --screenshot " + dir_ + "/shot.png --state-json " + dir_ + "/s.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat shot = cv::imread(dir_ + "/shot.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty());
  EXPECT_EQ(shot.cols, 1000);
  EXPECT_EQ(shot.rows, 700);
  const Json state = ReadJson("s.json");
  EXPECT_EQ(state["camera"]["view"], "front");
  EXPECT_EQ(state["frame"], 240);
  // FLOOR stands apart from the others: its pixel has its colour (the fifth, yellow).
  const auto [x, y] = ScreenPx(state, "FLOOR");
  const cv::Vec3b pixel =
      shot.at<cv::Vec3b>(static_cast<int>(std::lround(y)), static_cast<int>(std::lround(x)));
  EXPECT_NEAR(pixel[0], 66, 2);
  EXPECT_NEAR(pixel[1], 228, 2);
  EXPECT_NEAR(pixel[2], 240, 2);
}

TEST_F(ViewToolTest, ABadScriptLineIsAnErrorNamingTheFileAndLine) {
  Write("bad.txt", "# fine\nkey z\nclick 1 2\n");
  const ToolRun r =
      Mocap(view_ + " --script " + dir_ + "/bad.txt --state-json " + dir_ + "/s.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(
                "bad.txt:3: 'click' is not an event (expected down, move, up, key, wheel or wait)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/s.json"));
}

// A take without frames is said to have none ("runs from 0 s to -0.01 s" before), and
// nothing is written.
TEST_F(ViewToolTest, ATakeWithoutFramesSaysSo) {
  Write("none.csv", "# frame_rate_hz: 100\nframe,time_s,A_x,A_y,A_z\n");
  Write("empty.txt", "");
  const ToolRun r = Mocap("view " + dir_ + "/none.csv --time 5 --script " + dir_ +
                          "/empty.txt --state-json " + dir_ + "/s.json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the take has no frames"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("runs from"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/s.json"));
}

TEST_F(ViewToolTest, AnOutputThatIsAnInputIsRefused) {
  Write("empty.txt", "");
  ToolRun r = Mocap(view_ + " --script " + dir_ + "/empty.txt -o " + sample_);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("-o"), std::string::npos) << r.output;
  r = Mocap(view_ + " --script " + dir_ + "/empty.txt --screenshot " + dir_ + "/empty.txt");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(ReadFileToString(dir_ + "/empty.txt").value(), "");
  r = Mocap("view " + sample_ + " --script " + dir_ + "/empty.txt --width 100");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("ViewerOptions::width_px"), std::string::npos) << r.output;
}

// A scripted drag saved as one edit of `op`, which `mocap edit` reproduces byte for byte;
// the same drag then undone (`z`) writes the take as it was before it, byte for byte.
void ExpectDragReplaysAndUndoes(const ViewToolTest& t, const std::string& name,
                                const std::string& script, const std::string& op) {
  SCOPED_TRACE(name);
  t.Write(name + ".txt", script);
  ToolRun r = Mocap(t.view_ + " --script " + t.dir_ + "/" + name + ".txt --save-edits " + t.dir_ +
                    "/" + name + ".json -o " + t.dir_ + "/" + name + ".csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json saved = t.ReadJson(name + ".json");
  ASSERT_EQ(saved["edits"].size(), 1u) << saved.dump() << r.output;
  EXPECT_EQ(saved["edits"][0]["op"], op);
  t.ExpectEditReproduces(name + ".json", name + ".csv");
  t.Write(name + "_undo.txt", script + "key z\n");
  r = Mocap(t.view_ + " --script " + t.dir_ + "/" + name + "_undo.txt --save-edits " + t.dir_ +
            "/" + name + "_undo.json -o " + t.dir_ + "/" + name + "_undo.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(t.ReadJson(name + "_undo.json")["edits"].empty());
  const std::string undone = ReadFileToString(t.dir_ + "/" + name + "_undo.csv").value();
  EXPECT_EQ(undone, ReadFileToString(t.dir_ + "/before.csv").value());
  EXPECT_NE(undone, ReadFileToString(t.dir_ + "/" + name + ".csv").value());
}

TEST_F(ViewToolTest, VelocityAndScaleDragsReplayThroughMocapEditAndUndoBitForBit) {
  // The range framed (r), so that the ticks stand apart; the state there.
  Write("frame.txt", "key r\n");
  ToolRun r = Mocap(view_ + " --script " + dir_ + "/frame.txt --state-json " + dir_ +
                    "/s0.json -o " + dir_ + "/before.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json s0 = ReadJson("s0.json");
  // The velocity drag: the next tick pulled on along the path, twice its distance from
  // the dot.
  const auto [mx, my] = ScreenPx(s0, "RHAND");
  Json tick;
  for (const Json& m : s0["markers"])
    if (m["name"] == "RHAND") tick = m["next_tick"]["screen_px"];
  ASSERT_TRUE(tick.is_array()) << s0["markers"].dump();
  const double tx = tick[0].get<double>(), ty = tick[1].get<double>();
  ASSERT_GT(std::hypot(tx - mx, ty - my), 2.0) << "the tick stands apart from the dot";
  ExpectDragReplaysAndUndoes(*this, "velocity",
                             "key r\n" + DragScript(tx, ty, 2 * (tx - mx), 2 * (ty - my), ""),
                             "velocity");
  // The shaded range's end on the S chart: sideways a time scale, down an arc-length scale.
  const Json& chart = s0["timeline"]["charts_px"][0];
  const double end_s = s0["range"]["end_s"].get<double>();
  const double x = chart["x_px"].get<double>() +
                   (end_s - chart["t0_s"].get<double>()) /
                       (chart["t1_s"].get<double>() - chart["t0_s"].get<double>()) *
                       chart["width_px"].get<double>();
  const double y = chart["y_px"].get<double>() + 0.5 * chart["height_px"].get<double>();
  ExpectDragReplaysAndUndoes(*this, "time_scale", "key r\n" + DragScript(x, y, 40, 0, ""),
                             "time_scale");
  ExpectDragReplaysAndUndoes(*this, "arc_length_scale", "key r\n" + DragScript(x, y, 0, 6, ""),
                             "arc_length_scale");
}

// Probes on the headless screenshot at the state's pixels: the playhead's columns, the
// range bars at P(t_start) and P(t_end), and the warnings' marks at their columns; `n`
// and `p` walk the warnings.
TEST_F(ViewToolTest, TheScreenshotHasThePlayheadBarsAndWarningMarksWhereTheStateSays) {
  Write("n.txt", "key n\nkey p\nkey p\n");
  const ToolRun r = Mocap(view_ + " --script " + dir_ + "/n.txt --screenshot " + dir_ +
                          "/shot.png --state-json " + dir_ + "/s.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat shot = cv::imread(dir_ + "/shot.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(shot.empty());
  const Json s = ReadJson("s.json");
  const Json& warnings = s["warnings"];
  ASSERT_EQ(warnings.size(), 9u) << warnings.dump();
  EXPECT_EQ(warnings[0]["frame"], 150);
  EXPECT_EQ(warnings[0]["marker"], "RHAND");
  EXPECT_EQ(warnings[0]["kind"], "spike");
  EXPECT_EQ(warnings[4]["kind"], "long_gap");
  EXPECT_EQ(warnings[4]["frames"], 90);
  EXPECT_EQ(s["frame"], warnings[0]["frame"]);  // from frame 180: 300, back to 172, 150
  EXPECT_EQ(s["frame"], 150);
  const auto pixel = [&](double x, double y) {
    return shot.at<cv::Vec3b>(static_cast<int>(std::lround(y)), static_cast<int>(std::lround(x)));
  };
  const auto near = [](const cv::Vec3b& p, const cv::Vec3b& want, int tolerance) {
    for (int ch = 0; ch < 3; ++ch) {
      if (std::abs(p[ch] - want[ch]) > tolerance) return false;
    }
    return true;
  };
  // The playhead: a reddish purple column across each chart.
  for (int c = 0; c < 2; ++c) {
    const Json& chart = s["timeline"]["charts_px"][c];
    const double x = s["timeline"]["playhead_columns_px"][c].get<double>();
    for (double f : {0.25, 0.5, 0.75}) {
      const double y = chart["y_px"].get<double>() + f * chart["height_px"].get<double>();
      EXPECT_TRUE(near(pixel(x, y), cv::Vec3b(167, 121, 204), 0)) << c << " at " << f;
    }
  }
  // The bars: green at the range's start, vermillion at its end.
  EXPECT_TRUE(near(pixel(s["range"]["start_px"][0].get<double>(), s["range"]["start_px"][1]),
                   cv::Vec3b(115, 158, 0), 40));
  EXPECT_TRUE(near(pixel(s["range"]["end_px"][0].get<double>(), s["range"]["end_px"][1]),
                   cv::Vec3b(0, 94, 213), 40));
  // The marks: vermillion spikes, orange fills, a black long gap, where none crowds another.
  const double row = s["timeline"]["warning_marks_row_px"].get<double>();
  int probed = 0;
  for (const Json& w : warnings) {
    for (int c = 0; c < 2; ++c) {
      const double x = w["columns_px"][c].get<double>();
      bool alone = true;
      for (const Json& v : warnings)
        alone = alone && (&v == &w || std::abs(v["columns_px"][c].get<double>() - x) > 9);
      if (!alone) continue;
      const cv::Vec3b want = w["kind"] == "spike"  ? cv::Vec3b(0, 94, 213)
                             : w["kind"] == "fill" ? cv::Vec3b(0, 159, 230)
                                                   : cv::Vec3b(0, 0, 0);
      EXPECT_TRUE(near(pixel(x, row), want, 0)) << w.dump();
      ++probed;
    }
  }
  EXPECT_GE(probed, 10);
}

// The real window: Xvfb, `mocap view` opened on it, a drag done with xdotool (pointer down,
// moves, up), `w` to save and `q` to quit; the window's pixels are the headless frame's,
// and the saved list gives `mocap edit` the take the window wrote. Skips where Xvfb,
// xdotool or ImageMagick's import is missing, unless MOCAP_REQUIRE_XVFB is set (CI
// installs them and sets it).
TEST_F(ViewToolTest, ARealWindowTakesADragFromXdotoolAndSavesTheList) {
  for (const char* tool : {"/usr/bin/Xvfb", "/usr/bin/xdotool", "/usr/bin/import"}) {
    if (!std::filesystem::exists(tool)) {
      if (std::getenv("MOCAP_REQUIRE_XVFB") != nullptr) FAIL() << tool << " is missing";
      GTEST_SKIP() << "no " << tool
                   << " (Debian packages xvfb, xdotool, imagemagick; CI installs them)";
    }
  }
  Write("empty.txt", "");
  ToolRun r = Mocap(view_ + " --script " + dir_ + "/empty.txt --state-json " + dir_ +
                    "/s0.json --screenshot " + dir_ + "/headless.png");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto [x, y] = ScreenPx(ReadJson("s0.json"), "RHAND");
  const std::string mocap = MOCAP_BIN_DIR "/mocap ";
  // One shell: a server of its own, the viewer on it, the window's pixels, the drag, save,
  // quit, and the viewer's exit code; the server stopped whatever happens.
  std::string drag = "xdotool mousemove --sync " + std::to_string(std::lround(x)) + " " +
                     std::to_string(std::lround(y)) + " mousedown 1";
  for (int i = 1; i <= 6; ++i) {
    drag += " mousemove --sync " + std::to_string(std::lround(x + 2 * i)) + " " +
            std::to_string(std::lround(y - i)) + " sleep 0.05";
  }
  drag += " mouseup 1";
  const std::string script =
      "set -u; cd " + dir_ +
      "; Xvfb -displayfd 3 -screen 0 1600x1200x24 3>display.txt 2>xvfb.log & xvfb=$!; "
      "trap 'kill $xvfb 2>/dev/null' EXIT; "
      "for i in $(seq 100); do [ -s display.txt ] && break; sleep 0.1; done; "
      "export DISPLAY=:$(cat display.txt); "
      // Under the sanitizers (scripts/sanitize.sh), Qt's own allocations kept until exit
      // are not this program's leaks.
      "ASAN_OPTIONS=detect_leaks=0 " +
      mocap + view_ +
      " --save-edits saved.json -o window.csv > viewer.log 2>&1 & viewer=$!; "
      "id=$(timeout 30 xdotool search --sync --name 'mocap view' | head -1); "
      "[ -n \"$id\" ] || { echo no window; exit 3; }; "
      "xdotool windowmove --sync $id 0 0; sleep 0.5; import -window $id window.png; " +
      drag +
      "; sleep 0.3; xdotool key --window $id w; sleep 0.3; xdotool key --window $id q; "
      "for i in $(seq 100); do kill -0 $viewer 2>/dev/null || break; sleep 0.1; done; "
      "wait $viewer; echo viewer exit $?";
  Write("window.sh", script + "\n");
  r = testing::Shell("bash " + dir_ + "/window.sh 2>&1");
  const Result<std::string> log = ReadFileToString(dir_ + "/viewer.log");
  ASSERT_NE(r.output.find("viewer exit 0"), std::string::npos)
      << r.output << (log.ok() ? *log : std::string());
  // The window shows the headless frame's pixels.
  const cv::Mat window = cv::imread(dir_ + "/window.png", cv::IMREAD_COLOR);
  const cv::Mat headless = cv::imread(dir_ + "/headless.png", cv::IMREAD_COLOR);
  ASSERT_EQ(window.cols, 960);
  ASSERT_EQ(window.rows, 720);
  cv::Mat diff;
  cv::absdiff(window, headless, diff);
  EXPECT_LT(cv::norm(diff, cv::NORM_INF), 3.0);
  // The drag is one edit, saved, and `mocap edit` writes the window's take from it.
  const Json saved = ReadJson("saved.json");
  ASSERT_EQ(saved["edits"].size(), 1u) << saved.dump();
  EXPECT_EQ(saved["edits"][0]["op"], "temporal_translate");
  ExpectEditReproduces("saved.json", "window.csv");
}

// `x` in a script removes the selection's sample at the current frame, as a remove_samples
// edit in the file's numbering; the saved list (two removals) reproduces the window's take
// through `mocap edit`, byte for byte.
TEST_F(ViewToolTest, RemovedSamplesAreSavedAndMocapEditReproducesThem) {
  Write("remove.txt", "key x\nkey >\nkey x\n");
  const ToolRun r = Mocap(view_ + " --script " + dir_ + "/remove.txt --save-edits " + dir_ +
                          "/saved.json -o " + dir_ + "/view.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json saved = ReadJson("saved.json");
  ASSERT_EQ(saved["edits"].size(), 2u) << saved.dump();
  EXPECT_EQ(saved["edits"][0]["op"], "remove_samples");
  EXPECT_EQ(saved["edits"][0]["markers"], Json({"RHAND"}));
  EXPECT_EQ(saved["edits"][0]["frames"], Json({180, 180}));  // 1.5 s at 120 Hz, CSV from 0
  EXPECT_EQ(saved["edits"][1]["frames"], Json({190, 190}));
  ExpectEditReproduces("saved.json", "view.csv");
}

// A BVH take: `-o OUT.bvh` from the viewer is written from the skeleton as `mocap edit`
// writes it (every channel retimed by a time scale; a joint moved by IK), byte for byte; an
// edit the rotations cannot hold fails the write, saying so, with the edit list still saved;
// a rotate is refused at load.
TEST_F(ViewToolTest, ABvhTakeIsWrittenAsMocapEditWritesIt) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string bvh = testing::CapturePath("cmu_131_01.bvh");
  Write("scale.json", R"({"edits": [{"op": "time_scale", "markers": "all", "factor": 1.5,
                                      "range_s": [2, 3]}]})");
  Write("empty.txt", "");
  ToolRun r = Mocap("view " + bvh + " --edits " + dir_ + "/scale.json --script " + dir_ +
                    "/empty.txt -o " + dir_ + "/view.bvh");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Mocap("edit " + bvh + " --edits " + dir_ + "/scale.json -o " + dir_ + "/edit.bvh");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadFileToString(dir_ + "/view.bvh").value(),
            ReadFileToString(dir_ + "/edit.bvh").value());
  // A move of one joint is solved by IK, as mocap edit solves it, byte for byte.
  Write("move.json", R"({"edits": [{"op": "spatial_translate", "markers": ["LeftAnkle"],
      "time_s": 2.5, "delta_mm": [0, 10, 10], "range_s": [2, 3]}]})");
  r = Mocap("view " + bvh + " --edits " + dir_ + "/move.json --script " + dir_ +
            "/empty.txt --save-edits " + dir_ + "/saved.json -o " + dir_ + "/view_move.bvh");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Mocap("edit " + bvh + " --edits " + dir_ + "/saved.json -o " + dir_ + "/edit_move.bvh");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadFileToString(dir_ + "/view_move.bvh").value(),
            ReadFileToString(dir_ + "/edit_move.bvh").value());
  // A path scale of a joint is refused by the write, with the edit list still saved.
  Write("scale_joint.json", R"({"edits": [{"op": "arc_length_scale", "markers": ["LeftAnkle"],
      "factor": 0.8, "range_s": [2, 3]}]})");
  r = Mocap("view " + bvh + " --edits " + dir_ + "/scale_joint.json --script " + dir_ +
            "/empty.txt --save-edits " + dir_ + "/saved2.json -o " + dir_ + "/scale_joint.bvh");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("would move a joint that the BVH's rotations place"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/scale_joint.bvh"));
  EXPECT_EQ(ReadJson("saved2.json")["edits"].size(), 1u);
  // A rotate turns a skeleton's joint, which the viewer's marker fits cannot show: refused
  // at load, naming the edit.
  Write("rotate.json", R"({"edits": [{"op": "rotate", "markers": ["LeftKnee"], "time_s": 2.5,
      "axis": [1, 0, 0], "angle_deg": 20, "range_s": [2, 3]}]})");
  r = Mocap("view " + bvh + " --edits " + dir_ + "/rotate.json --script " + dir_ + "/empty.txt");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rotate.json: edit 0 (rotate): rotate turns a joint of a BVH skeleton, "
                          "not a marker's motion"),
            std::string::npos)
      << r.output;
  // Frames as the file numbers them (a BVH's first frame is 1): 1 s at 120 Hz is frame 121.
  r = Mocap("view " + bvh + " --time 1 --script " + dir_ + "/empty.txt --state-json " + dir_ +
            "/s.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadJson("s.json")["frame"], 121);
}

// The bone from `a` to `b` in a take written by the tools: its shortest and longest length
// over the frames where both are there.
std::pair<double, double> BoneLengthRange(const std::string& path, const std::string& a,
                                          const std::string& b) {
  Result<TakeRead> read = ReadTake(path);
  EXPECT_TRUE(read.ok()) << read.status().ToString();
  if (!read.ok()) return {0, 0};
  const Track* ta = nullptr;
  const Track* tb = nullptr;
  for (const Track& t : read->take.tracks) {
    if (t.name == a) ta = &t;
    if (t.name == b) tb = &t;
  }
  EXPECT_TRUE(ta != nullptr && tb != nullptr) << path << ": " << a << ", " << b;
  if (ta == nullptr || tb == nullptr) return {0, 0};
  double lo = INFINITY, hi = -INFINITY;
  for (Eigen::Index i = 0; i < ta->positions_mm.rows(); ++i) {
    if (!ta->positions_mm.row(i).allFinite() || !tb->positions_mm.row(i).allFinite()) continue;
    const double d = (ta->positions_mm.row(i) - tb->positions_mm.row(i)).norm();
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return {lo, hi};
}

// A joint of a BVH take dragged in the viewer (ctrl: a spatial move, solved by IK) and
// written as CSV and as BVH: each output is what `mocap edit` writes for the saved list,
// byte for byte, and the skeleton's bones stay rigid (the viewer once wrote the markers'
// fits of the joints, the shin stretching to 390.3-391.2 mm against 390.744 mm).
TEST_F(ViewToolTest, AJointDraggedInABvhTakeIsWrittenAsMocapEditWritesItBonesRigid) {
  MOCAP_NEED_CAPTURE_DATA();
  const std::string bvh = testing::CapturePath("cmu_131_01.bvh");
  const std::string view =
      "view " + bvh + " --marker LeftAnkle --time 2.5 --width 960 --height 720";
  Write("empty.txt", "");
  ToolRun r = Mocap(view + " --script " + dir_ + "/empty.txt --state-json " + dir_ + "/s0.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto [x, y] = ScreenPx(ReadJson("s0.json"), "LeftAnkle");
  Write("drag.txt", DragScript(x, y, 0, -30, " ctrl"));
  for (const char* ext : {".csv", ".bvh"}) {
    SCOPED_TRACE(ext);
    const std::string saved = dir_ + "/saved" + ext + ".json";
    const std::string viewed = dir_ + "/view" + std::string(ext);
    const std::string edited = dir_ + "/edit" + std::string(ext);
    r = Mocap(view + " --script " + dir_ + "/drag.txt --save-edits " + saved + " -o " + viewed);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Json list = Json::parse(ReadFileToString(saved).value());
    ASSERT_EQ(list["edits"].size(), 1u) << list.dump();
    EXPECT_EQ(list["edits"][0]["op"], "spatial_translate");
    r = Mocap("edit " + bvh + " --edits " + saved + " -o " + edited);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(ReadFileToString(viewed).value(), ReadFileToString(edited).value());
    for (const std::string& path : {viewed, edited}) {
      const auto [lo, hi] = BoneLengthRange(path, "LeftKnee", "LeftAnkle");
      EXPECT_GT(lo, 10.0) << path;
      EXPECT_LT(hi - lo, 0.01) << path << ": the shin runs from " << lo << " to " << hi << " mm";
    }
  }
  EXPECT_NE(ReadFileToString(dir_ + "/view.csv").value(),
            ReadFileToString(dir_ + "/view.bvh").value());
}

// With DISPLAY naming a display that no X server serves, and no --script, the viewer stops
// before any work: exit 1, a message naming DISPLAY and --script, nothing written (Qt used
// to abort the process).
TEST_F(ViewToolTest, ADisplayThatCannotBeOpenedIsAnErrorAndNothingIsWritten) {
  for (int n = 99; n < 110; ++n) {
    const std::string display = ":" + std::to_string(n);
    if (std::filesystem::exists("/tmp/.X11-unix/X" + std::to_string(n))) continue;
    Write("edits.json", R"({"edits": []})");
    const ToolRun r = testing::Shell(
        "env -u QT_QPA_PLATFORM -u WAYLAND_DISPLAY DISPLAY=" + display +
        " " MOCAP_BIN_DIR "/mocap " + view_ + " --edits " + dir_ + "/edits.json --save-edits " +
        dir_ + "/saved.json -o " + dir_ + "/out.csv --screenshot " + dir_ + "/s.png --state-json " +
        dir_ + "/state.json 2>&1");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("mocap view: cannot open a window: the X display DISPLAY=" + display +
                            " cannot be opened"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("--script"), std::string::npos) << r.output;
    for (const char* out : {"saved.json", "out.csv", "s.png", "state.json"})
      EXPECT_FALSE(std::filesystem::exists(dir_ + "/" + out)) << out;
    return;
  }
  GTEST_SKIP() << "X servers on every display from :99 to :109";
}

// Script errors echo a word cut short, its bytes escaped; a byte order mark at the start is
// taken as the UTF-8 mark it is.
TEST_F(ViewToolTest, ScriptErrorsShowAShortEscapedWordAndABomIsAccepted) {
  const std::string big(5 << 20, 'x');
  Write("big.txt", "key " + big + "\n");
  ToolRun r = Mocap(view_ + " --script " + dir_ + "/big.txt --state-json " + dir_ + "/s.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_LT(r.output.size(), 1000u);
  EXPECT_NE(r.output.find("big.txt:1: 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx... (5242880 bytes)' is not "
                          "a key"),
            std::string::npos)
      << r.output.substr(0, 1000);
  Write("nul.txt", std::string("move 1") + '\0' + "\x01 2\n");
  r = Mocap(view_ + " --script " + dir_ + "/nul.txt --state-json " + dir_ + "/s.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output.find('\0'), std::string::npos);
  EXPECT_NE(r.output.find("nul.txt:1: X '1\\x00\\x01' is not a number"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/s.json"));
  Write("bom.txt", "\xEF\xBB\xBFkey right\n");
  r = Mocap(view_ + " --script " + dir_ + "/bom.txt --state-json " + dir_ + "/s.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadJson("s.json")["frame"].get<int64_t>(), 181);  // 1.5 s at 120 Hz, one on
}

// A take whose file labels two points "A": the second reads as "A#2" (docs/formats.md,
// "Repeated labels"), and a ctrl-drag on it moves it, not the first "A".
TEST_F(ViewToolTest, ADragOnTheSecondOfTwoPointsOfOneLabelMovesThatPoint) {
  std::string csv = "# frame_rate_hz: 100\nframe,time_s,A_x,A_y,A_z,B_x,B_y,B_z,A_x,A_y,A_z\n";
  for (int i = 0; i < 200; ++i) {
    const double t = i / 100.0, c = 100 * std::cos(t), s = 100 * std::sin(t);
    csv += std::to_string(i);
    for (double v : {t, c, s, 1000 + s, 300 + c, s, 1000.0, -300 + c, s, 1000 - s})
      csv += "," + std::to_string(v);
    csv += "\n";
  }
  Write("dup.csv", csv);
  Write("empty.txt", "");
  const std::string view = "view " + dir_ + "/dup.csv --time 1 --width 960 --height 720";
  ToolRun r = Mocap(view + " --script " + dir_ + "/empty.txt --state-json " + dir_ +
                    "/s0.json -o " + dir_ + "/base.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("duplicate_label: 'A'"), std::string::npos) << r.output;
  const Json markers = ReadJson("s0.json")["markers"];
  ASSERT_EQ(markers.size(), 3u);
  EXPECT_EQ(markers[2]["name"], "A#2");
  const double x = markers[2]["screen_px"][0].get<double>();
  const double y = markers[2]["screen_px"][1].get<double>();
  Write("drag.txt", DragScript(x, y, 0, -20, " ctrl"));
  r = Mocap(view + " --script " + dir_ + "/drag.txt --save-edits " + dir_ + "/saved.json -o " +
            dir_ + "/view.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json saved = ReadJson("saved.json");
  ASSERT_EQ(saved["edits"].size(), 1u) << saved.dump();
  EXPECT_EQ(saved["edits"][0]["markers"], Json::array({"A#2"}));
  // The first A's columns as they were, the second's moved; both still labelled A.
  const Take base = ReadTake(dir_ + "/base.csv").value().take;
  const Take viewed = ReadTake(dir_ + "/view.csv").value().take;
  ASSERT_EQ(viewed.tracks.size(), 3u);
  EXPECT_EQ(viewed.tracks[2].name, "A#2");
  EXPECT_TRUE(viewed.tracks[0].positions_mm == base.tracks[0].positions_mm);
  EXPECT_FALSE(viewed.tracks[2].positions_mm.isApprox(base.tracks[2].positions_mm, 1e-9));
  const std::string text = ReadFileToString(dir_ + "/view.csv").value();
  EXPECT_EQ(text.find("A#2"), std::string::npos);
}

}  // namespace
}  // namespace mocap
