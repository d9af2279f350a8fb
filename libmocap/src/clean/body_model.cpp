#include "mocap/clean/body_model.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

namespace mocap {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMadToSigma = 1.4826;

Status Invalid(const std::string& what) { return Status(ErrorCode::kInvalidArgument, what); }

bool FiniteAtLeast(double v, double low, bool strict) {
  return std::isfinite(v) && (strict ? v > low : v >= low);
}

// Whether track k is part of the body: a marker whose positions the file stores (of a BVH
// take, a root).
bool IsBodyPoint(const Take& take, size_t k) {
  const Track& t = take.tracks[k];
  if (!t.IsMarker()) return false;
  if (!take.bvh) return true;
  for (const BvhJoint& j : take.bvh->joints) {
    if (j.name == t.name) return j.parent < 0;
  }
  return false;
}

// The median of `v` (reordered); NaN when empty.
double Median(std::vector<double>* v) {
  if (v->empty()) return kNaN;
  const size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(mid), v->end());
  return (*v)[mid];
}

// The sampled frames of every body point, contiguous, with the pair statistics.
struct PairTable {
  size_t n = 0;                           // points
  std::vector<int> track;                 // per point
  std::vector<int> point;                 // per track: its point, or -1
  std::vector<Eigen::MatrixX3d> samples;  // per point: sampled rows (NaN for gaps)
  std::vector<double> median, spread;     // n x n, spread inf when not measured
  std::vector<int> common;                // n x n, frames both seen
  double Median(size_t i, size_t j) const { return median[i * n + j]; }
  double Spread(size_t i, size_t j) const { return spread[i * n + j]; }
};

PairTable MeasurePairs(const Take& take, const BodyModelOptions& o) {
  PairTable p;
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    if (IsBodyPoint(take, k)) p.track.push_back(static_cast<int>(k));
  }
  p.n = p.track.size();
  p.point.assign(take.tracks.size(), -1);
  for (size_t i = 0; i < p.n; ++i) p.point[static_cast<size_t>(p.track[i])] = static_cast<int>(i);
  const int64_t frames = take.FrameCount();
  const int64_t stride = std::max<int64_t>(1, (frames + o.max_pair_frames - 1) / o.max_pair_frames);
  std::vector<int64_t> rows;
  for (int64_t r = 0; r < frames; r += stride) rows.push_back(r);
  for (int t : p.track) {
    Eigen::MatrixX3d s(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i)
      s.row(static_cast<Eigen::Index>(i)) =
          take.tracks[static_cast<size_t>(t)].positions_mm.row(rows[i]);
    p.samples.push_back(std::move(s));
  }
  p.median.assign(p.n * p.n, kNaN);
  p.spread.assign(p.n * p.n, kInf);
  p.common.assign(p.n * p.n, 0);
  oneapi::tbb::parallel_for(
      oneapi::tbb::blocked_range<size_t>(0, p.n, 1),
      [&](const oneapi::tbb::blocked_range<size_t>& range) {
        std::vector<double> d, dev;
        for (size_t i = range.begin(); i != range.end(); ++i) {
          for (size_t j = i + 1; j < p.n; ++j) {
            d.clear();
            for (Eigen::Index r = 0; r < p.samples[i].rows(); ++r) {
              const double x = (p.samples[i].row(r) - p.samples[j].row(r)).norm();
              if (std::isfinite(x)) d.push_back(x);
            }
            p.common[i * p.n + j] = p.common[j * p.n + i] = static_cast<int>(d.size());
            if (static_cast<int>(d.size()) < o.min_common_frames) continue;
            const double med = Median(&d);
            dev.resize(d.size());
            for (size_t q = 0; q < d.size(); ++q) dev[q] = std::abs(d[q] - med);
            const double spread = kMadToSigma * Median(&dev);
            p.median[i * p.n + j] = p.median[j * p.n + i] = med;
            p.spread[i * p.n + j] = p.spread[j * p.n + i] = spread;
          }
        }
      });
  return p;
}

// Whether the capture system measured the point: a positive residual at most of its seen
// frames (a model's computed points carry residual 0).
bool Measured(const Track& t) {
  if (t.residuals.size() != t.FrameCount()) return false;
  int64_t seen = 0, positive = 0;
  for (int64_t r = 0; r < t.FrameCount(); ++r) {
    if (!t.IsValid(r)) continue;
    ++seen;
    if (t.residuals[r] > 0.0) ++positive;
  }
  return seen > 0 && 2 * positive > seen;
}

// Points whose distance to another never varies: both derived, unless exactly one of the
// two was measured by the capture system (then only the other).
void MarkDerived(const Take& take, const PairTable& p, const BodyModelOptions& o,
                 std::vector<BodyMarker>* markers) {
  std::vector<char> measured(p.n);
  for (size_t i = 0; i < p.n; ++i)
    measured[i] = Measured(take.tracks[static_cast<size_t>(p.track[i])]);
  for (size_t i = 0; i < p.n; ++i) {
    const Track& ti = take.tracks[static_cast<size_t>(p.track[i])];
    for (size_t j = 0; j < p.n; ++j) {
      if (j == i) continue;
      const Track& tj = take.tracks[static_cast<size_t>(p.track[j])];
      const double limit = std::max({o.derived_spread_mm, ti.quantum_mm, tj.quantum_mm});
      if (!(p.Spread(i, j) < limit)) continue;
      if (measured[i] && !measured[j]) continue;  // j is computed from i
      (*markers)[i].derived = true;
      (*markers)[i].derived_from.push_back(p.track[j]);
    }
  }
}

// The point index of a user's donor name, or -1.
int PointNamed(const Take& take, const PairTable& p, const std::string& name) {
  for (size_t i = 0; i < p.n; ++i) {
    if (take.tracks[static_cast<size_t>(p.track[i])].name == name) return static_cast<int>(i);
  }
  return -1;
}

Status ChooseDonors(const Take& take, const PairTable& p, const BodyModelOptions& o,
                    std::vector<BodyMarker>* markers) {
  const std::string where = (o.donors_source.empty() ? "" : o.donors_source + ": ") + "'donors': ";
  std::vector<std::vector<int>> given(p.n);
  for (const auto& [marker, names] : o.donors) {
    const int m = PointNamed(take, p, marker);
    if (m < 0) return Invalid(where + "no marker '" + marker + "' in the take");
    for (const std::string& name : names) {
      const int d = PointNamed(take, p, name);
      if (d < 0)
        return Invalid(where + "'" + marker + "' names donor '" + name +
                       "', which is no marker of the take");
      if (d != m) given[static_cast<size_t>(m)].push_back(d);
    }
  }
  for (size_t i = 0; i < p.n; ++i) {
    BodyMarker& m = (*markers)[i];
    std::vector<int> order = given[i];
    std::vector<int> measured;
    for (size_t j = 0; j < p.n; ++j) {
      if (j == i || (*markers)[j].derived || !(p.Spread(i, j) <= o.max_donor_spread_mm)) continue;
      if (std::find(order.begin(), order.end(), static_cast<int>(j)) == order.end())
        measured.push_back(static_cast<int>(j));
    }
    std::stable_sort(measured.begin(), measured.end(),
                     [&](int a, int b) { return p.Spread(i, a) < p.Spread(i, b); });
    order.insert(order.end(), measured.begin(), measured.end());
    if (order.size() > static_cast<size_t>(std::max<int>(o.max_donors, given[i].size())))
      order.resize(std::max<size_t>(o.max_donors, given[i].size()));
    for (int j : order) {
      m.donors.push_back({p.track[static_cast<size_t>(j)], p.Median(i, j), p.Spread(i, j)});
    }
  }
  return Status::Ok();
}

// Segments: complete linkage over the markers that are not derived (two groups join when
// every pair between them holds within segment_spread_mm), the least spread pairs first.
std::vector<std::vector<int>> FindSegments(const PairTable& p, const BodyModelOptions& o,
                                           const std::vector<BodyMarker>& markers) {
  std::vector<std::pair<size_t, size_t>> edges;
  for (size_t i = 0; i < p.n; ++i) {
    for (size_t j = i + 1; j < p.n; ++j) {
      if (!markers[i].derived && !markers[j].derived && p.Spread(i, j) <= o.segment_spread_mm)
        edges.emplace_back(i, j);
    }
  }
  std::stable_sort(edges.begin(), edges.end(), [&](const auto& a, const auto& b) {
    return p.Spread(a.first, a.second) < p.Spread(b.first, b.second);
  });
  std::vector<int> group(p.n);
  std::iota(group.begin(), group.end(), 0);
  std::vector<std::vector<size_t>> members(p.n);
  for (size_t i = 0; i < p.n; ++i) members[i] = {i};
  for (const auto& [i, j] : edges) {
    const int gi = group[i], gj = group[j];
    if (gi == gj) continue;
    bool holds = true;
    for (size_t a : members[static_cast<size_t>(gi)]) {
      for (size_t b : members[static_cast<size_t>(gj)])
        holds = holds && p.Spread(a, b) <= o.segment_spread_mm;
    }
    if (!holds) continue;
    for (size_t b : members[static_cast<size_t>(gj)]) {
      group[b] = gi;
      members[static_cast<size_t>(gi)].push_back(b);
    }
    members[static_cast<size_t>(gj)].clear();
  }
  std::vector<std::vector<int>> segments;
  for (std::vector<size_t>& g : members) {
    if (g.size() < 2) continue;
    std::sort(g.begin(), g.end());
    std::vector<int> tracks;
    for (size_t i : g) tracks.push_back(p.track[i]);
    segments.push_back(std::move(tracks));
  }
  return segments;
}

// The frame of a triple (origin a, x toward b, z normal to a, b, c); false when degenerate.
bool TripleFrame(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 Eigen::Matrix3d* axes) {
  const Eigen::Vector3d x = b - a, z = x.cross(c - a);
  if (!(x.norm() > 1e-6) || !(z.norm() > 1e-9)) return false;
  axes->col(0) = x.normalized();
  axes->col(2) = z.normalized();
  axes->col(1) = axes->col(2).cross(axes->col(0));
  return true;
}

bool SidesHold(const BodyTriple& t, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               const Eigen::Vector3d& c) {
  return std::abs((a - b).norm() - t.ab_mm) <= t.side_tolerance_mm &&
         std::abs((a - c).norm() - t.ac_mm) <= t.side_tolerance_mm &&
         std::abs((b - c).norm() - t.bc_mm) <= t.side_tolerance_mm;
}

// The candidate triples of point i from its donors (rigid, wide enough), least spread first.
std::vector<BodyTriple> CandidateTriples(const PairTable& p, const BodyModelOptions& o, size_t i,
                                         const std::vector<int>& donors) {
  std::vector<std::pair<double, BodyTriple>> scored;
  for (size_t x = 0; x < donors.size(); ++x) {
    for (size_t y = x + 1; y < donors.size(); ++y) {
      for (size_t z = y + 1; z < donors.size(); ++z) {
        const size_t a = static_cast<size_t>(donors[x]), b = static_cast<size_t>(donors[y]),
                     c = static_cast<size_t>(donors[z]);
        const double sab = p.Spread(a, b), sac = p.Spread(a, c), sbc = p.Spread(b, c);
        if (!(std::max({sab, sac, sbc}) <= o.max_donor_spread_mm)) continue;
        BodyTriple t;
        t.a = static_cast<int>(a), t.b = static_cast<int>(b), t.c = static_cast<int>(c);
        t.ab_mm = p.Median(a, b), t.ac_mm = p.Median(a, c), t.bc_mm = p.Median(b, c);
        const double s = 0.5 * (t.ab_mm + t.ac_mm + t.bc_mm);
        const double area =
            std::sqrt(std::max(0.0, s * (s - t.ab_mm) * (s - t.ac_mm) * (s - t.bc_mm)));
        const double longest = std::max({t.ab_mm, t.ac_mm, t.bc_mm});
        if (std::min({t.ab_mm, t.ac_mm, t.bc_mm}) < o.min_triangle_mm ||
            2.0 * area / longest < 0.5 * o.min_triangle_mm)
          continue;
        t.side_tolerance_mm =
            std::max(0.5 * o.off_min_mm, o.off_factor * std::max({sab, sac, sbc}));
        const double score = p.Spread(i, a) + p.Spread(i, b) + p.Spread(i, c) + sab + sac + sbc;
        scored.emplace_back(score, t);
      }
    }
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& u, const auto& v) { return u.first < v.first; });
  std::vector<BodyTriple> triples;
  for (const auto& s : scored) triples.push_back(s.second);
  return triples;
}

// The marker's coordinates in each candidate triple's frame (the median over the sampled
// frames where all four are seen and the sides hold); up to max_triples that have enough.
void PlaceMarker(const PairTable& p, const BodyModelOptions& o, size_t i, BodyMarker* m) {
  std::vector<int> donors;  // point indices of the donors that are not derived
  for (const BodyDonor& d : m->donors) donors.push_back(p.point[static_cast<size_t>(d.track)]);
  const Eigen::MatrixX3d& s = p.samples[i];
  for (BodyTriple t : CandidateTriples(p, o, i, donors)) {
    const Eigen::MatrixX3d &sa = p.samples[static_cast<size_t>(t.a)],
                           &sb = p.samples[static_cast<size_t>(t.b)],
                           &sc = p.samples[static_cast<size_t>(t.c)];
    std::vector<double> coord[3];
    for (Eigen::Index r = 0; r < s.rows(); ++r) {
      const Eigen::Vector3d a = sa.row(r), b = sb.row(r), c = sc.row(r), x = s.row(r);
      Eigen::Matrix3d axes;
      if (!x.allFinite() || !a.allFinite() || !b.allFinite() || !c.allFinite() ||
          !SidesHold(t, a, b, c) || !TripleFrame(a, b, c, &axes))
        continue;
      const Eigen::Vector3d local = axes.transpose() * (x - a);
      for (int q = 0; q < 3; ++q) coord[q].push_back(local[q]);
    }
    if (static_cast<int>(coord[0].size()) < o.min_common_frames) continue;
    for (int q = 0; q < 3; ++q) t.local[q] = Median(&coord[q]);
    t.a = p.track[static_cast<size_t>(t.a)];
    t.b = p.track[static_cast<size_t>(t.b)];
    t.c = p.track[static_cast<size_t>(t.c)];
    m->triples.push_back(t);
    if (static_cast<int>(m->triples.size()) >= o.max_triples) break;
  }
}

// The marker's median misfit over the sampled frames and its tolerance (0 when too few
// frames can say).
void ScaleMisfit(const Take& take, const PairTable& p, const BodyModelOptions& o, size_t i,
                 BodyMarker* m) {
  if (m->triples.empty()) return;
  std::vector<double> misfits;
  BodyFrame frame(take.tracks.size(), Eigen::Vector3d::Constant(kNaN));
  for (Eigen::Index r = 0; r < p.samples[i].rows(); ++r) {
    for (const BodyTriple& t : m->triples) {
      for (int k : {t.a, t.b, t.c})
        frame[static_cast<size_t>(k)] =
            p.samples[static_cast<size_t>(p.point[static_cast<size_t>(k)])].row(r);
    }
    frame[static_cast<size_t>(m->track)] = p.samples[i].row(r);
    const double e = BodyMisfit(*m, frame);
    if (std::isfinite(e)) misfits.push_back(e);
  }
  if (static_cast<int>(misfits.size()) < o.min_common_frames) return;
  m->misfit_mm = Median(&misfits);
  if (m->misfit_mm <= o.max_misfit_mm)
    m->tolerance_mm = std::max(o.off_min_mm, o.off_factor * m->misfit_mm);
}

}  // namespace

Status BodyModelOptions::Validate() const {
  if (max_pair_frames < 10 || max_pair_frames > 1000000)
    return Invalid("body: max_pair_frames must be from 10 to 1000000");
  if (min_common_frames < 3 || min_common_frames > max_pair_frames)
    return Invalid("body: min_common_frames must be from 3 to max_pair_frames");
  if (max_donors < 3 || max_donors > 32) return Invalid("body: max_donors must be from 3 to 32");
  if (max_triples < 1 || max_triples > 20) return Invalid("body: max_triples must be from 1 to 20");
  if (!FiniteAtLeast(segment_spread_mm, 0.0, true) ||
      !FiniteAtLeast(max_donor_spread_mm, 0.0, true) || !FiniteAtLeast(off_min_mm, 0.0, true) ||
      !FiniteAtLeast(off_factor, 0.0, true) || !FiniteAtLeast(max_misfit_mm, 0.0, true))
    return Invalid(
        "body: segment_spread_mm, max_donor_spread_mm, off_min_mm, off_factor and max_misfit_mm "
        "must be "
        "finite and > 0");
  if (!FiniteAtLeast(derived_spread_mm, 0.0, false) || !FiniteAtLeast(min_triangle_mm, 0.0, false))
    return Invalid("body: derived_spread_mm and min_triangle_mm must be finite and >= 0");
  return Status::Ok();
}

BodyFrame FrameOf(const Take& take, int64_t row) {
  BodyFrame f(take.tracks.size());
  for (size_t k = 0; k < take.tracks.size(); ++k) f[k] = take.tracks[k].positions_mm.row(row);
  return f;
}

Eigen::Vector3d TriplePlace(const BodyTriple& t, const BodyFrame& frame) {
  const Eigen::Vector3d &a = frame[static_cast<size_t>(t.a)], &b = frame[static_cast<size_t>(t.b)],
                        &c = frame[static_cast<size_t>(t.c)];
  Eigen::Matrix3d axes;
  if (!a.allFinite() || !b.allFinite() || !c.allFinite() || !SidesHold(t, a, b, c) ||
      !TripleFrame(a, b, c, &axes))
    return Eigen::Vector3d::Constant(kNaN);
  return a + axes * t.local;
}

double BodyMisfit(const BodyMarker& marker, const BodyFrame& frame) {
  return BodyMisfitWithout(marker, frame, {});
}

double BodyMisfitWithout(const BodyMarker& marker, const BodyFrame& frame,
                         const std::vector<char>& excluded) {
  const Eigen::Vector3d& x = frame[static_cast<size_t>(marker.track)];
  if (!x.allFinite()) return kNaN;
  auto out = [&](int k) {
    return static_cast<size_t>(k) < excluded.size() && excluded[static_cast<size_t>(k)];
  };
  double best = kNaN;
  for (const BodyTriple& t : marker.triples) {
    if (out(t.a) || out(t.b) || out(t.c)) continue;
    const Eigen::Vector3d place = TriplePlace(t, frame);
    if (!place.allFinite()) continue;
    const double e = (x - place).norm();
    if (!(e >= best)) best = e;  // also the first (best is NaN)
  }
  return best;
}

Result<BodyModel> BuildBodyModel(const Take& take, const BodyModelOptions& options) {
  if (Status s = options.Validate(); !s.ok()) return s;
  const PairTable p = MeasurePairs(take, options);
  BodyModel model;
  model.marker_of_track.assign(take.tracks.size(), -1);
  model.markers.resize(p.n);
  for (size_t i = 0; i < p.n; ++i) {
    model.markers[i].track = p.track[i];
    model.marker_of_track[static_cast<size_t>(p.track[i])] = static_cast<int>(i);
  }
  MarkDerived(take, p, options, &model.markers);
  if (Status s = ChooseDonors(take, p, options, &model.markers); !s.ok()) return s;
  model.segments = FindSegments(p, options, model.markers);
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<size_t>(0, p.n, 1),
                            [&](const oneapi::tbb::blocked_range<size_t>& range) {
                              for (size_t i = range.begin(); i != range.end(); ++i) {
                                BodyMarker& m = model.markers[i];
                                if (m.derived) continue;
                                PlaceMarker(p, options, i, &m);
                                ScaleMisfit(take, p, options, i, &m);
                              }
                            });
  return model;
}

}  // namespace mocap
