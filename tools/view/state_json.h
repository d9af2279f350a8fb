// The viewer's state as JSON (--state-json): the current time and frame, the camera, the
// selection, the tool and its settings, the edit list (the applied edits, in the schema of
// docs/edit-list.md) with the undo position, the last refusal, every marker at the current
// time with its position and where the frame shows it (and a selected one's next tick), the
// edit range with its bars' pixels, the fit's warnings with their marks' columns, and the
// timeline's playhead columns, charts and marks' row.
#pragma once

#include <nlohmann/json.hpp>

#include "renderer.h"
#include "viewer_state.h"

namespace mocap::view {

// `frame`: the frame rendered from `state` (its camera places "screen_px", in the frame's
// pixels; null for a marker in a gap or behind the camera).
nlohmann::ordered_json StateJson(const ViewerState& state, const RenderedFrame& frame);

}  // namespace mocap::view
