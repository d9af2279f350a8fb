// C3D: the binary capture format of Vicon, Qualisys, OptiTrack, Motion Analysis and others
// (C3D.org's "C3D file format" user guide). 512-byte blocks: a header, a parameter section
// of groups and parameters, then frames of 3D points (x, y, z and a residual word) followed
// by their analog samples. All three processor formats (Intel, DEC/VAX, MIPS/SGI), integer
// and floating-point storage.
//
// Reading follows the parameter section (POINT:USED, FRAMES, DATA_START, SCALE, RATE, UNITS,
// LABELS/LABELS2..., ANALOG:USED, RATE) and falls back on the header where a parameter is
// absent or zero. Takes beyond 65535 frames: where POINT:FRAMES is absent or saturated at
// 65535, POINT:LONG_FRAMES or the TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD frame numbers
// (32 bits in two 16-bit words) give the count, and TRIAL the first frame; the writer stores
// POINT:FRAMES as a float, adds LONG_FRAMES and the TRIAL fields, and puts 1-65535 in the
// header for older readers. Positions come out in mm. A sample is a gap when
//   - its residual word, read as a signed 16-bit integer, is negative (in float files the
//     word is stored as a float and converted first, so 65535.0, written by some exporters
//     for "unused", reads as -1: such x = y = z = 0 samples are gaps), or
//   - a coordinate is NaN or infinite.
// A real coordinate of (0, 0, 0) with a valid residual stays a valid sample.
// Damaged files the reader still reads, with a warning in TakeRead::warnings:
//   - POINT:USED disagreeing with the header's point count (word 2): the count whose
//     declared frames fill the data section (they fit, and less than one frame and one
//     512-byte block remain) is read; when both do, the one the labels match, else
//     POINT:USED. Neither: an error.
//   - A record whose offset to the next points past the parameter section: when nothing
//     follows its contents (a zero byte, the end of the records) it is the last record (a
//     writer that stored that offset in the other byte order); otherwise an error, as are
//     offsets that point back.
//   - POINT:RATE outside take/limits.h's frame rates (0.001 to 1e6 Hz): the header's rate
//     if that is one, else an error.
//   - Frame counts beyond the data: the complete frames held (see allow_truncated); counts
//     never size an allocation beyond the bytes present.
// Points that are not markers: the labels listed in POINT:ANGLES, FORCES, MOMENTS, POWERS,
// SCALARS or REACTIONS (trimmed; also lists declared in POINT:TYPE_GROUPS, and points whose
// own POINT:UNITS entry is not a length) get that Track::kind. Their positions_mm hold the
// file's numbers untouched by the length units (a float as stored, an integer times
// |POINT:SCALE|): degrees stay degrees, Nmm stay Nmm, whatever POINT:UNITS says. The writer
// stores them back as they are, so they round-trip bit for bit, and keeps those lists as
// read while they agree with the tracks' kinds (else it rewrites them from the kinds).
// Track::quantum_mm is |POINT:SCALE| in mm for an integer file (in the quantity's own units
// for the other kinds) and 0 for a float file.
// Labels are bytes: kept exactly as stored (Latin-1, UTF-8 or anything else) and written back
// the same; nothing is transcoded.
// Everything else (parameters, analog samples, header events, camera masks, processor and
// storage) goes into Take::c3d for the writer.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mocap/io/csv.h"
#include "mocap/take/take.h"

namespace mocap {

struct C3dReadOptions {
  // A file whose data section holds fewer complete frames than it declares (a cut or
  // truncated file) reads the frames it holds, with a warning; false makes that an error.
  bool allow_truncated = true;

  // A sample whose residual word is negative is invalid by the C3D specification and is
  // read as a gap. Some exporters flag every sample so while writing its coordinates; the
  // reader warns once per file when flagged samples have coordinates other than (0, 0, 0).
  // true reads those samples as valid (residual 0, no camera mask); flagged samples at
  // (0, 0, 0) stay gaps either way.
  bool ignore_residuals = false;

  // Ok: no field can be out of range (both are plain choices). Kept so that every I/O
  // options struct checks itself the same way, and for fields to come.
  Status Validate() const;
};

Result<TakeRead> ParseC3d(std::string_view bytes, const std::string& source,
                          const C3dReadOptions& options = {});
Result<TakeRead> ReadC3d(const std::string& path, const C3dReadOptions& options = {});

struct C3dWriteOptions {
  // Defaults: those of the file the take was read from, else Intel and float storage.
  std::optional<C3dProcessor> processor;
  std::optional<bool> float_storage;

  // Ok, or kInvalidArgument when `processor` holds a value that is not one of C3dProcessor's
  // (84 Intel, 85 DEC, 86 MIPS/SGI).
  Status Validate() const;
};

// A C3D file for the take: the record's parameters kept, with POINT and ANALOG parameters
// set from the take (labels, counts, rate, scale, units, data start). Gaps are written with a
// residual word of -1 and zero coordinates. Analog samples are kept when they match the
// take's frames; otherwise they are dropped with a warning. Refused (nothing written): a take
// Take::Validate refuses, frames beyond C3D's 1 to 16777216 (a first frame below 0 or past
// 16777215 minus the frames), more than 65535 points, an integer file whose coordinates do
// not fit 16 bits at its scale. The rate and scale are float32s (the rate reads back to
// float32's precision); the scale is at least float32's least normal number.
Result<std::string> FormatC3d(const Take& take, const C3dWriteOptions& options = {},
                              std::vector<std::string>* warnings = nullptr);
// Written atomically (see atomic_file.h).
Status WriteC3d(const Take& take, const std::string& path, const C3dWriteOptions& options = {},
                std::vector<std::string>* warnings = nullptr);

}  // namespace mocap
