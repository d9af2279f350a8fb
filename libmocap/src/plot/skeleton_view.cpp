#include "mocap/plot/skeleton_view.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "mocap/plot/chart.h"
#include "mocap/plot/palette.h"
#include "option_checks.h"

namespace mocap::plot {

std::vector<int> BvhParents(const Take& take) {
  if (!take.bvh || take.bvh->joints.size() != take.tracks.size()) return {};
  std::vector<int> parents;
  for (const BvhJoint& j : take.bvh->joints) parents.push_back(j.parent);
  return parents;
}

Status SkeletonViewOptions::Validate() const {
  using namespace internal;
  if (Status s = Within("SkeletonViewOptions::view", view.Validate()); !s.ok()) return s;
  for (size_t i = 0; i < ghost_times_s.size(); ++i) {
    if (Status s = CheckFinite("SkeletonViewOptions::ghost_times_s[" + std::to_string(i) + "]",
                               ghost_times_s[i]);
        !s.ok()) {
      return s;
    }
  }
  for (size_t i = 0; i < fit_times_s.size(); ++i) {
    if (Status s = CheckFinite("SkeletonViewOptions::fit_times_s[" + std::to_string(i) + "]",
                               fit_times_s[i]);
        !s.ok()) {
      return s;
    }
  }
  return FirstError({
      CheckFinite("SkeletonViewOptions::current_time_s", current_time_s),
      CheckNonNegative("SkeletonViewOptions::ghost_span_s", ghost_span_s),
  });
}

namespace {

// The frame nearest time t, within the take.
int64_t FrameAt(const Take& take, double t) {
  const int64_t frames = take.FrameCount();
  return std::clamp<int64_t>(
      static_cast<int64_t>(std::llround(t * take.frame_rate_hz)) - take.first_frame, 0,
      std::max<int64_t>(0, frames - 1));
}

const Track* RootTrack(const Take& take, int root) {
  if (root >= 0 && root < static_cast<int>(take.tracks.size()))
    return &take.tracks[static_cast<size_t>(root)];
  return nullptr;
}

// The corners of the box the view fits: every track at the poses shown, and the root's
// whole path.
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
};

void AddShown(const Take& take, const SkeletonViewOptions& o, Bounds* bounds) {
  Bounds& b = *bounds;
  std::vector<int64_t> shown;
  for (double t : o.ghost_times_s) shown.push_back(FrameAt(take, t));
  for (double t : o.fit_times_s) shown.push_back(FrameAt(take, t));
  shown.push_back(FrameAt(take, o.current_time_s));
  for (const Track& t : take.tracks) {
    for (int64_t f : shown) {
      if (f < t.FrameCount() && t.IsValid(f))
        b.lo = b.lo.cwiseMin(t.positions_mm.row(f).transpose()),
        b.hi = b.hi.cwiseMax(t.positions_mm.row(f).transpose());
    }
  }
  if (const Track* r = RootTrack(take, o.root)) {
    for (int64_t f = 0; f < r->FrameCount(); ++f) {
      if (r->IsValid(f))
        b.lo = b.lo.cwiseMin(r->positions_mm.row(f).transpose()),
        b.hi = b.hi.cwiseMax(r->positions_mm.row(f).transpose());
    }
  }
}

Bounds ShownBounds(const Take& take, const SkeletonViewOptions& o) {
  Bounds b;
  AddShown(take, o, &b);
  if (o.before != nullptr) AddShown(*o.before, o, &b);
  return b;
}

cv::Point2d Pixel(const View& view, const Track& t, int64_t f) {
  const Eigen::Vector2d p = view.Project(t.positions_mm.row(f).transpose());
  return cv::Point2d(p.x(), p.y());
}

// The bones of frame f: each joint to its parent.
void DrawBones(const Take& take, const std::vector<int>& parents, int64_t f,
               const cv::Scalar& colour, const View& view, cv::Mat* image) {
  for (size_t k = 0; k < take.tracks.size() && k < parents.size(); ++k) {
    const int p = parents[k];
    if (p < 0) continue;
    const Track& a = take.tracks[k];
    const Track& b = take.tracks[static_cast<size_t>(p)];
    if (f >= a.FrameCount() || f >= b.FrameCount() || !a.IsValid(f) || !b.IsValid(f)) continue;
    DrawPolyline(*image, {Pixel(view, b, f), Pixel(view, a, f)}, colour, 2);
  }
}

// Poses, the oldest first; each blended in by its opacity, the skeleton before the edit
// (if any) under it in grey.
void DrawPoses(const Take& take, const std::vector<int>& parents, const SkeletonViewOptions& o,
               SkeletonView* out) {
  std::vector<std::pair<double, int64_t>> poses;
  for (double t : o.ghost_times_s) {
    if (t < o.current_time_s) poses.emplace_back(t, FrameAt(take, t));
  }
  std::sort(poses.begin(), poses.end());
  poses.emplace_back(o.current_time_s, FrameAt(take, o.current_time_s));
  for (const auto& [t, f] : poses) {
    const double alpha =
        std::clamp(1.0 - (o.current_time_s - t) / std::max(1e-9, o.ghost_span_s), 0.08, 1.0);
    cv::Mat drawn = out->image.clone();
    if (o.before != nullptr)
      DrawBones(*o.before, parents, FrameAt(*o.before, t), kGrey, out->view, &drawn);
    DrawBones(take, parents, f, kBlack, out->view, &drawn);
    cv::addWeighted(drawn, alpha, out->image, 1.0 - alpha, 0.0, out->image);
  }
}

}  // namespace

Result<SkeletonView> DrawSkeletonView(const Take& take, const std::vector<int>& parents,
                                      const SkeletonViewOptions& o) {
  if (Status s = o.Validate(); !s.ok()) return s;
  if (o.before != nullptr) {
    bool same = o.before->tracks.size() == take.tracks.size();
    for (size_t k = 0; same && k < take.tracks.size(); ++k)
      same = o.before->tracks[k].name == take.tracks[k].name;
    if (!same) {
      return Status(ErrorCode::kInvalidArgument,
                    "SkeletonViewOptions::before: the take before the edit has other joints "
                    "than the one drawn (expected the same names in the same order)");
    }
  }
  const Bounds b = ShownBounds(take, o);
  SkeletonView out{cv::Mat(o.view.height_px, o.view.width_px, CV_8UC3, kWhite),
                   View::Fit(o.view, b.lo, b.hi)};
  DrawText(
      out.image,
      o.title + " (" +
          (o.view_label.empty() ? std::string(ViewKindName(o.view.kind)) + " view" : o.view_label) +
          ")",
      {0.5 * o.view.width_px, 0.6 * o.view.margin_px}, 0.55, kBlack, 0);
  // The root's path, before the edit thin grey.
  if (const Track* r = o.before != nullptr ? RootTrack(*o.before, o.root) : nullptr) {
    std::vector<cv::Point2d> line;
    for (int64_t f = 0; f < r->FrameCount(); ++f)
      line.push_back(r->IsValid(f) ? Pixel(out.view, *r, f) : cv::Point2d(NAN, NAN));
    DrawPolyline(out.image, line, kGrey, 1);
  }
  if (const Track* r = RootTrack(take, o.root)) {
    std::vector<cv::Point2d> line;
    for (int64_t f = 0; f < r->FrameCount(); ++f)
      line.push_back(r->IsValid(f) ? Pixel(out.view, *r, f) : cv::Point2d(NAN, NAN));
    DrawPolyline(out.image, line, kSkyBlue, 2);
  }
  DrawPoses(take, parents, o, &out);
  return out;
}

}  // namespace mocap::plot
