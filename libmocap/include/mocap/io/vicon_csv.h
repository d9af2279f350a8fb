// Vicon Nexus "Trajectories" CSV export:
//   Trajectories
//   100                                  (the frame rate)
//   ,,Subject:LASI,,,Subject:RASI,,,...  (labels over their X column)
//   Frame,Sub Frame,X,Y,Z,X,Y,Z,...
//   ,,mm,mm,mm,...                       (units)
//   1,0,x,y,z,...                        (frames counted from 1)
// Gaps are empty fields (rows may stop early: the rest are gaps); the section ends at a
// blank line or the end of the file. Labels keep their "Subject:" prefix, as in Nexus's C3D.
// Read only: takes are written in mocap's own CSV layout (csv.h). ParseCsv and ReadCsv hand
// such a text to ParseViconCsv. Rates from 0.001 Hz to 1 MHz, frame numbers up to 1e9.
// Track::quantum_mm is the step of the printed digits, as for TRC (trc.h).
#pragma once

#include <string>
#include <string_view>

#include "mocap/io/csv.h"

namespace mocap {

// True when the text starts like a Nexus export (its first field is "Trajectories").
bool LooksLikeViconCsv(std::string_view text);
Result<TakeRead> ParseViconCsv(std::string_view text, const std::string& source);
// options.units, when set, replaces the units row (with a warning when they differ); the
// other options are the CSV reader's and unused here.
Result<TakeRead> ParseViconCsv(std::string_view text, const std::string& source,
                               const CsvReadOptions& options);

}  // namespace mocap
