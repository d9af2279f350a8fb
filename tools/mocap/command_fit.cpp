// mocap fit IN -o OUT.json [--marker NAME]... [--tolerance-mm X] [--max-gap-s S]
//           [--resampled OUT2] [--graph-tolerance-mm X] [--no-refine]
//           [--forward-differenced-graph] [--time-parameters]
// Fits every marker (or those named) to motions (Q, S) and writes the curves as JSON, with
// the guarantee on each motion (space_time: the largest |P(t_i) - x_i|, the samples beyond
// the tolerance, and a warning when the tolerance is finer than the jitter); with
// --resampled, also the positions P(t) at the input's frame times, in any writable format.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "fit_flags.h"
#include "fit_json.h"
#include "fit_markers.h"
#include "json_text.h"
#include "mocap/fit/fit.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "point_kinds.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

struct FitArgs {
  ReadFlags read_flags;  // --units, --bvh-unit-mm
  std::string input, output, resampled;
  std::vector<std::string> markers;
  FitFlags fit;
  std::optional<double> graph_tolerance_mm;  // 0 (as given) is the default too
  bool no_refine = false;
  bool forward_differenced_graph = false;
  bool time_parameters = false;
};

// The guarantee on the motion, and a tolerance the jitter does not allow.
void WarnOfMisses(const Track& track, const TrackFit& fit, const FitOptions& options) {
  if (fit.low_tolerance) {
    fmt::print(stderr,
               "mocap fit: warning: marker '{}': the tolerance {:.3g} mm is below {:.3g} noise "
               "sigmas ({:.3g} mm), "
               "finer than the jitter allows: Q and S keep their rules between samples instead "
               "of chasing the noise; "
               "{} of {} samples are further than the tolerance from P(t) (at most {:.3g} mm)\n",
               track.name, fit.tolerance_mm, options.low_tolerance_sigmas, fit.low_tolerance_mm,
               fit.space_time_misses,
               track.ValidCount() - static_cast<int64_t>(fit.outliers.size()),
               fit.max_space_time_error_mm);
  } else if (fit.space_time_misses > 0) {
    fmt::print(stderr,
               "mocap fit: warning: marker '{}': {} samples are further than the tolerance "
               "{:.3g} mm from P(t) (at most {:.3g} mm)\n",
               track.name, fit.space_time_misses, fit.tolerance_mm, fit.max_space_time_error_mm);
  }
}

// --resampled: the fitted take in the extension's format, the camera masks of the points
// that are not markers carried over (the fitted markers were seen by no camera).
Status StageResampled(const FitArgs& args, const Take& take, const std::vector<size_t>& kept,
                      Take* out, OutputFiles* files) {
  if (out->c3d) {
    const auto& masks = take.c3d->camera_masks;
    const bool have = masks.rows() == take.FrameCount() &&
                      masks.cols() == static_cast<Eigen::Index>(take.tracks.size());
    out->c3d->camera_masks.setZero(out->FrameCount(),
                                   static_cast<Eigen::Index>(out->tracks.size()));
    for (size_t i = 0; i < kept.size() && have; ++i) {
      if (!take.tracks[kept[i]].IsMarker()) {
        out->c3d->camera_masks.col(static_cast<Eigen::Index>(i)) =
            masks.col(static_cast<Eigen::Index>(kept[i]));
      }
    }
  }
  std::vector<std::string> warnings;
  Result<std::string> bytes = FormatTake(*out, args.resampled, &warnings);
  for (const std::string& w : warnings)
    fmt::print(stderr, "mocap fit: warning: {}: {}\n", args.resampled, w);
  return bytes.ok() ? files->Stage(args.resampled, *bytes) : bytes.status();
}

// The markers named by --marker exist and are markers; else the message to print.
Status CheckNamedMarkers(const FitArgs& args, const Take& take) {
  for (const std::string& name : args.markers) {
    if (take.FindTrack(name) == nullptr)
      return Status(ErrorCode::kInvalidArgument, args.input + ": no marker named '" + name + "'");
    if (const Track* other = NonMarkerNamed(take, name)) {
      return Status(ErrorCode::kInvalidArgument,
                    args.input + ": --marker: " + NotAMarker(*other, "fit fits markers"));
    }
  }
  return Status::Ok();
}

FitOptions OptionsFromArgs(const FitArgs& args) {
  FitOptions options;
  args.fit.ApplyTo(&options);
  if (args.graph_tolerance_mm && *args.graph_tolerance_mm > 0)
    options.graph_tolerance_mm = args.graph_tolerance_mm;
  options.refine_path = !args.no_refine;
  options.forward_differenced_graph = args.forward_differenced_graph;
  options.path.time_parameters = args.time_parameters;
  return options;
}

// What fitting the take's markers gives: their JSON records, and for --resampled the same
// file record with fitted positions for the markers fitted and the points that are not
// markers as read (with their camera masks).
struct FittedTake {
  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  Take out;
  std::vector<size_t> kept;  // input track of each output track
  int64_t samples = 0;       // valid samples fitted
};

Result<FittedTake> FitMarkers(const FitArgs& args, const Take& take, const FitOptions& options) {
  const int64_t base = take.first_frame + take.frame_number_base;
  Result<std::vector<FittedMarker>> fits = FitEveryMarker(take, options, args.input, args.markers);
  if (!fits.ok()) return fits.status();
  FittedTake r;
  r.out = take;
  r.out.tracks.clear();
  size_t next = 0;  // the next fit, in track order
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    const Track& track = take.tracks[k];
    if (!track.IsMarker()) {
      r.out.tracks.push_back(track);
      r.kept.push_back(k);
      continue;
    }
    if (next == fits->size() || (*fits)[next].track != k) continue;  // not chosen
    const TrackFit& fit = (*fits)[next++].fit;
    r.samples += track.ValidCount();
    r.markers.push_back(MarkerFitJson(track, fit, base));
    fmt::print(stderr,
               "  {:<16} noise {:.3f} mm, tolerance {:.2f} mm, {:>5} segments, {:>5} S keys, max "
               "error {:.2f} mm, {} outliers, {} pieces\n",
               track.name, fit.noise.sigma_mm, fit.tolerance_mm, fit.segments, fit.graph_keys,
               fit.max_error_mm, fit.outliers.size(), fit.pieces.size());
    WarnOfMisses(track, fit, options);
    Track fitted;
    fitted.name = track.name;
    fitted.file_label = track.file_label;
    fitted.positions_mm =
        ResampleFit(fit, FrameTimes{take.StartTime(), take.frame_rate_hz, take.FrameCount()});
    fitted.residuals = Eigen::VectorXd::Zero(take.FrameCount());  // C3D: 0 marks processed data
    r.out.tracks.push_back(std::move(fitted));
    r.kept.push_back(k);
  }
  return r;
}

// The fit's JSON (and the --resampled take), staged and committed together.
Status WriteFitOutputs(const FitArgs& args, const Take& take, FittedTake* fitted,
                       OutputFiles* files) {
  const nlohmann::ordered_json j = FitJson(args.input, take, fitted->markers);
  if (Status s = files->Stage(args.output, DumpJson(j, 1) + "\n"); !s.ok()) return s;
  if (!args.resampled.empty()) {
    if (Status s = StageResampled(args, take, fitted->kept, &fitted->out, files); !s.ok()) return s;
  }
  return files->Commit();
}

int RunFit(const FitArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFiles files;
  if (Status s = PlanOutputs(&files, {{args.input, "the input take"}},
                             {{args.output, "-o"}, {args.resampled, "--resampled"}});
      !s.ok()) {
    fmt::print(stderr, "mocap fit: {}\n", s.message());
    return RefusalExitCode(s);
  }
  Result<TakeRead> read = ReadTake(args.input, ReadOptionsFromFlags(args.read_flags));
  if (!read.ok()) {
    fmt::print(stderr, "mocap fit: {}\n", read.status().ToString());
    return 1;
  }
  for (const std::string& w : read->warnings) fmt::print(stderr, "mocap fit: warning: {}\n", w);
  const Take& take = read->take;
  if (Status s = CheckNamedMarkers(args, take); !s.ok()) {
    fmt::print(stderr, "mocap fit: {}\n", s.message());
    return 1;
  }
  Result<FittedTake> fitted = FitMarkers(args, take, OptionsFromArgs(args));
  if (!fitted.ok()) {
    fmt::print(stderr, "mocap fit: {}\n", fitted.status().message());
    return 1;
  }
  if (Status s = WriteFitOutputs(args, take, &*fitted, &files); !s.ok()) {
    fmt::print(stderr, "mocap fit: {}\n", s.ToString());
    return 1;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print(stderr, "mocap fit: {} -> {}{}: {} markers, {} samples in {:.3f} s\n", args.input,
             args.output, args.resampled.empty() ? "" : " and " + args.resampled,
             fitted->markers.size(), fitted->samples, seconds);
  if (const std::string others = NonMarkerCountsText(take); !others.empty()) {
    fmt::print(stderr, "mocap fit: not fitted, not markers: {}{}\n", others,
               args.resampled.empty() ? "" : " (written to " + args.resampled + " as read)");
  }
  return 0;
}

}  // namespace

Command AddFit(CLI::App& app) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* sub = app.add_subcommand(
      "fit", "Fit each marker to a motion path Q and motion graph S (noise-aware)");
  sub->add_option("input", args->input, "Input take")->required();
  sub->add_option("-o,--output", args->output,
                  "The fitted curves as JSON (schema in docs/reports.md)")
      ->required();
  sub->add_option("--marker", args->markers, "Only this marker (repeatable; default: all)");
  AddFitFlags(sub, &args->fit,
              {"Max distance from a sample to its fitted position P(t) (default: from the "
               "noise; below 3 sigmas warned about)",
               "Bridge gaps up to this long (default 0.5 s)"});
  sub->add_option("--resampled", args->resampled,
                  "Also write P(t) at the input's frames (format from the extension)");
  sub->add_option("--graph-tolerance-mm", args->graph_tolerance_mm,
                  "Max distance of S from the smoothed distances (default: one noise sigma)")
      ->check(FiniteNonNegative());
  sub->add_flag("--no-refine", args->no_refine,
                "Skip the global Ceres refinement of Q (noise-tested segmentation only)");
  sub->add_flag("--forward-differenced-graph", args->forward_differenced_graph,
                "The paper's S: cumulative chord length of the samples, a key per sample (follows "
                "the noise)");
  sub->add_flag("--time-parameters", args->time_parameters,
                "Fit Q with parameters from sample times, not chord lengths");
  AddReadOptions(sub, &args->read_flags);
  return [args] { return RunGuarded("mocap fit", args->input, [&] { return RunFit(*args); }); };
}

}  // namespace mocap::tool
