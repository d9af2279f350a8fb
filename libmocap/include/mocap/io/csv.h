// CSV takes: mocap's own layout, which is also what it writes,
//
//   # frame_rate_hz: 120            (optional comment lines "# key: value" before the header)
//   # units: mm                     (optional: m, cm or mm; mm when absent)
//   # point_kind: moment LHipMoment (optional, one per column set that is not a marker:
//                                    its numbers are read as they are, not as lengths)
//   frame,time_s,LASI_x,LASI_y,LASI_z,LASI_residual,RASI_x,...
//   0,0,12.5,-3,950.25,0.8,...
//
// and the layouts users have from spreadsheets and other tools (see ParseCsv):
//
//   Time,LASI_X,LASI_Y,LASI_Z,...         (also NAME_x, NAME.x, NAME.X, NAME:x, NAME:X; the
//                                          time column may be time, time_s or "Time (s)",
//                                          and a frame column may come before it)
//   Time,LASI[0],LASI[1],LASI[2],LASI[3]  (Kinetics Toolkit's export: metres, the fourth
//                                          homogeneous coordinate optional and always 1)
//   Trajectories ...                      (a Vicon Nexus export, see vicon_csv.h)
//
// The time column is the clock: rows must be one frame apart, at a uniform step, from any
// origin; the frame column, when there is one, must count up by one from any first number.
// Positions are mm inside the library, converted from the file's units at read. A gap is an
// empty field or NaN (any spelling). Other comment lines are kept as the take's properties.
// Track::quantum_mm is the step of the printed digits, as for TRC (trc.h): 10^-d of the
// units read in, in mm, for the most decimals d among the marker's x, y, z (trailing zeros
// not counted).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/take/take.h"

namespace mocap {

// A take read from a file, with the warnings for things that were odd but readable.
struct TakeRead {
  Take take;
  std::vector<std::string> warnings;
};

// Length unit of the coordinates in a CSV file.
enum class CsvUnits { kMillimetres, kCentimetres, kMetres };

// "mm", "cm" or "m" (any case, surrounding spaces ignored), or nothing: for a `# units:`
// comment and for a command line's --units flag.
std::optional<CsvUnits> ParseCsvUnits(std::string_view text);
// "mm", "cm" or "m".
const char* CsvUnitsName(CsvUnits units);
// 1, 10 or 1000.
double MmPerUnit(CsvUnits units);

struct CsvReadOptions {
  // The unit of the file's coordinates. Unset (the default): the file's `# units:` comment,
  // else metres for the NAME[0] layout (Kinetics Toolkit), else the units row of a Vicon
  // export, else mm. Set: this unit whatever the file says (with a warning when the file says
  // another). The unit used is recorded as the take's "units" property.
  std::optional<CsvUnits> units;
  // How far a row's time may be from the uniform grid, as a fraction of the time step: the
  // room left for times printed to a few decimals. A row farther off is an error that names
  // it. An origin off the frame grid by more than this is kept as the "csv.time_offset_s"
  // property (see ParseCsv). Must be in (0, 0.5).
  double time_tolerance_steps = 0.05;

  // Ok, or kInvalidArgument saying which field is out of range.
  Status Validate() const;
};

// Reads a take from CSV text; `source` names the text in messages ("take.csv:12: ...").
//
// The header is the first line that is not blank or a `#` comment. It holds, in order: an
// optional frame column (`frame`, `Frame`, `Frame#`; or an unnamed first column, a
// spreadsheet's row index, which is ignored), a time column in seconds (`time_s`, `time`,
// `Time`, `TIME`, `Time (s)`, `time (s)`), then per marker three columns NAME_x NAME_y
// NAME_z in one of the spellings above, optionally followed by NAME_residual (after the
// `_x` spelling) or NAME[3] (after NAME[0..2]; it must be 1, empty or NaN). Every row has
// the header's number of fields.
//
// The rate is the `# frame_rate_hz:` comment, else 1 / the time step (snapped to a whole
// number of Hz, else of 0.01 Hz, when that still fits every row). Every row's time must be
// within `time_tolerance_steps` of origin + row / rate; rates from 0.001 Hz to 1 MHz, frame
// numbers and time / step up to 1e9 in magnitude.
//
// Inside the library row i is at time (first_frame + i) / rate, as everywhere: first_frame is
// the file's first time over the step, rounded; an origin off that grid by more than the
// tolerance is kept, in seconds, as the property "csv.time_offset_s". The file's numbering is
// kept in frame_number_base (file frame = first_frame + frame_number_base + row; 0 when the
// file has no frame column). FormatCsv puts both back, so a CSV read and written again has
// the same frame and time columns (exactly when its times are the shortest text of
// (first_frame + i) / rate, as mocap writes them and as spreadsheets write steps like 0.01).
Result<TakeRead> ParseCsv(std::string_view text, const std::string& source,
                          const CsvReadOptions& options);
Result<TakeRead> ParseCsv(std::string_view text, const std::string& source);
Result<TakeRead> ReadCsv(const std::string& path, const CsvReadOptions& options);
Result<TakeRead> ReadCsv(const std::string& path);

// mocap's layout, always in mm (a "units" property is written as `# units: mm`), frames
// numbered first_frame + frame_number_base + i, times (first_frame + i) / rate plus the
// "csv.time_offset_s" property when there is one. Numbers are written in the shortest form
// that reads back to the same double, so CSV -> Take -> CSV is exact.
std::string FormatCsv(const Take& take);
// Written atomically (see atomic_file.h).
Status WriteCsv(const Take& take, const std::string& path);

}  // namespace mocap
