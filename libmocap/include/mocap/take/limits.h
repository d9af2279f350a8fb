// Bounds that keep absurd input (a rate of 1e9 Hz, a 1e12 mm coordinate, a factor of 1e300)
// from sizing an allocation: the sizes a take may reach are checked before the memory is
// asked for, and an oversized one is an error naming the value.
#pragma once

#include <cstdint>
#include <string>

#include "mocap/status.h"

namespace mocap {

// The highest frame rate accepted anywhere (Hz): above every capture system's.
constexpr double kMaxFrameRateHz = 1e6;
// The lowest output rate a command may be asked for (Hz): a frame every 1000 s. The CSV
// reader holds files to it too, so whatever is written reads back.
constexpr double kMinOutputRateHz = 1e-3;

// The largest coordinate a take may hold (mm): 1e15 mm is a billion km, beyond any capture
// volume, and far enough from double overflow that lengths and their squares stay finite.
// A wilder value in a file is an error at read (ReadTake); up to it, a wild sample is data
// that the cleanup removes as a spike.
constexpr double kMaxCoordinateMm = 1e15;

// The BVH unit (mm per file unit) a reader accepts: a micrometre to a kilometre. Outside
// it the positions (offsets times the unit) lose all their digits or leave every capture
// volume, and the writer, which divides by it, could not give the file back.
constexpr double kMinBvhUnitMm = 1e-6;
constexpr double kMaxBvhUnitMm = 1e6;

// The largest frame number an edit may name (remove_samples' frames), either sign: far past
// any take a machine could hold (CheckTakeSize allows far fewer rows), and exact in a
// double, so that the JSON number converts to int64 without loss.
constexpr double kMaxFrameNumber = 1e12;

// The largest capture noise sigma a track may record (Track::capture_sigma_mm), in mm: a
// metre of jitter is no capture; a file stating more is an error.
constexpr double kMaxCaptureSigmaMm = 1000.0;

// The most memory (bytes) one take's samples may need: half of this machine's physical
// memory.
double TakeMemoryBudgetBytes();

// OK when `frames` rows of `tracks` markers fit the budget (positions and residuals); else
// an error "<what>: N frames of M markers would need X GB, more than ...". `frames` may be
// a double so that an overflowing count is caught before it is converted.
Status CheckTakeSize(double frames, double tracks, const std::string& what);

}  // namespace mocap
