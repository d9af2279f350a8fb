// Skeleton edit speed (issue 16's target: a time scale of the whole skeleton ≤ 20 ms): a
// BVH take fitted once as `mocap edit` fits it, then, per iteration, a time scale of 1.5 over
// one second on "all" applied to every joint's motions and the BVH written from the
// skeleton (every channel retimed by slerp at the warped times: bvh_edit.h), as
// `mocap edit X.bvh -o Y.bvh` does after its fit.
//   BM_SkeletonTimeScale/8s    the CMU walk cmu_131_01 (38 joints, 994 frames at 120 Hz)
//   BM_SkeletonTimeScale/60s   its motion rows repeated to 60 s (7,200 frames)
//   BM_SkeletonReach/8s, /60s  a spatial_translate of LeftAnkle by 5 cm over one second,
//                              solved by IK (the chain LHipJoint, LeftHip, LeftKnee; 119
//                              frames), as `mocap edit X.bvh -o Y.bvh` does after its fit:
//                              the marker edit, the retimed copy, the IK and the FK
//   BM_SkeletonReachIk/8s, /60s  the IK alone (ApplySkeletonEdit on the motion rows)
// The real file is read from ../shared/data/capture (or $MOCAP_CAPTURE_DIR); without it the
// benchmark says so and skips.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "bvh_edit.h"
#include "edit_job.h"
#include "huge_pages.h"
#include "mocap/edit/skeleton_edit.h"
#include "mocap/io/take_file.h"
#include "mocap/skeleton/skeleton.h"
#include "run_benchmarks.h"

namespace {

struct Fitted {
  mocap::Take take;
  std::vector<mocap::MarkerMotions> markers;
  bool ok = false;
};

// cmu_131_01 with its motion rows repeated until it lasts `seconds` (0: as read).
Fitted Load(double seconds) {
  Fitted f;
  const char* env = std::getenv("MOCAP_CAPTURE_DIR");
  const std::string dir = env != nullptr ? env : MOCAP_SOURCE_DIR "/../shared/data/capture";
  mocap::Result<mocap::TakeRead> read = mocap::ReadTake(dir + "/cmu_131_01.bvh");
  if (!read.ok()) return f;
  mocap::Take take = std::move(read->take);
  if (seconds > 0) {
    const Eigen::Index n = take.bvh->motion.rows();
    const Eigen::Index want = static_cast<Eigen::Index>(seconds * take.frame_rate_hz);
    Eigen::MatrixXd rows(want, take.bvh->motion.cols());
    for (Eigen::Index i = 0; i < want; ++i) rows.row(i) = take.bvh->motion.row(i % n);
    std::vector<std::vector<std::string>> text(static_cast<size_t>(want));
    for (Eigen::Index i = 0; i < want; ++i)
      text[static_cast<size_t>(i)] = take.bvh->motion_text[static_cast<size_t>(i % n)];
    take.bvh->motion = rows;
    take.bvh->motion_text = std::move(text);
    for (mocap::Track& t : take.tracks) {
      Eigen::MatrixX3d p(want, 3);
      for (Eigen::Index i = 0; i < want; ++i) p.row(i) = t.positions_mm.row(i % n);
      t.positions_mm = p;
      t.residuals.resize(0);
    }
  }
  std::vector<std::string> warnings;
  mocap::Result<std::vector<mocap::MarkerMotions>> m =
      mocap::tool::FitTakeForEdits(take, {}, "cmu_131_01.bvh", &warnings);
  if (!m.ok()) return f;
  f.take = std::move(take);
  f.markers = std::move(m).value();
  f.ok = true;
  return f;
}

// The take for the benchmark's argument (8: as read, 60: repeated to 60 s), fitted once for
// every benchmark; nullptr (the state told why) without the capture file.
const Fitted* TakeFor(benchmark::State& state) {
  static const Fitted eight = Load(0.0), sixty = Load(60.0);
  const Fitted& f = state.range(0) == 8 ? eight : sixty;
  if (f.ok) return &f;
  state.SkipWithError("no cmu_131_01.bvh in ../shared/data/capture or $MOCAP_CAPTURE_DIR");
  return nullptr;
}

// Per iteration, one edit applied to every joint's motions and the BVH written, as
// `mocap edit X.bvh -o Y.bvh` does after its fit.
void EditWrittenAsBvh(benchmark::State& state, const mocap::Edit& e) {
  const Fitted* f = TakeFor(state);
  if (f == nullptr) return;
  for (auto _ : state) {
    std::vector<mocap::MarkerMotions> markers = f->markers;
    mocap::tool::BvhEditTrail trail;
    std::vector<std::string> warnings;
    double change = 0.0;
    if (mocap::Status s =
            mocap::tool::ApplyEditForBvh(e, f->take, &markers, &warnings, &trail, &change);
        !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    const int64_t count = mocap::tool::EditedFrameCount(f->take, markers, change).value();
    mocap::Result<mocap::Take> out =
        mocap::tool::EditedBvhOutput({e}, trail, f->take, f->markers, markers, count, &warnings);
    if (!out.ok()) {
      state.SkipWithError(out.status().message().c_str());
      return;
    }
    benchmark::DoNotOptimize(out->bvh->motion.data());
  }
  state.counters["frames"] = static_cast<double>(f->take.FrameCount());
}

void BM_SkeletonTimeScale(benchmark::State& state) {
  mocap::Edit e;
  e.op = mocap::EditOp::kTimeScale;
  e.range = {2.0, 3.0};
  e.factor = 1.5;
  EditWrittenAsBvh(state, e);
}
BENCHMARK(BM_SkeletonTimeScale)->Arg(8)->Arg(60)->Unit(benchmark::kMillisecond);

mocap::Edit AnkleMove() {
  mocap::Edit e;
  e.op = mocap::EditOp::kSpatialTranslate;
  e.markers = {"LeftAnkle"};
  e.time_s = 2.0;
  e.range = {1.5, 2.5};
  e.vector_mm = Eigen::Vector3d(30, 40, 0);  // 5 cm
  return e;
}

void BM_SkeletonReach(benchmark::State& state) { EditWrittenAsBvh(state, AnkleMove()); }
BENCHMARK(BM_SkeletonReach)->Arg(8)->Arg(60)->Unit(benchmark::kMillisecond);

void BM_SkeletonReachIk(benchmark::State& state) {
  const Fitted* fitted = TakeFor(state);
  if (fitted == nullptr) return;
  const Fitted& f = *fitted;
  const mocap::Skeleton skeleton = mocap::SkeletonFromBvh(*f.take.bvh).value();
  Eigen::VectorXd times(f.take.FrameCount());
  for (int64_t k = 0; k < f.take.FrameCount(); ++k) times[k] = f.take.Time(k);
  const mocap::Edit e = AnkleMove();
  int64_t solved = 0;
  for (auto _ : state) {
    mocap::BvhRecord record = *f.take.bvh;
    mocap::Result<mocap::SkeletonEditReport> r =
        mocap::ApplySkeletonEdit(e, skeleton, times, &record);
    if (!r.ok()) {
      state.SkipWithError(r.status().message().c_str());
      return;
    }
    solved = r->frames_solved;
    benchmark::DoNotOptimize(record.motion.data());
  }
  state.counters["frames_solved"] = static_cast<double>(solved);
}
BENCHMARK(BM_SkeletonReachIk)->Arg(8)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  mocap::tool::ReexecWithHugePages(argv);
  return mocap::bench::RunBenchmarks(&argc, argv);
}
