// mocap batch's runner (batch_job.h): the takes listed and checked, cleaned on worker
// threads as `mocap clean` cleans one, skipped when up to date, and summed up.
#include "batch_job.h"

#include <fmt/core.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "batch_takes.h"
#include "clean_job.h"
#include "input_record.h"
#include "json_text.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "plots.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct Outcome {
  std::string status = "pending";  // cleaned, skipped, failed, interrupted
  CleanJobResult result;
  std::string error;
};

std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

// `dir` and the folders above it that are missing, made one by one; one that another
// process makes meanwhile (EEXIST) is as good. An error names the folder and the reason.
Status MakeFolders(const fs::path& dir) {
  if (dir.empty()) return Status::Ok();
  fs::path at;
  for (const fs::path& part : dir.lexically_normal()) {
    at /= part;
    if (::mkdir(at.c_str(), 0777) == 0) continue;
    const int error = errno;  // before anything else can change it
    std::error_code ec;
    if (error == EEXIST && fs::is_directory(at, ec)) continue;
    return Status(ErrorCode::kIoError, fmt::format("{}: cannot create the folder: {}", at.string(),
                                                   error == EEXIST ? "it exists and is not a folder"
                                                                   : std::strerror(error)));
  }
  return Status::Ok();
}

// A take's name inside OUTDIR must stay inside it: relative, without "..", and not through
// a link that leads out.
Status CheckInside(const fs::path& dir, const std::string& relative, const std::string& role) {
  const fs::path r = fs::path(relative).lexically_normal();
  bool escapes = r.empty() || r.is_absolute() || r.has_root_name();
  for (const fs::path& part : r) escapes = escapes || part == "..";
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(dir, ec), full = fs::weakly_canonical(dir / r, ec);
  auto it = std::mismatch(root.begin(), root.end(), full.begin(), full.end());
  escapes = escapes || it.first != root.end();
  if (!escapes) return Status::Ok();
  return Status(ErrorCode::kInvalidArgument,
                role + " " + (dir / relative).string() + " would lie outside " + dir.string() +
                    "; mocap batch writes only inside its output folder");
}

// The cleanup report at `path` (clean_job.h), or a discarded value when there is none.
Json ReadCleanupReport(const std::string& path) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return Json(Json::value_t::discarded);
  Json j = Json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("options") || !j.contains("totals") ||
      !j.contains("input") || !j["input"].is_string())
    return Json(Json::value_t::discarded);
  return j;
}

// An output that exists already must be one mocap made: a cleanup report beside it. Anything
// else there (a raw take inside OUTDIR, a user's file) is never replaced. (Whether it was
// made from this take is each take's own question: JudgeOutputs.) A batch writes a take's
// output a moment before its report, so an output found alone is looked at again briefly:
// another batch into the same folder may be between the two.
Status CheckOwnOutput(const std::string& out, const BatchTake& t) {
  std::error_code ec;
  for (int look = 0; look < 10; ++look) {
    if (!fs::exists(out, ec)) return Status::Ok();
    if (!ReadCleanupReport(out + ".report.json").is_discarded()) return Status::Ok();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return Status(ErrorCode::kInvalidArgument,
                out + " exists and was not made by mocap batch from " + t.input +
                    " (no cleanup report beside it); "
                    "mocap never replaces a file it did not make: choose another output folder");
}

// Every path of the batch checked before any work: names stay inside OUTDIR (and the
// pictures' folder), no output is an input (any take, the manifest, the config) or a file
// the batch did not make, none is a folder, device or FIFO, no two outputs share a path.
// A take whose names the file system cannot hold fails alone (in *doomed), the rest go on.
Status PlanBatch(const BatchArgs& args, const std::vector<BatchTake>& takes,
                 const std::string& suffix, std::map<size_t, std::string>* doomed) {
  std::error_code ec;
  if (fs::exists(args.output_dir, ec) && !fs::is_directory(args.output_dir, ec)) {
    return Status(ErrorCode::kInvalidArgument,
                  "-o " + args.output_dir + ": exists and is not a folder");
  }
  if (fs::is_directory(args.input, ec) &&
      fs::weakly_canonical(args.input, ec) == fs::weakly_canonical(args.output_dir, ec)) {
    return Status(ErrorCode::kInvalidArgument,
                  "-o " + args.output_dir +
                      " is the input folder: the cleaned takes would replace the raw ones. Choose "
                      "another folder (a folder inside the input folder is fine: it is never "
                      "searched for takes)");
  }
  OutputFiles plan;
  for (const BatchTake& t : takes) {
    if (CheckInputFile(t.input).ok())
      (void)plan.AddInput(t.input, "the input take");  // a missing take fails alone
  }
  if (!fs::is_directory(args.input, ec)) (void)plan.AddInput(args.input, "the manifest");
  if (!args.config.empty()) (void)plan.AddInput(args.config, "the --config file");
  std::map<std::string, std::string> listed;  // output -> the take that gets it
  for (size_t i = 0; i < takes.size(); ++i) {
    const BatchTake& t = takes[i];
    const std::string role = "the output of " + t.input + ",";
    if (Status s = CheckInside(args.output_dir, t.relative, role); !s.ok()) return s;
    const std::string out = (fs::path(args.output_dir) / t.relative).lexically_normal().string();
    const std::string same = fs::weakly_canonical(t.input, ec).string();
    if (auto [it, fresh] = listed.emplace(out, same); !fresh) {
      return Status(ErrorCode::kInvalidArgument,
                    it->second == same
                        ? t.input + " is listed twice"
                        : t.input + " and another take would both be cleaned into " + out);
    }
    const std::string name = fs::path(out).filename().string() + ".report.json";
    if (name.size() > 255) {
      (*doomed)[i] = t.input + ": the report's name " + fs::path(out).filename().string() +
                     ".report.json is longer than a file name may be (255 bytes)";
      continue;
    }
    if (Status s = plan.AddOutput(out, role, true); !s.ok()) return s;
    if (Status s = CheckOwnOutput(out, t); !s.ok()) return s;
    if (Status s = plan.AddOutput(out + ".report.json", "the report of " + t.input + ",", true);
        !s.ok())
      return s;
  }
  const std::string summary = (fs::path(args.output_dir) / ("batch_summary" + suffix)).string();
  if (Status s = plan.AddOutput(summary + ".csv", "the summary", true); !s.ok()) return s;
  if (Status s = plan.AddOutput(summary + ".json", "the summary", true); !s.ok()) return s;
  if (!args.plots.empty()) {
    if (Status s = DrawingAvailable(); !s.ok()) return s;  // before any take is worked on
    if (Status s = plan.AddOutputFolder(args.plots, "--plots"); !s.ok()) return s;
    if (Status s = plan.AddOutput((fs::path(args.plots) / ("index" + suffix + ".html")).string(),
                                  "the index", true);
        !s.ok())
      return s;
    for (size_t i = 0; i < takes.size(); ++i) {
      if (doomed->count(i) > 0) continue;
      const std::string role = "the pictures of " + takes[i].input + ",";
      if (Status s = CheckInside(args.plots, takes[i].relative, role); !s.ok()) return s;
      if (Status s =
              plan.AddOutputFolder((fs::path(args.plots) / takes[i].relative).string(), role);
          !s.ok())
        return s;
    }
  }
  return Status::Ok();
}

// Progress: a bar on a terminal, a line per take otherwise.
class Progress {
 public:
  Progress(size_t total, bool quiet)
      : total_(total),
        tty_(::isatty(2) == 1),
        quiet_(quiet),
        start_(std::chrono::steady_clock::now()) {}

  void Started(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = name;
    if (tty_ && !quiet_) DrawBar();
  }
  void Finished(const std::string& name, const Outcome& o) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (quiet_) {  // failures still shown
      if (o.status == "failed") fmt::print(stderr, "batch: {} failed: {}\n", name, o.error);
      return;
    }
    const double elapsed = Seconds();
    std::string line;
    if (o.status == "failed") {
      line = fmt::format("batch: [{}/{}] {} failed: {}", done_, total_, name, o.error);
    } else if (o.status == "skipped") {
      line = fmt::format("batch: [{}/{}] {} skipped (outputs up to date)", done_, total_, name);
    } else {
      line = fmt::format("batch: [{}/{}] {} cleaned in {:.2f} s ({} gaps filled, {} warnings)",
                         done_, total_, name, o.result.seconds, o.result.report.gaps_filled,
                         o.result.report.warnings.size());
    }
    if (tty_) {
      if (o.status == "failed")
        fmt::print(stderr, "\r\033[K{}\n", line);  // failures stay on screen
      DrawBar();
    } else {
      fmt::print(stderr, "{} [{:.1f} s elapsed]\n", line, elapsed);
    }
  }
  void End() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && !quiet_) fmt::print(stderr, "\n");
  }

 private:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void DrawBar() {
    const double elapsed = Seconds();
    const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    const int width = 30;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
    fmt::print(stderr, "\r\033[K[{}{}] {}/{} takes, {:.2f} takes/s, ETA {:.0f} s, now {}",
               std::string(static_cast<size_t>(filled), '='),
               std::string(static_cast<size_t>(width - filled), ' '), done_, total_, rate, eta,
               current_.substr(0, 40));
  }

  std::mutex mutex_;
  size_t total_, done_ = 0;
  bool tty_, quiet_;
  std::string current_;
  std::chrono::steady_clock::time_point start_;
};

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// INPUT is a folder or a manifest; a take given alone is a usage error. 0 when it is
// usable, else the exit code (the message printed).
int CheckBatchInput(const std::string& input, std::string* error) {
  std::error_code ec;
  if (fs::is_directory(input, ec)) return 0;
  if (Result<FileIdentity> id = CheckInputFile(input); !id.ok()) {
    *error = fmt::format("{} (expected a folder of takes or a manifest)", id.status().message());
    return 2;
  }
  if (IsTakeFile(input)) {
    *error = fmt::format(
        "{} is a take; mocap batch expects a folder of takes or a manifest "
        "(a JSON or "
        "text list of takes). To clean one take: mocap clean {} -o OUT",
        input, input);
    return 2;
  }
  return 0;
}

// --shard I/N: every N-th take starting at I (0 <= I < N). Empty: the whole batch.
struct Shard {
  size_t index = 0, count = 1;
};
std::optional<Shard> ParseShard(const std::string& text) {
  if (text.empty()) return Shard{};
  unsigned long i = 0, n = 0;
  char tail = 0;
  if (text.find_first_not_of("0123456789/") != std::string::npos ||
      std::sscanf(text.c_str(), "%lu/%lu%c", &i, &n, &tail) != 2 || n == 0 || i >= n) {
    return std::nullopt;
  }
  return Shard{i, n};
}

// What every take's cleanup shares: the arguments, the takes that fail before they start.
struct BatchPlan {
  const BatchArgs& args;
  const std::map<size_t, std::string>& doomed;
};

// What the outputs already there are to a take: none (or --force), up to date (skip it),
// out of date (clean it again), or made from another take (it fails: never replaced).
enum class Existing { kClean, kUpToDate, kOtherTake };

// Up to date: the report records this very file (its absolute path) with the same bytes
// (size and FNV-1a 64; a take touched but unchanged is up to date), read with the same
// --units/--bvh-unit-mm and cleaned with the same options; and the page is there when
// pictures are asked for. A report of an older mocap, without that record, is out of date
// when it names a take of the same file name, else another take's.
Existing JudgeOutputs(const BatchPlan& plan, const BatchTake& t, const CleanJob& job,
                      const std::string& page, std::string* why) {
  std::error_code ec;
  if (plan.args.force || !fs::exists(job.output, ec)) return Existing::kClean;
  const Json j = ReadCleanupReport(job.report);
  if (j.is_discarded()) return Existing::kClean;  // made, but its report was not there yet
  InputRecord made_from;
  std::string other;
  bool changed = true;
  if (InputRecordFromJson(j.value("input_file", Json()), &made_from)) {
    Result<InputMatch> match = MatchInput(made_from, t.input, job.read);
    if (match.ok() && *match == InputMatch::kOther) other = made_from.path;
    changed = !match.ok() || *match != InputMatch::kSame;
  } else if (const std::string named = j["input"].get<std::string>();
             fs::path(named).filename() != fs::path(t.input).filename()) {
    other = named;
  }
  if (!other.empty()) {
    *why = fmt::format(
        "{} was cleaned from {} (its report {} says so), not from {}: mocap batch never "
        "replaces another take's output. Choose another output folder, or give --force to "
        "replace it",
        job.output, other, job.report, fs::absolute(t.input).lexically_normal().string());
    return Existing::kOtherTake;
  }
  const bool same_options = j["options"] == CleanOptionsJson(job.options);
  const bool page_there = page.empty() || fs::exists(page, ec);
  return !changed && same_options && page_there ? Existing::kUpToDate : Existing::kClean;
}

// One take of the batch, on a worker: skipped when up to date, failed when doomed, else
// cleaned; whatever goes wrong with it is its own failure, and the batch goes on.
void CleanBatchTake(const BatchPlan& plan, size_t i, const BatchTake& t,
                    const CleanOptions& options, Progress* progress, Outcome* o) {
  const BatchArgs& args = plan.args;
  std::error_code ec;  // this worker's own
  if (g_interrupted.load()) {
    o->status = "interrupted";
    return;
  }
  const fs::path out = fs::path(args.output_dir) / t.relative;
  CleanJob job;
  job.input = t.input;
  job.output = out.string();
  job.report = out.string() + ".report.json";
  job.options = options;
  job.other_inputs = {{args.config, "the --config file"},
                      {fs::is_directory(args.input, ec) ? "" : args.input, "the manifest"}};
  job.make_folders = true;
  job.read = ReadOptionsFromFlags(args.read_flags);
  if (!args.plots.empty()) job.plots_dir = (fs::path(args.plots) / t.relative).string();
  const std::string page =
      job.plots_dir.empty()
          ? ""
          : (fs::path(job.plots_dir) / (fs::path(t.input).stem().string() + ".html")).string();
  if (auto it = plan.doomed.find(i); it != plan.doomed.end()) {
    o->status = "failed";
    o->error = it->second;
    progress->Finished(t.relative, *o);
    return;
  }
  std::string why;
  const Existing existing = JudgeOutputs(plan, t, job, page, &why);
  if (existing != Existing::kClean) {
    o->status = existing == Existing::kUpToDate ? "skipped" : "failed";
    o->error = why;
    progress->Finished(t.relative, *o);
    return;
  }
  // The outputs' folders made here, where a batch racing into OUTDIR may make them too.
  Status made = MakeFolders(fs::path(job.output).parent_path());
  if (made.ok() && !job.plots_dir.empty()) made = MakeFolders(job.plots_dir);
  if (!made.ok()) {
    o->status = "failed";
    o->error = t.input + ": " + made.message();
    progress->Finished(t.relative, *o);
    return;
  }
  progress->Started(t.relative);
  try {
    o->result = RunCleanJob(job);
    o->status = o->result.status.ok() ? "cleaned" : "failed";
    if (!o->result.status.ok()) o->error = o->result.status.ToString();
  } catch (const std::bad_alloc&) {
    o->status = "failed";
    o->error = t.input + ": out of memory (the take needs more memory than this machine has)";
  } catch (const std::exception& e) {
    o->status = "failed";
    o->error = t.input + ": failed: " + e.what();
  }
  progress->Finished(t.relative, *o);
}

// The summary, one row per take, as CSV and as the JSON's "takes"; `counts` gets the
// takes per status.
void SummaryRows(const BatchArgs& args, const std::vector<BatchTake>& takes,
                 const std::vector<Outcome>& outcomes, std::string* csv, Json* rows,
                 std::map<std::string, int>* counts) {
  *csv =
      "file,status,duration_s,markers,gaps_filled,frames_filled,gaps_left,outliers,warnings,"
      "seconds,error\n";
  *rows = Json::array();
  for (size_t i = 0; i < takes.size(); ++i) {
    const Outcome& o = outcomes[i];
    const CleanReport& r = o.result.report;
    ++(*counts)[o.status];
    const bool ran = o.status == "cleaned";
    *csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(takes[i].input), o.status,
        ran ? fmt::format("{:.6g}", o.result.duration_s) : "",
        ran ? std::to_string(o.result.markers) : "", ran ? std::to_string(r.gaps_filled) : "",
        ran ? std::to_string(r.frames_filled) : "", ran ? std::to_string(r.gaps_left) : "",
        ran ? std::to_string(r.outliers) : "", ran ? std::to_string(r.warnings.size()) : "",
        o.status == "skipped" ? "" : fmt::format("{:.3f}", o.result.seconds), CsvField(o.error));
    Json warnings = Json::array();
    for (const CleanWarning& w : r.warnings)
      warnings.push_back(
          {{"marker", w.marker}, {"kind", CleanWarningKindName(w.kind)}, {"message", w.message}});
    rows->push_back({{"file", takes[i].input},
                     {"output", (fs::path(args.output_dir) / takes[i].relative).string()},
                     {"status", o.status},
                     {"duration_s", ran ? Json(o.result.duration_s) : Json(nullptr)},
                     {"markers", ran ? Json(o.result.markers) : Json(nullptr)},
                     {"gaps_filled", ran ? Json(r.gaps_filled) : Json(nullptr)},
                     {"frames_filled", ran ? Json(r.frames_filled) : Json(nullptr)},
                     {"gaps_left", ran ? Json(r.gaps_left) : Json(nullptr)},
                     {"outliers", ran ? Json(r.outliers) : Json(nullptr)},
                     {"warnings", warnings},
                     {"seconds", o.status == "skipped" ? Json(nullptr) : Json(o.result.seconds)},
                     {"error", o.error.empty() ? Json(nullptr) : Json(o.error)}});
  }
}

// The pictures' index: one row per take, failures and warnings first.
void WritePictureIndex(const BatchArgs& args, const std::vector<BatchTake>& takes,
                       const std::vector<Outcome>& outcomes, const std::string& suffix) {
  std::error_code ec;
  std::vector<IndexRow> index;
  for (size_t i = 0; i < takes.size(); ++i) {
    const Outcome& o = outcomes[i];
    const fs::path dir = fs::path(args.plots) / takes[i].relative;
    const std::string stem = fs::path(takes[i].input).stem().string();
    IndexRow row;
    row.take = takes[i].relative;
    row.status = o.status;
    row.error = o.error;
    row.warnings = static_cast<int>(o.result.report.warnings.size());
    for (size_t w = 0; w < std::min<size_t>(3, o.result.report.warnings.size()); ++w) {
      const CleanWarning& cw = o.result.report.warnings[w];
      row.first_warnings.push_back((cw.marker.empty() ? "" : cw.marker + ": ") + cw.message);
    }
    if (fs::exists(dir / (stem + ".html"), ec)) {
      row.page = (fs::path(takes[i].relative) / (stem + ".html")).string();
      row.thumbnail = (fs::path(takes[i].relative) / (stem + "_gaps.png")).string();
    }
    index.push_back(std::move(row));
  }
  const std::string index_path = (fs::path(args.plots) / ("index" + suffix + ".html")).string();
  OutputFiles index_file;
  Status s = index_file.AddOutput(index_path, "the index", true);
  if (s.ok())
    s = WriteIndexPage(index_path, "mocap batch: " + args.input, std::move(index), &index_file);
  if (s.ok()) s = index_file.Commit();
  if (!s.ok()) {
    fmt::print(stderr, "mocap batch: {}\n", s.ToString());
  } else if (!args.quiet) {
    fmt::print(stderr, "mocap batch: pictures indexed in {}\n", index_path);
  }
}

// The summary's two files, written together.
Status WriteSummary(const fs::path& summary, const std::string& csv, const Json& j) {
  OutputFiles summary_files;
  Status written = summary_files.AddOutput(summary.string() + ".csv", "the summary");
  if (written.ok()) written = summary_files.AddOutput(summary.string() + ".json", "the summary");
  if (written.ok()) written = summary_files.Stage(summary.string() + ".csv", csv);
  if (written.ok())
    written = summary_files.Stage(summary.string() + ".json", DumpJson(j, 1) + "\n");
  if (written.ok()) written = summary_files.Commit();
  return written;
}

// What a batch knows before its first take: its shard, options and takes, and the takes
// that fail before they start.
struct BatchSetup {
  size_t shard_index = 0, shard_count = 1;
  size_t listed = 0;  // takes in the input, before the shard's share
  std::vector<BatchTake> takes;
  std::vector<CleanOptions> options;  // per take
  std::string suffix;                 // of the summary's name: the shard
  std::map<size_t, std::string> doomed;
  std::string error;  // why the batch did not start
};

// The shard, the config, the takes and their options, checked before any work; then the
// output folder. 0, or the exit code after the message.
int PrepareBatch(const BatchArgs& args, BatchSetup* b) {
  const std::optional<Shard> shard = ParseShard(args.shard);
  if (!shard) {
    b->error =
        fmt::format("--shard {}: expected I/N with 0 <= I < N (for example 0/4)", args.shard);
    return 2;
  }
  b->shard_index = shard->index;
  b->shard_count = shard->count;
  CleanOptions base;
  if (!args.config.empty()) {
    if (Status s = ReadCleanOptionsFile(args.config, &base); !s.ok()) {
      b->error = s.message();
      return 2;
    }
  }
  Result<std::vector<BatchTake>> listed = ListBatchTakes(args.input, args.output_dir);
  if (!listed.ok()) {
    b->error = listed.status().ToString();
    return 2;
  }
  b->listed = listed->size();
  for (size_t i = b->shard_index; i < listed->size(); i += b->shard_count)
    b->takes.push_back((*listed)[i]);
  // Per-take options: a bad manifest entry is a usage error, found before any work.
  b->options.assign(b->takes.size(), base);
  for (size_t i = 0; i < b->takes.size(); ++i) {
    if (Status s = ApplyCleanOptionsJson(b->takes[i].options, args.input + ": " + b->takes[i].input,
                                         &b->options[i]);
        !s.ok()) {
      b->error = s.message();
      return 2;
    }
  }
  b->suffix =
      b->shard_count > 1 ? fmt::format(".shard-{}-of-{}", b->shard_index, b->shard_count) : "";
  if (Status s = PlanBatch(args, b->takes, b->suffix, &b->doomed); !s.ok()) {
    b->error = s.message();
    return RefusalExitCode(s);
  }
  if (Status s = MakeFolders(args.output_dir); !s.ok()) {
    b->error = fmt::format("-o {}: {}", args.output_dir, s.message());
    return 1;
  }
  RemoveStaleTemporaries(args.output_dir);
  if (!args.plots.empty()) RemoveStaleTemporaries(args.plots);
  return 0;
}

// Every take on `jobs` workers; the time they took (s).
double CleanTakes(const BatchArgs& args, const BatchSetup& b, int jobs,
                  std::vector<Outcome>* outcomes) {
  outcomes->assign(b.takes.size(), Outcome{});
  Progress progress(b.takes.size(), args.quiet);
  const BatchPlan plan{args, b.doomed};
  const auto start = std::chrono::steady_clock::now();
  oneapi::tbb::task_arena arena(jobs);
  arena.execute([&] {
    oneapi::tbb::parallel_for(
        oneapi::tbb::blocked_range<size_t>(0, b.takes.size(), 1),
        [&](const oneapi::tbb::blocked_range<size_t>& r) {
          for (size_t i = r.begin(); i != r.end(); ++i)
            CleanBatchTake(plan, i, b.takes[i], b.options[i], &progress, &(*outcomes)[i]);
        },
        oneapi::tbb::simple_partitioner());
  });
  progress.End();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The summary (CSV and JSON), the picture index, the closing line; the exit code.
int SummariseBatch(const BatchArgs& args, const BatchSetup& b, int jobs,
                   const std::vector<Outcome>& outcomes, double seconds, Json* summary_out) {
  std::map<std::string, int> counts;
  std::string csv;
  Json rows;
  SummaryRows(args, b.takes, outcomes, &csv, &rows, &counts);
  const fs::path summary = fs::path(args.output_dir) / ("batch_summary" + b.suffix);
  const Json j = {{"input", args.input},
                  {"output_dir", args.output_dir},
                  {"shard", b.shard_count > 1 ? Json(args.shard) : Json(nullptr)},
                  {"workers", jobs},
                  {"seconds", seconds},
                  {"cleaned", counts["cleaned"]},
                  {"skipped", counts["skipped"]},
                  {"failed", counts["failed"]},
                  {"interrupted", counts["interrupted"]},
                  {"takes", rows}};
  if (!args.plots.empty()) WritePictureIndex(args, b.takes, outcomes, b.suffix);
  const Status written = WriteSummary(summary, csv, j);
  *summary_out = j;
  if (!written.ok()) fmt::print(stderr, "mocap batch: {}\n", written.ToString());
  if (!args.quiet || counts["failed"] > 0 || counts["interrupted"] > 0) {
    fmt::print(stderr,
               "mocap batch: {} cleaned, {} skipped, {} failed{} in {:.1f} s; summary in {}.csv "
               "and .json\n",
               counts["cleaned"], counts["skipped"], counts["failed"],
               counts["interrupted"] > 0
                   ? fmt::format(", {} not started (interrupted)", counts["interrupted"])
                   : "",
               seconds, summary.string());
  }
  if (counts["interrupted"] > 0) return 130;
  return counts["failed"] > 0 || !written.ok() ? 1 : 0;
}

}  // namespace

BatchResult RunBatch(const BatchArgs& args) {
  BatchResult result;
  if (int code = CheckBatchInput(args.input, &result.error); code != 0) {
    result.exit_code = code;
    return result;
  }
  // Ctrl-C and SIGTERM from the start: they let the running takes finish. The handlers
  // before (SIG_DFL in the tool, the interpreter's in the Python module) are put back.
  g_interrupted = false;
  const auto previous_int = std::signal(SIGINT, OnInterrupt);
  const auto previous_term = std::signal(SIGTERM, OnInterrupt);
  BatchSetup b;
  if (int code = PrepareBatch(args, &b); code != 0) {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    result.exit_code = code;
    result.error = b.error;
    return result;
  }
  const int jobs = args.jobs > 0
                       ? args.jobs
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!args.quiet) {
    fmt::print(stderr, "mocap batch: {} takes{} into {}, {} worker{}\n", b.takes.size(),
               b.shard_count > 1
                   ? fmt::format(" (shard {}/{} of {})", b.shard_index, b.shard_count, b.listed)
                   : "",
               args.output_dir, jobs, jobs == 1 ? "" : "s");
  }
  std::vector<Outcome> outcomes;
  const double seconds = CleanTakes(args, b, jobs, &outcomes);
  result.exit_code = SummariseBatch(args, b, jobs, outcomes, seconds, &result.summary);
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  return result;
}

}  // namespace mocap::tool
