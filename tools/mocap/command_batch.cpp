// mocap batch INPUT [-o OUTDIR] [-j N] [--shard I/N] [--config CLEAN.json] [--force]
//                   [--plots DIR]
// Cleans many takes: INPUT is a folder (searched for .c3d, .trc, .bvh and .csv files) or a
// manifest (JSON {"takes": [{"file": ..., "options": {...}}]}, or a text file with one path
// per line). Each take is cleaned as `mocap clean` does, on worker threads (oneTBB), into
// OUTDIR with its report; a take whose report records this very file with the same bytes,
// read and cleaned with the same options, is skipped, and an output made from another
// file fails its take (never replaced without --force). A summary of the batch is written as CSV
// and JSON. Exit code 0 when every take is cleaned or skipped, 1 when some failed, 2 for a usage
// error, 130 when interrupted. The runner is batch_job.h (shared with the Python module).
#include <fmt/core.h>

#include <memory>
#include <string>

#include "batch_job.h"
#include "commands.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

int RunBatchCommand(const BatchArgs& args) {
  const BatchResult r = RunBatch(args);
  if (!r.error.empty()) fmt::print(stderr, "mocap batch: {}\n", r.error);
  return r.exit_code;
}

}  // namespace

Command AddBatch(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* sub = app.add_subcommand(
      "batch", "Clean many takes (a folder or a manifest) on worker threads, resumably");
  sub->add_option(
         "input", args->input,
         "A folder of takes (searched recursively) or a manifest (JSON or one path per line)")
      ->required();
  sub->add_option("-o,--output-dir", args->output_dir,
                  "Where the cleaned takes, their reports and the summary go (default ./cleaned)");
  sub->add_option("-j,--jobs", args->jobs, "Worker threads (default: the core count)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--shard", args->shard,
                  "I/N: take every N-th take starting at I (0-based), for farms");
  sub->add_option("--config", args->config,
                  "Cleanup options as JSON: tolerance_mm, max_gap_s, rate_hz, ...");
  sub->add_option("--plots", args->plots,
                  "Draw every take's pictures and page into this folder, with an index.html");
  sub->add_flag("--force", args->force,
                "Clean every take again, even where the outputs are up to date");
  sub->add_flag("-q,--quiet", args->quiet, "No progress, only failures and errors");
  AddReadOptions(sub, &args->read_flags);
  return [args] {
    return RunGuarded("mocap batch", args->input, [&] { return RunBatchCommand(*args); });
  };
}

}  // namespace mocap::tool
