// The viewer's library (tools/view/): the event script, the drags through the controller
// (the same handler the window's callbacks call), undo and redo, and pixel probes on the
// rendered frame. On the sample take, fitted once as `mocap edit` fits it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>

#include "capture_data.h"
#include "controller.h"
#include "edit_job.h"
#include "edit_json.h"
#include "events.h"
#include "fit_findings.h"
#include "mocap/document/remove_samples.h"
#include "mocap/edit/graph_edit.h"
#include "mocap/edit/manipulation.h"
#include "mocap/io/take_file.h"
#include "mocap/motion/resample.h"
#include "mocap/plot/palette.h"
#include "mocap/plot/skeleton_view.h"
#include "range_bars.h"
#include "renderer.h"
#include "window.h"

namespace mocap::view {
namespace {

constexpr double kGoalMm = 1e-6;

class ViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Result<TakeRead> read = ReadTake(MOCAP_SOURCE_DIR "/data/sample_take.csv", {});
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    std::vector<std::string> warnings;
    Result<std::vector<MarkerMotions>> fitted =
        tool::FitTakeForEdits(read->take, FitOptions{}, "sample", &warnings);
    ASSERT_TRUE(fitted.ok()) << fitted.status().ToString();
    take_ = new Take(read->take);
    fitted_ = new std::vector<MarkerMotions>(std::move(fitted).value());
    findings_ = new std::vector<MarkerFindings>(FindFitFindings(*take_, *fitted_, FitOptions{}));
  }
  static void TearDownTestSuite() {
    delete take_;
    delete fitted_;
    delete findings_;
  }

  // A state on the sample with `marker` selected at time t, the camera framing everything.
  ViewerState StateAt(const std::string& marker, double t) const {
    ViewerState s;
    s.document = Document::Open(*take_, *fitted_, {}, "none").value();
    s.SetFindings(*findings_);
    s.options.width_px = 960;
    s.options.height_px = 720;
    s.time_s = t;
    for (size_t k = 0; k < s.document.markers().size(); ++k)
      if (s.document.markers()[k].name == marker) s.selection.push_back(k);
    FrameSelection(&s);
    return s;
  }
  static size_t IndexOf(const ViewerState& s, const std::string& name) {
    for (size_t k = 0; k < s.document.markers().size(); ++k)
      if (s.document.markers()[k].name == name) return k;
    ADD_FAILURE() << "no marker " << name;
    return 0;
  }
  static InputEvent Mouse(EventKind kind, Eigen::Vector2d px, bool ctrl = false) {
    InputEvent e;
    e.kind = kind;
    e.px = px;
    e.modifiers.ctrl = ctrl;
    return e;
  }
  static InputEvent Key(int key) {
    InputEvent e;
    e.kind = EventKind::kKey;
    e.key = key;
    return e;
  }
  // Presses on the marker, moves in `steps` to `to`, releases.
  static void Drag(Controller* c, Eigen::Vector2d from, Eigen::Vector2d to, bool ctrl,
                   int steps = 8) {
    c->Handle(Mouse(EventKind::kDown, from, ctrl));
    for (int i = 1; i <= steps; ++i)
      c->Handle(Mouse(EventKind::kMove, from + (to - from) * i / steps, ctrl));
    c->Handle(Mouse(EventKind::kUp, to, ctrl));
  }
  // Every marker at every frame of the take (NaN in gaps), for exact comparisons.
  static std::vector<Eigen::MatrixX3d> Positions(const std::vector<MarkerMotions>& markers) {
    std::vector<Eigen::MatrixX3d> out;
    const FrameTimes frames{take_->StartTime(), take_->frame_rate_hz, take_->FrameCount()};
    for (const MarkerMotions& m : markers) {
      std::vector<const Motion*> pieces;
      for (const Motion& p : m.pieces) pieces.push_back(&p);
      out.push_back(ResamplePieces(pieces, frames));
    }
    return out;
  }
  static bool SameBits(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
    if (a.rows() != b.rows()) return false;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      const double x = a.data()[i], y = b.data()[i];
      if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
    }
    return true;
  }

  static Take* take_;
  static std::vector<MarkerMotions>* fitted_;
  static std::vector<MarkerFindings>* findings_;
};

Take* ViewTest::take_ = nullptr;
std::vector<MarkerMotions>* ViewTest::fitted_ = nullptr;
std::vector<MarkerFindings>* ViewTest::findings_ = nullptr;

// Whether some pixel within `radius` of `at` is within `tolerance` of `colour` in every
// channel (anti-aliased lines blend into their neighbours).
bool NearColour(const cv::Mat& img, const Eigen::Vector2d& at, const cv::Scalar& colour,
                double tolerance, int radius = 1) {
  const int x0 = static_cast<int>(std::lround(at.x())), y0 = static_cast<int>(std::lround(at.y()));
  for (int y = y0 - radius; y <= y0 + radius; ++y) {
    for (int x = x0 - radius; x <= x0 + radius; ++x) {
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      bool near = true;
      for (int ch = 0; ch < 3; ++ch) near = near && std::abs(p[ch] - colour[ch]) <= tolerance;
      if (near) return true;
    }
  }
  return false;
}
bool IsDark(const cv::Vec3b& p) { return p[0] < 90 && p[1] < 90 && p[2] < 90; }

TEST(EventScript, ReadsEveryKindOfLineAndComments) {
  Result<std::vector<InputEvent>> events = ParseEventScript(
      "# a drag\n\ndown 10 20 shift ctrl\nmove 11.5 21\nup 12 22  # release\nkey z\nkey esc\n"
      "wheel 5 6 -2 alt\nwait 100\n",
      "e.txt");
  ASSERT_TRUE(events.ok()) << events.status().ToString();
  ASSERT_EQ(events->size(), 7u);
  EXPECT_EQ((*events)[0].kind, EventKind::kDown);
  EXPECT_TRUE((*events)[0].modifiers.shift && (*events)[0].modifiers.ctrl);
  EXPECT_FALSE((*events)[0].modifiers.alt);
  EXPECT_EQ((*events)[1].px, Eigen::Vector2d(11.5, 21));
  EXPECT_EQ((*events)[3].key, 'z');
  EXPECT_EQ((*events)[4].key, kKeyEscape);
  EXPECT_EQ((*events)[5].wheel_notches, -2.0);
  EXPECT_TRUE((*events)[5].modifiers.alt);
  EXPECT_EQ((*events)[6].wait_ms, 100.0);
  EXPECT_TRUE(ParseEventScript("", "empty.txt").value().empty());
}

TEST(EventScript, ABadLineNamesTheFileTheLineAndWhatWasExpected) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"down 1 2\nmove 3\n", "e.txt:2: missing Y (expected a number)"},
      {"\n\njump 1 2\n",
       "e.txt:3: 'jump' is not an event (expected down, move, up, key, wheel or wait)"},
      {"down 1 2 meta\n", "e.txt:1: 'meta' is not a modifier (expected shift, ctrl or alt)"},
      {"key\n", "e.txt:1: expected 'key K'"},
      {"key f1\n", "e.txt:1: 'f1' is not a key"},
      {"move nan 2\n", "e.txt:1: X 'nan' is not a number"},
      {"wait -5\n", "e.txt:1: wait MS must not be negative"},
  };
  for (const auto& c : cases) {
    Result<std::vector<InputEvent>> r = ParseEventScript(c.text, "e.txt");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.status().message().find(c.message), std::string::npos) << r.status().message();
  }
}

// A word is echoed cut short with its length, its bytes past printable ASCII escaped; a
// UTF-8 byte order mark at the start of the script is skipped.
TEST(EventScript, EchoesAShortEscapedWordAndSkipsAByteOrderMark) {
  Result<std::vector<InputEvent>> r = ParseEventScript("wait " + std::string(100000, '7'), "e.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("MS '77777777777777777777777777777777... (100000 bytes)' "
                                      "is not a number"),
            std::string::npos)
      << r.status().message();
  EXPECT_LT(r.status().message().size(), 200u);
  r = ParseEventScript(std::string("down 1 2 sh") + '\0' + "ift\xff\n", "e.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("e.txt:1: 'sh\\x00ift\\xff' is not a modifier"),
            std::string::npos)
      << r.status().message();
  r = ParseEventScript("\xEF\xBB\xBFkey z\nwait 5\n", "e.txt");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].key, 'z');
  // Only at the start: elsewhere the mark is no part of the format.
  r = ParseEventScript("key z\n\xEF\xBB\xBFwait 5\n", "e.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("e.txt:2: '\\xef\\xbb\\xbfwait' is not an event"),
            std::string::npos)
      << r.status().message();
}

// A number too small for a double is that number rounded, not "not within +-1e6" (std::stod
// threw out_of_range on it); a word with something after the number is still refused.
TEST(EventScript, ANumberBelowTheSmallestDoubleIsANumber) {
  Result<std::vector<InputEvent>> r = ParseEventScript("move 1e-320 2\nwait 1e-400\n", "e.txt");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[0].px.x(), 1e-320);
  EXPECT_EQ((*r)[1].wait_ms, 0.0);
  r = ParseEventScript("move 12px 2\n", "e.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("'12px' is not a number"), std::string::npos)
      << r.status().message();
}

TEST(ViewerOptions, RefusesEachFieldOutOfRangeByName) {
  EXPECT_TRUE(ViewerOptions{}.Validate().ok());
  ViewerOptions o;
  o.width_px = 100;
  EXPECT_NE(o.Validate().message().find("ViewerOptions::width_px"), std::string::npos);
  o = ViewerOptions{};
  o.height_px = 20000;
  EXPECT_NE(o.Validate().message().find("ViewerOptions::height_px"), std::string::npos);
  o = ViewerOptions{};
  o.tick_frames = 0;
  EXPECT_NE(o.Validate().message().find("ViewerOptions::tick_frames"), std::string::npos);
  o = ViewerOptions{};
  o.pick_radius_px = NAN;
  EXPECT_NE(o.Validate().message().find("ViewerOptions::pick_radius_px"), std::string::npos);
  o = ViewerOptions{};
  o.range_half_width_s = 0;
  EXPECT_NE(o.Validate().message().find("ViewerOptions::range_half_width_s"), std::string::npos);
  o = ViewerOptions{};
  o.drag_threshold_px = -1;
  EXPECT_NE(o.Validate().message().find("ViewerOptions::drag_threshold_px"), std::string::npos);
}

TEST(EditListText, ReadsBackToTheSameEdits) {
  Edit a;
  a.op = EditOp::kTemporalTranslate;
  a.markers = {"RHAND", "TOOL"};
  a.time_s = 1.0 / 3.0;
  a.range = TimeRange{0.1, 0.7};
  a.delta_mm = 12.345678901234567;
  Edit b;
  b.op = EditOp::kSpatialTranslate;
  b.time_s = 2.5;
  b.range = TimeRange{2.0, 3.0};
  b.vector_mm = Eigen::Vector3d(0.1, -2.0 / 7.0, 30);
  b.keep = Keep::kVelocity;
  b.options.continuity = Continuity::kC2;
  Edit c;  // a rotate of a skeleton's joint
  c.op = EditOp::kRotate;
  c.markers = {"LeftKnee"};
  c.time_s = 2.0;
  c.range = TimeRange{1.5, 2.5};
  c.axis = Eigen::Vector3d(1.0 / 3.0, 0, -2);
  c.angle_deg = -17.25;
  Edit d = b;  // a move of one joint by IK from a named chain root
  d.markers = {"LeftAnkle"};
  d.chain_root = "LeftHip";
  const std::vector<Edit> back = tool::ParseEditList(tool::EditListText({a, b, c, d}), "t").value();
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[2].op, EditOp::kRotate);
  EXPECT_EQ(back[2].markers, c.markers);
  EXPECT_EQ(back[2].axis, c.axis);
  EXPECT_EQ(back[2].angle_deg, c.angle_deg);
  EXPECT_EQ(back[3].chain_root, "LeftHip");
  EXPECT_TRUE(back[1].chain_root.empty());
  EXPECT_EQ(back[0].markers, a.markers);
  EXPECT_EQ(back[0].time_s, a.time_s);
  EXPECT_EQ(back[0].range.start_s, a.range.start_s);
  EXPECT_EQ(back[0].delta_mm, a.delta_mm);
  EXPECT_TRUE(back[1].markers.empty());
  EXPECT_EQ(back[1].vector_mm, b.vector_mm);
  EXPECT_EQ(back[1].keep, Keep::kVelocity);
  EXPECT_EQ(back[1].options.continuity, Continuity::kC2);
}

TEST_F(ViewTest, TemporalDragPutsTheObjectAtThePointOfQClosestToTheMouseRay) {
  ViewerState s = StateAt("RHAND", 1.5);
  const size_t k = IndexOf(s, "RHAND");
  const Camera camera = s.SceneCamera();
  const Motion start = *PieceAt(s.document.markers()[k], 1.5);
  const std::vector<Eigen::MatrixX3d> before = Positions(s.document.markers());
  const Eigen::Vector2d at = camera.Project(s.PositionAt(k));
  // Along the path on screen: towards where the marker is 0.2 s later.
  const Eigen::Vector2d to = camera.Project(start.Position(1.7));
  Controller c(&s, nullptr);
  Drag(&c, at, to, false);
  ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
  const Edit e = s.document.AppliedEdits()[0];
  EXPECT_EQ(e.op, EditOp::kTemporalTranslate);
  EXPECT_EQ(e.markers, std::vector<std::string>{"RHAND"});
  EXPECT_GT(e.delta_mm, 10.0);
  const CurveParameter u = ClosestPathParameterToRay(start.path(), camera.RayThrough(to));
  EXPECT_LT((s.PositionAt(k) - start.path().Position(u)).norm(), kGoalMm);
  // Nothing outside the range changes; the other markers do not change at all.
  const std::vector<Eigen::MatrixX3d> after = Positions(s.document.markers());
  for (size_t m = 0; m < after.size(); ++m) {
    if (m != k) {
      EXPECT_TRUE(SameBits(after[m], before[m])) << m;
      continue;
    }
    for (Eigen::Index i = 0; i < after[m].rows(); ++i) {
      const double t = take_->Time(i);
      if (t > e.range.start_s && t < e.range.end_s) continue;
      if (before[m].row(i).hasNaN()) {
        EXPECT_TRUE(after[m].row(i).hasNaN()) << "frame " << i;  // a gap stays a gap
        continue;
      }
      EXPECT_LT((after[m].row(i) - before[m].row(i)).norm(), 1e-9) << "frame " << i;
    }
  }
}

TEST_F(ViewTest, SpatialDragMovesTheObjectByTheMouseDeltaOnTheFilmPlane) {
  ViewerState s = StateAt("RHAND", 1.5);
  const size_t k = IndexOf(s, "RHAND");
  const Camera camera = s.SceneCamera();
  const Eigen::Vector3d q = s.PositionAt(k);
  const Eigen::Vector2d at = camera.Project(q), to = at + Eigen::Vector2d(25, -15);
  Controller c(&s, nullptr);
  Drag(&c, at, to, /*ctrl=*/true);
  ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
  const Edit e = s.document.AppliedEdits()[0];
  EXPECT_EQ(e.op, EditOp::kSpatialTranslate);
  // The pixel delta at q's depth, along the screen's axes.
  const double mm_per_px = (q - camera.eye).dot(camera.Forward()) / camera.FocalPx();
  const Eigen::Vector3d expected = mm_per_px * (25.0 * camera.Right() - 15.0 * camera.Down());
  EXPECT_LT((e.vector_mm - expected).norm(), kGoalMm);
  EXPECT_LT((s.PositionAt(k) - (q + expected)).norm(), kGoalMm);
  EXPECT_LT(std::abs(e.vector_mm.dot(camera.Forward())), kGoalMm);  // in the film plane
}

TEST_F(ViewTest, VelocityDragMovesTheNextTickTowardsTheMouseAndKeepsThePositionNow) {
  ViewerState s = StateAt("RHAND", 1.5);
  const size_t k = IndexOf(s, "RHAND");
  s.camera.target = s.PositionAt(k);  // close up: a frame's motion is several pixels
  s.camera.distance_mm = 300.0;
  const Camera camera = s.SceneCamera();
  const Motion start = *PieceAt(s.document.markers()[k], 1.5);
  const double tick = s.NextTickTime(k);
  EXPECT_NEAR(tick, 184.0 / 120.0, 1e-12);  // every 4 frames from the take's start
  const Eigen::Vector2d from = camera.Project(start.Position(tick)),
                        to = camera.Project(start.Position(1.56));
  Controller c(&s, nullptr);
  Drag(&c, from, to, false);
  ASSERT_EQ(s.document.applied_count(), 1u)
      << s.last_refusal << " tool " << ToolName(s.tool) << " from " << from.transpose() << " to "
      << to.transpose() << " marker at " << camera.Project(s.PositionAt(k)).transpose();
  const Edit e = s.document.AppliedEdits()[0];
  EXPECT_EQ(e.op, EditOp::kVelocity);
  EXPECT_EQ(e.time_s, 1.5);
  const Eigen::Vector3d goal =
      start.path().Position(ClosestPathParameterToRay(start.path(), camera.RayThrough(to)));
  const double ds = start.path().arc_length().Length(
                        ClosestPathParameterToRay(start.path(), camera.RayThrough(to))) -
                    start.graph().Distance(tick);
  // The paper's first-order dv = ds / (t1 - t), made exact (the tick lands under the mouse).
  EXPECT_NEAR(e.delta_mm_per_s, VelocityDragDelta(ds, tick - 1.5),
              0.2 * std::abs(e.delta_mm_per_s));
  const Motion& edited = *PieceAt(s.document.markers()[k], 1.5);
  EXPECT_LT((edited.Position(1.5) - start.Position(1.5)).norm(), kGoalMm);  // kept at t
  const double before = (start.Position(tick) - goal).norm(),
               after = (edited.Position(tick) - goal).norm();
  EXPECT_GT(before, 1.0);
  EXPECT_LT(after, kGoalMm) << "the tick follows the mouse";
}

TEST_F(ViewTest, DraggingTheRedBarSetsTheRangesEndWhereTheObjectPassesUnderTheMouse) {
  ViewerState s = StateAt("RHAND", 1.5);
  const size_t k = IndexOf(s, "RHAND");
  const Camera camera = s.SceneCamera();
  const Motion start = *PieceAt(s.document.markers()[k], 1.5);
  ASSERT_EQ(ShownRange(s)->end_s, 2.0);
  Controller c(&s, nullptr);
  Drag(&c, camera.Project(start.Position(2.0)), camera.Project(start.Position(1.8)), false);
  EXPECT_EQ(s.document.applied_count(), 0u);  // a range is no edit
  ASSERT_TRUE(s.custom_range.has_value());
  EXPECT_NEAR(s.custom_range->end_s, 1.8, 1e-6);
  EXPECT_EQ(s.custom_range->start_s, 1.0);
  // The next drag takes that range.
  const Eigen::Vector2d at = camera.Project(s.PositionAt(k));
  Drag(&c, at, camera.Project(start.Position(1.6)), false);
  ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
  EXPECT_EQ(s.document.AppliedEdits()[0].range.end_s, s.custom_range->end_s);
  // The green bar cannot pass the current time.
  Drag(&c, camera.Project(start.Position(1.0)), camera.Project(start.Position(1.9)), false);
  EXPECT_LE(s.custom_range->start_s, 1.5 - 1.0 / 120.0);
}

TEST_F(ViewTest, UndoRestoresTheStateBitForBitAndRedoTheEdit) {
  ViewerState s = StateAt("TOOL", 3.0);
  const size_t k = IndexOf(s, "TOOL");
  const std::vector<Eigen::MatrixX3d> before = Positions(s.document.markers());
  const Camera camera = s.SceneCamera();
  const Eigen::Vector2d at = camera.Project(s.PositionAt(k));
  Controller c(&s, nullptr);
  Drag(&c, at, at + Eigen::Vector2d(0, -20), true);
  ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
  const std::vector<Eigen::MatrixX3d> edited = Positions(s.document.markers());
  EXPECT_FALSE(SameBits(edited[k], before[k]));
  c.Handle(Key('z'));
  EXPECT_EQ(s.document.applied_count(), 0u);
  const std::vector<Eigen::MatrixX3d> undone = Positions(s.document.markers());
  for (size_t m = 0; m < before.size(); ++m) EXPECT_TRUE(SameBits(undone[m], before[m])) << m;
  c.Handle(Key('y'));
  EXPECT_EQ(s.document.applied_count(), 1u);
  EXPECT_TRUE(SameBits(Positions(s.document.markers())[k], edited[k]));
}

// A drag the timing math refuses (here the object would run backwards over a short range)
// clamps at the allowed limit: the status line says so, the preview and the committed edit
// (kept with "clamp": true) put the object where the largest allowed delta puts it, and a
// hair more than that limit is refused.
TEST_F(ViewTest, ARefusedDragClampsAtTheAllowedLimitAndSaysSo) {
  ViewerState s = StateAt("RHAND", 1.5);
  s.options.range_half_width_s = 0.05;  // a short range: a long move would run backwards
  s.options.drag_threshold_px = 0.0;
  const size_t k = IndexOf(s, "RHAND");
  const Camera camera = s.SceneCamera();
  const Motion start = *PieceAt(s.document.markers()[k], 1.5);
  Controller c(&s, nullptr);
  const Eigen::Vector2d at = camera.Project(s.PositionAt(k));
  c.Handle(Mouse(EventKind::kDown, at));
  c.Handle(Mouse(EventKind::kMove, camera.Project(start.Position(1.51))));
  ASSERT_TRUE(s.last_refusal.empty()) << s.last_refusal;
  ASSERT_TRUE(s.preview.has_value());
  const Eigen::Vector3d small = s.PositionAt(k);
  c.Handle(Mouse(EventKind::kMove, camera.Project(start.Position(2.9))));
  EXPECT_NE(s.last_refusal.find("clamped at the allowed limit"), std::string::npos)
      << s.last_refusal;
  const Eigen::Vector3d shown = s.PositionAt(k);
  EXPECT_GT((shown - start.Position(1.5)).norm(), (small - start.Position(1.5)).norm());
  c.Handle(Mouse(EventKind::kUp, camera.Project(start.Position(2.9))));
  ASSERT_EQ(s.document.applied_count(), 1u);
  EXPECT_EQ(s.PositionAt(k), shown);  // what was shown is what was committed
  const Edit e = s.document.AppliedEdits().back();
  EXPECT_TRUE(e.options.clamp);
  // The limit, from the refusal of the unclamped edit: the committed motion is the edit at
  // exactly that delta, and a hair past it is refused.
  Edit unclamped = e;
  unclamped.options.clamp = false;
  const Result<Motion> refused =
      TemporalTranslate(start, e.time_s, e.delta_mm, e.range, unclamped.options);
  ASSERT_FALSE(refused.ok());
  const std::string& m = refused.status().message();
  const size_t comma = m.rfind(", "), close = m.rfind(']');
  ASSERT_NE(comma, std::string::npos) << m;
  const double limit = std::stod(m.substr(comma + 2, close - comma - 2));
  ASSERT_EQ(e.delta_mm > 0, limit > 0) << m;
  const Result<Motion> at_limit =
      TemporalTranslate(start, e.time_s, limit, e.range, unclamped.options);
  ASSERT_TRUE(at_limit.ok()) << at_limit.status().message();
  EXPECT_LT((at_limit->Position(1.5) - shown).norm(), 1e-3);  // the message has 10 digits
  EXPECT_FALSE(
      TemporalTranslate(start, e.time_s, limit * (1 + 1e-6), e.range, unclamped.options).ok());
}

TEST_F(ViewTest, ClicksSelectKeysSelectAllAndChangeTheView) {
  ViewerState s = StateAt("RHAND", 1.5);
  const Camera camera = s.SceneCamera();
  const size_t tool = IndexOf(s, "TOOL");
  Controller c(&s, nullptr);
  const Eigen::Vector2d at = camera.Project(s.PositionAt(tool)) + Eigen::Vector2d(3, -2);
  c.Handle(Mouse(EventKind::kDown, at));
  c.Handle(Mouse(EventKind::kUp, at));
  EXPECT_EQ(s.selection, std::vector<size_t>{tool});
  c.Handle(Key('A'));
  EXPECT_EQ(s.selection.size(), s.document.markers().size());
  c.Handle(Key('1'));
  EXPECT_EQ(s.view_kind, plot::ViewKind::kFront);
  EXPECT_LT((s.SceneCamera().Forward() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  c.Handle(Key('3'));
  EXPECT_LT((s.SceneCamera().Forward() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  const int64_t frame = s.Frame();
  c.Handle(Key('.'));
  EXPECT_EQ(s.Frame(), frame + 1);
  EXPECT_FALSE(c.Handle(Key('j')));  // a key with no binding does nothing
  EXPECT_TRUE(c.Handle(Key('q')));
}

TEST_F(ViewTest, SpacePlaysAtRealSpeedAsTimePassesAndStopsAtTheEnd) {
  ViewerState s = StateAt("RHAND", 1.5);
  Controller c(&s, nullptr);
  InputEvent wait;
  wait.kind = EventKind::kWait;
  wait.wait_ms = 250.0;
  c.Handle(wait);
  EXPECT_EQ(s.Frame(), 180);  // not playing: time stands
  c.Handle(Key(' '));
  c.Handle(wait);
  EXPECT_EQ(s.Frame(), 210);  // a quarter second at 120 Hz
  c.Handle(wait);
  EXPECT_EQ(s.Frame(), 240);
  c.Handle(Key(' '));
  c.Handle(wait);
  EXPECT_EQ(s.Frame(), 240);  // paused
  c.Handle(Key(' '));
  wait.wait_ms = 60000.0;
  c.Handle(wait);
  EXPECT_EQ(s.Frame(), s.LastFrame());
  EXPECT_FALSE(s.playing);
}

TEST_F(ViewTest, PressingAndDraggingOnTheTimelineMovesThePlayhead) {
  ViewerState s = StateAt("RHAND", 1.5);
  RenderedFrame f = RenderFrame(s).value();
  Controller c(&s, nullptr);
  const plot::Chart& chart = f.speed;
  const double y = chart.area.y + 0.5 * chart.area.height;
  c.Handle(Mouse(EventKind::kDown, {chart.ToPixel(4.0, 0).x, y}));
  EXPECT_EQ(s.tool, Tool::kScrub);
  EXPECT_NEAR(s.time_s, 4.0, 1.0 / 120.0 + 1e-9);
  c.Handle(Mouse(EventKind::kMove, {chart.ToPixel(6.25, 0).x, y}));
  c.Handle(Mouse(EventKind::kUp, {chart.ToPixel(6.25, 0).x, y}));
  EXPECT_NEAR(s.time_s, 6.25, 1.0 / 120.0 + 1e-9);
  EXPECT_EQ(s.time_s, s.TimeOfFrame(s.Frame()));  // on a frame
  EXPECT_EQ(s.document.applied_count(), 0u);
  f = RenderFrame(s).value();
  EXPECT_EQ(f.image.at<cv::Vec3b>(static_cast<int>(y),
                                  static_cast<int>(std::lround(chart.ToPixel(s.time_s, 0).x))),
            cv::Vec3b(kPlayheadColour[0], kPlayheadColour[1], kPlayheadColour[2]));
}

TEST_F(ViewTest, DraggingTheRangesEndOnTheTimelineScalesItsDurationOrItsDistance) {
  for (bool distance : {false, true}) {
    SCOPED_TRACE(distance ? "arc-length scale" : "time scale");
    ViewerState s = StateAt("RHAND", 1.5);
    const size_t k = IndexOf(s, "RHAND");
    const Motion start = *PieceAt(s.document.markers()[k], 1.5);
    const TimeRange r = *ShownRange(s);
    const RenderedFrame f = RenderFrame(s).value();
    const plot::Chart& c = f.distance;
    const Eigen::Vector2d from(c.ToPixel(r.end_s, 0).x, c.area.y + 0.5 * c.area.height);
    // Shorter (a longer distance would run past the end of its path) or longer.
    const Eigen::Vector2d to = from + (distance ? Eigen::Vector2d(0, 6) : Eigen::Vector2d(40, 0));
    Controller ctl(&s, nullptr);
    Drag(&ctl, from, to, false);
    ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
    const Edit e = s.document.AppliedEdits()[0];
    EXPECT_EQ(e.op, distance ? EditOp::kArcLengthScale : EditOp::kTimeScale);
    EXPECT_EQ(e.range.end_s, r.end_s);
    const Motion& edited = *PieceAt(s.document.markers()[k], 1.5);
    const double s0 = start.graph().Distance(r.start_s), s1 = start.graph().Distance(r.end_s);
    if (distance) {
      const double ds = -(to.y() - from.y()) / c.area.height * (c.y1 - c.y0);
      EXPECT_NEAR(e.factor, (s1 - s0 + ds) / (s1 - s0), 1e-12);
      EXPECT_LT(e.factor, 1.0);
      EXPECT_NEAR(edited.graph().Distance(r.end_s) - edited.graph().Distance(r.start_s),
                  e.factor * (s1 - s0), 1e-6);
    } else {
      const double dt = (to.x() - from.x()) / c.area.width * (c.x1 - c.x0);
      EXPECT_NEAR(e.factor, (r.Width() + dt) / r.Width(), 1e-12);
      EXPECT_GT(e.factor, 1.0);
      EXPECT_NEAR(edited.EndTime() - start.EndTime(), (e.factor - 1.0) * r.Width(), 1e-9);
    }
    EXPECT_LT((edited.Position(r.start_s) - start.Position(r.start_s)).norm(), 1e-9);
  }
}

TEST_F(ViewTest, QuittingWithUnsavedEditsAsksForASecondKey) {
  ViewerState s = StateAt("RHAND", 1.5);
  const Camera camera = s.SceneCamera();
  const size_t k = IndexOf(s, "RHAND");
  const Eigen::Vector2d at = camera.Project(s.PositionAt(k));
  Controller c(&s, nullptr);
  EXPECT_FALSE(c.Handle(Key('.')));
  Drag(&c, at, at + Eigen::Vector2d(0, -20), true);
  ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
  EXPECT_FALSE(c.Handle(Key('q')));
  EXPECT_NE(s.message.find("unsaved edits"), std::string::npos);
  EXPECT_FALSE(c.Handle(Key('.')));  // another key: asked again
  EXPECT_FALSE(c.Handle(Key(kKeyEscape)));
  EXPECT_TRUE(c.Handle(Key(kKeyEscape)));
  // Closing the window asks the same way: the first close is refused (the window opens
  // again, asking), the second quits.
  ViewerState closing = StateAt("RHAND", 1.5);
  Controller w(&closing, nullptr);
  EXPECT_TRUE(w.WindowClosed());  // nothing to lose
  ViewerState edited = StateAt("RHAND", 1.5);
  Controller v(&edited, nullptr);
  Drag(&v, at, at + Eigen::Vector2d(0, -20), true);
  ASSERT_EQ(edited.document.applied_count(), 1u);
  EXPECT_FALSE(v.WindowClosed());
  EXPECT_FALSE(v.quit());
  EXPECT_NE(edited.message.find("closed with unsaved edits"), std::string::npos);
  EXPECT_TRUE(v.WindowClosed());
  EXPECT_TRUE(v.quit());
  // With a save, nothing is left unsaved: one q quits.
  ViewerState t = StateAt("RHAND", 1.5);
  int saves = 0;
  Controller saving(&t, [&](const ViewerState&) {
    ++saves;
    return Status::Ok();
  });
  Drag(&saving, at, at + Eigen::Vector2d(0, -20), true);
  EXPECT_EQ(saves, 1);
  EXPECT_TRUE(saving.Handle(Key('q')));
}

TEST_F(ViewTest, TheFrameHasTheAskedSizeTheMarkersColoursAndThePlayhead) {
  ViewerState s = StateAt("RHAND", 1.5);
  s.options.width_px = 1000;
  s.options.height_px = 640;
  const RenderedFrame f = RenderFrame(s).value();
  EXPECT_EQ(f.image.cols, 1000);
  EXPECT_EQ(f.image.rows, 640);
  int probed = 0;
  for (size_t k = 0; k < s.document.markers().size(); ++k) {
    const Eigen::Vector3d p = s.PositionAt(k);
    if (!p.allFinite()) continue;
    const Eigen::Vector2d at = f.camera.Project(p);
    if (!(at.x() >= 0 && at.x() < f.image.cols && at.y() >= 0 && at.y() < s.SceneHeightPx()))
      continue;
    bool alone = true;  // no other marker (or its label) near enough to cover it
    for (size_t j = 0; j < s.document.markers().size(); ++j) {
      if (j != k && s.PositionAt(j).allFinite() &&
          (f.camera.Project(s.PositionAt(j)) - at).norm() < 80.0)
        alone = false;
    }
    if (!alone) continue;
    const cv::Vec3b pixel = f.image.at<cv::Vec3b>(static_cast<int>(std::lround(at.y())),
                                                  static_cast<int>(std::lround(at.x())));
    const cv::Scalar want = MarkerColour(k);
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(pixel[ch], want[ch], 2) << s.document.markers()[k].name;
    ++probed;
  }
  EXPECT_GE(probed, 2);
  for (const plot::Chart* c : {&f.distance, &f.speed}) {
    const int x = static_cast<int>(std::lround(c->ToPixel(s.time_s, 0).x));
    const int y = c->area.y + c->area.height / 3;
    const cv::Vec3b pixel = f.image.at<cv::Vec3b>(y, x);
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(pixel[ch], kPlayheadColour[ch]);
    // The playhead is one column: its neighbours are something else.
    EXPECT_NE(f.image.at<cv::Vec3b>(y, x + 2), pixel);
  }
}

// RHAND misses frames 480 to 569 (4 s to 4.74 s) of the sample take: black there in its
// band of the gap strip, the valid colour elsewhere.
TEST_F(ViewTest, TheGapStripShowsEachMarkersGapsAtTheirTimes) {
  ViewerState s = StateAt("RHAND", 1.5);
  const RenderedFrame f = RenderFrame(s).value();
  const int row = GapStripRowPx(s, IndexOf(s, "RHAND"));
  for (const plot::Chart* c : {&f.distance, &f.speed}) {
    const auto at = [&](double t) {
      return f.image.at<cv::Vec3b>(row, static_cast<int>(std::lround(c->ToPixel(t, 0).x)));
    };
    EXPECT_EQ(at(4.3), cv::Vec3b(0, 0, 0));
    EXPECT_EQ(at(2.0), cv::Vec3b(240, 215, 170));
    EXPECT_EQ(at(7.0), cv::Vec3b(240, 215, 170));
  }
  // LASI misses 300 to 311 (2.5 s to 2.6 s), a pixel column or two, which the fit bridges:
  // the fill colour (orange).
  const int lasi = GapStripRowPx(s, IndexOf(s, "LASI"));
  EXPECT_EQ(
      f.image.at<cv::Vec3b>(lasi, static_cast<int>(std::lround(f.distance.ToPixel(2.55, 0).x))),
      cv::Vec3b(0, 159, 230));
  EXPECT_EQ(
      f.image.at<cv::Vec3b>(lasi, static_cast<int>(std::lround(f.distance.ToPixel(4.3, 0).x))),
      cv::Vec3b(240, 215, 170));
}

// Removing samples: an alt-drag across the gap strip chooses frames and the markers whose
// bands it crosses, `x` removes them as one remove_samples edit (the file's frame numbers),
// which is what RemoveSamples does on the document's motions; the chosen frames are shaded;
// undo restores every marker bit for bit; without chosen frames, `x` removes the selection's
// sample at the current frame.
TEST_F(ViewTest, AnAltDragOnTheTimelineChoosesSamplesAndXRemovesThem) {
  ViewerState s = StateAt("LASI", 1.5);
  RenderedFrame f = RenderFrame(s).value();
  Controller c(&s, nullptr);
  const size_t rhand = IndexOf(s, "RHAND");
  const double y = GapStripRowPx(s, rhand);
  InputEvent down = Mouse(EventKind::kDown, {f.distance.ToPixel(3.0, 0).x, y});
  down.modifiers.alt = true;
  c.Handle(down);
  EXPECT_EQ(s.tool, Tool::kSampleSpan);
  c.Handle(Mouse(EventKind::kMove, {f.distance.ToPixel(3.2, 0).x, y}));
  c.Handle(Mouse(EventKind::kUp, {f.distance.ToPixel(3.2, 0).x, y}));
  ASSERT_TRUE(s.sample_span.has_value());
  EXPECT_NEAR(s.sample_span->first, 360, 1);  // 3.0 s at 120 Hz, to a pixel column
  EXPECT_NEAR(s.sample_span->last, 384, 1);
  EXPECT_EQ(s.selection, std::vector<size_t>{rhand});  // the band the drag crossed
  EXPECT_EQ(s.time_s, 1.5);                            // the playhead stays
  // The chosen frames are tinted on the charts.
  f = RenderFrame(s).value();
  const int mid_x = static_cast<int>(std::lround(f.speed.ToPixel(3.1, 0).x));
  const cv::Vec3b tinted = f.image.at<cv::Vec3b>(f.speed.area.y + 2, mid_x);
  const cv::Vec3b plain = f.image.at<cv::Vec3b>(
      f.speed.area.y + 2, static_cast<int>(std::lround(f.speed.ToPixel(4.5, 0).x)));
  EXPECT_NE(tinted, plain);
  const std::vector<Eigen::MatrixX3d> before = Positions(s.document.markers());
  const mocap::FrameRange span = *s.sample_span;
  c.Handle(Key('x'));
  ASSERT_EQ(s.document.applied_count(), 1u) << s.last_refusal;
  EXPECT_FALSE(s.sample_span.has_value());
  const Edit e = s.document.AppliedEdits().back();
  EXPECT_EQ(e.op, EditOp::kRemoveSamples);
  EXPECT_EQ(e.markers, std::vector<std::string>{"RHAND"});
  EXPECT_EQ(e.frame_first, span.first + take_->frame_number_base);
  EXPECT_EQ(e.frame_last, span.last + take_->frame_number_base);
  // The document holds what RemoveSamples makes of the fit.
  std::vector<MarkerMotions> expected = *fitted_;
  std::vector<std::string> warnings;
  ASSERT_TRUE(RemoveSamples(e, *take_, &expected, &warnings).ok());
  const std::vector<Eigen::MatrixX3d> after = Positions(s.document.markers()),
                                      want = Positions(expected);
  for (size_t k = 0; k < after.size(); ++k) {
    EXPECT_TRUE(SameBits(after[k], want[k])) << k;
    if (k != rhand) EXPECT_TRUE(SameBits(after[k], before[k])) << k;
  }
  c.Handle(Key('z'));
  const std::vector<Eigen::MatrixX3d> undone = Positions(s.document.markers());
  for (size_t k = 0; k < undone.size(); ++k) EXPECT_TRUE(SameBits(undone[k], before[k])) << k;
  // Redo, then `x` (Delete) at the current frame alone, on the selection.
  c.Handle(Key('y'));
  c.Handle(Key(kKeyDelete));
  ASSERT_EQ(s.document.applied_count(), 2u) << s.last_refusal;
  EXPECT_EQ(s.document.AppliedEdits().back().frame_first, s.Frame() + take_->frame_number_base);
  EXPECT_EQ(s.document.AppliedEdits().back().frame_last, s.Frame() + take_->frame_number_base);
  // An alt-drag that leaves the chart clamps at its end (here past the right edge, across
  // the V chart and off the frame): the chosen frames run to the last one.
  {
    InputEvent d = Mouse(EventKind::kDown, {f.distance.ToPixel(9.0, 0).x, y});
    d.modifiers.alt = true;
    c.Handle(d);
    c.Handle(Mouse(EventKind::kMove, {f.speed.ToPixel(1.0, 0).x, y}));
    c.Handle(Mouse(EventKind::kMove, {5000.0, -300.0}));
    c.Handle(Mouse(EventKind::kUp, {5000.0, -300.0}));
    ASSERT_TRUE(s.sample_span.has_value());
    EXPECT_NEAR(s.sample_span->first, 1080, 1);
    EXPECT_EQ(s.sample_span->last, s.LastFrame());
    s.sample_span.reset();
  }
  // In a gap of the selection (RHAND misses 480..569 and the fit does not bridge it), `x`
  // refuses: no edit that removes nothing.
  s.selection = {rhand};
  s.time_s = s.TimeOfFrame(500);
  const size_t before_gap = s.document.applied_count();
  c.Handle(Key('x'));
  EXPECT_EQ(s.document.applied_count(), before_gap);
  EXPECT_NE(s.last_refusal.find("no samples in frames 500-500"), std::string::npos)
      << s.last_refusal;
  // With nothing selected, `x` refuses and says why.
  s.selection.clear();
  c.Handle(Key('x'));
  EXPECT_EQ(s.document.applied_count(), 2u);
  EXPECT_NE(s.last_refusal.find("select a marker"), std::string::npos) << s.last_refusal;
}

TEST_F(ViewTest, TheRangeBarsSitAtTheRangesEndsOnThePath) {
  ViewerState s = StateAt("LASI", 2.0);  // walking on: the path does not come back
  const size_t k = IndexOf(s, "LASI");
  const RenderedFrame f = RenderFrame(s).value();
  const std::optional<TimeRange> r = ShownRange(s);
  ASSERT_TRUE(r.has_value());
  const Motion& piece = *PieceAt(s.document.markers()[k], 2.0);
  for (size_t j = 0; j < 5; ++j) {  // no marker is drawn in a bar's colour
    EXPECT_NE(MarkerColour(j), plot::kBluishGreen);
    EXPECT_NE(MarkerColour(j), plot::kVermillion);
  }
  const cv::Scalar colours[2] = {plot::kBluishGreen, plot::kVermillion};
  const double ends[2] = {r->start_s, r->end_s};
  for (int e = 0; e < 2; ++e) {
    const Eigen::Vector2d at = f.camera.Project(piece.Position(ends[e]));
    const cv::Vec3b pixel = f.image.at<cv::Vec3b>(static_cast<int>(std::lround(at.y())),
                                                  static_cast<int>(std::lround(at.x())));
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(pixel[ch], colours[e][ch], 40) << e;
  }
}

TEST_F(ViewTest, FramingTheRangeBringsItsEndsIntoTheSceneCloserThanFitAll) {
  ViewerState s = StateAt("RHAND", 1.5);
  Controller c(&s, nullptr);
  c.Handle(Key('a'));
  const double all = s.camera.distance_mm;
  c.Handle(Key('r'));
  EXPECT_LT(s.camera.distance_mm, 0.5 * all);
  const Camera camera = s.SceneCamera();
  const Motion& piece = *PieceAt(s.document.markers()[IndexOf(s, "RHAND")], 1.5);
  for (double t : {ShownRange(s)->start_s, ShownRange(s)->end_s}) {
    const Eigen::Vector2d p = camera.Project(piece.Position(t));
    EXPECT_TRUE(p.x() > 0 && p.x() < camera.width_px && p.y() > 0 && p.y() < camera.height_px)
        << t << ": " << p.transpose();
  }
}

// The sample's defects (data/sample_take_defects.csv) as the fit finds them: gaps up to
// 0.5 s bridged (TOOL 172-189, LASI 300-311, RASI 620-655, FLOOR 900-905), RHAND's 480-569
// ending its first piece, its 0-5 at the take's start neither, and the four spikes.
TEST_F(ViewTest, TheFindingsAreTheSamplesGapsFillsAndSpikes) {
  const ViewerState s = StateAt("RHAND", 1.5);
  const auto ranges = [](const std::vector<mocap::FrameRange>& r) {
    std::vector<std::pair<int64_t, int64_t>> out;
    for (const mocap::FrameRange& g : r) out.emplace_back(g.first, g.last);
    return out;
  };
  using Ranges = std::vector<std::pair<int64_t, int64_t>>;
  const MarkerFindings& rhand = s.findings[IndexOf(s, "RHAND")];
  EXPECT_EQ(ranges(rhand.filled), Ranges{});
  EXPECT_EQ(ranges(rhand.long_gaps), (Ranges{{480, 569}}));
  EXPECT_EQ(rhand.spikes, std::vector<int64_t>{150});
  EXPECT_EQ(ranges(s.findings[IndexOf(s, "TOOL")].filled), (Ranges{{172, 189}}));
  EXPECT_EQ(s.findings[IndexOf(s, "TOOL")].spikes, std::vector<int64_t>{1000});
  EXPECT_EQ(ranges(s.findings[IndexOf(s, "RASI")].filled), (Ranges{{620, 655}}));
  EXPECT_EQ(ranges(s.findings[IndexOf(s, "FLOOR")].filled), (Ranges{{900, 905}}));
  EXPECT_TRUE(s.findings[IndexOf(s, "FLOOR")].long_gaps.empty());
  // The warnings: in frame order, one per spike, fill and long gap.
  ASSERT_EQ(s.warnings.size(), 9u);
  EXPECT_EQ(s.warnings[0].frame, 150);
  EXPECT_EQ(s.warnings[0].kind, WarningKind::kSpike);
  EXPECT_EQ(s.warnings[4].frame, 479);  // the last frame of the piece the gap ends
  EXPECT_EQ(s.warnings[4].kind, WarningKind::kLongGap);
  EXPECT_EQ(s.warnings[4].rows, 90);
  EXPECT_EQ(WarningText(s.warnings[0], "RHAND", 0), "spike removed: RHAND frame 150");
}

// The findings are FitTrack's own: its outliers, and the gaps inside and after its pieces'
// rows, for every marker of the sample and of a real capture with many markers.
TEST(ViewFitFindings, AreWhatFitTrackReportsForEveryMarker) {
  std::vector<std::string> files = {MOCAP_SOURCE_DIR "/data/sample_take.csv"};
  if (std::filesystem::is_directory(mocap::testing::CaptureDir()))
    files.push_back(mocap::testing::CapturePath("ezc3d_Vicon.c3d"));
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    Result<TakeRead> read = ReadTake(file, {});
    ASSERT_TRUE(read.ok()) << read.status().ToString();
    const Take& take = read->take;
    std::vector<std::string> warnings;
    const std::vector<MarkerMotions> fitted =
        tool::FitTakeForEdits(take, FitOptions{}, "f", &warnings).value();
    const std::vector<MarkerFindings> found = FindFitFindings(take, fitted, FitOptions{});
    ASSERT_EQ(found.size(), fitted.size());
    size_t k = 0;
    int spikes = 0, fills = 0;
    for (const Track& track : take.tracks) {
      if (!track.IsMarker()) continue;
      const TrackFit fit =
          FitTrack(track, take.frame_rate_hz, take.first_frame, FitOptions{}).value();
      const MarkerFindings& f = found[k++];
      EXPECT_EQ(f.spikes, fit.outliers) << track.name;
      // Every gap row inside a piece is in exactly one fill, and no other row is.
      std::vector<int> in_fill(static_cast<size_t>(track.FrameCount()), 0);
      for (const mocap::FrameRange& g : f.filled) {
        for (int64_t r = g.first; r <= g.last; ++r) ++in_fill[static_cast<size_t>(r)];
      }
      std::vector<char> inside(static_cast<size_t>(track.FrameCount()), 0);
      for (const FitPiece& p : fit.pieces) {
        for (int64_t r = p.rows.first + 1; r < p.rows.last; ++r) inside[static_cast<size_t>(r)] = 1;
      }
      for (int64_t r = 0; r < track.FrameCount(); ++r) {
        const size_t i = static_cast<size_t>(r);
        EXPECT_EQ(in_fill[i], inside[i] && !track.IsValid(r) ? 1 : 0) << track.name << " row " << r;
      }
      // A long gap starts after each piece that neither the next piece nor the take's end
      // follows at once.
      std::vector<int64_t> want, got;
      for (size_t i = 0; i < fit.pieces.size(); ++i) {
        const int64_t next =
            i + 1 < fit.pieces.size() ? fit.pieces[i + 1].rows.first : track.FrameCount();
        if (fit.pieces[i].rows.last + 1 < next) want.push_back(fit.pieces[i].rows.last + 1);
      }
      for (const mocap::FrameRange& g : f.long_gaps) got.push_back(g.first);
      EXPECT_EQ(got, want) << track.name;
      spikes += static_cast<int>(f.spikes.size());
      fills += static_cast<int>(f.filled.size());
    }
    EXPECT_GT(spikes + fills, 0);
  }
}

// In the gap strip, TOOL's bridged frames are the gap map's fill colour (orange) and
// RHAND's spike its spike colour (vermillion); a long gap stays black.
TEST_F(ViewTest, TheGapStripShowsFillsAndSpikesInTheGapMapsColours) {
  const ViewerState s = StateAt("RHAND", 1.5);
  const RenderedFrame f = RenderFrame(s).value();
  // Whether the column that shows this row (the one at its time, or a neighbour where the
  // row's frame straddles a column's edge) has the state's colour.
  const auto shows = [&](const std::string& marker, int64_t row, plot::CellState state) {
    const int x = static_cast<int>(std::floor(f.distance.ToPixel(take_->Time(row), 0).x));
    const cv::Scalar k = plot::CellColour(state);
    const cv::Vec3b want(static_cast<uchar>(k[0]), static_cast<uchar>(k[1]),
                         static_cast<uchar>(k[2]));
    for (int dx = -1; dx <= 1; ++dx) {
      if (f.image.at<cv::Vec3b>(GapStripRowPx(s, IndexOf(s, marker)), x + dx) == want) return true;
    }
    return false;
  };
  EXPECT_TRUE(shows("TOOL", 180, plot::CellState::kFilled));
  EXPECT_TRUE(shows("RASI", 640, plot::CellState::kFilled));
  EXPECT_TRUE(shows("RHAND", 150, plot::CellState::kOutlier));
  EXPECT_TRUE(shows("TOOL", 1000, plot::CellState::kOutlier));
  EXPECT_TRUE(shows("RHAND", 520, plot::CellState::kGap));
  EXPECT_TRUE(shows("TOOL", 300, plot::CellState::kValid));
  EXPECT_FALSE(shows("TOOL", 300, plot::CellState::kFilled));
  EXPECT_FALSE(shows("RHAND", 520, plot::CellState::kFilled));
}

// Each warning's triangle over the strip at its frame's column, in its kind's colour (where
// no other warning's is near enough to cover it), and nothing between them.
TEST_F(ViewTest, TheWarningsAreMarkedOverTheStripAtTheirFrames) {
  const ViewerState s = StateAt("RHAND", 1.5);
  const RenderedFrame f = RenderFrame(s).value();
  const int row = WarningMarksRowPx(s);
  const cv::Scalar colours[] = {plot::kVermillion, plot::kOrange, plot::kBlack};
  int probed = 0;
  for (const plot::Chart* c : {&f.distance, &f.speed}) {
    for (const Warning& w : s.warnings) {
      const int x = WarningColumnPx(s, *c, w);
      bool alone = true;
      for (const Warning& v : s.warnings)
        alone = alone && (&v == &w || std::abs(WarningColumnPx(s, *c, v) - x) > 9);
      if (!alone) continue;
      const cv::Vec3b p = f.image.at<cv::Vec3b>(row, x);
      const cv::Scalar& want = colours[static_cast<int>(w.kind)];
      for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(p[ch], want[ch]) << WarningKindName(w.kind);
      ++probed;
    }
    // Half-way between the first two warnings' columns: white.
    const int mid =
        (WarningColumnPx(s, *c, s.warnings[1]) + WarningColumnPx(s, *c, s.warnings[2])) / 2;
    EXPECT_EQ(f.image.at<cv::Vec3b>(row, mid), cv::Vec3b(255, 255, 255));
  }
  EXPECT_GE(probed, 10);  // at least five of the nine on each chart
}

TEST_F(ViewTest, NAndPJumpBetweenTheWarningsAndTheStatusLineSaysWhich) {
  ViewerState s = StateAt("RHAND", 1.5);  // frame 180
  Controller c(&s, nullptr);
  c.Handle(Key('n'));
  EXPECT_EQ(s.Frame(), 300);
  EXPECT_NE(s.message.find("gap filled: LASI frames 300-311"), std::string::npos) << s.message;
  c.Handle(Key('p'));
  EXPECT_EQ(s.Frame(), 172);
  EXPECT_NE(s.message.find("gap filled: TOOL frames 172-189"), std::string::npos) << s.message;
  c.Handle(Key('p'));
  EXPECT_EQ(s.Frame(), 150);
  EXPECT_NE(s.message.find("warning 1/9: spike removed: RHAND frame 150"), std::string::npos)
      << s.message;
  c.Handle(Key('p'));
  EXPECT_EQ(s.Frame(), 150);
  EXPECT_EQ(s.message, "no warning before frame 150");
  c.Handle(Key(kKeyEnd));
  c.Handle(Key('p'));
  EXPECT_EQ(s.Frame(), 1000);
  EXPECT_NE(s.message.find("spike removed: TOOL frame 1000"), std::string::npos) << s.message;
  c.Handle(Key('n'));
  EXPECT_EQ(s.Frame(), 1000);
  EXPECT_EQ(s.message, "no warning after frame 1000");
}

// Warnings that share a frame are walked one by one, both ways.
TEST_F(ViewTest, WarningsAtOneFrameAreWalkedOneByOne) {
  ViewerState s = StateAt("RHAND", 1.5);
  std::vector<MarkerFindings> found(s.document.markers().size());
  found[IndexOf(s, "LASI")].spikes = {200};
  found[IndexOf(s, "TOOL")].spikes = {200};
  found[IndexOf(s, "RASI")].filled = {mocap::FrameRange{200, 203}};
  s.SetFindings(found);
  ASSERT_EQ(s.warnings.size(), 3u);
  Controller c(&s, nullptr);
  std::vector<std::string> seen;
  for (int i = 0; i < 3; ++i) {
    c.Handle(Key('n'));
    EXPECT_EQ(s.Frame(), 200);
    seen.push_back(s.message);
  }
  EXPECT_EQ(seen[0], "warning 1/3: spike removed: LASI frame 200");
  EXPECT_EQ(seen[1],
            "warning 2/3: gap filled: RASI frames 200-203 (4 frames, the path there is "
            "invented)");
  EXPECT_EQ(seen[2], "warning 3/3: spike removed: TOOL frame 200");
  c.Handle(Key('n'));
  EXPECT_EQ(s.message, "no warning after frame 200");
  c.Handle(Key('p'));
  EXPECT_EQ(s.message,
            "warning 2/3: gap filled: RASI frames 200-203 (4 frames, the path there "
            "is invented)");
}

// RHAND's spike at frame 150: a vermillion cross at its captured position, and a thin line
// from there towards P at 1.25 s.
TEST_F(ViewTest, ARemovedSpikeIsACrossAtItsCapturedPositionWithALineToP) {
  ViewerState s = StateAt("RHAND", 1.5);
  const size_t k = IndexOf(s, "RHAND");
  const Track* track = nullptr;
  for (const Track& t : take_->tracks)
    if (t.name == "RHAND") track = &t;
  ASSERT_NE(track, nullptr);
  const Eigen::Vector3d captured = track->positions_mm.row(150).transpose();
  s.camera.target = captured;  // close up: the cross stands clear of the path
  s.camera.distance_mm = 400.0;
  const RenderedFrame f = RenderFrame(s).value();
  const Eigen::Vector2d at = f.camera.Project(captured),
                        p = f.camera.Project(
                            PieceAt(s.document.markers()[k], 1.25)->Position(1.25));
  ASSERT_GT((at - p).norm(), 20.0) << "the spike stands off the path on screen";
  EXPECT_TRUE(NearColour(f.image, at, plot::kVermillion, 30));
  EXPECT_TRUE(NearColour(f.image, at + Eigen::Vector2d(4, 4), plot::kVermillion, 30));
  EXPECT_TRUE(NearColour(f.image, at + Eigen::Vector2d(-4, 4), plot::kVermillion, 30));
  EXPECT_TRUE(NearColour(f.image, at + 0.6 * (p - at), plot::kVermillion, 100));
  // Without the findings, none of it.
  s.SetFindings({});
  const RenderedFrame bare = RenderFrame(s).value();
  EXPECT_FALSE(NearColour(bare.image, at, plot::kVermillion, 30, 2));
  EXPECT_FALSE(NearColour(bare.image, at + 0.6 * (p - at), plot::kVermillion, 100));
}

// RASI's bridged gap (frames 620 to 655) dashed: along it the path's pixels alternate with
// white; before it, the path is solid.
TEST_F(ViewTest, ABridgedGapIsDashedOnThePath) {
  ViewerState s = StateAt("RASI", 5.0);
  FrameRange(&s);
  const size_t k = IndexOf(s, "RASI");
  const RenderedFrame f = RenderFrame(s).value();
  const Motion& piece = *PieceAt(s.document.markers()[k], 5.0);
  const auto count = [&](double t0, double t1, int* white, int* path) {
    *white = *path = 0;
    for (int i = 0; i <= 100; ++i) {
      const Eigen::Vector2d at = f.camera.Project(piece.Position(t0 + (t1 - t0) * i / 100.0));
      const cv::Vec3b px = f.image.at<cv::Vec3b>(static_cast<int>(std::lround(at.y())),
                                                 static_cast<int>(std::lround(at.x())));
      if (px == cv::Vec3b(255, 255, 255)) ++*white;
      if (NearColour(f.image, at, MarkerColour(k), 40, 0)) ++*path;
    }
  };
  int white = 0, path = 0;
  count(take_->Time(621), take_->Time(654), &white, &path);
  EXPECT_GE(white, 25);
  EXPECT_GE(path, 25);
  count(take_->Time(560), take_->Time(610), &white, &path);
  EXPECT_EQ(white, 0);
  EXPECT_GE(path, 60);
}

// The ticks lie at P of the tick times: a dark pixel at each projected P(t_k) (the tick is
// drawn across the path there), none half-way between two ticks (the path's colour).
TEST_F(ViewTest, TheTicksLieAtTheProjectedPositionsOfTheTickTimes) {
  ViewerState s = StateAt("RASI", 5.0);
  FrameRange(&s);
  const size_t k = IndexOf(s, "RASI");
  const RenderedFrame f = RenderFrame(s).value();
  const Motion& piece = *PieceAt(s.document.markers()[k], 5.0);
  const double dt = s.TickIntervalS(k);
  // Ghosts (every 0.25 s back from the current time) and the dot cover what is under them.
  const auto clear_of_ghosts = [&](const Eigen::Vector2d& at) {
    for (int j = 0; j <= 8; ++j) {
      if ((f.camera.Project(piece.Position(5.0 - 0.25 * j)) - at).norm() < 12.0) return false;
    }
    return true;
  };
  int ticks = 0;
  for (int64_t row = 540; row < 600; row += 4) {  // on the tick grid, before the fill
    const double t = take_->Time(row);
    ASSERT_NEAR(std::fmod(t - take_->StartTime() + 1e-9, dt), 0.0, 1e-6);
    const Eigen::Vector2d at = f.camera.Project(piece.Position(t)),
                          mid = f.camera.Project(piece.Position(t + 0.5 * dt));
    if (!clear_of_ghosts(at) || !clear_of_ghosts(mid)) continue;
    ASSERT_GT((f.camera.Project(piece.Position(t + dt)) - at).norm(), 8.0) << "ticks apart";
    bool dark = false, dark_mid = false;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point p(static_cast<int>(std::lround(at.x())) + dx,
                          static_cast<int>(std::lround(at.y())) + dy);
        const cv::Point q(static_cast<int>(std::lround(mid.x())) + dx,
                          static_cast<int>(std::lround(mid.y())) + dy);
        dark = dark || IsDark(f.image.at<cv::Vec3b>(p));
        dark_mid = dark_mid || IsDark(f.image.at<cv::Vec3b>(q));
      }
    }
    EXPECT_TRUE(dark) << "tick at frame " << row;
    EXPECT_FALSE(dark_mid) << "between the ticks after frame " << row;
    EXPECT_TRUE(NearColour(f.image, mid, MarkerColour(k), 40)) << row;
    ++ticks;
  }
  EXPECT_GE(ticks, 6);
}

// The selected marker's dot is ringed in black, 9 px out; an unselected one's is not.
TEST_F(ViewTest, TheSelectionRingCirclesTheSelectedMarkersDot) {
  ViewerState s = StateAt("RASI", 5.0);
  FrameRange(&s);
  const RenderedFrame f = RenderFrame(s).value();
  const auto ring = [&](size_t k) {
    const Eigen::Vector2d c = f.camera.Project(s.PositionAt(k));
    int dark = 0;
    for (int i = 0; i < 16; ++i) {
      const double a = 2.0 * M_PI * i / 16.0;
      const Eigen::Vector2d p = c + 9.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
      const cv::Vec3b px = f.image.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())),
                                                 static_cast<int>(std::lround(p.x())));
      if (IsDark(px)) ++dark;
    }
    return dark;
  };
  EXPECT_GE(ring(IndexOf(s, "RASI")), 13);
  EXPECT_LE(ring(IndexOf(s, "LASI")), 2);
}

// Q's principal normal at time t, from the path alone: the second difference of Q in arc
// length (Q(s + h) - 2 Q(s) + Q(s - h) = h^2 kappa N + O(h^4)).
Eigen::Vector3d NormalOfQ(const Motion& m, double t) {
  const double s = m.path().arc_length().Length(m.PathParameter(t)), h = 2.0;
  const MotionPath& q = m.path();
  return (q.PointAtDistance(s + h) - 2.0 * q.PointAtDistance(s) + q.PointAtDistance(s - h))
      .normalized();
}

// The bars lie along Q's Frenet normal as it projects: each bar's screen direction is that
// of N at its end of the range, and its pixels (not only its centre) have its colour.
TEST_F(ViewTest, TheRangeBarsLieAlongQsPrincipalNormal) {
  ViewerState s = StateAt("RASI", 5.0);
  FrameRange(&s);
  const size_t k = IndexOf(s, "RASI");
  const RenderedFrame f = RenderFrame(s).value();
  const Motion& piece = *PieceAt(s.document.markers()[k], 5.0);
  const TimeRange r = *ShownRange(s);
  const cv::Scalar colours[2] = {plot::kBluishGreen, plot::kVermillion};
  const double ends[2] = {r.start_s, r.end_s};
  for (int e = 0; e < 2; ++e) {
    RangeBar bar;
    ASSERT_TRUE(RangeBarAt(piece, ends[e], f.camera, &bar));
    EXPECT_EQ(bar.orientation, BarOrientation::kNormal) << e;
    const Eigen::Vector3d p = piece.Position(ends[e]);
    const Eigen::Vector2d n =
        (f.camera.Project(p + 0.5 * NormalOfQ(piece, ends[e])) - f.camera.Project(p)).normalized();
    const Eigen::Vector2d along = (bar.b - bar.a).normalized();
    EXPECT_GT(std::abs(along.dot(n)), std::cos(2.0 * M_PI / 180.0)) << e;
    // Not the old rule: across the path on screen is a different direction here.
    const Eigen::Vector2d v =
        (f.camera.Project(p + 1e-3 * piece.Velocity(ends[e])) - f.camera.Project(p)).normalized();
    EXPECT_GT(std::abs(along.dot(v)), std::sin(10.0 * M_PI / 180.0)) << e;
    EXPECT_LT((0.5 * (bar.a + bar.b) - f.camera.Project(p)).norm(), 1e-9);
    for (double u : {-0.35, 0.35}) {
      const Eigen::Vector2d at = 0.5 * (bar.a + bar.b) + u * (bar.b - bar.a);
      EXPECT_TRUE(NearColour(f.image, at, colours[e], 40)) << e << " at " << u;
    }
  }
}

// Looking along N, the bar would be a dot: it lies along the binormal instead; a motion
// seen from straight ahead has no bar on screen but across the path.
TEST_F(ViewTest, ARangeBarSeenAlongItsNormalLiesAlongTheBinormal) {
  const ViewerState s = StateAt("RASI", 5.0);
  const Motion& piece = *PieceAt(s.document.markers()[IndexOf(s, "RASI")], 5.0);
  const double t = ShownRange(s)->end_s;
  const Eigen::Vector3d p = piece.Position(t), n = NormalOfQ(piece, t);
  Camera camera;
  camera.target = p;
  camera.eye = p - 1500.0 * n;
  camera.up = std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  RangeBar bar;
  ASSERT_TRUE(RangeBarAt(piece, t, camera, &bar));
  EXPECT_EQ(bar.orientation, BarOrientation::kBinormal);
  const Eigen::Vector3d tangent = piece.Velocity(t).normalized(), b = tangent.cross(n);
  const Eigen::Vector2d want = (camera.Project(p + 0.5 * b) - camera.Project(p)).normalized();
  EXPECT_GT(std::abs((bar.b - bar.a).normalized().dot(want)), std::cos(2.0 * M_PI / 180.0));
  EXPECT_GT((bar.b - bar.a).norm(), 0.9 * RangeBarOptions{}.length_px);
}

// A BVH take is y-up and its skeleton is drawn: grey pixels half-way along a bone.
TEST(ViewBvh, TheSkeletonsBonesAreDrawnBetweenTheJoints) {
  MOCAP_NEED_CAPTURE_DATA();
  Result<TakeRead> read = ReadTake(mocap::testing::CapturePath("cmu_131_01.bvh"), {});
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  std::vector<std::string> warnings;
  ViewerState s;
  s.document =
      Document::Open(read->take,
                     tool::FitTakeForEdits(read->take, FitOptions{}, "bvh", &warnings).value(), {},
                     "none")
          .value();
  s.camera.up = UpAxis::kY;
  s.camera.SetView(plot::ViewKind::kFront);
  s.time_s = s.TimeOfFrame(read->take.first_frame + 100);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;  // the pose, close up
  for (size_t k = 0; k < s.document.markers().size(); ++k)
    lo = lo.cwiseMin(s.PositionAt(k)), hi = hi.cwiseMax(s.PositionAt(k));
  s.camera.FitBox(lo, hi, s.options.width_px, s.SceneHeightPx());
  const RenderedFrame f = RenderFrame(s).value();
  const std::vector<int> parents = plot::BvhParents(read->take);
  int bones = 0, grey = 0;
  for (size_t t = 0; t < parents.size(); ++t) {
    if (parents[t] < 0) continue;
    const Eigen::Vector2d a = f.camera.Project(s.PositionAt(t)),
                          b = f.camera.Project(s.PositionAt(static_cast<size_t>(parents[t])));
    if ((a - b).norm() < 40.0) continue;  // short bones sit under the joints' dots
    ++bones;
    const Eigen::Vector2d mid = 0.5 * (a + b);
    const cv::Vec3b px = f.image.at<cv::Vec3b>(static_cast<int>(std::lround(mid.y())),
                                               static_cast<int>(std::lround(mid.x())));
    if (std::abs(px[0] - 150) < 30 && std::abs(px[1] - 150) < 30 && std::abs(px[2] - 150) < 30)
      ++grey;
  }
  EXPECT_GE(bones, 5);
  EXPECT_GE(grey, bones * 3 / 4) << grey << " of " << bones;
}

TEST(HighguiKeys, ArrowsOfBothBackendsAndCharacters) {
  InputEvent e;
  ASSERT_TRUE(KeyFromHighgui(0xff51, &e));
  EXPECT_EQ(e.key, kKeyLeft);
  ASSERT_TRUE(KeyFromHighgui(0x1000014, &e));
  EXPECT_EQ(e.key, kKeyRight);
  ASSERT_TRUE(KeyFromHighgui('z', &e));
  EXPECT_EQ(e.key, 'z');
  EXPECT_FALSE(KeyFromHighgui(-1, &e));
}

}  // namespace
}  // namespace mocap::view
