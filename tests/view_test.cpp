// The viewer's library (tools/view/): the event script, the drags through the controller
// (the same handler the window's callbacks call), undo and redo, and pixel probes on the
// rendered frame. On the sample take, fitted once as `mocap edit` fits it.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "capture_data.h"
#include "controller.h"
#include "edit_job.h"
#include "edit_json.h"
#include "events.h"
#include "mocap/document/remove_samples.h"
#include "mocap/edit/graph_edit.h"
#include "mocap/edit/manipulation.h"
#include "mocap/io/take_file.h"
#include "mocap/motion/resample.h"
#include "mocap/plot/palette.h"
#include "mocap/plot/skeleton_view.h"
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
  }
  static void TearDownTestSuite() {
    delete take_;
    delete fitted_;
  }

  // A state on the sample with `marker` selected at time t, the camera framing everything.
  ViewerState StateAt(const std::string& marker, double t) const {
    ViewerState s;
    s.document = Document::Open(*take_, *fitted_, {}, "none").value();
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
};

Take* ViewTest::take_ = nullptr;
std::vector<MarkerMotions>* ViewTest::fitted_ = nullptr;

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
  const std::vector<Edit> back = tool::ParseEditList(tool::EditListText({a, b}), "t").value();
  ASSERT_EQ(back.size(), 2u);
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
  // LASI misses 300 to 311 (2.5 s to 2.6 s), a pixel column or two.
  const int lasi = GapStripRowPx(s, IndexOf(s, "LASI"));
  EXPECT_EQ(
      f.image.at<cv::Vec3b>(lasi, static_cast<int>(std::lround(f.distance.ToPixel(2.55, 0).x))),
      cv::Vec3b(0, 0, 0));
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
