// Skeleton ghosts for BVH takes: the skeleton's bones (each joint to its parent, from the
// joints' world positions) drawn at ghost times along the root's path, fading as time
// recedes from the current time; the current pose in black. After an edit, the skeleton
// before it is drawn under each pose in grey, at the same time, so the change is what
// differs between the two (the paper's ghosts, section 5, for a body).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mocap/plot/view.h"
#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap::plot {

struct SkeletonViewOptions {
  ViewOptions view;
  std::vector<double> ghost_times_s;  // poses to draw (at the nearest frame)
  double current_time_s = 0.0;        // drawn solid; earlier ghosts fade over ghost_span_s
  double ghost_span_s = 1.0;
  int root = 0;  // the track whose path is drawn (none where it is not a track)
  // The take before an edit (the same joints, in the same order; its own frames): drawn in
  // grey under every pose, and its root's path thin grey. nullptr: none.
  const Take* before = nullptr;
  // Times whose poses the view also fits (of this take and of `before`), so that pictures
  // of single poses at those times share one scale; empty: only the poses drawn.
  std::vector<double> fit_times_s;
  std::string title;
  std::string view_label;  // after the title; empty: the view's name

  // An error naming the first field out of its range: the view (ViewOptions::Validate);
  // every one of ghost_times_s, fit_times_s and current_time_s finite; ghost_span_s finite
  // and non-negative.
  Status Validate() const;
};

struct SkeletonView {
  cv::Mat image;
  View view;
};

// `parents[k]`: the track index of track k's parent joint, -1 for a root. The picture, or the
// error of options.Validate() (or kInvalidArgument when `before` has other tracks).
Result<SkeletonView> DrawSkeletonView(const Take& take, const std::vector<int>& parents,
                                      const SkeletonViewOptions& options);

// The parent of every track of a BVH take (tracks follow the record's joints), or empty.
std::vector<int> BvhParents(const Take& take);

}  // namespace mocap::plot
