// mocap resample IN -o OUT [--rate HZ] [--marker NAME]... [--exact]
// Converts every valid run of every marker to a motion (Q, S) by the interpolating
// conversion and writes the positions P(t) on a frame grid at the new rate.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "cli_checks.h"
#include "commands.h"
#include "read_options.h"
#include "mocap/fit/interpolate.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

struct ResampleArgs {
  std::string units;  // --units: a CSV input's units
  std::string input, output;
  double rate_hz = 0.0;
  std::vector<std::string> markers;
  bool exact = false;
};

int RunResample(const ResampleArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFiles files;
  if (Status s = PlanOutputs(&files, {{args.input, "the input take"}}, {{args.output, "-o"}}); !s.ok()) {
    fmt::print(stderr, "mocap resample: {}\n", s.message());
    return RefusalExitCode(s);
  }
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.units));
  if (!read.ok()) {
    fmt::print(stderr, "mocap resample: {}\n", read.status().ToString());
    return 1;
  }
  for (const std::string& w : read->warnings) fmt::print(stderr, "mocap resample: warning: {}\n", w);
  InterpolateTakeOptions options;
  options.rate_hz = args.rate_hz;
  options.markers = args.markers;
  options.resample.exact_inverse = args.exact;
  Result<InterpolateTakeResult> result = InterpolateTake(read->take, options);
  if (!result.ok()) {
    fmt::print(stderr, "mocap resample: {}: {}\n", args.input, result.status().ToString());
    return 1;
  }
  std::vector<std::string> warnings;
  Result<std::string> bytes = FormatTake(result->take, args.output, &warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "mocap resample: warning: {}: {}\n", args.output, w);
  Status written = bytes.ok() ? files.Stage(args.output, *bytes) : bytes.status();
  if (written.ok()) written = files.Commit();
  if (!written.ok()) {
    fmt::print(stderr, "mocap resample: {}\n", written.ToString());
    return 1;
  }
  const Take& in = read->take;
  const Take& out = result->take;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print(stderr, "mocap resample: {} -> {}\n", args.input, args.output);
  fmt::print(stderr, "  {} frames at {:g} Hz -> {} frames at {:g} Hz, {:.3f} s of motion\n", in.FrameCount(),
             in.frame_rate_hz, out.FrameCount(), out.frame_rate_hz,
             in.FrameCount() > 0 ? in.EndTime() - in.StartTime() : 0.0);
  for (size_t i = 0; i < out.tracks.size(); ++i) {
    const Track& t = out.tracks[i];
    fmt::print(stderr, "  {:<12} {:>3} runs {:>6} path segments {:>7} of {} frames valid\n", t.name,
               result->runs[i], result->segments[i], t.ValidCount(), t.FrameCount());
  }
  fmt::print(stderr, "  done in {:.3f} s\n", seconds);
  return 0;
}

}  // namespace

Command AddResample(CLI::App& app) {
  auto args = std::make_shared<ResampleArgs>();
  CLI::App* sub = app.add_subcommand(
      "resample", "Interpolate each marker's valid runs as motion path + motion graph and resample them");
  sub->add_option("input", args->input, "Input take (.csv)")->required();
  sub->add_option("-o,--output", args->output, "Output take; the format follows the extension")->required();
  sub->add_option("--rate", args->rate_hz, "Output frame rate in Hz (default: the input's)")
      ->check(FrameRate());
  sub->add_option("--marker", args->markers, "Only this marker (repeatable; default: all)");
  sub->add_flag("--exact", args->exact, "Invert arc length by Newton at every frame instead of the table");
  AddReadOptions(sub, &args->units);
  return [args] { return RunGuarded("mocap resample", args->input, [&] { return RunResample(*args); }); };
}

}  // namespace mocap::tool
