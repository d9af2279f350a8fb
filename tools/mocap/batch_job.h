// `mocap batch`'s runner, shared by the command and the Python module (mocap.batch): the
// takes of a folder or manifest (batch_takes.h), every N-th for a shard, cleaned on worker
// threads as `mocap clean` cleans one (clean_job.h), skipped when up to date, and the
// summary written as OUTDIR/batch_summary[.shard-I-of-N].csv and .json. See docs/commands.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "flag_values.h"

namespace mocap::tool {

struct BatchArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, output_dir = "cleaned", shard, config, plots;
  int jobs = 0;  // 0: the core count
  bool force = false;
  bool quiet = false;  // no progress on stderr (failures still shown)
};

struct BatchResult {
  // 0 when every take was cleaned or skipped, 1 when some failed (or the summary could not
  // be written), 2 for a usage error (nothing done), 130 when interrupted (SIGINT, SIGTERM).
  int exit_code = 0;
  std::string error;  // why the batch did not start (exit code 1 or 2), without a prefix
  // The summary's JSON as written (empty when the batch did not start): "takes" holds the
  // rows.
  nlohmann::ordered_json summary;
};

// Ctrl-C and SIGTERM, while it runs, let the running takes finish and start no more; the
// signal handlers in place before are restored on return.
BatchResult RunBatch(const BatchArgs& args);

}  // namespace mocap::tool
