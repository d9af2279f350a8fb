// Bounds that keep absurd input (a rate of 1e9 Hz, a 1e12 mm coordinate, a factor of 1e300)
// from sizing an allocation: the sizes a take may reach are checked before the memory is
// asked for, and an oversized one is an error naming the value.
#pragma once

#include <cstdint>
#include <string>

#include "mocap/status.h"

namespace mocap {

// The frame rates a take may have (Hz), one range for every reader, every writer, a take
// built in code (Take::Validate) and every command's output rate (resample, clean): a frame
// every 1000 s to a million frames a second. Above every capture system's rate; below it,
// times and durations in seconds stay far from the values (1e15 s and more) whose steps a
// double no longer resolves. Both ends survive C3D's float32 POINT:RATE: 1e6 is exact in
// float32 and 1e-3 rounds up, so a rate in range reads back in range.
constexpr double kMinFrameRateHz = 1e-3;
constexpr double kMaxFrameRateHz = 1e6;
// The lowest output rate a command may be asked for: the lowest frame rate (an older name).
constexpr double kMinOutputRateHz = kMinFrameRateHz;

// The largest first frame (Take::first_frame), either sign: at 1 kHz eleven days of
// recording before the take starts. Every text format holds it (a time of at most 1e12 s,
// printed exactly, gives the frame back to far within a step) and so does an int32; C3D
// holds fewer (frames 1 to 2^24, see c3d.h), and its writer refuses more.
constexpr int64_t kMaxFirstFrame = 1000000000;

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

// OK when `rate_hz` is in [kMinFrameRateHz, kMaxFrameRateHz]; else an error "<what> X Hz
// is outside the accepted 0.001 to 1000000 Hz" (`what` names the field: "the frame rate",
// "--rate", "rate_hz").
Status CheckFrameRate(double rate_hz, const std::string& what);
// The accepted rates, for messages: "0.001 to 1000000 Hz".
std::string FrameRateRangeText();
// OK when |first_frame| <= kMaxFirstFrame; else an error "<what> N is beyond the accepted
// -1000000000 to 1000000000".
Status CheckFirstFrame(int64_t first_frame, const std::string& what);

// The most memory (bytes) one take's samples may need: half of this machine's physical
// memory.
double TakeMemoryBudgetBytes();

// OK when `frames` rows of `tracks` markers fit the budget (positions and residuals); else
// an error "<what>: N frames of M markers would need X GB, more than ...". `frames` may be
// a double so that an overflowing count is caught before it is converted.
Status CheckTakeSize(double frames, double tracks, const std::string& what);

}  // namespace mocap
