// The points of a take that are not markers (joint angles, forces, moments, powers: see
// Track::kind), as every command treats them: carried through as read, never fitted, edited
// or drawn as paths, and listed apart from the markers.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mocap/take/take.h"

namespace mocap::tool {

// The non-marker track named `name` when no marker has that name, else nullptr: for the
// commands that take marker names, to refuse a non-marker with NotAMarker.
const Track* NonMarkerNamed(const Take& take, const std::string& name);
// "'LHipMoment' is a moment, not a marker; <what>" ("edits move markers").
std::string NotAMarker(const Track& track, const std::string& what);

// [{"name", "kind"}] for every point that is not a marker, in track order.
nlohmann::ordered_json NonMarkerPointsJson(const Take& take);
// {"angle": 24, "force": 14, ...}: how many points of each kind other than marker.
nlohmann::ordered_json NonMarkerCountsJson(const Take& take);
// "24 angles, 14 forces, 13 moments, 12 powers" (empty when every point is a marker).
std::string NonMarkerCountsText(const Take& take);
int64_t MarkerCount(const Take& take);

// The take with only its marker tracks (the C3D record's camera masks cut to them); `index`,
// when given, receives each kept track's index in `take`.
Take MarkersOnly(const Take& take, std::vector<size_t>* index = nullptr);

}  // namespace mocap::tool
