#include "mocap/clean/fill.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

namespace mocap {

const char* FillMethodName(FillMethod method) {
  switch (method) {
    case FillMethod::kRigid:
      return "rigid";
    case FillMethod::kSpaceTime:
      return "space_time";
    case FillMethod::kPca:
      return "pca";
  }
  return "?";
}

namespace {

constexpr int kLocalFrames =
    10;  // nearest frames each side for the marker's coordinates in the partners' frame

// The marker's track with some rows hidden: a stretch of valid samples punched out to try
// a fill method where the truth is known.
struct MarkerView {
  const Track& track;
  FrameRange hidden{0, -1};
  bool Valid(int64_t r) const { return (r < hidden.first || r > hidden.last) && track.IsValid(r); }
  Eigen::Vector3d Row(int64_t r) const { return track.positions_mm.row(r).transpose(); }
  int64_t FrameCount() const { return track.FrameCount(); }
};

// Up to `n` valid rows next to the gap, contiguous with it: before row `a` or after row
// `b`, in increasing order.
std::vector<int64_t> RowsBefore(const MarkerView& v, int64_t a, int n) {
  std::vector<int64_t> rows;
  for (int64_t r = a - 1; r >= 0 && static_cast<int>(rows.size()) < n && v.Valid(r); --r)
    rows.push_back(r);
  std::reverse(rows.begin(), rows.end());
  return rows;
}
std::vector<int64_t> RowsAfter(const MarkerView& v, int64_t b, int n) {
  std::vector<int64_t> rows;
  for (int64_t r = b + 1; r < v.FrameCount() && static_cast<int>(rows.size()) < n && v.Valid(r);
       ++r)
    rows.push_back(r);
  return rows;
}

// The value and rate (per row) at row `at` of the least-squares polynomial of degree
// min(max_degree, points - 1) through (rows, values).
struct EndState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};
EndState LocalPolynomial(const std::vector<int64_t>& rows,
                         const std::vector<Eigen::Vector3d>& values, int64_t at, int max_degree) {
  EndState e;
  const int n = static_cast<int>(rows.size());
  const int degree = std::min(max_degree, n - 1);
  if (degree <= 0) {
    for (const Eigen::Vector3d& v : values) e.p += v;
    if (n > 0) e.p /= n;
    return e;
  }
  Eigen::MatrixXd a(n, degree + 1);
  Eigen::MatrixXd y(n, 3);
  for (int i = 0; i < n; ++i) {
    const double x = static_cast<double>(rows[static_cast<size_t>(i)] - at);
    double power = 1.0;
    for (int d = 0; d <= degree; ++d, power *= x) a(i, d) = power;
    y.row(i) = values[static_cast<size_t>(i)].transpose();
  }
  const Eigen::MatrixXd c = a.colPivHouseholderQr().solve(y);
  e.p = c.row(0).transpose();
  e.v = c.row(1).transpose();
  return e;
}

// The cubic Bezier of a Hermite from (p0, v0) to (p1, v1) over `span` rows, its handles
// bounded by `max_handle`, at fraction u.
struct Hermite {
  Eigen::Vector3d c0, c1, c2, c3;
  Hermite(const EndState& a, const EndState& b, double span, double max_handle) : c0(a.p), c3(b.p) {
    Eigen::Vector3d h0 = a.v * span / 3.0, h1 = b.v * span / 3.0;
    if (h0.norm() > max_handle) h0 *= max_handle / h0.norm();
    if (h1.norm() > max_handle) h1 *= max_handle / h1.norm();
    c1 = c0 + h0;
    c2 = c3 - h1;
  }
  Eigen::Vector3d At(double u) const {
    const double w = 1.0 - u;
    return w * w * w * c0 + 3.0 * w * w * u * c1 + 3.0 * w * u * u * c2 + u * u * u * c3;
  }
};

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

Eigen::Vector3d Row(const Track& t, int64_t r) { return t.positions_mm.row(r).transpose(); }

// A rigid placement: current = rotation * reference + translation.
struct Placement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_mm = 0.0;  // how far the partners are from the placed reference
};

class PartnerSet {
 public:
  PartnerSet(const Take& take, std::vector<int> partners, int64_t reference_row)
      : take_(take), partners_(std::move(partners)) {
    reference_ = Positions(reference_row);
  }
  const std::vector<int>& partners() const { return partners_; }
  // The second principal extent (RMS, mm) of the partners at the reference row.
  double Spread() const {
    const Eigen::Matrix3Xd centred = reference_.colwise() - reference_.rowwise().mean();
    Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
    return svd.singularValues()(1) / std::sqrt(static_cast<double>(reference_.cols()));
  }
  Placement At(int64_t row) const {
    const Eigen::Matrix3Xd current = Positions(row);
    const Eigen::Matrix4d m = Eigen::umeyama(reference_, current, false);
    Placement p;
    p.rotation = m.topLeftCorner<3, 3>();
    p.translation = m.topRightCorner<3, 1>();
    const Eigen::Matrix3Xd placed = (p.rotation * reference_).colwise() + p.translation;
    p.rms_mm = std::sqrt((placed - current).squaredNorm() / static_cast<double>(current.cols()));
    return p;
  }

 private:
  Eigen::Matrix3Xd Positions(int64_t row) const {
    Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(partners_.size()));
    for (size_t j = 0; j < partners_.size(); ++j)
      m.col(static_cast<Eigen::Index>(j)) =
          Row(take_.tracks[static_cast<size_t>(partners_[j])], row);
    return m;
  }
  const Take& take_;
  std::vector<int> partners_;
  Eigen::Matrix3Xd reference_;
};

// RMS distance of `values` at `rows` from their least-squares line in the row.
double LineRms(const std::vector<int64_t>& rows, const std::vector<Eigen::Vector3d>& values) {
  if (rows.size() < 3) return 0.0;
  const EndState e = LocalPolynomial(rows, values, rows.front(), 1);
  double sum2 = 0.0;
  for (size_t i = 0; i < rows.size(); ++i) {
    sum2 += (values[i] - (e.p + e.v * static_cast<double>(rows[i] - rows.front()))).squaredNorm();
  }
  return std::sqrt(sum2 / static_cast<double>(rows.size()));
}

// How many of the most rigid candidates the search for a set that is not collinear looks at.
constexpr size_t kSpreadCandidates = 12;

// The velocity weights a space-time fill tries: 1 keeps the ends' velocities, 0 is the
// straight line at uniform speed, 0.5 between.
constexpr double kVelocityWeights[] = {1.0, 0.5, 0.0};

// The marker tracks other than k by the robust spread of their distance to `marker` over
// the frames both are seen (1.4826 times the median absolute deviation of up to 2000 of
// them, evenly spread), most rigid first; without those seen with it on fewer than three
// frames, and those whose distance varies by less than `derived_mm` (max - min over every
// such frame: points computed from the marker) where another's spreads by 1000 times that.
std::vector<std::pair<double, int>> RankDonors(const Take& take, int k, const Track& marker,
                                               double derived_mm) {
  std::vector<std::pair<double, int>> ranking;
  std::vector<std::pair<double, size_t>> ranges;  // max - min of the distance, per ranked
  const int64_t frames = marker.FrameCount();
  std::vector<int64_t> rows;
  for (int64_t r = 0; r < frames; ++r) {
    if (marker.IsValid(r)) rows.push_back(r);
  }
  const size_t stride = std::max<size_t>(1, rows.size() / 2000);
  std::vector<double> sampled;
  for (size_t j = 0; j < take.tracks.size(); ++j) {
    const Track& t = take.tracks[j];
    if (static_cast<int>(j) == k || !t.IsMarker() || t.FrameCount() != frames) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    sampled.clear();
    for (size_t i = 0; i < rows.size(); ++i) {
      if (!t.IsValid(rows[i])) continue;
      const double d = (Row(t, rows[i]) - Row(marker, rows[i])).norm();
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      if (i % stride == 0) sampled.push_back(d);
    }
    if (sampled.size() < 3) continue;
    ranges.emplace_back(hi - lo, ranking.size());
    auto median = [](std::vector<double>& x) {
      std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
      return x[x.size() / 2];
    };
    const double m = median(sampled);
    for (double& x : sampled) x = std::abs(x - m);
    ranking.emplace_back(1.4826 * median(sampled), static_cast<int>(j));
  }
  // Where every distance holds exactly (a made-up body, a take of computed points only)
  // nothing tells a computed point from a marker: only beside a marker that moves on the
  // body (its robust spread 1000 times derived_mm) does an exactly held distance give one
  // away.
  double widest = 0.0;  // robust: a spike of one marker does not make the body move
  for (const auto& [spread, j] : ranking) widest = std::max(widest, spread);
  if (widest >= 1000.0 * derived_mm) {
    std::vector<std::pair<double, int>> kept;
    for (const auto& [range, i] : ranges) {
      if (!(range < derived_mm)) kept.push_back(ranking[i]);
    }
    ranking = std::move(kept);
  }
  std::sort(ranking.begin(), ranking.end());
  return ranking;
}

class GapFiller {
 public:
  GapFiller(const Take& take, size_t k, const Track& marker, double sigma_mm, double tolerance_mm,
            const FillOptions& options)
      : take_(take),
        track_(marker),
        k_(static_cast<int>(k)),
        sigma_(sigma_mm),
        tolerance_(tolerance_mm),
        o_(options),
        space_time_rows_(options.max_gap_s * take.frame_rate_hz) {}

  GapFill Fill(const FrameRange& gap) const {
    GapFill f;
    f.rows = gap;
    Reasons why;
    std::vector<Candidate> candidates = Candidates(gap, &why);
    if (candidates.empty()) {
      f.refused = true;
      f.reason = why.Text(o_);
      return f;
    }
    TryOnTrials(gap, &candidates);
    // A PCA model that no stretch of the marker's own samples could test is not trusted.
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                    [](const Candidate& c) {
                                      return c.method == FillMethod::kPca && c.own_rows == 0;
                                    }),
                     candidates.end());
    if (candidates.empty()) {
      f.refused = true;
      f.reason = "pca: no stretch of the marker's own samples as long as the gap to try it on";
      return f;
    }
    const size_t best = Choose(gap, candidates);
    const Candidate& chosen = candidates[best];
    f.method = chosen.method;
    f.velocity_weight = chosen.method == FillMethod::kSpaceTime ? chosen.weight : 0.0;
    if (chosen.method != FillMethod::kSpaceTime) f.partners = chosen.donors;
    if (chosen.method == FillMethod::kRigid) f.rigid_rms_mm = chosen.rigid_rms;
    if (chosen.own_rows > 0)
      f.expected_error_mm = std::sqrt(chosen.own_sum2 / static_cast<double>(chosen.own_rows));
    f.reason = Note(candidates, best, why);
    f.positions_mm = chosen.fill;
    return f;
  }

 private:
  struct Candidate {
    explicit Candidate(FillMethod m, double w = 0.0) : method(m), weight(w) {}
    FillMethod method;
    double weight = 0.0;      // space-time: the velocity weight; pca: the variance kept
    std::vector<int> donors;  // rigid, pca
    double rigid_rms = 0.0;   // rigid
    Eigen::MatrixX3d fill;
    double sum2 = 0.0;      // on the stretches every candidate could fill
    double own_sum2 = 0.0;  // on the stretches this one could fill
    int64_t own_rows = 0;
    double stand_out = 0.0;
  };
  // Why each method was not a candidate ("off" when switched off).
  struct Reasons {
    std::string rigid = "off", pca = "off", space_time = "off";
    std::string Text(const FillOptions& o) const {
      std::string t;
      if (o.rigid) t += "rigid: " + rigid + "; ";
      if (o.pca) t += "pca: " + pca + "; ";
      return t + "space_time: " + space_time;
    }
  };
  mutable int64_t common_rows_ = 0;  // set by TryOnTrials (Fill is the only caller)

  bool AtEnd(const FrameRange& gap) const {
    return gap.first == 0 || gap.last == track_.FrameCount() - 1;
  }

  // Rigid (where partners pass), pca (where donors are visible), and the three space-time
  // weights (interior gaps up to max_gap_s), in that order of preference.
  std::vector<Candidate> Candidates(const FrameRange& gap, Reasons* why) const {
    std::vector<Candidate> candidates;
    const MarkerView real{track_};
    const bool at_end = AtEnd(gap);
    const bool donors_may = !at_end || o_.fill_ends;
    const bool long_gap = static_cast<double>(gap.size()) > space_time_rows_ + 1e-9;
    if (o_.rigid && donors_may) {
      Candidate c(FillMethod::kRigid, 1.0);
      if (ChoosePartners(gap, &c.donors, &c.fill, &c.rigid_rms, &why->rigid))
        candidates.push_back(std::move(c));
      // Past max_gap_s, where no space-time fill competes: also the take's three most rigid
      // donors (their distance spreading by at most 4 max_local_rms_mm over the take), not
      // held to max_local_rms_mm around the gap, their placements from both ends blended
      // linearly (the trials judge them; a step in rate at the ends of at most the marker's
      // drift on them).
      Candidate plain(FillMethod::kRigid, 0.0);
      plain.donors = RankedSet(gap, gap.first - 3, gap.last + 3, 4.0 * o_.max_local_rms_mm);
      if (long_gap && !plain.donors.empty()) {
        plain.donors.resize(3);
        std::string ignored;
        if (Rigid(real, gap, plain.donors, &plain.fill, &plain.rigid_rms, &ignored, plain.weight))
          candidates.push_back(std::move(plain));
      }
    }
    // Two PCA models: the options' (its leading components) and every component the data
    // holds (exact where the body is rigid, wild where the gap leaves the frames it learnt).
    std::vector<int> donors;
    if (o_.pca && donors_may && PcaDonors(gap, &donors, &why->pca)) {
      for (double variance : {o_.pca_model.variance_kept, 1.0}) {
        Candidate c(FillMethod::kPca, variance);
        c.donors = donors;
        if (Pca(real, gap, c.donors, variance, &c.fill, &why->pca))
          candidates.push_back(std::move(c));
        if (o_.pca_model.variance_kept >= 1.0) break;
      }
    }
    if (!o_.space_time) return candidates;
    if (at_end) {
      why->space_time = "nothing is extrapolated past the take's ends";
    } else if (long_gap) {
      why->space_time = "the gap is longer than max_gap_s";
    } else {
      for (double w : kVelocityWeights) {
        Candidate c(FillMethod::kSpaceTime, w);
        if (SpaceTime(real, gap, w, &c.fill, &why->space_time)) candidates.push_back(std::move(c));
      }
    }
    return candidates;
  }

  bool Redo(const Candidate& c, const MarkerView& view, const FrameRange& trial,
            Eigen::MatrixX3d* m) const {
    std::string ignored;
    double rms = 0.0;
    switch (c.method) {
      case FillMethod::kRigid:
        return Rigid(view, trial, c.donors, m, &rms, &ignored, c.weight);
      case FillMethod::kPca:
        return Pca(view, trial, c.donors, c.weight, m, &ignored);
      case FillMethod::kSpaceTime:
        return SpaceTime(view, trial, c.weight, m, &ignored);
    }
    return false;
  }

  // Each candidate redone on stretches of the marker's own samples next to the gap, as
  // long as it, where the truth is known: its own error where it could be made (its
  // expected error), and the error on the stretches every candidate could fill (which
  // decides).
  void TryOnTrials(const FrameRange& gap, std::vector<Candidate>* candidates) const {
    common_rows_ = 0;
    for (const auto& [trial, hidden] : Trials(gap)) {
      const MarkerView view{track_, hidden};
      std::vector<double> sums(candidates->size(), -1.0);
      for (size_t i = 0; i < candidates->size(); ++i) {
        Candidate& c = (*candidates)[i];
        Eigen::MatrixX3d m;
        if (!Redo(c, view, trial, &m)) continue;
        double sum2 = 0.0;
        for (int64_t r = 0; r < trial.size(); ++r)
          sum2 += (m.row(r).transpose() - view.Row(trial.first + r)).squaredNorm();
        sums[i] = sum2;
        c.own_sum2 += sum2;
        c.own_rows += trial.size();
      }
      if (std::any_of(sums.begin(), sums.end(), [](double x) { return x < 0; })) continue;
      for (size_t i = 0; i < candidates->size(); ++i) (*candidates)[i].sum2 += sums[i];
      common_rows_ += trial.size();
    }
  }

  // The candidate that misses the trials least; a short fill that would stand out as a
  // spike goes behind those that do not; without trials the order of preference decides.
  size_t Choose(const FrameRange& gap, std::vector<Candidate>& candidates) const {
    const MarkerView real{track_};
    for (Candidate& c : candidates) c.stand_out = StandOut(real, gap, c.fill);
    size_t best = 0;
    auto better = [&](size_t c) {
      const Candidate &x = candidates[c], &y = candidates[best];
      const bool c_out = x.stand_out > 0, best_out = y.stand_out > 0;
      if (c_out != best_out) return !c_out;
      if (c_out) return x.stand_out < y.stand_out;
      // (A gain under 0.01 mm RMS is a tie: the order of preference keeps it.)
      return common_rows_ > 0 && x.sum2 + 1e-4 * static_cast<double>(common_rows_) < y.sum2;
    };
    for (size_t c = 1; c < candidates.size(); ++c) best = better(c) ? c : best;
    return best;
  }

  // Why the chosen fill is not the first method's (empty when it is).
  std::string Note(const std::vector<Candidate>& candidates, size_t best,
                   const Reasons& why) const {
    const Candidate& first = candidates[0];
    const Candidate& chosen = candidates[best];
    if (first.method != FillMethod::kRigid) return o_.rigid ? "rigid: " + why.rigid : "";
    if (best == 0) return "";
    char text[200];
    if (first.stand_out > 0) {
      std::snprintf(text, sizeof(text),
                    "rigid would stand out as a spike (%.2f mm beyond the spike threshold, "
                    "%.2f mm, from its neighbours' quadratic)",
                    first.stand_out, *o_.spike_threshold_mm);
    } else {
      const double n = static_cast<double>(std::max<int64_t>(1, common_rows_));
      std::snprintf(
          text, sizeof(text), "rigid missed the marker's own samples by %.2f mm RMS, %s by %.2f",
          std::sqrt(first.sum2 / n), FillMethodName(chosen.method), std::sqrt(chosen.sum2 / n));
    }
    return text;
  }

  // Stretches as long as the gap, with `end_frames` valid rows on both sides of each: up to
  // trials_per_side before the gap and as many after, one after another outwards from it,
  // where the marker has them; each with the rows hidden to try it (the stretch, and for a
  // gap at a take's end everything between the stretch and that end, so that the trial is
  // filled from one side as the gap is).
  std::vector<std::pair<FrameRange, FrameRange>> Trials(const FrameRange& gap) const {
    const int64_t n = gap.size(), e = std::max(2, o_.end_frames), frames = track_.FrameCount();
    const bool at_start = gap.first == 0, at_finish = gap.last == frames - 1;
    std::vector<std::pair<FrameRange, FrameRange>> trials;
    auto valid = [&](int64_t from, int64_t to) {
      if (from < 0 || to >= frames) return false;
      for (int64_t r = from; r <= to; ++r) {
        if (!track_.IsValid(r)) return false;
      }
      return true;
    };
    for (int64_t k = 1; k <= o_.trials_per_side; ++k) {
      const int64_t step = k * (e + n);
      if (!at_start && valid(gap.first - step - e, gap.first - 1)) {
        const FrameRange t{gap.first - step, gap.first - step + n - 1};
        trials.emplace_back(t, at_finish ? FrameRange{t.first, frames - 1} : t);
      }
      if (!at_finish && valid(gap.last + 1, gap.last + step + e)) {
        const FrameRange t{gap.last + step - n + 1, gap.last + step};
        trials.emplace_back(t, at_start ? FrameRange{0, t.last} : t);
      }
    }
    return trials;
  }

  // How far beyond the spike threshold the fill's furthest point lies from the quadratic
  // through the marker's valid neighbours (up to 4 a side, at least 2): 0 when it does not
  // stand out, when the gap is longer than kSpikeCheckRows, or without a threshold.
  double StandOut(const MarkerView& v, const FrameRange& gap, const Eigen::MatrixX3d& fill) const {
    if (!o_.spike_threshold_mm || gap.size() > kSpikeCheckRows) return 0.0;
    const std::vector<int64_t> before = RowsBefore(v, gap.first, 4),
                               after = RowsAfter(v, gap.last, 4);
    if (before.size() < 2 || after.size() < 2) return 0.0;
    std::vector<int64_t> rows = before;
    rows.insert(rows.end(), after.begin(), after.end());
    std::vector<Eigen::Vector3d> values;
    for (int64_t r : rows) values.push_back(v.Row(r));
    double worst = 0.0;
    for (int64_t i = 0; i < gap.size(); ++i) {
      const Eigen::Vector3d p = LocalPolynomial(rows, values, gap.first + i, 2).p;
      worst = std::max(worst, (fill.row(i).transpose() - p).norm() - *o_.spike_threshold_mm);
    }
    return worst;
  }

  // How far from the gap's chord the ends' motion explains a fill point to be: the chord,
  // half the distance the faster end covers over the gap, three tolerances.
  double ChordBound(const MarkerView& v, const FrameRange& gap, const EndState& before,
                    const EndState& after) const {
    const double span = static_cast<double>(gap.size() + 1);
    const double speed = std::max(before.v.norm(), after.v.norm());
    return (v.Row(gap.last + 1) - v.Row(gap.first - 1)).norm() + 0.5 * speed * span +
           3.0 * tolerance_;
  }
  bool PassesChordCheck(const MarkerView& v, const FrameRange& gap, const Eigen::MatrixX3d& fill,
                        double bound, std::string* why) const {
    const Eigen::Vector3d a = v.Row(gap.first - 1), b = v.Row(gap.last + 1);
    for (Eigen::Index i = 0; i < fill.rows(); ++i) {
      const double d = DistanceToSegment(fill.row(i).transpose(), a, b);
      if (!(d <= bound)) {
        *why = "a fill point " + std::to_string(static_cast<int>(std::lround(d))) +
               " mm from the gap's chord, more than the " +
               std::to_string(static_cast<int>(std::lround(bound))) + " mm the motion explains";
        return false;
      }
    }
    return true;
  }

  EndState Ends(const MarkerView& v, const std::vector<int64_t>& rows, int64_t at,
                int degree) const {
    std::vector<Eigen::Vector3d> values;
    for (int64_t r : rows) values.push_back(v.Row(r));
    return LocalPolynomial(rows, values, at, degree);
  }

  bool SpaceTime(const MarkerView& v, const FrameRange& gap, double weight, Eigen::MatrixX3d* out,
                 std::string* why) const {
    const std::vector<int64_t> before = RowsBefore(v, gap.first, o_.end_frames),
                               after = RowsAfter(v, gap.last, o_.end_frames);
    if (before.empty() || after.empty()) {
      *why = "no valid frame on one side";
      return false;
    }
    EndState a = Ends(v, before, gap.first - 1, 2), b = Ends(v, after, gap.last + 1, 2);
    const double span = static_cast<double>(gap.size() + 1);
    // The chord's uniform rate: the velocity of a side with a single frame, and what the
    // weight blends the ends' velocities toward.
    const Eigen::Vector3d chord_rate = (b.p - a.p) / span;
    if (before.size() < 2) a.v = chord_rate;
    if (after.size() < 2) b.v = chord_rate;
    const EndState a_used{a.p, weight * a.v + (1.0 - weight) * chord_rate},
        b_used{b.p, weight * b.v + (1.0 - weight) * chord_rate};
    const Hermite h(a_used, b_used, span,
                    o_.handle_chord_factor * (b.p - a.p).norm() + 3.0 * sigma_);
    Eigen::MatrixX3d fill(gap.size(), 3);
    for (int64_t i = 0; i < gap.size(); ++i)
      fill.row(i) = h.At(static_cast<double>(i + 1) / span).transpose();
    if (!PassesChordCheck(v, gap, fill, ChordBound(v, gap, a, b), why)) return false;
    *out = std::move(fill);
    return true;
  }

  // Markers valid at every frame around and in the gap, by the spread of their distance to
  // this marker around it; then the largest set of the most rigid ones (at most
  // max_partners, at least min_partners) that is not collinear and rigid with the marker.
  bool ChoosePartners(const FrameRange& gap, std::vector<int>* partners, Eigen::MatrixX3d* fill,
                      double* rms, std::string* why) const {
    const MarkerView v{track_};
    const int context =
        std::clamp(static_cast<int>(gap.size()), o_.context_min_frames, o_.context_max_frames);
    const std::vector<int64_t> before = RowsBefore(v, gap.first, context),
                               after = RowsAfter(v, gap.last, context);
    std::vector<int64_t> around = before;
    around.insert(around.end(), after.begin(), after.end());
    if (around.size() < 3) {
      *why = "too few valid frames around the gap";
      return false;
    }
    // Partners must be valid through the gap and the few frames next to it; around it, the
    // frames where they are valid count.
    const int64_t near = 3;
    const int64_t from = std::max<int64_t>(0, gap.first - near),
                  to = std::min(track_.FrameCount() - 1, gap.last + near);
    std::vector<std::pair<double, int>> candidates;
    for (size_t j = 0; j < take_.tracks.size(); ++j) {
      const Track& t = take_.tracks[j];
      if (static_cast<int>(j) == k_ || !t.IsMarker() || Derived(static_cast<int>(j))) continue;
      bool valid = true;
      for (int64_t r = from; r <= to && valid; ++r) valid = t.IsValid(r);
      if (!valid) continue;
      double sum = 0.0, sum2 = 0.0, n = 0.0;
      for (int64_t r : around) {
        if (!t.IsValid(r)) continue;
        const double d = (Row(t, r) - v.Row(r)).norm();
        sum += d;
        sum2 += d * d;
        n += 1.0;
      }
      if (n < 3.0) continue;
      candidates.emplace_back(std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))),
                              static_cast<int>(j));
    }
    if (static_cast<int>(candidates.size()) < o_.min_partners) {
      *why = "fewer than " + std::to_string(o_.min_partners) + " markers valid through the gap";
      return false;
    }
    std::sort(candidates.begin(), candidates.end());
    const double limit = o_.max_local_rms_mm + 3.0 * sigma_;
    // The sets tried: the most rigid `count` candidates, for count from max_partners down
    // to min_partners; then, if every one failed, the most rigid set that is not collinear.
    std::vector<std::vector<int>> sets;
    for (int count = std::min<int>(o_.max_partners, static_cast<int>(candidates.size()));
         count >= o_.min_partners; --count) {
      std::vector<int> ids;
      for (int i = 0; i < count; ++i) ids.push_back(candidates[static_cast<size_t>(i)].second);
      sets.push_back(std::move(ids));
    }
    std::vector<int> spread_out = SpreadOutSet(candidates, gap);
    if (!spread_out.empty() && std::find(sets.begin(), sets.end(), spread_out) == sets.end())
      sets.push_back(std::move(spread_out));
    // The most rigid over the whole take (the ranking), where the local spread misleads.
    std::vector<int> ranked = RankedSet(gap, from, to);
    if (!ranked.empty() && std::find(sets.begin(), sets.end(), ranked) == sets.end())
      sets.push_back(std::move(ranked));
    // A set made but less rigid than the limit competes on the trials when another method
    // does too (the least rigid of those made, within twice the limit).
    std::vector<int> loose_ids;
    Eigen::MatrixX3d loose_fill;
    double loose_rms = 2.0 * limit;
    for (const std::vector<int>& ids : sets) {
      Eigen::MatrixX3d m;
      if (!Rigid(v, gap, ids, &m, rms, why)) continue;
      if (!(*rms <= limit)) {
        char text[128];
        std::snprintf(text, sizeof(text),
                      "the partners are not rigid with the marker (%.2f mm RMS, more than %.2f)",
                      *rms, limit);
        *why = text;
        if (*rms < loose_rms) loose_ids = ids, loose_fill = std::move(m), loose_rms = *rms;
        continue;
      }
      *partners = ids;
      *fill = std::move(m);
      return true;
    }
    if (loose_ids.empty() || !(o_.pca || o_.space_time)) return false;
    *partners = std::move(loose_ids);
    *fill = std::move(loose_fill);
    *rms = loose_rms;
    return true;
  }

  // The three or four most rigid markers of the ranking valid on rows from..to that are not
  // collinear (the most rigid three that are, then a fourth that keeps them so), of those
  // whose distance to the marker spreads by at most max_spread_mm over the take.
  std::vector<int> RankedSet(const FrameRange& gap, int64_t from, int64_t to,
                             double max_spread_mm = std::numeric_limits<double>::infinity()) const {
    std::vector<std::pair<double, int>> valid;
    for (const auto& p : Ranking()) {
      if (valid.size() >= kSpreadCandidates || !(p.first <= max_spread_mm)) break;
      if (AllValid({p.second}, from, to)) valid.push_back(p);
    }
    return SpreadOutSet(valid, gap);
  }

  // The most rigid set that is not collinear: of the first kSpreadCandidates candidates
  // (sorted, most rigid first), the three whose least rigid is the most rigid possible with
  // a spread of at least min_spread_mm at the frame next to the gap, then the most rigid
  // others of them that keep the spread, up to max_partners. Empty when there is no such
  // three, or fewer than min_partners. Where a segment's most rigid markers lie on a line
  // (three along a shank, a dense cluster), markers off it still carry the rotation about
  // it.
  std::vector<int> SpreadOutSet(const std::vector<std::pair<double, int>>& candidates,
                                const FrameRange& gap) const {
    const int64_t row = gap.first > 0 ? gap.first - 1 : gap.last + 1;
    const size_t m = std::min(candidates.size(), kSpreadCandidates);
    if (row >= track_.FrameCount() || m < 3 || o_.max_partners < 3) return {};
    auto spread = [&](std::vector<int> ids) {
      return PartnerSet(take_, std::move(ids), row).Spread() >= o_.min_spread_mm;
    };
    for (size_t l = 2; l < m; ++l) {
      for (size_t j = 1; j < l; ++j) {
        for (size_t i = 0; i < j; ++i) {
          std::vector<int> ids{candidates[i].second, candidates[j].second, candidates[l].second};
          if (!spread(ids)) continue;
          for (size_t c = 0; c < m && static_cast<int>(ids.size()) < o_.max_partners; ++c) {
            if (c == i || c == j || c == l) continue;
            std::vector<int> with = ids;
            with.push_back(candidates[c].second);
            if (spread(with))
              ids = std::move(with);  // (the spread is an RMS: a point on the line lowers it)
          }
          if (static_cast<int>(ids.size()) < o_.min_partners) return {};
          return ids;
        }
      }
    }
    return {};
  }

  // The marker carried through `gap` by the partners `ids`; `rms` receives how rigid they
  // are with it (its coordinates in their frame against a line in time, each side) and
  // among themselves during the gap.
  bool Rigid(const MarkerView& v, const FrameRange& gap, const std::vector<int>& ids,
             Eigen::MatrixX3d* out, double* rms, std::string* why,
             double velocity_weight = 1.0) const {
    const int context =
        std::clamp(static_cast<int>(gap.size()), o_.context_min_frames, o_.context_max_frames);
    std::vector<int64_t> before = RowsBefore(v, gap.first, context),
                         after = RowsAfter(v, gap.last, context);
    auto partners_valid = [&](int64_t r) {
      for (int id : ids) {
        if (!take_.tracks[static_cast<size_t>(id)].IsValid(r)) return false;
      }
      return true;
    };
    for (int64_t r = gap.first; r <= gap.last; ++r) {
      if (!partners_valid(r)) {
        *why = "a partner has a gap";
        return false;
      }
    }
    // Around the gap, the frames where every partner is valid; the ones next to the gap
    // must be (they anchor the fill's ends).
    if ((!before.empty() && !partners_valid(before.back())) ||
        (!after.empty() && !partners_valid(after.front()))) {
      *why = "a partner has a gap";
      return false;
    }
    before.erase(
        std::remove_if(before.begin(), before.end(), [&](int64_t r) { return !partners_valid(r); }),
        before.end());
    after.erase(
        std::remove_if(after.begin(), after.end(), [&](int64_t r) { return !partners_valid(r); }),
        after.end());
    if (before.size() + after.size() < 3) {
      *why = "too few valid frames around the gap";
      return false;
    }
    const PartnerSet set(take_, ids, before.empty() ? after.front() : before.back());
    if (set.Spread() < o_.min_spread_mm) {
      *why = "the most rigid partners are nearly collinear";
      return false;
    }
    auto local = [&](int64_t r) {
      const Placement p = set.At(r);
      return Eigen::Vector3d(p.rotation.transpose() * (v.Row(r) - p.translation));
    };
    std::vector<Eigen::Vector3d> local_before, local_after;
    for (int64_t r : before) local_before.push_back(local(r));
    for (int64_t r : after) local_after.push_back(local(r));
    *rms = std::max(LineRms(before, local_before), LineRms(after, local_after));
    std::vector<Placement> placements;
    for (int64_t r = gap.first; r <= gap.last; ++r) {
      placements.push_back(set.At(r));
      *rms = std::max(*rms, placements.back().rms_mm);
    }
    // The nearest kLocalFrames of a side.
    auto nearest = [](const std::vector<int64_t>& rows, const std::vector<Eigen::Vector3d>& values,
                      bool last) {
      const size_t n = std::min<size_t>(rows.size(), kLocalFrames);
      const long first = static_cast<long>(last ? rows.size() - n : 0);
      return std::make_pair(
          std::vector<int64_t>(rows.begin() + first, rows.begin() + first + static_cast<long>(n)),
          std::vector<Eigen::Vector3d>(values.begin() + first,
                                       values.begin() + first + static_cast<long>(n)));
    };
    Eigen::MatrixX3d fill(gap.size(), 3);
    if (!before.empty() && !after.empty()) {
      const auto [rb, vb] = nearest(before, local_before, true);
      const auto [ra, va] = nearest(after, local_after, false);
      EndState a = LocalPolynomial(rb, vb, gap.first - 1, 1),
               b = LocalPolynomial(ra, va, gap.last + 1, 1);
      const double span = static_cast<double>(gap.size() + 1);
      // The ends' rates in the partners' frame, blended toward the chord's (weight 0: the
      // placements from both ends blended linearly).
      const Eigen::Vector3d chord_rate = (b.p - a.p) / span;
      a.v = velocity_weight * a.v + (1.0 - velocity_weight) * chord_rate;
      b.v = velocity_weight * b.v + (1.0 - velocity_weight) * chord_rate;
      const Hermite h(a, b, span, o_.handle_chord_factor * (b.p - a.p).norm() + 3.0 * sigma_);
      for (int64_t i = 0; i < gap.size(); ++i) {
        const Placement& p = placements[static_cast<size_t>(i)];
        fill.row(i) =
            (p.rotation * h.At(static_cast<double>(i + 1) / span) + p.translation).transpose();
      }
      // The partners' own motion off their chords explains as much of the marker's.
      if (!DonorChordCheck(v, gap, ids, fill, why)) return false;
    } else {
      // At a take's end: the coordinates held at their value next to the gap.
      const bool after_only = before.empty();
      const auto [r, vals] = nearest(after_only ? after : before,
                                     after_only ? local_after : local_before, !after_only);
      const EndState e = LocalPolynomial(r, vals, after_only ? gap.last + 1 : gap.first - 1, 1);
      for (int64_t i = 0; i < gap.size(); ++i) {
        const Placement& p = placements[static_cast<size_t>(i)];
        fill.row(i) = (p.rotation * e.p + p.translation).transpose();
      }
    }
    *out = std::move(fill);
    return true;
  }

  // The other markers by the spread of their distance to this one over the take (robust:
  // 1.4826 times its median absolute deviation), most rigid first, without the points
  // computed from it (FillOptions::derived_spread_mm); computed when first asked.
  const std::vector<std::pair<double, int>>& Ranking() const {
    if (!ranking_) ranking_ = RankDonors(take_, k_, track_, o_.derived_spread_mm);
    return *ranking_;
  }
  bool Derived(int j) const {
    const std::vector<std::pair<double, int>>& r = Ranking();
    return std::none_of(r.begin(), r.end(), [j](const auto& p) { return p.second == j; });
  }

  // Rows `from` to `to` (clamped to the take) where every track of `ids` is valid.
  bool AllValid(const std::vector<int>& ids, int64_t from, int64_t to) const {
    from = std::max<int64_t>(0, from);
    to = std::min(track_.FrameCount() - 1, to);
    for (int id : ids) {
      const Track& t = take_.tracks[static_cast<size_t>(id)];
      for (int64_t r = from; r <= to; ++r) {
        if (!t.IsValid(r)) return false;
      }
    }
    return true;
  }

  // The PCA fill's donors: the most rigid markers of the ranking visible through the gap
  // and the frame each side, up to pca_max_donors, at least three.
  bool PcaDonors(const FrameRange& gap, std::vector<int>* donors, std::string* why) const {
    donors->clear();
    for (const auto& [spread, j] : Ranking()) {
      if (static_cast<int>(donors->size()) >= o_.pca_max_donors) break;
      if (AllValid({j}, gap.first - 1, gap.last + 1)) donors->push_back(j);
    }
    if (donors->size() >= 3) return true;
    *why = "fewer than 3 markers visible across the gap";
    return false;
  }

  // The marker through `gap` from a PCA model of it and `donors` (pca_fill.h), learnt on the
  // frames near the gap where the marker and every donor are seen, weighted toward the gap;
  // the model's miss at both ends (the marker's own samples less the model's) carried
  // across the gap by a Hermite, so that the fill meets the marker in position and rate.
  bool Pca(const MarkerView& v, const FrameRange& gap, const std::vector<int>& donors,
           double variance_kept, Eigen::MatrixX3d* out, std::string* why) const {
    if (!AllValid(donors, gap.first, gap.last)) {
      *why = "a donor has a gap";
      return false;
    }
    const double rate = take_.frame_rate_hz;
    const double sigma = std::max(o_.pca_time_sigma_s * rate, static_cast<double>(gap.size()));
    const int64_t reach = static_cast<int64_t>(std::min(o_.pca_window_s * rate, 4.0 * sigma));
    auto seen = [&](int64_t r) { return v.Valid(r) && AllValid(donors, r, r); };
    std::vector<int64_t> rows;
    for (int64_t r = std::max<int64_t>(0, gap.first - reach);
         r <= std::min(v.FrameCount() - 1, gap.last + reach); ++r) {
      if (seen(r)) rows.push_back(r);
    }
    const Eigen::Index d = static_cast<Eigen::Index>(donors.size()) * 3;
    if (static_cast<Eigen::Index>(rows.size()) < std::max<Eigen::Index>(10, d / 3 + 2)) {
      *why = "too few frames where the marker and its donors are seen";
      return false;
    }
    auto donor_row = [&](int64_t r) {
      Eigen::VectorXd x(d);
      for (size_t j = 0; j < donors.size(); ++j)
        x.segment<3>(3 * static_cast<Eigen::Index>(j)) =
            Row(take_.tracks[static_cast<size_t>(donors[j])], r);
      return x;
    };
    Eigen::MatrixXd samples(static_cast<Eigen::Index>(rows.size()), d + 3);
    Eigen::VectorXd weights(samples.rows());
    for (size_t i = 0; i < rows.size(); ++i) {
      const int64_t r = rows[i];
      const double off = static_cast<double>(r < gap.first ? gap.first - r : r - gap.last);
      samples.row(static_cast<Eigen::Index>(i)) << donor_row(r).transpose(), v.Row(r).transpose();
      weights(static_cast<Eigen::Index>(i)) = std::exp(-0.5 * (off / sigma) * (off / sigma));
    }
    PcaModelOptions model_options = o_.pca_model;
    model_options.variance_kept = variance_kept;
    Result<PcaModel> model = PcaModel::Learn(samples, weights, model_options);
    if (!model.ok()) {
      *why = model.status().message();
      return false;
    }
    auto miss_at = [&](const std::vector<int64_t>& side) {
      std::vector<int64_t> used;
      std::vector<Eigen::Vector3d> miss;
      for (int64_t r : side) {
        if (!AllValid(donors, r, r)) continue;
        used.push_back(r);
        miss.push_back(v.Row(r) - model->Predict(donor_row(r)));
      }
      return std::make_pair(used, miss);
    };
    const auto [rb, mb] = miss_at(RowsBefore(v, gap.first, kLocalFrames));
    const auto [ra, ma] = miss_at(RowsAfter(v, gap.last, kLocalFrames));
    if (rb.empty() && ra.empty()) {
      *why = "no frame next to the gap where the donors are seen";
      return false;
    }
    const double span = static_cast<double>(gap.size() + 1);
    EndState a = LocalPolynomial(rb, mb, gap.first - 1, 1),
             b = LocalPolynomial(ra, ma, gap.last + 1, 1);
    // At a take's end the miss is held at its value next to the gap.
    if (rb.empty()) a = EndState{b.p, Eigen::Vector3d::Zero()}, b.v.setZero();
    if (ra.empty()) b = EndState{a.p, Eigen::Vector3d::Zero()}, a.v.setZero();
    const Hermite h(a, b, span, o_.handle_chord_factor * (b.p - a.p).norm() + 3.0 * sigma_);
    Eigen::MatrixX3d fill(gap.size(), 3);
    for (int64_t i = 0; i < gap.size(); ++i) {
      fill.row(i) =
          (model->Predict(donor_row(gap.first + i)) + h.At(static_cast<double>(i + 1) / span))
              .transpose();
    }
    if (!rb.empty() && !ra.empty() && !DonorChordCheck(v, gap, donors, fill, why)) return false;
    *out = std::move(fill);
    return true;
  }

  // A fill carried by donors lies no further from the gap's chord than the motion at both
  // ends and the donors' own motion off their chords explain.
  bool DonorChordCheck(const MarkerView& v, const FrameRange& gap, const std::vector<int>& ids,
                       const Eigen::MatrixX3d& fill, std::string* why) const {
    double partner_bound = 0.0;
    for (int id : ids) {
      const Track& t = take_.tracks[static_cast<size_t>(id)];
      for (int64_t r = gap.first; r <= gap.last; ++r) {
        partner_bound = std::max(partner_bound, DistanceToSegment(Row(t, r), Row(t, gap.first - 1),
                                                                  Row(t, gap.last + 1)));
      }
    }
    const EndState ea = Ends(v, RowsBefore(v, gap.first, o_.end_frames), gap.first - 1, 2);
    const EndState eb = Ends(v, RowsAfter(v, gap.last, o_.end_frames), gap.last + 1, 2);
    return PassesChordCheck(v, gap, fill, ChordBound(v, gap, ea, eb) + partner_bound, why);
  }

  const Take& take_;
  const Track& track_;
  int k_;
  double sigma_, tolerance_;
  const FillOptions& o_;
  double space_time_rows_;  // the longest gap a space-time fill takes (rows)
  mutable std::optional<std::vector<std::pair<double, int>>> ranking_;
};

}  // namespace

Status FillOptions::Validate() const {
  auto invalid = [](const char* what) { return Status(ErrorCode::kInvalidArgument, what); };
  if (!(max_gap_s >= 0) || !std::isfinite(max_gap_s))
    return invalid("max_gap_s must be a finite number of seconds, >= 0");
  if (!(max_donor_gap_s >= 0) || !std::isfinite(max_donor_gap_s))
    return invalid("max_donor_gap_s must be a finite number of seconds, >= 0");
  if (pca_max_donors < 3 || pca_max_donors > 64)
    return invalid("pca_max_donors must be from 3 to 64");
  if (!(pca_window_s >= 0) || !std::isfinite(pca_window_s) || !(pca_time_sigma_s >= 0) ||
      !std::isfinite(pca_time_sigma_s))
    return invalid("pca_window_s and pca_time_sigma_s must be finite numbers of seconds, >= 0");
  if (Status s = pca_model.Validate(); !s.ok()) return s;
  if (!(derived_spread_mm >= 0) || !std::isfinite(derived_spread_mm))
    return invalid("derived_spread_mm must be a finite number of mm, >= 0");
  if (!(low_confidence_mm >= 0) || !std::isfinite(low_confidence_mm))
    return invalid("low_confidence_mm must be a finite number of mm, >= 0");
  if (min_partners < 3 || max_partners < min_partners || max_partners > 32)
    return invalid("partners: need 3 <= min_partners <= max_partners <= 32");
  if (context_min_frames < 1 || context_max_frames < context_min_frames ||
      context_max_frames > 100000)
    return invalid("context frames: need 1 <= context_min_frames <= context_max_frames <= 100000");
  if (!(max_local_rms_mm > 0) || !std::isfinite(max_local_rms_mm))
    return invalid("max_local_rms_mm must be a finite positive number of mm");
  if (!(min_spread_mm >= 0) || !std::isfinite(min_spread_mm))
    return invalid("min_spread_mm must be a finite number of mm, >= 0");
  if (end_frames < 1 || end_frames > 1000) return invalid("end_frames must be from 1 to 1000");
  if (trials_per_side < 1 || trials_per_side > 20)
    return invalid("trials_per_side must be from 1 to 20");
  if (!(handle_chord_factor > 0) || !std::isfinite(handle_chord_factor))
    return invalid("handle_chord_factor must be a finite positive number");
  if (spike_threshold_mm && !(*spike_threshold_mm > 0 && std::isfinite(*spike_threshold_mm)))
    return invalid("spike_threshold_mm, when given, must be a finite positive number of mm");
  return Status::Ok();
}

Result<std::vector<GapFill>> FillGaps(const Take& take, size_t k, double noise_sigma_mm,
                                      double tolerance_mm, const FillOptions& options) {
  if (k >= take.tracks.size()) return std::vector<GapFill>{};
  return FillGaps(take, k, take.tracks[k], noise_sigma_mm, tolerance_mm, options);
}

Result<std::vector<GapFill>> FillGaps(const Take& take, size_t k, const Track& track,
                                      double noise_sigma_mm, double tolerance_mm,
                                      const FillOptions& options) {
  if (Status valid = options.Validate(); !valid.ok()) return valid;
  std::vector<GapFill> fills;
  if (k >= take.tracks.size() || !track.IsMarker() || !(take.frame_rate_hz > 0)) return fills;
  if (track.FrameCount() != take.FrameCount() || track.ValidCount() == 0) return fills;
  // Donors may fill longer gaps than max_gap_s (the space-time fills stop there).
  const double longest_s = options.rigid || options.pca
                               ? std::max(options.max_gap_s, options.max_donor_gap_s)
                               : options.max_gap_s;
  const double max_rows =
      std::min(longest_s * take.frame_rate_hz, static_cast<double>(track.FrameCount()));
  const GapFiller filler(take, k, track, noise_sigma_mm, tolerance_mm, options);
  for (const FrameRange& gap : GapRanges(track)) {
    if (static_cast<double>(gap.size()) > max_rows + 1e-9) continue;
    fills.push_back(filler.Fill(gap));
  }
  return fills;
}

}  // namespace mocap
