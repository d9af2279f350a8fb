#include "fill_harness.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <map>
#include <utility>

namespace mocap::testing {

uint64_t SplitMix64::Next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint64_t SplitMix64::Below(uint64_t n) {
  // Reject the top partial block of 2^64 so that every residue is equally likely.
  const uint64_t limit = n == 0 ? 0 : (0 - n) % n;  // 2^64 mod n
  for (;;) {
    const uint64_t x = Next();
    if (x >= limit) return x % n;
  }
}

const char* GapKindName(GapKind kind) {
  switch (kind) {
    case GapKind::kInterior:
      return "interior";
    case GapKind::kTakeStart:
      return "take_start";
    case GapKind::kTakeEnd:
      return "take_end";
  }
  return "?";
}

namespace {

bool Overlaps(const FrameRange& a, const FrameRange& b) {
  return a.first <= b.last && b.first <= a.last;
}

bool OverlapsAny(const FrameRange& w, const std::vector<FrameRange>& placed) {
  for (const FrameRange& p : placed) {
    if (Overlaps(w, p)) return true;
  }
  return false;
}

}  // namespace

std::vector<GapSite> ChooseGapSites(const Take& take, const FillHarnessOptions& o) {
  std::vector<GapSite> sites;
  const int64_t n = take.FrameCount();
  const int64_t margin = std::max(0, o.margin);
  std::vector<int> lengths;
  for (int L : o.lengths) {
    if (L > 0) lengths.push_back(L);
  }
  if (lengths.empty() || n == 0) return sites;
  std::vector<int> longest_first = lengths;
  std::stable_sort(longest_first.begin(), longest_first.end(), [](int a, int b) { return a > b; });

  // Per track: its valid runs, its own generator (so a track's sites do not depend on the
  // tracks before it), the windows gap +- margin placed on it, its sites.
  struct Slot {
    int track;
    std::vector<FrameRange> runs;
    SplitMix64 rng;
    std::vector<FrameRange> windows;
    std::vector<GapSite> sites;
  };
  std::vector<Slot> slots;
  int markers = 0;
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    if (k < o.skip_track.size() && o.skip_track[k]) continue;
    ++markers;
    std::vector<FrameRange> runs = ValidRanges(take.tracks[k]);
    if (runs.empty()) continue;
    slots.push_back({static_cast<int>(k),
                     std::move(runs),
                     SplitMix64(o.seed ^ (0x9E3779B97F4A7C15ull * (static_cast<uint64_t>(k) + 1))),
                     {},
                     {}});
  }
  // How many tracks may have a window on any frame (0: any number).
  const int cap =
      o.max_concurrent_fraction > 0.0
          ? std::max(1, static_cast<int>(std::floor(o.max_concurrent_fraction * markers)))
          : 0;
  std::vector<int> occupancy(static_cast<size_t>(n), 0);
  auto room = [&](const FrameRange& w) {
    if (cap == 0) return true;
    for (int64_t i = std::max<int64_t>(0, w.first); i <= std::min(n - 1, w.last); ++i) {
      if (occupancy[static_cast<size_t>(i)] >= cap) return false;
    }
    return true;
  };
  auto place = [&](Slot& slot, const GapSite& site, const FrameRange& window) {
    slot.sites.push_back(site);
    slot.windows.push_back(window);
    for (int64_t i = std::max<int64_t>(0, window.first); i <= std::min(n - 1, window.last); ++i)
      ++occupancy[static_cast<size_t>(i)];
  };

  if (o.end_gaps) {
    for (Slot& slot : slots) {
      const size_t m = lengths.size(), k = static_cast<size_t>(slot.track);
      const int64_t ls = lengths[k % m], le = lengths[(k + m / 2) % m];
      const FrameRange& head = slot.runs.front();
      const FrameRange start_window{0, ls - 1 + margin};
      if (head.first == 0 && head.size() >= ls + margin && room(start_window)) {
        place(slot, {slot.track, {0, ls - 1}, GapKind::kTakeStart}, start_window);
      }
      const FrameRange& tail = slot.runs.back();
      const FrameRange end_window{n - le - margin, n - 1};
      if (tail.last == n - 1 && tail.size() >= le + margin &&
          !OverlapsAny(end_window, slot.windows) && room(end_window)) {
        place(slot, {slot.track, {n - le, n - 1}, GapKind::kTakeEnd}, end_window);
      }
    }
  }
  // Interior sites, one per track in turn, so that under a cap every track gets its share:
  // without a cap each track's longest first (they are the hardest to place); under a cap
  // each track starts at another length, so that every length gets its share too.
  const size_t m = longest_first.size();
  for (size_t round = 0; round < m * static_cast<size_t>(std::max(0, o.gaps_per_length)); ++round) {
    {
      for (Slot& slot : slots) {
        const int L = longest_first[cap == 0 ? round / static_cast<size_t>(o.gaps_per_length)
                                             : (round + static_cast<size_t>(slot.track)) % m];
        // Candidate first rows: the window [f - margin, f + L - 1 + margin] inside one valid
        // run, clear of this track's windows and (under a cap) of crowded frames.
        auto fits = [&](int64_t f) {
          const FrameRange w{f - margin, f + L - 1 + margin};
          return !OverlapsAny(w, slot.windows) && room(w);
        };
        uint64_t count = 0;
        for (const FrameRange& r : slot.runs) {
          for (int64_t f = r.first + margin; f + L - 1 + margin <= r.last; ++f)
            count += fits(f) ? 1 : 0;
        }
        if (count == 0) continue;
        uint64_t pick = slot.rng.Below(count);
        int64_t chosen = -1;
        for (const FrameRange& r : slot.runs) {
          for (int64_t f = r.first + margin; f + L - 1 + margin <= r.last && chosen < 0; ++f) {
            if (!fits(f)) continue;
            if (pick == 0)
              chosen = f;
            else
              --pick;
          }
          if (chosen >= 0) break;
        }
        place(slot, {slot.track, {chosen, chosen + L - 1}, GapKind::kInterior},
              {chosen - margin, chosen + L - 1 + margin});
      }
    }
  }
  for (Slot& slot : slots) {
    std::sort(slot.sites.begin(), slot.sites.end(),
              [](const GapSite& a, const GapSite& b) { return a.rows.first < b.rows.first; });
    sites.insert(sites.end(), slot.sites.begin(), slot.sites.end());
  }
  return sites;
}

std::vector<std::string> CaptureTakeFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const std::filesystem::directory_entry& e : std::filesystem::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".c3d" || ext == ".trc" || ext == ".csv") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Take PunchGaps(const Take& take, const std::vector<GapSite>& sites) {
  Take out = take;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const GapSite& s : sites) {
    Track& t = out.tracks[static_cast<size_t>(s.track)];
    for (int64_t i = s.rows.first; i <= s.rows.last; ++i) {
      t.positions_mm.row(i).setConstant(nan);
      if (t.residuals.size() == t.FrameCount()) t.residuals[i] = -1.0;
    }
  }
  return out;
}

CleanOptions FillCleanOptions(const Take& take, const FillHarnessOptions& o) {
  CleanOptions c;
  int longest = 0;
  for (int L : o.lengths) longest = std::max(longest, L);
  // The fit fills gaps of floor(max_gap_s * rate + 1e-9) missing frames; one frame more
  // than the longest keeps the rounding (and a neighbour removed as a spike) clear.
  c.fit.max_gap_s = std::max(c.fit.max_gap_s, (longest + 1.0) / take.frame_rate_hz);
  return c;
}

Eigen::MatrixX3d LinearFill(const Track& punched, const FrameRange& gap) {
  Eigen::MatrixX3d fill =
      Eigen::MatrixX3d::Constant(gap.size(), 3, std::numeric_limits<double>::quiet_NaN());
  const int64_t a = gap.first - 1, b = gap.last + 1;
  if (a < 0 || b >= punched.FrameCount() || !punched.IsValid(a) || !punched.IsValid(b)) return fill;
  for (int64_t i = gap.first; i <= gap.last; ++i) {
    const double s = static_cast<double>(i - a) / static_cast<double>(b - a);
    fill.row(i - gap.first) =
        (1.0 - s) * punched.positions_mm.row(a) + s * punched.positions_mm.row(b);
  }
  return fill;
}

Eigen::MatrixX3d LocalCubicFill(const Track& punched, const FrameRange& gap, int side, int reach) {
  Eigen::MatrixX3d fill =
      Eigen::MatrixX3d::Constant(gap.size(), 3, std::numeric_limits<double>::quiet_NaN());
  std::vector<int64_t> rows;
  int found = 0;
  for (int64_t i = gap.first - 1; i >= std::max<int64_t>(0, gap.first - reach) && found < side;
       --i) {
    if (punched.IsValid(i)) rows.push_back(i), ++found;
  }
  if (found < side) return fill;
  found = 0;
  for (int64_t i = gap.last + 1;
       i <= std::min(punched.FrameCount() - 1, gap.last + reach) && found < side; ++i) {
    if (punched.IsValid(i)) rows.push_back(i), ++found;
  }
  if (found < side || side < 2) return fill;
  // Time in frames about the gap's centre, scaled to about [-1, 1] for conditioning.
  const double centre = 0.5 * static_cast<double>(gap.first + gap.last);
  double half = 1.0;
  for (int64_t i : rows) half = std::max(half, std::abs(static_cast<double>(i) - centre));
  const int degree = std::min(3, 2 * side - 1);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), degree + 1);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t r = 0; r < rows.size(); ++r) {
    const double t = (static_cast<double>(rows[r]) - centre) / half;
    double p = 1.0;
    for (int d = 0; d <= degree; ++d, p *= t) A(static_cast<Eigen::Index>(r), d) = p;
    y.row(static_cast<Eigen::Index>(r)) = punched.positions_mm.row(rows[r]);
  }
  const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(y);  // (degree + 1) by 3
  for (int64_t i = gap.first; i <= gap.last; ++i) {
    const double t = (static_cast<double>(i) - centre) / half;
    Eigen::RowVectorXd basis(degree + 1);
    double p = 1.0;
    for (int d = 0; d <= degree; ++d, p *= t) basis(d) = p;
    fill.row(i - gap.first) = basis * coef;
  }
  return fill;
}

void ErrorStats::Add(double e) {
  ++rows;
  sum_sq += e * e;
  max_mm = std::max(max_mm, e);
}

void ErrorStats::Merge(const ErrorStats& other) {
  rows += other.rows;
  sum_sq += other.sum_sq;
  max_mm = std::max(max_mm, other.max_mm);
}

ErrorStats FillError(const Eigen::MatrixX3d& fill, const Track& truth, const FrameRange& gap) {
  ErrorStats s;
  if (!fill.allFinite()) return s;
  for (int64_t i = gap.first; i <= gap.last; ++i) {
    s.Add((fill.row(i - gap.first) - truth.positions_mm.row(i)).norm());
  }
  return s;
}

std::vector<GapScore> ScoreFills(const Take& truth, const Take& punched,
                                 const std::vector<GapSite>& sites, const CleanResult& cleaned,
                                 const FillHarnessOptions& o) {
  std::vector<GapScore> scores;
  scores.reserve(sites.size());
  for (const GapSite& site : sites) {
    const size_t k = static_cast<size_t>(site.track);
    const Track& t = truth.tracks[k];
    const Track& p = punched.tracks[k];
    const Track& c = cleaned.take.tracks[k];
    const MarkerCleanReport* m =
        k < cleaned.report.markers.size() ? &cleaned.report.markers[k] : nullptr;
    const FrameRange& g = site.rows;
    GapScore s;
    s.site = site;
    s.marker = t.name;
    s.tolerance_mm = m != nullptr ? m->tolerance_mm : 0.0;
    bool reported = false;
    if (m != nullptr) {
      for (const FrameRange& r : m->gaps_filled)
        reported = reported || (r.first <= g.first && r.last >= g.last);
    }
    const bool same_frames = c.FrameCount() == t.FrameCount();
    const Eigen::MatrixX3d ours =
        same_frames
            ? Eigen::MatrixX3d(c.positions_mm.middleRows(g.first, g.size()))
            : Eigen::MatrixX3d::Constant(g.size(), 3, std::numeric_limits<double>::quiet_NaN());
    s.filled = reported && ours.allFinite();
    if (s.filled) s.ours = FillError(ours, t, g);
    if (site.kind == GapKind::kInterior) {
      s.linear = FillError(LinearFill(p, g), t, g);
      s.cubic = FillError(LocalCubicFill(p, g, o.cubic_side, o.margin), t, g);
    }
    if (same_frames) {
      auto visit = [&](int64_t i) {
        if (i < 0 || i >= t.FrameCount() || !t.IsValid(i) || !p.IsValid(i)) return;
        if (!c.IsValid(i)) {
          ++s.neighbour_rows_unfilled;
          return;
        }
        const double d = (c.positions_mm.row(i) - t.positions_mm.row(i)).norm();
        if (s.neighbour_move_row < 0 || d > s.neighbour_move_mm) {
          s.neighbour_move_mm = d;
          s.neighbour_move_row = i;
        }
      };
      for (int64_t i = g.first - o.margin; i < g.first; ++i) visit(i);
      for (int64_t i = g.last + 1; i <= g.last + o.margin; ++i) visit(i);
      if (m != nullptr && s.neighbour_move_row >= 0) {
        s.neighbour_move_is_outlier = std::find(m->outliers.begin(), m->outliers.end(),
                                                s.neighbour_move_row) != m->outliers.end();
      }
    }
    scores.push_back(std::move(s));
  }
  return scores;
}

std::vector<bool> RigidPartners(const Take& take, double max_std_mm, int64_t min_common) {
  const size_t m = take.tracks.size();
  std::vector<bool> partner(m, false);
  const int64_t n = take.FrameCount();
  std::vector<std::vector<char>> valid(m);
  for (size_t a = 0; a < m; ++a) {
    valid[a].resize(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) valid[a][static_cast<size_t>(i)] = take.tracks[a].IsValid(i);
  }
  for (size_t a = 0; a < m; ++a) {
    for (size_t b = a + 1; b < m; ++b) {
      if (partner[a] && partner[b]) continue;
      int64_t count = 0;
      double shift = 0.0, sum = 0.0, sum2 = 0.0;
      for (int64_t i = 0; i < n; ++i) {
        const size_t j = static_cast<size_t>(i);
        if (!valid[a][j] || !valid[b][j]) continue;
        const double d =
            (take.tracks[a].positions_mm.row(i) - take.tracks[b].positions_mm.row(i)).norm();
        if (count == 0) shift = d;
        sum += d - shift;
        sum2 += (d - shift) * (d - shift);
        ++count;
      }
      if (count < min_common) continue;
      const double mean = sum / static_cast<double>(count);
      const double var = std::max(0.0, sum2 / static_cast<double>(count) - mean * mean);
      // A distance of (near) zero is one marker written twice, not a rigid partner.
      if (std::sqrt(var) <= max_std_mm && shift + mean > 10.0) partner[a] = partner[b] = true;
    }
  }
  return partner;
}

Result<FillRun> RunFillHarness(const Take& take, const FillHarnessOptions& o) {
  FillRun run;
  run.sites = ChooseGapSites(take, o);
  run.punched = PunchGaps(take, run.sites);
  run.clean_options = FillCleanOptions(take, o);
  const auto start = std::chrono::steady_clock::now();
  Result<CleanResult> cleaned = CleanTake(run.punched, run.clean_options);
  run.clean_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!cleaned.ok()) return cleaned.status();
  run.cleaned = std::move(cleaned).value();
  run.scores = ScoreFills(take, run.punched, run.sites, run.cleaned, o);
  const std::vector<bool> partner = RigidPartners(take);
  for (GapScore& s : run.scores) s.has_rigid_partner = partner[static_cast<size_t>(s.site.track)];
  return run;
}

std::vector<FillSummary> Summarize(const std::vector<GapScore>& scores,
                                   const std::function<bool(const GapScore&)>& keep) {
  std::map<std::pair<int, int64_t>, FillSummary> by;
  for (const GapScore& s : scores) {
    if (keep && !keep(s)) continue;
    FillSummary& f = by[{static_cast<int>(s.site.kind), s.site.length()}];
    f.kind = s.site.kind;
    f.length = s.site.length();
    ++f.gaps;
    if (s.filled) {
      ++f.filled;
      f.ours.Merge(s.ours);
      if (s.linear.available()) {
        f.linear.Merge(s.linear);
        if (s.ours.rms_mm() > s.linear.rms_mm() + 1.0) ++f.worse_than_linear;
      }
      if (s.cubic.available()) {
        f.cubic.Merge(s.cubic);
        if (s.ours.rms_mm() > s.cubic.rms_mm()) ++f.worse_than_cubic;
      }
    }
    f.max_neighbour_move_mm = std::max(f.max_neighbour_move_mm, s.neighbour_move_mm);
    if (s.tolerance_mm > 0.0 && s.neighbour_move_row >= 0) {
      f.max_move_over_tolerance_mm =
          std::max(f.max_move_over_tolerance_mm, s.neighbour_move_mm - s.tolerance_mm);
      if (s.neighbour_move_mm > s.tolerance_mm + 1e-9) ++f.moves_over_tolerance;
    }
  }
  std::vector<FillSummary> out;
  for (auto& [key, f] : by) out.push_back(f);
  return out;
}

}  // namespace mocap::testing

// ---- Gaps given in seconds, several markers at once, four baselines -----------------------

namespace mocap::testing {

namespace {

Eigen::Vector3d At(const Track& t, int64_t r) { return t.positions_mm.row(r).transpose(); }

bool ValidOn(const Track& t, int64_t from, int64_t to) {
  if (from < 0 || to >= t.FrameCount()) return false;
  for (int64_t r = from; r <= to; ++r) {
    if (!t.IsValid(r)) return false;
  }
  return true;
}

// Standard deviation and range of the distance between two tracks over the frames both are
// seen; count = those frames.
struct DistanceSpread {
  double sd = 0.0, range = 0.0;
  int64_t count = 0;
};
DistanceSpread Spread(const Track& a, const Track& b) {
  DistanceSpread s;
  double sum = 0.0, sum2 = 0.0, shift = 0.0, lo = 0.0, hi = 0.0;
  for (int64_t r = 0; r < a.FrameCount() && r < b.FrameCount(); ++r) {
    if (!a.IsValid(r) || !b.IsValid(r)) continue;
    const double d = (At(a, r) - At(b, r)).norm();
    if (s.count == 0) shift = lo = hi = d;
    sum += d - shift;
    sum2 += (d - shift) * (d - shift);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    ++s.count;
  }
  if (s.count == 0) return s;
  const double mean = sum / static_cast<double>(s.count);
  s.sd = std::sqrt(std::max(0.0, sum2 / static_cast<double>(s.count) - mean * mean));
  s.range = hi - lo;
  return s;
}

Eigen::MatrixX3d NanRows(int64_t n) {
  return Eigen::MatrixX3d::Constant(n, 3, std::numeric_limits<double>::quiet_NaN());
}

Eigen::Matrix3Xd Positions(const Take& take, const std::vector<size_t>& ids, int64_t r) {
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(ids.size()));
  for (size_t j = 0; j < ids.size(); ++j)
    m.col(static_cast<Eigen::Index>(j)) = At(take.tracks[ids[j]], r);
  return m;
}

}  // namespace

std::vector<bool> DerivedPoints(const Take& take, double max_spread_mm) {
  const size_t m = take.tracks.size();
  std::vector<bool> derived(m, false);
  for (size_t a = 0; a < m; ++a) {
    if (!take.tracks[a].IsMarker() || derived[a]) continue;
    for (size_t b = a + 1; b < m; ++b) {
      if (!take.tracks[b].IsMarker() || derived[b]) continue;
      const DistanceSpread s = Spread(take.tracks[a], take.tracks[b]);
      if (s.count >= 10 && s.range < max_spread_mm) derived[b] = true;
    }
  }
  return derived;
}

Take WithoutTracks(const Take& take, const std::vector<bool>& drop) {
  Take out = take;
  out.c3d.reset();
  out.tracks.clear();
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    if (k >= drop.size() || !drop[k]) out.tracks.push_back(take.tracks[k]);
  }
  return out;
}

Eigen::MatrixX3d RigidThreeFill(const Take& punched, size_t k, const FrameRange& gap) {
  const int64_t a = gap.first - 1, b = gap.last + 1;
  const Track& marker = punched.tracks[k];
  if (a < 0 || b >= marker.FrameCount() || !marker.IsValid(a) || !marker.IsValid(b))
    return NanRows(gap.size());
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t j = 0; j < punched.tracks.size(); ++j) {
    const Track& t = punched.tracks[j];
    if (j == k || !t.IsMarker() || !ValidOn(t, a, b)) continue;
    const DistanceSpread s = Spread(marker, t);
    if (s.count >= 10) ranked.emplace_back(s.sd, j);
  }
  std::sort(ranked.begin(), ranked.end());
  const size_t n = std::min<size_t>(ranked.size(), 12);
  for (size_t l = 2; l < n; ++l) {
    for (size_t j = 1; j < l; ++j) {
      for (size_t i = 0; i < j; ++i) {
        const std::vector<size_t> ids{ranked[i].second, ranked[j].second, ranked[l].second};
        const Eigen::Matrix3Xd ref = Positions(punched, ids, a);
        const Eigen::Matrix3Xd centred = ref.colwise() - ref.rowwise().mean();
        if (Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues()(1) / std::sqrt(3.0) < 15.0)
          continue;
        const Eigen::Matrix3Xd ref_b = Positions(punched, ids, b);
        Eigen::MatrixX3d fill(gap.size(), 3);
        for (int64_t r = gap.first; r <= gap.last; ++r) {
          const Eigen::Matrix3Xd now = Positions(punched, ids, r);
          const Eigen::Matrix4d ta = Eigen::umeyama(ref, now, false),
                                tb = Eigen::umeyama(ref_b, now, false);
          const Eigen::Vector3d pa =
              ta.topLeftCorner<3, 3>() * At(marker, a) + ta.topRightCorner<3, 1>();
          const Eigen::Vector3d pb =
              tb.topLeftCorner<3, 3>() * At(marker, b) + tb.topRightCorner<3, 1>();
          const double s = static_cast<double>(r - a) / static_cast<double>(b - a);
          fill.row(r - gap.first) = ((1.0 - s) * pa + s * pb).transpose();
        }
        return fill;
      }
    }
  }
  return NanRows(gap.size());
}

Eigen::MatrixX3d PlainPcaFill(const Take& punched, size_t k, const FrameRange& gap) {
  const Track& marker = punched.tracks[k];
  const int64_t frames = marker.FrameCount();
  // The markers visible through the gap, most frames seen with the marker first.
  std::vector<std::pair<int64_t, size_t>> visible;
  for (size_t j = 0; j < punched.tracks.size(); ++j) {
    const Track& t = punched.tracks[j];
    if (j == k || !t.IsMarker() || !ValidOn(t, gap.first, gap.last)) continue;
    int64_t both = 0;
    for (int64_t r = 0; r < frames; ++r) both += marker.IsValid(r) && t.IsValid(r) ? 1 : 0;
    visible.emplace_back(-both, j);
  }
  std::sort(visible.begin(), visible.end());
  std::vector<char> seen(static_cast<size_t>(frames));
  for (int64_t r = 0; r < frames; ++r) seen[static_cast<size_t>(r)] = marker.IsValid(r);
  std::vector<size_t> ids;
  for (const auto& [count, j] : visible) {
    if (ids.size() >= 30) break;
    std::vector<char> with = seen;
    int64_t left = 0;
    for (int64_t r = 0; r < frames; ++r) {
      char& w = with[static_cast<size_t>(r)];
      w = w && punched.tracks[j].IsValid(r);
      left += w;
    }
    const int64_t dims = 3 * static_cast<int64_t>(ids.size() + 2);
    if (left < std::max<int64_t>(50, 2 * dims)) continue;
    ids.push_back(j);
    seen = std::move(with);
  }
  if (ids.size() < 3) return NanRows(gap.size());
  std::vector<int64_t> rows;
  for (int64_t r = 0; r < frames; ++r) {
    if (seen[static_cast<size_t>(r)]) rows.push_back(r);
  }
  const size_t stride = std::max<size_t>(1, rows.size() / 500);
  const Eigen::Index d = static_cast<Eigen::Index>(3 * ids.size()), cols = d + 3;
  Eigen::MatrixXd x(
      (static_cast<Eigen::Index>(rows.size()) + static_cast<Eigen::Index>(stride) - 1) /
          static_cast<Eigen::Index>(stride),
      cols);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const int64_t r = rows[static_cast<size_t>(i) * stride];
    for (size_t j = 0; j < ids.size(); ++j)
      x.row(i).segment<3>(3 * static_cast<Eigen::Index>(j)) = At(punched.tracks[ids[j]], r);
    x.row(i).tail<3>() = At(marker, r);
  }
  const Eigen::RowVectorXd mean = x.colwise().mean();
  x.rowwise() -= mean;
  const Eigen::RowVectorXd scale =
      (x.array().square().colwise().sum() / static_cast<double>(x.rows())).sqrt().max(1e-6);
  x = x.array().rowwise() / scale.array();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(x.transpose() * x /
                                                           static_cast<double>(x.rows()));
  const Eigen::VectorXd values = eig.eigenvalues().reverse();
  Eigen::Index kept = 0;
  double sum = 0.0;
  while (kept < d && sum < 0.999 * values.sum()) sum += values(kept++);
  const Eigen::MatrixXd v =
      eig.eigenvectors().rowwise().reverse().leftCols(std::max<Eigen::Index>(1, kept));
  const Eigen::MatrixXd solve = v.topRows(d).completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixX3d fill(gap.size(), 3);
  for (int64_t r = gap.first; r <= gap.last; ++r) {
    Eigen::VectorXd z(d);
    for (size_t j = 0; j < ids.size(); ++j)
      z.segment<3>(3 * static_cast<Eigen::Index>(j)) = At(punched.tracks[ids[j]], r);
    z = (z - mean.head(d).transpose()).cwiseQuotient(scale.head(d).transpose());
    const Eigen::Vector3d miss = v.bottomRows(3) * (solve * z);
    fill.row(r - gap.first) =
        (miss.cwiseProduct(scale.tail<3>().transpose()) + mean.tail<3>().transpose()).transpose();
  }
  return fill;
}

namespace {

// Up to `groups` windows for gaps of `length` rows, each with `per_group` markers valid on
// the window (gap +- margin), the windows apart.
std::vector<GapSite> DurationSites(const Take& take, const std::vector<size_t>& markers,
                                   int64_t length, const DurationHarnessOptions& o,
                                   SplitMix64* rng) {
  std::vector<GapSite> sites;
  const int64_t n = take.FrameCount(), margin = o.margin;
  if (n < length + 2 * margin) return sites;
  std::vector<FrameRange> windows;
  for (int attempt = 0; attempt < 20 * o.groups_per_duration &&
                        static_cast<int>(windows.size()) < o.groups_per_duration;
       ++attempt) {
    const int64_t first =
        margin +
        static_cast<int64_t>(rng->Below(static_cast<uint64_t>(n - length - 2 * margin + 1)));
    const FrameRange window{first - margin, first + length - 1 + margin};
    bool clear = true;
    for (const FrameRange& w : windows)
      clear = clear && (window.last < w.first || window.first > w.last);
    if (!clear) continue;
    std::vector<size_t> valid;
    for (size_t k : markers) {
      if (ValidOn(take.tracks[k], window.first, window.last)) valid.push_back(k);
    }
    if (static_cast<int>(valid.size()) < o.markers_per_group + 3) continue;
    for (int i = 0; i < o.markers_per_group; ++i) {
      const size_t pick =
          i + static_cast<size_t>(rng->Below(valid.size() - static_cast<size_t>(i)));
      std::swap(valid[static_cast<size_t>(i)], valid[pick]);
      sites.push_back({static_cast<int>(valid[static_cast<size_t>(i)]),
                       {first, first + length - 1},
                       GapKind::kInterior});
    }
    windows.push_back(window);
  }
  std::sort(sites.begin(), sites.end(), [](const GapSite& a, const GapSite& b) {
    return a.track != b.track ? a.track < b.track : a.rows.first < b.rows.first;
  });
  return sites;
}

DurationScore ScoreDurationSite(const Take& truth, const Take& punched, const CleanResult& cleaned,
                                const GapSite& site, const DurationHarnessOptions& o) {
  const size_t k = static_cast<size_t>(site.track);
  const FrameRange& g = site.rows;
  DurationScore s;
  s.site = site;
  s.marker = truth.tracks[k].name;
  const Track& t = truth.tracks[k];
  const Track& p = punched.tracks[k];
  s.linear = FillError(LinearFill(p, g), t, g);
  auto or_linear = [&](const ErrorStats& e) { return e.available() ? e : s.linear; };
  s.cubic = or_linear(FillError(LocalCubicFill(p, g, 4, o.margin), t, g));
  s.rigid = or_linear(FillError(RigidThreeFill(punched, k, g), t, g));
  s.pca = or_linear(FillError(PlainPcaFill(punched, k, g), t, g));
  for (size_t j = 0; j < punched.tracks.size(); ++j) {
    if (j != k && punched.tracks[j].IsMarker() &&
        ValidOn(punched.tracks[j], g.first - 1, g.last + 1))
      ++s.visible_markers;
  }
  const MarkerCleanReport& m = cleaned.report.markers[k];
  for (const FillRecord& f : m.fills) {
    if (f.rows.first <= g.first && f.rows.last >= g.last) {
      s.method = f.method;
      s.expected_error_mm = f.expected_error_mm;
    }
  }
  bool reported = false;
  for (const FrameRange& r : m.gaps_filled)
    reported = reported || (r.first <= g.first && r.last >= g.last);
  const Eigen::MatrixX3d ours = cleaned.take.tracks[k].positions_mm.middleRows(g.first, g.size());
  s.filled = reported && ours.allFinite() && cleaned.take.FrameCount() == truth.FrameCount();
  s.ours = s.filled ? FillError(ours, t, g) : s.linear;
  return s;
}

}  // namespace

Result<DurationRun> RunDurationHarness(const Take& take, const DurationHarnessOptions& o) {
  DurationRun run;
  run.truth = WithoutTracks(take, DerivedPoints(take));
  std::vector<size_t> markers;
  for (size_t k = 0; k < run.truth.tracks.size(); ++k) {
    if (run.truth.tracks[k].IsMarker()) markers.push_back(k);
  }
  run.markers = static_cast<int>(markers.size());
  for (size_t d = 0; d < o.durations_s.size(); ++d) {
    const int64_t length =
        std::max<int64_t>(1, std::llround(o.durations_s[d] * run.truth.frame_rate_hz));
    run.lengths.push_back(length);
    if (run.markers < o.min_markers) continue;
    SplitMix64 rng(o.seed ^ (0x9E3779B97F4A7C15ull * (d + 1)));
    const std::vector<GapSite> sites = DurationSites(run.truth, markers, length, o, &rng);
    if (sites.empty()) continue;
    const Take punched = PunchGaps(run.truth, sites);
    // The defaults, as a user gets them: space-time fills up to 0.5 s, donors up to 2 s.
    const CleanOptions options;
    const auto start = std::chrono::steady_clock::now();
    Result<CleanResult> cleaned = CleanTake(punched, options);
    run.clean_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!cleaned.ok()) return cleaned.status();
    for (const GapSite& site : sites) {
      DurationScore s = ScoreDurationSite(run.truth, punched, *cleaned, site, o);
      s.duration = d;
      run.scores.push_back(std::move(s));
    }
  }
  return run;
}

double DurationSummary::BestBaselineRms() const {
  return std::min({linear.rms_mm(), cubic.rms_mm(), rigid.rms_mm(), pca.rms_mm()});
}

DurationSummary SummarizeDuration(const std::vector<DurationScore>& scores, size_t duration) {
  DurationSummary s;
  for (const DurationScore& x : scores) {
    if (x.duration != duration) continue;
    ++s.gaps;
    s.filled += x.filled ? 1 : 0;
    s.ours.Merge(x.ours);
    s.linear.Merge(x.linear);
    s.cubic.Merge(x.cubic);
    s.rigid.Merge(x.rigid);
    s.pca.Merge(x.pca);
  }
  return s;
}

}  // namespace mocap::testing
