// One take's cleanup as `mocap clean` and `mocap batch` both run it: read, clean, write the
// cleaned take and its JSON report (both atomically), and sum it up. The report's schema is
// in docs/reports.md ("The cleanup report").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clean_options.h"
#include "input_record.h"
#include "mocap/clean/clean.h"
#include "mocap/io/take_file.h"
#include "mocap/status.h"
#include "output_plan.h"

namespace mocap::tool {

struct CleanJob {
  std::string input, output, report;  // report empty: none written
  CleanOptions options;
  std::string plots_dir;  // empty: no pictures; else the picture set and its page go there
  // Other files the job reads (a --config, a manifest): no output may be one of them.
  std::vector<PathRole> other_inputs;
  bool make_folders = false;  // the outputs' folders may be made (a batch's OUTDIR/sub/...)
  ReadTakeOptions read;       // how the input is read (--units)
};

struct CleanJobResult {
  Status status;         // why the take failed, naming the file
  bool refused = false;  // the paths were refused before any work (output_plan.h)
  CleanReport report;    // when it succeeded
  std::string format;    // the input's format
  int markers = 0;
  double duration_s = 0.0;                 // of the output take
  double seconds = 0.0;                    // wall time of the job
  int64_t frame_base = 0;                  // the file's number for the input's first row
  std::string plots_page;                  // the HTML page, when pictures were drawn
  std::string gap_map;                     // its gap map picture
  std::vector<std::string> file_warnings;  // from reading and writing
  // The input by content, taken before reading it (RunCleanJob); its path empty when the
  // take was not read from a file by the job (Python's mocap.clean): null in the report.
  InputRecord input_record;
};

// Every path is checked first (output_plan.h); the outputs appear together at the end, and
// not at all when anything fails.
CleanJobResult RunCleanJob(const CleanJob& job);

// The middle of the job, on a take in memory (RunCleanJob's, and Python's mocap.clean): the
// take cleaned with job.options and `result` filled (format, markers, frame base, report,
// the output's duration, the cleanup's seconds). Errors name job.input.
Result<CleanResult> CleanTakeForJob(const Take& take, const CleanJob& job, CleanJobResult* result);

// The report as JSON (frames in the file's own numbering), and a one-screen text summary.
nlohmann::ordered_json CleanReportJson(const CleanJob& job, const CleanJobResult& result);
std::string CleanSummaryText(const CleanJob& job, const CleanJobResult& result);

}  // namespace mocap::tool
