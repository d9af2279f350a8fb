// mocap resample IN -o OUT [--rate HZ] [--marker NAME]... [--exact]
// Converts every valid run of every marker to a motion (Q, S) by the interpolating
// conversion and writes the positions P(t) on a frame grid at the new rate. Points that are
// not markers (angles, forces, moments, powers) are carried along, linearly interpolated in
// time per component (take/resample_linear.h): at the input's rate they are copied as read.
// A C3D output lists them in POINT:ANGLES, FORCES, ... from their kinds; like the rest of the
// input's parameters, their units (ANGLE_UNITS, ...) are not carried into it.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "mocap/fit/interpolate.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "mocap/take/resample_linear.h"
#include "output_plan.h"
#include "point_kinds.h"
#include "read_options.h"
#include "resample_job.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

struct ResampleArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, output;
  std::optional<double> rate_hz;
  std::vector<std::string> markers;
  bool exact = false;
};

// The outputs planned, the input read (its warnings printed) and the --marker names checked.
// 0, or the exit code.
int ReadResampleInput(const ResampleArgs& args, OutputFiles* files, TakeRead* input) {
  if (Status s = PlanOutputs(files, {{args.input, "the input take"}}, {{args.output, "-o"}});
      !s.ok()) {
    fmt::print(stderr, "mocap resample: {}\n", s.message());
    return RefusalExitCode(s);
  }
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.read_flags));
  if (!read.ok()) {
    fmt::print(stderr, "mocap resample: {}\n", read.status().ToString());
    return 1;
  }
  for (const std::string& w : read->warnings)
    fmt::print(stderr, "mocap resample: warning: {}\n", w);
  for (const std::string& name : args.markers) {
    if (const Track* other = NonMarkerNamed(read->take, name)) {
      fmt::print(
          stderr, "mocap resample: {}: --marker: {}\n", args.input,
          NotAMarker(*other,
                     "resample interpolates markers (the other points are always carried along)"));
      return 1;
    }
  }
  *input = std::move(read).value();
  return 0;
}

// The markers interpolated at the new rate, the other points carried along. 0, or the exit
// code.
int InterpolateMarkers(const ResampleArgs& args, const Take& in, Resampled* r) {
  InterpolateTakeOptions options;
  options.rate_hz = args.rate_hz;
  options.markers = args.markers;
  options.resample.exact_inverse = args.exact;
  Result<Resampled> result = ResampleTakeMarkers(in, options);
  if (!result.ok()) {
    fmt::print(stderr, "mocap resample: {}: {}\n", args.input, result.status().ToString());
    return 1;
  }
  *r = std::move(result).value();
  return 0;
}

// The output take formatted (its warnings printed) and committed. 0, or the exit code.
int WriteResampled(const ResampleArgs& args, const Take& out, OutputFiles* files) {
  std::vector<std::string> warnings;
  Result<std::string> bytes = FormatTake(out, args.output, &warnings);
  for (const std::string& w : warnings)
    fmt::print(stderr, "mocap resample: warning: {}: {}\n", args.output, w);
  Status written = bytes.ok() ? files->Stage(args.output, *bytes) : bytes.status();
  if (written.ok()) written = files->Commit();
  if (!written.ok()) {
    fmt::print(stderr, "mocap resample: {}\n", written.ToString());
    return 1;
  }
  return 0;
}

void PrintResampleSummary(const ResampleArgs& args, const Take& in, const Resampled& r,
                          double seconds) {
  const Take& out = r.take;
  fmt::print(stderr, "mocap resample: {} -> {}\n", args.input, args.output);
  fmt::print(stderr, "  {} frames at {:g} Hz -> {} frames at {:g} Hz, {:.3f} s of motion\n",
             in.FrameCount(), in.frame_rate_hz, out.FrameCount(), out.frame_rate_hz,
             in.FrameCount() > 0 ? in.EndTime() - in.StartTime() : 0.0);
  for (size_t i = 0; i < out.tracks.size(); ++i) {
    const Track& t = out.tracks[i];
    if (r.runs[i] < 0) {
      fmt::print(stderr, "  {:<12} {} (not a marker), linear in time {:>7} of {} frames valid\n",
                 t.name, PointKindName(t.kind), t.ValidCount(), t.FrameCount());
      continue;
    }
    fmt::print(stderr, "  {:<12} {:>3} runs {:>6} path segments {:>7} of {} frames valid\n", t.name,
               r.runs[i], r.segments[i], t.ValidCount(), t.FrameCount());
  }
  fmt::print(stderr, "  done in {:.3f} s\n", seconds);
}

int RunResample(const ResampleArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFiles files;
  TakeRead input;
  if (int code = ReadResampleInput(args, &files, &input); code != 0) return code;
  const Take& in = input.take;
  Resampled r;
  if (int code = InterpolateMarkers(args, in, &r); code != 0) return code;
  if (int code = WriteResampled(args, r.take, &files); code != 0) return code;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintResampleSummary(args, in, r, seconds);
  return 0;
}

}  // namespace

Command AddResample(CLI::App& app) {
  auto args = std::make_shared<ResampleArgs>();
  CLI::App* sub = app.add_subcommand(
      "resample",
      "Interpolate each marker's valid runs as motion path + motion graph and resample them");
  sub->add_option("input", args->input, "Input take (.csv)")->required();
  sub->add_option("-o,--output", args->output, "Output take; the format follows the extension")
      ->required();
  sub->add_option("--rate", args->rate_hz, "Output frame rate in Hz (default: the input's)")
      ->check(FrameRate());
  sub->add_option("--marker", args->markers, "Only this marker (repeatable; default: all)");
  sub->add_flag("--exact", args->exact,
                "Invert arc length by Newton at every frame instead of the table");
  AddReadOptions(sub, &args->read_flags);
  return [args] {
    return RunGuarded("mocap resample", args->input, [&] { return RunResample(*args); });
  };
}

}  // namespace mocap::tool
