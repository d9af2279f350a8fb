// TRC: the OpenSim / Motion Analysis marker text format. Tab (or comma) separated, LF or
// CRLF:
//   PathFileType  4  (X/Y/Z)  name.trc
//   DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame
//   OrigNumFrames <their values> Frame#  Time  M1 (three columns)  M2 ...
//           X1 Y1 Z1 X2 ...
//   <rows: frame number, time, x y z per marker>
// Gaps are blank fields or NaN in any spelling. Reading trusts the data: header counts
// that disagree with it, ragged rows (missing fields are gaps, unlabelled extra columns are
// dropped) and a time column that steps at another rate than DataRate are read with a
// warning (the rate then follows the time column); rows off that grid are skipped, frames
// without a row are gaps. Labels are the non-empty fields after Time, trimmed of spaces.
// Labels are bytes (any encoding, kept and written back exactly); a UTF-8 byte order mark
// is skipped. DataRate, and a rate taken from the Time column, must be finite and in
// (0, 1e6] Hz; frames of the grid without a row are gaps only up to 16 frames a row (plus
// 100,000) and 10 million gap samples beyond 16 times the samples held, so a jumping Time
// column cannot size the take. Units m, cm and mm convert to mm; the header's other fields
// are kept as the take's properties ("trc.CameraRate", ...) and written back.
// Track::quantum_mm is the step of the printed digits: 10^-d units in mm for the most
// decimals d among the marker's numbers (zeros that end the decimals are padding and do
// not count; with an exponent, the mantissa's last digit times its power of ten), 0 for a
// marker without numbers. Every point is a marker.
#pragma once

#include <string>
#include <string_view>

#include "mocap/io/csv.h"
#include "mocap/take/take.h"

namespace mocap {

Result<TakeRead> ParseTrc(std::string_view text, const std::string& source);
Result<TakeRead> ReadTrc(const std::string& path);

// Tab-separated, LF; numbers in their shortest exact form, gaps as blank fields.
std::string FormatTrc(const Take& take, const std::string& file_name);
Status WriteTrc(const Take& take, const std::string& path);

}  // namespace mocap
