// Reading an edit list (the JSON schema in docs/edit-list.md) and fitting a take's markers for it:
// shared by `mocap edit` and `mocap plot --edits`. Every error names the file, the edit's
// index and the field.
#pragma once

#include <string>
#include <vector>

#include "mocap/edit/edit_list.h"
#include "mocap/fit/fit.h"

namespace mocap::tool {

Result<std::vector<Edit>> ReadEdits(const std::string& path);
// The same from text; `source` names it in messages. Nesting deeper than kMaxJsonDepth,
// numbers out of a double's range and every other malformation are errors, never a crash.
Result<std::vector<Edit>> ParseEditList(const std::string& text, const std::string& source);

// The edit list as text in the same schema, which ParseEditList reads back to the very same
// edits (numbers are written with enough digits to round-trip; options at their defaults
// are left out). Written by `mocap view --save-edits`.
std::string EditListText(const std::vector<Edit>& edits);

// Every marker of a take fitted as `mocap edit` fits it, as the markers' motions, one per
// marker track in track order (points that are not markers are not fitted, so "all" in an
// edit never reaches them); an error names `file` and the marker.
Result<std::vector<MarkerMotions>> FitMarkerMotions(const Take& take, const FitOptions& options,
                                                    const std::string& file);

// An error when an edit names a point of the take that is not a marker: "EDITS: edit 2
// (spatial_translate): 'LHipMoment' is a moment, not a marker; edits move markers".
Status CheckEditsNameMarkers(const std::vector<Edit>& edits, const Take& take,
                             const std::string& edits_file);

}  // namespace mocap::tool
