// The picture set of a take (`mocap plot`, and `--plots` of clean, edit and batch): the gap
// map, the motion path of every marker in four views, for a BVH take its skeleton at ghost
// times along the root's path, and for the chosen markers their path view, motion graph and
// residuals; an HTML page with the pictures and the report's numbers beside them; and a
// batch's index page. PNG files, written atomically.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mocap/clean/clean.h"
#include "mocap/edit/edit_list.h"
#include "mocap/io/output_files.h"
#include "mocap/plot/view.h"
#include "mocap/status.h"

namespace mocap::tool {

struct PlotRequest {
  std::string dir;                     // where the files go (created)
  std::string stem;                    // file names start with it
  std::string title;                   // of the page
  const Take* input = nullptr;         // the raw take
  const CleanResult* clean = nullptr;  // its cleanup: fits, report, cleaned take
  // After an edit: every marker's edited motions (one per marker track, in the input's order;
  // points that are not markers have none), and the last edit's range and time, drawn as
  // bars and marks. Only markers are drawn; the other points are listed on the page.
  const std::vector<MarkerMotions>* edited = nullptr;
  const std::vector<MarkerMotions>* fitted =
      nullptr;  // the motions before the edits (else the cleanup's fits)
  std::optional<TimeRange> edit_range;
  double edit_time_s = 0.0;
  // After an edit of a BVH take: the take as its edited BVH is written (its tracks the
  // joints' positions of the new motion). The skeleton picture then shows it over the
  // input's skeleton in grey, at poses across the last edit's range.
  const Take* edited_bvh = nullptr;
  std::vector<std::string> markers;  // for the per-marker pictures; empty: chosen by work
  double current_time_s = -1.0;      // ghosts fade back from here; < 0: the middle of the take
  plot::ViewOptions view;            // for the per-marker path views
  int width_px = 960;                // of every picture (heights follow)
  int tick_frames = 0;               // per-marker path views: a tick every N frames (0: chosen)
  double ghost_interval_s = 0.25;    // per-marker path views: a ghost every so many seconds
  // A BVH take's joints whose rotation paths are drawn on their spheres (the rotation as
  // its channels give it, relative to the parent, fitted as a rotation motion): the
  // direction to the joint's first child traced, ticks every 1/30 s. A name that is not a
  // rotating joint of the skeleton is an error.
  std::vector<std::string> rotations;
  // Where the files are staged (dir declared with AddOutputFolder): they appear only when the
  // caller commits. nullptr: written at once, each atomically.
  OutputFiles* outputs = nullptr;
};

struct PlotFile {
  std::string file;  // inside dir
  std::string caption;
};

struct PlotSet {
  std::vector<PlotFile> files;
  std::string html;  // the page's file name, inside dir
};

Result<PlotSet> WritePlots(const PlotRequest& request);

// Whether pictures can be drawn here. Always, where the drawing is linked in (plots.cpp: the
// Python module, the tests); in build/bin/mocap, when its drawing plugin loads (drawing.h),
// else the loader's error. Commands ask first, so that a missing plugin stops them before
// the work, not after it.
Status DrawingAvailable();

// Marks the last of `edits` on the request: its range and time, ghosts from that time and
// its markers, unless the request already has a current time or markers of its own. A
// remove_samples' range is the time its frames span on `take`'s clock (a frame either side
// when it names one frame).
void MarkLastEdit(const std::vector<Edit>& edits, const Take& take, PlotRequest* request);

// A batch's index page: one row per take (warnings first), with a thumbnail of its gap map
// and a link to its page. `rows`: take name, status, page (relative to dir, or empty), gap
// map picture (relative), warning count, error.
struct IndexRow {
  std::string take, status, page, thumbnail, error;
  int warnings = 0;
  std::vector<std::string> first_warnings;
};
Status WriteIndexPage(const std::string& path, const std::string& title, std::vector<IndexRow> rows,
                      OutputFiles* outputs = nullptr);

}  // namespace mocap::tool
