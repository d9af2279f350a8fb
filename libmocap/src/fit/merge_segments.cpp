#include "mocap/fit/merge_segments.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fit/projection.h"
#include "mocap/curve/closest_point.h"

namespace mocap {
namespace {

using Vec = Eigen::Vector3d;

// Unit direction of v, or `fallback` when v is (almost) zero.
Vec UnitOr(const Vec& v, const Vec& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Vec(v / n) : fallback;
}

// The unit tangent leaving a segment's start, and the one entering its end (pointing
// backwards, from the end into the segment); zero when that handle has no length.
Vec StartDirection(const Bezier3& b) { return UnitOr(b.b[1] - b.b[0], Vec::Zero()); }
Vec EndDirection(const Bezier3& b) { return UnitOr(b.b[2] - b.b[3], Vec::Zero()); }

// A run of the input's segments [first, last] and what replaced it: one merged cubic when
// `merged`, else the input's own segments.
struct MergeRun {
  size_t first = 0, last = 0;
  bool merged = false;
  Bezier3 bezier;
};

class Merger {
 public:
  Merger(const Eigen::MatrixX3d& samples, const MergeSegmentsOptions& options,
         PathSegmentation* seg)
      : p_(samples),
        o_(options),
        seg_(*seg),
        n_(static_cast<size_t>(samples.rows())),
        input_(seg->path.segments()),
        count_(input_.size()),
        tol2_(std::pow(options.tolerance_share * options.tolerance_mm, 2)),
        t_(seg->t) {
    // Samples of segment k: first_sample_[k] up to first_sample_[k + 1] (in time order).
    first_sample_.assign(count_ + 1, n_);
    for (size_t i = n_; i-- > 0;) first_sample_[static_cast<size_t>(seg_.segment_of[i])] = i;
    for (size_t k = count_; k-- > 0;)
      first_sample_[k] = std::min(first_sample_[k], first_sample_[k + 1]);
    std::vector<PowerCubic> power(input_.begin(), input_.end());
    input_ratio_ =
        internal::BetweenSampleRatios(power, input_, p_, seg_.segment_of, seg_.t, o_.tolerance_mm);
    input_distance_ = seg_.distance_mm;
    if (input_distance_.size() != n_) input_distance_.assign(n_, 0.0);
    FindCorners();
  }

  MergeReport Run();

 private:
  // Joint k (between segments k and k + 1) is a corner: the segmentation kept a sample
  // there as one, or the tangents on its two sides differ (or one has no length).
  void FindCorners() {
    corner_.assign(count_, 0);
    for (int c : seg_.corners) {
      if (c >= 0 && static_cast<size_t>(c) < n_)
        corner_[static_cast<size_t>(seg_.segment_of[static_cast<size_t>(c)])] = 1;
    }
    for (size_t k = 0; k + 1 < count_; ++k) {
      const Vec in = EndDirection(input_[k]), out = StartDirection(input_[k + 1]);
      if (in.squaredNorm() == 0 || out.squaredNorm() == 0 || (-in).dot(out) < 1.0 - 1e-9)
        corner_[k] = 1;
    }
  }

  // Least-squares handles on the samples [lo, hi) at parameters u, with the ends a0, a3
  // fixed: Schneider's lengths along the unit tangents t1 (leaving a0) and t2 (entering
  // a3, pointing backwards), except at a `free` end (a corner or the path's end, where no
  // neighbour's tangent must be met), whose handle is solved for in full.
  Bezier3 Generate(size_t lo, size_t hi, const std::vector<double>& u, const Vec& a0, const Vec& a3,
                   const Vec& t1, const Vec& t2, bool free1, bool free2) const {
    double s11 = 0, s12 = 0, s22 = 0;
    Vec q1 = Vec::Zero(), q2 = Vec::Zero();
    for (size_t i = lo; i < hi; ++i) {
      const Eigen::Vector4d b = CubicBernstein(u[i - lo]);
      const Vec r = p_.row(static_cast<Eigen::Index>(i)).transpose() - (b[0] + b[1]) * a0 -
                    (b[2] + b[3]) * a3;
      s11 += b[1] * b[1];
      s12 += b[1] * b[2];
      s22 += b[2] * b[2];
      q1 += b[1] * r;
      q2 += b[2] * r;
    }
    // Handle j = m_j y_j with m_j the tangent (fixed) or the identity (free); the normal
    // equations [s11 m1'm1, s12 m1'm2; s12 m2'm1, s22 m2'm2] y = [m1'q1; m2'q2].
    const int n1 = free1 ? 3 : 1, n2 = free2 ? 3 : 1;
    Eigen::MatrixXd m1 = free1 ? Eigen::MatrixXd(Eigen::Matrix3d::Identity()) : Eigen::MatrixXd(t1);
    Eigen::MatrixXd m2 = free2 ? Eigen::MatrixXd(Eigen::Matrix3d::Identity()) : Eigen::MatrixXd(t2);
    Eigen::MatrixXd normal(n1 + n2, n1 + n2);
    normal.topLeftCorner(n1, n1) = s11 * m1.transpose() * m1;
    normal.topRightCorner(n1, n2) = s12 * m1.transpose() * m2;
    normal.bottomLeftCorner(n2, n1) = s12 * m2.transpose() * m1;
    normal.bottomRightCorner(n2, n2) = s22 * m2.transpose() * m2;
    Eigen::VectorXd rhs(n1 + n2);
    rhs.head(n1) = m1.transpose() * q1;
    rhs.tail(n2) = m2.transpose() * q2;
    const double chord = (a3 - a0).norm();
    Vec h1 = chord / 3.0 * t1, h2 = chord / 3.0 * t2;  // Schneider's fallback
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
    const double scale = std::max(1e-300, normal.diagonal().cwiseAbs().maxCoeff());
    if (ldlt.info() == Eigen::Success && ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * scale) {
      const Eigen::VectorXd y = ldlt.solve(rhs);
      const Vec g1 = m1 * y.head(n1), g2 = m2 * y.tail(n2);
      // Fixed tangents keep their sense (a handle against it is a cusp); any handle keeps
      // some length.
      const bool usable = g1.norm() > 1e-6 * chord && g2.norm() > 1e-6 * chord &&
                          (free1 || y[0] > 0) && (free2 || y[n1] > 0);
      if (usable) h1 = g1, h2 = g2;
    }
    if (o_.max_handle_ratio > 0) {
      const double cap = o_.max_handle_ratio * chord;
      if (h1.norm() > cap) h1 *= cap / h1.norm();
      if (h2.norm() > cap) h2 *= cap / h2.norm();
    }
    return Bezier3{{a0, a0 + h1, a3 + h2, a3}};
  }

  // A segment's length, as a polyline of 8 chords.
  static double Length(const Bezier3& b) {
    double length = 0;
    Vec before = b.b[0];
    for (int j = 1; j <= 8; ++j) {
      const Vec now = b.Evaluate(j / 8.0);
      length += (now - before).norm();
      before = now;
    }
    return length;
  }

  double Chord(size_t i) const {
    return (p_.row(static_cast<Eigen::Index>(i + 1)) - p_.row(static_cast<Eigen::Index>(i))).norm();
  }

  // The ratio of interval (i, i + 1) that is allowed: the rule, or what the input had.
  double AllowedRatio(size_t i) const { return std::max(o_.max_arc_ratio, input_ratio_[i]); }

  // One cubic over the input's segments [first, last], which are `current` (one cubic over
  // first..last - 1, the samples' parameters in t_) and the input's segment `last`; the
  // segment before them is `before`, already final, when first > 0. True with `bezier` and
  // `u` (the parameters of samples first_sample_[first]..first_sample_[last + 1]) when it
  // keeps the guarantees.
  bool TryMerge(size_t first, size_t last, const Bezier3& current, const Bezier3& before,
                Bezier3* bezier, std::vector<double>* u) const {
    const size_t lo = first_sample_[first], hi = first_sample_[last + 1];
    if (hi <= lo) return false;
    const Vec a0 = input_[first].b[0], a3 = input_[last].b[3];
    const Vec chord_dir = UnitOr(a3 - a0, Vec::UnitX());
    const Vec t1 = UnitOr(input_[first].b[1] - a0, UnitOr(input_[first].b[2] - a0, chord_dir));
    const Vec t2 = UnitOr(input_[last].b[2] - a3, UnitOr(input_[last].b[1] - a3, -chord_dir));
    // Ends with no neighbour's tangent to meet: the path's own, and corners.
    const bool free1 = first == 0 || corner_[first - 1];
    const bool free2 = last + 1 == count_ || corner_[last];
    // Parameters from those the samples have: the run so far (`current`, over segments
    // first..last - 1) and the segment added, each scaled by its share of the merged
    // parameter. The share that keeps the speed continuous at the joint (the handle
    // lengths on its two sides, h1 and h2, are the speeds there over the widths): h1 / w1
    // = h2 / w2; exact for pieces cut from one cubic. Where that is far from the share of
    // the length (lengths refined apart), the share of the length.
    const size_t mid = first_sample_[last];
    const double l1 = Length(current), l2 = Length(input_[last]);
    if (!(l1 + l2 > 0)) return false;
    double share = l1 / (l1 + l2);
    const double h1 = (current.b[3] - current.b[2]).norm();
    const double h2 = (input_[last].b[1] - input_[last].b[0]).norm();
    if (h1 > 0 && h2 > 0) {
      const double speed_share = h1 / (h1 + h2);
      if (speed_share < 3.0 * share && 1.0 - speed_share < 3.0 * (1.0 - share)) share = speed_share;
    }
    std::vector<double>& v = *u;
    v.resize(hi - lo);
    for (size_t i = lo; i < hi; ++i)
      v[i - lo] = i < mid ? share * t_[i] : share + (1.0 - share) * seg_.t[i];
    // Least squares and Newton in turn. The error after each sample's Newton step is
    // taken across the tangent there (its distance to the tangent line, which the true
    // distance is near once the parameter is close: along a straight stretch, the error
    // along the curve is only the parameter's, not the curve's).
    Bezier3 b = Generate(lo, hi, v, a0, a3, t1, t2, free1, free2);
    for (int pass = 0;; ++pass) {
      const PowerCubic power(b);
      double err = 0.0;
      for (size_t i = lo; i < hi; ++i) {
        const Vec p = p_.row(static_cast<Eigen::Index>(i)).transpose();
        double& x = v[i - lo];
        x = NewtonStep(power, p, x);
        const Vec d = power.Evaluate(x) - p;
        const Vec tangent = power.Derivative(x);
        const double speed2 = tangent.squaredNorm();
        const double along = speed2 > 0 ? d.dot(tangent) : 0.0;
        err = std::max(err, d.squaredNorm() - (speed2 > 0 ? along * along / speed2 : 0.0));
      }
      if (err <= tol2_) break;
      if (pass == 0 && err > tol2_ * o_.give_up_ratio * o_.give_up_ratio) return false;
      if (pass >= o_.reparameterizations) break;
      b = Generate(lo, hi, v, a0, a3, t1, t2, free1, free2);
    }
    if (!KeepsTheGuarantees(b, before, lo, hi, last, &v)) return false;
    *bezier = b;
    return true;
  }

  // The guarantees of a merged cubic `b` over samples [lo, hi) (`v` their parameters, set
  // to the closest points): every sample within the tolerance, the parameters in order, and
  // with max_arc_ratio the length between neighbours (and across the joints with `before`
  // and the input's segment after `last`) bounded by the chord.
  bool KeepsTheGuarantees(const Bezier3& b, const Bezier3& before, size_t lo, size_t hi,
                          size_t last, std::vector<double>* u) const {
    std::vector<double>& v = *u;
    const PowerCubic power(b);
    for (size_t i = lo; i < hi; ++i) {
      double d2 = 0.0;
      v[i - lo] =
          ProjectOnCubic(power, p_.row(static_cast<Eigen::Index>(i)).transpose(), v[i - lo], &d2);
      if (d2 > tol2_) return false;
      if (i > lo && v[i - lo] < v[i - lo - 1]) return false;
    }
    if (o_.max_arc_ratio > 0) {
      const double slack = o_.tolerance_mm;
      for (size_t i = lo; i + 1 < hi; ++i) {
        const double length = PieceLengthBound(power, v[i - lo], v[i + 1 - lo]);
        if (length > AllowedRatio(i) * (Chord(i) + slack)) return false;
      }
      if (lo > 0) {
        const double length = PieceLengthBound(PowerCubic(before), t_[lo - 1], 1.0) +
                              PieceLengthBound(power, 0.0, v[0]);
        if (length > AllowedRatio(lo - 1) * (Chord(lo - 1) + slack)) return false;
      }
      if (hi < n_) {
        const double length = PieceLengthBound(power, v[hi - 1 - lo], 1.0) +
                              PieceLengthBound(PowerCubic(input_[last + 1]), 0.0, seg_.t[hi]);
        if (length > AllowedRatio(hi - 1) * (Chord(hi - 1) + slack)) return false;
      }
    }
    return true;
  }

  // The path of `runs`, with segment_of and the parameters t_ (the merged runs' own, the
  // others' the input's) and the distances and ratios measured on it.
  void Assemble(const std::vector<MergeRun>& runs) {
    std::vector<Bezier3> segments;
    std::vector<int> new_index(count_, 0);
    for (const MergeRun& r : runs) {
      if (r.merged) {
        for (size_t k = r.first; k <= r.last; ++k) new_index[k] = static_cast<int>(segments.size());
        segments.push_back(r.bezier);
      } else {
        for (size_t k = r.first; k <= r.last; ++k) {
          new_index[k] = static_cast<int>(segments.size());
          segments.push_back(input_[k]);
        }
      }
    }
    segment_of_.resize(n_);
    for (size_t i = 0; i < n_; ++i)
      segment_of_[i] = new_index[static_cast<size_t>(seg_.segment_of[i])];
    distance_.assign(n_, 0.0);
    internal::MeasureDistances(segments, p_, segment_of_, &t_, &distance_);
    std::vector<PowerCubic> power(segments.begin(), segments.end());
    ratio_ = internal::BetweenSampleRatios(power, segments, p_, segment_of_, t_, o_.tolerance_mm);
    segments_ = std::move(segments);
  }

  const Eigen::MatrixX3d& p_;
  const MergeSegmentsOptions& o_;
  PathSegmentation& seg_;
  const size_t n_;
  const std::vector<Bezier3> input_;
  const size_t count_;
  const double tol2_;      // the squared share of the tolerance a merged segment may use
  std::vector<double> t_;  // per sample: its parameter on the (merged) path
  std::vector<size_t> first_sample_;
  std::vector<char> corner_;  // per joint
  std::vector<double> input_ratio_, input_distance_;
  // The assembled path and its measures.
  std::vector<Bezier3> segments_;
  std::vector<int> segment_of_;
  std::vector<double> distance_, ratio_;
};

MergeReport Merger::Run() {
  MergeReport report;
  report.segments_before = static_cast<int>(count_);
  std::vector<MergeRun> runs;
  std::vector<double> u;
  Bezier3 before;  // the last segment made
  for (size_t k = 0; k < count_;) {
    MergeRun run{k, k, false, input_[k]};
    while (run.last + 1 < count_ && !corner_[run.last] &&
           first_sample_[run.last + 2] - first_sample_[run.first] <=
               static_cast<size_t>(o_.max_samples)) {
      ++report.trials;
      Bezier3 merged;
      if (!TryMerge(run.first, run.last + 1, run.bezier, before, &merged, &u)) break;
      ++run.last;
      run.merged = true;
      run.bezier = merged;
      const size_t lo = first_sample_[run.first];
      std::copy(u.begin(), u.end(), t_.begin() + static_cast<long>(lo));
    }
    runs.push_back(run);
    before = run.merged ? run.bezier : input_[run.last];
    k = run.last + 1;
  }
  Assemble(runs);
  // Measured on the whole path, a merged run can still break a guarantee its trial could
  // not see (a sample that was closer to the segment beyond a joint): split it back.
  for (;;) {
    std::vector<char> split(runs.size(), 0);
    std::vector<size_t> run_of;  // per assembled segment: its run
    for (size_t r = 0; r < runs.size(); ++r) {
      const size_t pieces = runs[r].merged ? 1 : runs[r].last - runs[r].first + 1;
      run_of.insert(run_of.end(), pieces, r);
    }
    auto mark = [&](long segment) {
      if (segment < 0 || static_cast<size_t>(segment) >= run_of.size()) return;
      const size_t r = run_of[static_cast<size_t>(segment)];
      if (runs[r].merged) split[r] = 1;
    };
    for (size_t i = 0; i < n_; ++i) {
      if (distance_[i] > std::max(o_.tolerance_mm, input_distance_[i])) {
        for (long d : {-1L, 0L, 1L}) mark(segment_of_[i] + d);
      }
    }
    if (o_.max_arc_ratio > 0) {
      for (size_t i = 0; i + 1 < n_; ++i) {
        if (ratio_[i] > AllowedRatio(i)) {
          mark(segment_of_[i]);
          mark(segment_of_[i + 1]);
        }
      }
    }
    if (std::none_of(split.begin(), split.end(), [](char s) { return s != 0; })) break;
    for (size_t r = 0; r < runs.size(); ++r) {
      if (!split[r]) continue;
      runs[r].merged = false;
      ++report.reverted;
      for (size_t i = first_sample_[runs[r].first]; i < first_sample_[runs[r].last + 1]; ++i)
        t_[i] = seg_.t[i];
    }
    Assemble(runs);
  }
  report.segments_after = static_cast<int>(segments_.size());
  seg_.path = PiecewiseBezier3(std::move(segments_));
  seg_.segment_of = std::move(segment_of_);
  seg_.t = std::move(t_);
  seg_.distance_mm = std::move(distance_);
  seg_.max_error_mm = *std::max_element(seg_.distance_mm.begin(), seg_.distance_mm.end());
  seg_.max_arc_ratio = ratio_.empty() ? 0.0 : *std::max_element(ratio_.begin(), ratio_.end());
  return report;
}

}  // namespace

Status MergeSegmentsOptions::Validate() const {
  auto invalid = [](const std::string& what) { return Status(ErrorCode::kInvalidArgument, what); };
  if (!(tolerance_mm > 0) || !std::isfinite(tolerance_mm))
    return invalid("tolerance_mm must be a finite positive number of mm");
  if (!(tolerance_share > 0 && tolerance_share <= 1))
    return invalid("tolerance_share must be in (0, 1]");
  if (!(max_arc_ratio >= 0) || !std::isfinite(max_arc_ratio))
    return invalid("max_arc_ratio must be finite and >= 0 (0 turns the check off)");
  if (!(max_handle_ratio >= 0) || !std::isfinite(max_handle_ratio))
    return invalid("max_handle_ratio must be finite and >= 0 (0: no cap)");
  if (reparameterizations < 0 || reparameterizations > 100)
    return invalid("reparameterizations must be from 0 to 100");
  if (!(give_up_ratio >= 1) || !std::isfinite(give_up_ratio))
    return invalid("give_up_ratio must be a finite number of at least 1");
  if (max_samples < 2) return invalid("max_samples must be at least 2");
  return Status::Ok();
}

Result<MergeReport> MergeSegments(const Eigen::MatrixX3d& samples,
                                  const MergeSegmentsOptions& options,
                                  PathSegmentation* segmentation) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  if (segmentation == nullptr)
    return Status(ErrorCode::kInvalidArgument, "no segmentation to merge was given");
  const size_t n = static_cast<size_t>(samples.rows());
  const int count = segmentation->path.SegmentCount();
  if (segmentation->segment_of.size() != n || segmentation->t.size() != n)
    return Status(ErrorCode::kInvalidArgument, "the segmentation does not belong to these samples");
  for (size_t i = 0; i < n; ++i) {
    const int k = segmentation->segment_of[i];
    if (k < 0 || k >= count || (i > 0 && k < segmentation->segment_of[i - 1]))
      return Status(ErrorCode::kInvalidArgument,
                    "the segmentation's segment_of must be in time order and name its segments");
  }
  if (count < 2 || n < 2) {
    MergeReport same;
    same.segments_before = same.segments_after = count;
    return same;
  }
  return Merger(samples, options, segmentation).Run();
}

}  // namespace mocap
