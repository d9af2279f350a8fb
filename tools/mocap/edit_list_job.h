// An edit list applied to a take, as `mocap edit` and Python's `mocap.edit` both run it: one
// function, so that the two cannot drift (a copy in the Python module once wrote a BVH take's
// `rotate` and IK moves as if they were not there). The markers are fitted, the edits
// applied in order, and the output take built for the output's format: from the skeleton
// (bones rigid, the rotations retimed and turned) for a BVH take written as BVH or with
// skeleton edits in its list, else from the markers' edited motions at the input's frames.
// The report (`mocap edit --report`) is built here too.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bvh_edit.h"
#include "edit_job.h"
#include "mocap/document/remove_samples.h"
#include "mocap/edit/edit_list.h"
#include "mocap/fit/fit.h"
#include "mocap/io/take_file.h"
#include "mocap/take/take.h"

namespace mocap::tool {

// The names the messages and the report use.
struct EditListNames {
  std::string input;   // the take's file ("" for a take made in memory)
  std::string edits;   // the edit list's file, or what stands for it
  std::string output;  // the output's path ("" when there is none yet)
};

// How the output take is made from the edited motions.
struct EditListOptions {
  // false (the default): a marker format's take keeps the capture where no edit acts and
  // carries its detail through the edits (capture_detail.h); true (`--from-fit`): the edited
  // fit at every frame, smooth. A take built from the skeleton is the same either way.
  bool from_fit = false;
};

// What one edit did: its own warnings (without any prefix), the samples a remove_samples
// took out, and for a skeleton edit (IK or rotate) its report.
struct EditDone {
  std::vector<std::string> warnings;
  std::vector<RemovedSamples> removed;
  std::optional<SkeletonEditReport> skeleton;
};

struct EditListOutcome {
  std::vector<MarkerMotions> fitted;  // every marker's fit, before the edits
  std::vector<MarkerMotions> edited;  // after them
  BvhEditTrail trail;
  int64_t frame_count = 0;
  bool from_skeleton = false;                // `take` was built from the skeleton (BVH record kept)
  Take take;                                 // the output take
  std::vector<std::string> fit_warnings;     // markers with samples but no fitted motion
  std::vector<std::string> output_warnings;  // building the output take (no prefix)
  std::vector<EditDone> edits;               // one per edit, in order
};

// The edit list applied to `take` for an output of `output_format` (a BVH take's skeleton is
// used for kBvh, or for any format when the list has skeleton edits). Errors carry the
// whole message after the command's name, naming the edit list and the edit (`LIST: edit 2
// (rotate): ...`), the output, or the input's fit.
Result<EditListOutcome> RunEditList(const Take& take, const std::vector<Edit>& edits,
                                    const FitOptions& fit_options, TakeFormat output_format,
                                    const EditListNames& names,
                                    const EditListOptions& options = {});

// The same from markers fitted already (`fitted`, as FitTakeForEdits gives them: the viewer's
// document holds them), so nothing is fitted again; `fit_warnings` stays empty. An empty
// `names.edits` leaves the list's name out of the messages ("edit 2 (rotate): ...").
Result<EditListOutcome> ApplyEditListToFit(const Take& take, const std::vector<Edit>& edits,
                                           std::vector<MarkerMotions> fitted,
                                           TakeFormat output_format, const EditListNames& names,
                                           const EditListOptions& options = {});

// What `mocap plot --edits` (and Python's `mocap.plot`) draw: the edits applied to `fitted`,
// and a BVH take's skeleton after them. A skeleton that cannot be built is a note (the
// markers are still drawn), not an error; an edit that cannot be applied is, naming the
// list (`edits_name`) and the edit.
struct EditsForPlots {
  std::vector<MarkerMotions> edited;
  std::optional<Take> skeleton;  // a BVH take's, after the edits
  std::string note;              // why the skeleton is not there, for a BVH take
};
Result<EditsForPlots> ApplyEditsForPlots(const Take& take, const std::vector<Edit>& edits,
                                         const std::vector<MarkerMotions>& fitted,
                                         const std::string& edits_name);

// `mocap edit --report`'s JSON: the input, list and output names, the frame count and
// duration (frames / rate, as `mocap info` and the cleanup report give it), the warnings,
// the reader's warnings, one entry per edit (its op, markers, warnings, removed samples, the
// IK or rotate report), the points that are not markers, and for a BVH output the input
// frame each output frame shows.
nlohmann::json EditReportJson(const Take& take, const std::vector<Edit>& edits,
                              const EditListOutcome& outcome, const EditListNames& names,
                              const std::vector<std::string>& file_warnings,
                              TakeFormat output_format);

// Every warning of the outcome in the order `mocap edit` prints them: the fit's, each
// edit's ("edit N: ..."), the output's, then the skeleton edits' ("edit N: ...").
std::vector<std::string> EditListWarnings(const EditListOutcome& outcome);

}  // namespace mocap::tool
