// The bound every take read is held to, for takes made elsewhere (the Python module's arrays)
// to be held to it the same way.
#pragma once

#include <string>

#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap {

// Ok when every coordinate of the take lies within kMaxCoordinateMm (take/limits.h; gaps
// aside), else kParseError "<source>: marker 'X', frame N: coordinate V mm is beyond +-B mm,
// larger than any capture volume" for the first one (frames as the file numbers them; the
// other kinds of point "value V is beyond +-B"). ReadTake holds every file to it.
Status CheckTakeCoordinates(const Take& take, const std::string& source);

}  // namespace mocap
