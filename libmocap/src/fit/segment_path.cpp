#include "mocap/fit/segment_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "fit/local_quadratic.h"
#include "fit/projection.h"
#include "fit/sample_ranges.h"

namespace mocap {
namespace {

using Vec = Eigen::Vector3d;

// Sample indices are Eigen::Index throughout (the row index of the #samples by 3 matrix);
// per-sample values are Eigen vectors and matrices, indexed without conversions.
using Index = Eigen::Index;

class Segmenter {
 public:
  Segmenter(const Eigen::MatrixX3d& p, const std::vector<double>& t, const SegmentPathOptions& o)
      : p_(p), t_(t.data(), p.rows()), o_(o), n_(p.rows()), tol2_(o.tolerance_mm * o.tolerance_mm) {
    // The local fits on evenly spaced windows: fixed weights for the value, and the slope
    // sum k y_k / S2 per sample step (S2 the sum of k^2; odd and even parts decouple).
    const int w = o_.anchor_half_window;
    if (w > 0) {
      const std::vector<double> weights = internal::QuadraticCenterWeights(w, false);
      center_weights_ = Eigen::Map<const Eigen::VectorXd>(weights.data(), 2 * w + 1);
    }
    double s2 = 0;
    for (int k = -w; k <= w; ++k) s2 += k * k;
    slope_norm_ = s2;
    // The samples contiguous, and the running chord length (or time) for the parameters.
    pts_ = p_.transpose();
    cumulative_ = Eigen::VectorXd::Zero(n_);
    for (Index i = 1; i < n_; ++i) {
      const double step =
          o_.time_parameters ? t_[i] - t_[i - 1] : (pts_.col(i) - pts_.col(i - 1)).norm();
      cumulative_[i] = cumulative_[i - 1] + step;
    }
    anchors_.resize(3, n_);
    internal::ForEachSampleRange(static_cast<size_t>(n_), [&](size_t first, size_t last) {
      for (Index j = static_cast<Index>(first); j < static_cast<Index>(last); ++j) {
        const Vec fitted = LocalFit(j).position;
        const Vec sample = pts_.col(j);
        anchors_.col(j) = (fitted - sample).squaredNorm() <= tol2_ ? fitted : sample;
      }
    });
  }

  PathSegmentation Run() {
    PathSegmentation out;
    // Pieces between corners, each fitted with its own end tangents.
    std::vector<Index> breaks = {0};
    for (Index c : FindCorners()) breaks.push_back(c);
    breaks.push_back(n_ - 1);
    for (size_t b = 1; b + 1 < breaks.size(); ++b)
      out.corners.push_back(static_cast<int>(breaks[b]));
    for (size_t b = 0; b + 1 < breaks.size(); ++b) {
      const Index first = breaks[b], last = breaks[b + 1];
      const size_t before = segments_.size();
      const Vec start = StartTangent(first, last), end = EndTangent(first, last);
      Span whole;
      Index worst = 0;
      if (last - first <= kChunk || TryFit(first, last, start, end, &whole, &worst)) {
        FitCubic(first, last, start, end, &segments_, &repaired_);
      } else {
        // A long piece that one cubic cannot fit: chunks first, so that the splitting does
        // not pass over every sample once per level from the top. The chunks' ends and
        // tangents come from the samples alone, so the chunks are fitted in parallel, each
        // into its own list, and joined in order: the same segments as one after another.
        const size_t chunks = static_cast<size_t>((last - first + kChunk - 1) / kChunk);
        std::vector<Index> ends(chunks + 1);
        std::vector<Vec> outs(chunks);
        for (size_t c = 0; c <= chunks; ++c)
          ends[c] = first + (last - first) * static_cast<Index>(c) / static_cast<Index>(chunks);
        for (size_t c = 0; c < chunks; ++c)
          outs[c] = ends[c + 1] == last ? end : Vec(-Direction(ends[c + 1], 0, n_ - 1, +1));
        std::vector<std::vector<Span>> fitted(chunks);
        std::vector<int> repaired(chunks, 0);
        oneapi::tbb::parallel_for(size_t{0}, chunks, [&](size_t c) {
          const Vec in = c == 0 ? start : Vec(-outs[c - 1]);
          FitCubic(ends[c], ends[c + 1], in, outs[c], &fitted[c], &repaired[c]);
        });
        for (size_t c = 0; c < chunks; ++c) {
          segments_.insert(segments_.end(), std::make_move_iterator(fitted[c].begin()),
                           std::make_move_iterator(fitted[c].end()));
          repaired_ += repaired[c];
        }
      }
      if (o_.merge_segments) Merge(before);
    }
    // Every sample to its segment (the joint belongs to the segment before), then to the
    // parameter of its closest point there.
    out.segment_of.resize(static_cast<size_t>(n_));
    out.t.resize(static_cast<size_t>(n_));
    std::vector<Bezier3> beziers;
    for (size_t k = 0; k < segments_.size(); ++k) {
      beziers.push_back(segments_[k].bezier);
      const Span& s = segments_[k];
      const Eigen::VectorXd u = Parameters(s.first, s.last, s.u);
      for (Index i = s.first + (k > 0 ? 1 : 0); i <= s.last; ++i) {
        out.segment_of[static_cast<size_t>(i)] = static_cast<int>(k);
        out.t[static_cast<size_t>(i)] = u[i - s.first];
      }
    }
    out.max_error_mm =
        internal::MeasureDistances(beziers, p_, out.segment_of, &out.t, &out.distance_mm);
    std::vector<PowerCubic> power(beziers.begin(), beziers.end());
    const std::vector<double> ratios =
        internal::BetweenSampleRatios(power, beziers, p_, out.segment_of, out.t, o_.tolerance_mm);
    out.max_arc_ratio = ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end());
    out.repaired_segments = repaired_;
    out.path = PiecewiseBezier3(std::move(beziers));
    return out;
  }

 private:
  struct Span {
    Index first, last;
    Bezier3 bezier;
    Eigen::VectorXd u;            // final local parameters of samples first..last
    Vec tangent_in, tangent_out;  // unit tangents used at the ends (out points backwards)
  };
  struct Local {
    Vec position, velocity;
  };

  // Quadratic least squares in time over the samples around j (within [lo, hi]).
  Local LocalFit(Index j, Index lo = 0, Index hi = -1) const {
    if (hi < 0) hi = n_ - 1;
    const Index w = o_.anchor_half_window;
    const Index a = std::max(lo, j - w), b = std::min(hi, j + w);
    if (w == 0 || b - a < 2) {
      const Index k = std::min(j + 1, hi), m = std::max(j - 1, lo);
      const double dt = k > m ? t_[k] - t_[m] : 1.0;
      return {p_.row(j).transpose(),
              k > m ? Vec((p_.row(k) - p_.row(m)).transpose() / dt) : Vec::Zero()};
    }
    if (b - a == 2 * w && Uniform(a, b)) {
      // A full window of evenly spaced samples: fixed weights (Savitzky-Golay), the same
      // fit without solving.
      Vec position = Vec::Zero(), slope = Vec::Zero();
      for (Index k = -w; k <= w; ++k) {
        const Vec sample = p_.row(j + k).transpose();
        position += center_weights_[k + w] * sample;
        slope += static_cast<double>(k) * sample;
      }
      const double dt = (t_[b] - t_[a]) / static_cast<double>(2 * w);
      return {position, slope / (slope_norm_ * dt)};
    }
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d rhs = Eigen::Matrix3d::Zero();  // column per axis
    const double tj = t_[j];
    for (Index i = a; i <= b; ++i) {
      const double x = t_[i] - tj;
      const Eigen::Vector3d basis(1.0, x, x * x);
      m += basis * basis.transpose();
      rhs += basis * p_.row(i);
    }
    const Eigen::Matrix3d coef = m.ldlt().solve(rhs);  // rows: constant, slope, curvature
    return {coef.row(0).transpose(), coef.row(1).transpose()};
  }

  // True when the samples a..b are evenly spaced in time (to a part in a million).
  bool Uniform(Index a, Index b) const {
    const double step = (t_[b] - t_[a]) / static_cast<double>(b - a);
    for (Index i = a; i < b; ++i) {
      if (std::abs(t_[i + 1] - t_[i] - step) > 1e-6 * step) return false;
    }
    return true;
  }

  // The joint at sample j: the local fit, unless it is further than the tolerance from the
  // sample (then the sample), so that a joint never costs its sample the tolerance.
  Vec Anchor(Index j) const { return anchors_.col(j); }

  // Unit direction of travel at j from the local fit, else from a chord far enough away.
  Vec Direction(Index j, Index lo, Index hi, int sign) const {
    Vec v = LocalFit(j, lo, hi).velocity;
    if (v.norm() > 0) return sign * v.normalized();
    for (Index k = 1; k <= hi - lo; ++k) {
      const Index m = std::clamp(j + sign * k, lo, hi);
      const Vec d = p_.row(m).transpose() - p_.row(j).transpose();
      if (d.norm() > 0) return d.normalized();
    }
    return Vec::Zero();
  }

  Vec StartTangent(Index first, Index last) const { return Direction(first, first, last, +1); }
  // Points backwards, from the end into the piece.
  Vec EndTangent(Index first, Index last) const { return Direction(last, first, last, -1); }

  // Directions into and out of sample j, over the nearest anchors at least twice the
  // tolerance away (at most 64 samples): a scale set by the path, not by the sample rate.
  bool Directions(Index j, Vec* in, Vec* out) const {
    const double reach2 = 4.0 * o_.tolerance_mm * o_.tolerance_mm;
    const Vec h = Anchor(j);
    Index a = j, b = j;
    while (a > 0 && j - a < 64 && (Anchor(a) - h).squaredNorm() < reach2) --a;
    while (b < n_ - 1 && b - j < 64 && (Anchor(b) - h).squaredNorm() < reach2) ++b;
    *in = h - Anchor(a);
    *out = Anchor(b) - h;
    return in->squaredNorm() >= reach2 && out->squaredNorm() >= reach2;
  }

  double TurnCosine(Index j) const {
    Vec in, out;
    if (!Directions(j, &in, &out)) return 1.0;
    return in.dot(out) / (in.norm() * out.norm());
  }

  // Corners: runs of samples where the path turns by more than the threshold; the middle
  // of each run (near a cusp many samples turn by almost 180 degrees, so the sharpest one is
  // decided by noise, while the run is centred on the turn).
  std::vector<Index> FindCorners() const {
    std::vector<Index> corners;
    for (Index j = 1; j + 1 < n_; ++j) {
      if (!(TurnCosine(j) < o_.corner_cosine)) continue;
      const Index start = j;
      while (j + 2 < n_ && TurnCosine(j + 1) < o_.corner_cosine) ++j;
      const Index middle = (start + j) / 2;
      if (middle > 1 && middle < n_ - 2 && (corners.empty() || middle - corners.back() > 2))
        corners.push_back(middle);
    }
    return corners;
  }

  Eigen::VectorXd Parameters(Index first, Index last, const Eigen::VectorXd& given) const {
    if (given.size() > 0) return given;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(last - first + 1);
    const double base = cumulative_[first];
    const double total = cumulative_[last] - base;
    if (total > 0) {
      for (Index i = first + 1; i <= last; ++i) u[i - first] = (cumulative_[i] - base) / total;
      u[u.size() - 1] = 1.0;
    } else {
      for (Index i = 0; i < u.size(); ++i)
        u[i] = static_cast<double>(i) / static_cast<double>(u.size() - 1);
    }
    return u;
  }

  // Least-squares alphas along the fixed unit tangents (Schneider's GenerateBezier).
  Bezier3 Generate(Index first, Index last, const Eigen::VectorXd& u, const Vec& a0, const Vec& a3,
                   const Vec& t1, const Vec& t2) const {
    // The normal equations in sums of scalars: with v1 = B1 t1, v2 = B2 t2 and
    // r = p - a0 (B0 + B1) - a3 (B2 + B3), c00 = sum v1.v1 = (t1.t1) sum B1^2, and so on.
    double s11 = 0, s12 = 0, s22 = 0, e10 = 0, e13 = 0, e20 = 0, e23 = 0;
    Vec p1 = Vec::Zero(), p2 = Vec::Zero();
    for (Index i = first; i <= last; ++i) {
      const double ui = u[i - first];
      const Eigen::Vector4d basis = CubicBernstein(ui);
      const double b0 = basis[0], b1 = basis[1], b2 = basis[2], b3 = basis[3];
      const double h0 = b0 + b1, h3 = b2 + b3;
      const auto p = pts_.col(i);
      s11 += b1 * b1;
      s12 += b1 * b2;
      s22 += b2 * b2;
      e10 += b1 * h0;
      e13 += b1 * h3;
      e20 += b2 * h0;
      e23 += b2 * h3;
      p1 += b1 * p;
      p2 += b2 * p;
    }
    const double c00 = t1.squaredNorm() * s11, c01 = t1.dot(t2) * s12, c11 = t2.squaredNorm() * s22;
    const double x0 = t1.dot(p1 - a0 * e10 - a3 * e13), x1 = t2.dot(p2 - a0 * e20 - a3 * e23);
    const double det = c00 * c11 - c01 * c01;
    double alpha1 = 0, alpha2 = 0;
    if (std::abs(det) > 1e-12 * std::max(1.0, c00 * c11)) {
      alpha1 = (x0 * c11 - x1 * c01) / det;
      alpha2 = (c00 * x1 - c01 * x0) / det;
    }
    const double length = (a3 - a0).norm();
    const double eps = 1e-6 * length;
    if (alpha1 < eps || alpha2 < eps) alpha1 = alpha2 = length / 3.0;  // Schneider's fallback
    // Noisy samples can ask for handles many times the chord: a cubic that runs out and
    // back between two samples to pass near a third. Capped, such a cubic misses the
    // tolerance and is split instead.
    if (o_.max_handle_ratio > 0) {
      const double cap = o_.max_handle_ratio * length;
      alpha1 = std::min(alpha1, cap);
      alpha2 = std::min(alpha2, cap);
    }
    return Bezier3{{a0, a0 + alpha1 * t1, a3 + alpha2 * t2, a3}};
  }

  // Largest squared distance at the assigned parameters, and where; `mean` gets the mean
  // squared distance.
  double MaxError(Index first, Index last, const Bezier3& bezier, const Eigen::VectorXd& u,
                  Index* worst, double* mean = nullptr) const {
    const PowerCubic b(bezier);
    double max = 0, sum = 0;
    *worst = (first + last) / 2;
    for (Index i = first + 1; i < last; ++i) {
      const double e = (b.Evaluate(u[i - first]) - pts_.col(i)).squaredNorm();
      sum += e;
      if (e > max) max = e, *worst = i;
    }
    if (mean != nullptr)
      *mean = last - first > 1 ? sum / static_cast<double>(last - first - 1) : 0.0;
    // The ends are anchors, not samples: they count too.
    for (Index i : {first, last}) {
      const double e = (b.Evaluate(u[i - first]) - pts_.col(i)).squaredNorm();
      if (e > max) max = e;
    }
    return max;
  }

  // Tries one cubic over [first, last]; true with `span` filled when it meets the tolerance.
  bool TryFit(Index first, Index last, const Vec& t1, const Vec& t2, Span* span,
              Index* worst) const {
    const Vec a0 = Anchor(first), a3 = Anchor(last);
    Eigen::VectorXd u = Parameters(first, last, {});
    Bezier3 b = Generate(first, last, u, a0, a3, t1, t2);
    double err = MaxError(first, last, b, u, worst);
    for (int iter = 0;
         err > tol2_ && err < tol2_ * o_.reparameterize_below * o_.reparameterize_below &&
         iter < o_.max_reparameterizations;
         ++iter) {
      const PowerCubic power(b);
      for (Index i = first; i <= last; ++i) {
        double& ui = u[i - first];
        ui = NewtonStep(power, pts_.col(i), ui);
      }
      b = Generate(first, last, u, a0, a3, t1, t2);
      err = MaxError(first, last, b, u, worst);
    }
    *span = Span{first, last, b, u, t1, t2};
    if (err > tol2_) return false;
    if (o_.noise_sigma_mm && last - first > 2) {
      const double sigma = *o_.noise_sigma_mm;
      double mean = 0;
      MaxError(first, last, b, u, worst, &mean);
      const double m = static_cast<double>(last - first - 1);
      // Across the path two axes of noise remain; on a near-stationary stretch all three.
      const double axes = (b.b[3] - b.b[0]).norm() > 20.0 * sigma ? 2.0 : 3.0;
      const double limit = axes * sigma * sigma * (1.0 + 2.5 / std::sqrt(m));
      if (mean > limit) return false;
    }
    return KeepsArcRule(first, last, b, u, worst);
  }

  // The guarantee between samples (SegmentPathOptions::max_arc_ratio) at the assigned
  // parameters; where it fails, `worst` gets an inner sample of the worst interval.
  bool KeepsArcRule(Index first, Index last, const Bezier3& bezier, const Eigen::VectorXd& u,
                    Index* worst) const {
    if (!(o_.max_arc_ratio > 0)) return true;
    const PowerCubic b(bezier);
    double excess = 1.0;
    Index at = -1;
    for (Index i = first; i < last; ++i) {
      const double chord = (pts_.col(i + 1) - pts_.col(i)).norm();
      const double length = PieceLengthBound(b, u[i - first], u[i + 1 - first]);
      const double r = length / (o_.max_arc_ratio * (chord + o_.tolerance_mm));
      if (r > excess) excess = r, at = i;
    }
    if (at < 0) return true;
    *worst = at > first ? at : at + 1;
    return false;
  }

  // Fits [first, last], splitting at the worst sample until every cubic keeps the rules;
  // the cubics go to `out` in order, and `repaired` counts the repairs (see
  // PathSegmentation::repaired_segments).
  void FitCubic(Index first, Index last, const Vec& t1, const Vec& t2, std::vector<Span>* out,
                int* repaired) const {
    Span span;
    Index worst = 0;
    if (last - first <= 1 || TryFit(first, last, t1, t2, &span, &worst)) {
      if (last - first <= 1) {
        // Two samples: the handles a third of the chord along the tangents, shortened
        // (halved, at last to nothing) while the cubic breaks the rule between samples.
        const Vec a0 = Anchor(first), a3 = Anchor(last);
        double d = (a3 - a0).norm() / 3.0;
        span = Span{
            first, last, Bezier3{{a0, a0 + d * t1, a3 + d * t2, a3}}, Eigen::Vector2d(0.0, 1.0),
            t1,    t2};
        bool shortened = false;
        for (int halving = 0;
             halving < 6 && !KeepsArcRule(first, last, span.bezier, span.u, &worst); ++halving) {
          d = halving == 5 ? 0.0 : d / 2.0;
          span.bezier.b[1] = a0 + d * t1;
          span.bezier.b[2] = a3 + d * t2;
          shortened = true;
        }
        if (shortened) ++*repaired;
      }
      out->push_back(std::move(span));
      return;
    }
    if (o_.max_arc_ratio > 0 && span.u.size() == last - first + 1) {
      // Count the cubics that met the tolerance but not the rule between samples.
      Index ignored = 0;
      if (MaxError(first, last, span.bezier, span.u, &ignored) <= tol2_ &&
          !KeepsArcRule(first, last, span.bezier, span.u, &ignored)) {
        ++*repaired;
      }
    }
    worst = std::clamp(worst, first + 1, last - 1);
    const Vec center = Direction(worst, 0, n_ - 1, +1);
    FitCubic(first, worst, t1, -center, out, repaired);
    FitCubic(worst, last, center, t2, out, repaired);
  }

  // Greedy: join each segment with the next while one cubic meets the tolerance.
  void Merge(size_t from) {
    std::vector<Span> merged(segments_.begin() + static_cast<long>(from), segments_.end());
    segments_.resize(from);
    std::vector<Span> out;
    for (Span& s : merged) {
      if (!out.empty()) {
        Span joined;
        Index worst = 0;
        if (s.last - out.back().first <= 2 * kChunk &&
            TryFit(out.back().first, s.last, out.back().tangent_in, s.tangent_out, &joined,
                   &worst)) {
          out.back() = std::move(joined);
          continue;
        }
      }
      out.push_back(std::move(s));
    }
    segments_.insert(segments_.end(), out.begin(), out.end());
  }

  // Pieces longer than this (in samples) are fitted in chunks, and merges stop at twice
  // it: one segment per 4096 samples at most costs nothing, passes over every sample do.
  static constexpr Index kChunk = 4096;

  const Eigen::MatrixX3d& p_;  // #samples by 3
  const Eigen::Map<const Eigen::VectorXd> t_;
  const SegmentPathOptions& o_;
  const Index n_;
  const double tol2_;
  Eigen::Matrix3Xd pts_;            // the samples, a column each (contiguous)
  Eigen::VectorXd cumulative_;      // chord length (or time) from the first sample
  Eigen::Matrix3Xd anchors_;        // see Anchor()
  Eigen::VectorXd center_weights_;  // see the constructor
  double slope_norm_ = 1.0;
  std::vector<Span> segments_;
  int repaired_ = 0;  // see PathSegmentation::repaired_segments
};

}  // namespace

Status SegmentPathOptions::Validate() const {
  auto invalid = [](const std::string& what) { return Status(ErrorCode::kInvalidArgument, what); };
  if (!(tolerance_mm > 0) || !std::isfinite(tolerance_mm))
    return invalid("tolerance_mm must be positive");
  if (noise_sigma_mm && (!(*noise_sigma_mm > 0) || !std::isfinite(*noise_sigma_mm)))
    return invalid("noise_sigma_mm, when given, must be a finite positive number of mm");
  if (max_reparameterizations < 0 || max_reparameterizations > 1000)
    return invalid("max_reparameterizations must be from 0 to 1000");
  if (!(reparameterize_below >= 1.0) || !std::isfinite(reparameterize_below))
    return invalid("reparameterize_below must be a finite number of at least 1");
  if (anchor_half_window < 0 || anchor_half_window > 1000)
    return invalid("anchor_half_window must be from 0 to 1000 samples");
  if (!(corner_cosine >= -1.0 && corner_cosine <= 1.0))
    return invalid("corner_cosine must be in [-1, 1]");
  if (!(max_arc_ratio >= 0) || !std::isfinite(max_arc_ratio))
    return invalid("max_arc_ratio must be finite and >= 0 (0 turns the check off)");
  if (!(max_handle_ratio >= 0) || !std::isfinite(max_handle_ratio))
    return invalid("max_handle_ratio must be finite and >= 0 (0: no cap)");
  return Status::Ok();
}

Result<PathSegmentation> SegmentPath(const Eigen::MatrixX3d& samples,
                                     const std::vector<double>& times,
                                     const SegmentPathOptions& options) {
  if (samples.rows() < 2)
    return Status(ErrorCode::kInvalidArgument, "a path needs at least two samples");
  if (static_cast<Eigen::Index>(times.size()) != samples.rows())
    return Status(ErrorCode::kInvalidArgument, "one time per sample is needed");
  if (!samples.allFinite())
    return Status(ErrorCode::kInvalidArgument, "samples must be finite (gaps removed)");
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  for (size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1]))
      return Status(ErrorCode::kInvalidArgument, "sample times must increase");
  }
  return Segmenter(samples, times, options).Run();
}

}  // namespace mocap
