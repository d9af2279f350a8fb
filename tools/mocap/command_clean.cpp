// mocap clean IN -o OUT [--tolerance-mm X] [--max-gap-s S] [--rate HZ] [--report R.json]
//                       [--config CLEAN.json] [--plots DIR]
// Cleans one take (clean/clean.h): spikes out, short gaps filled through the motion, jitter
// gone, long gaps left; writes the cleaned take in the output's format, the JSON report, and
// a one-screen summary on stderr.
#include <fmt/core.h>

#include <memory>
#include <optional>
#include <string>

#include "clean_job.h"
#include "cli_checks.h"
#include "commands.h"
#include "fit_flags.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

struct CleanArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, output, report, config, plots;
  FitFlags fit;
  std::optional<double> rate_hz;
  bool quiet = false;
};

int RunClean(const CleanArgs& args) {
  CleanJob job;
  job.input = args.input;
  job.output = args.output;
  job.report = args.report;
  job.plots_dir = args.plots;
  job.other_inputs = {{args.config, "the --config file"}};
  job.read = ReadOptionsFromFlags(args.read_flags);
  if (!args.config.empty()) {
    if (Status s = ReadCleanOptionsFile(args.config, &job.options); !s.ok()) {
      fmt::print(stderr, "mocap clean: {}\n", s.message());
      return 2;
    }
  }
  // Flags override the config file.
  args.fit.ApplyTo(&job.options.fit);
  if (args.rate_hz) job.options.rate_hz = args.rate_hz;
  const CleanJobResult r = RunCleanJob(job);
  for (const std::string& w : r.file_warnings) fmt::print(stderr, "mocap clean: warning: {}\n", w);
  if (!r.status.ok()) {
    fmt::print(stderr, "mocap clean: {}\n", r.refused ? r.status.message() : r.status.ToString());
    return r.refused ? 2 : 1;
  }
  if (!args.quiet) fmt::print(stderr, "{}", CleanSummaryText(job, r));
  if (!args.quiet && !r.plots_page.empty()) fmt::print(stderr, "  pictures: {}\n", r.plots_page);
  return 0;
}

}  // namespace

Command AddClean(CLI::App& app) {
  auto args = std::make_shared<CleanArgs>();
  CLI::App* sub = app.add_subcommand(
      "clean", "Clean a take: remove spikes, fill short gaps through the motion, remove jitter");
  sub->add_option("input", args->input, "Input take (.c3d, .trc, .bvh, .csv)")->required();
  sub->add_option("-o,--output", args->output,
                  "The cleaned take (format from the extension); written atomically")
      ->required();
  AddFitFlags(sub, &args->fit,
              {"Largest change at valid samples (default: from each marker's noise)",
               "Fill gaps up to this long (default 0.5 s); longer ones stay gaps"});
  sub->add_option("--rate", args->rate_hz, "Output frame rate (default: the input's frames)")
      ->check(FrameRate());
  sub->add_option("--report", args->report, "What was done, as JSON (schema in docs/reports.md)");
  sub->add_option("--config", args->config,
                  "Cleanup options as JSON (the keys of a batch --config); flags win");
  sub->add_option("--plots", args->plots,
                  "Draw the diagnostic pictures and an HTML page into this folder");
  sub->add_flag("-q,--quiet", args->quiet, "No summary on stderr");
  AddReadOptions(sub, &args->read_flags);
  return [args] { return RunGuarded("mocap clean", args->input, [&] { return RunClean(*args); }); };
}

}  // namespace mocap::tool
