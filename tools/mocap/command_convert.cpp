// mocap convert IN OUT: between the formats, chosen by file extension.
#include <fmt/core.h>

#include <memory>
#include <string>

#include "commands.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "output_plan.h"
#include "point_kinds.h"
#include "read_options.h"
#include "run_guard.h"

namespace mocap::tool {
namespace {

int RunConvert(const std::string& input, const std::string& output, const ReadFlags& units) {
  OutputFiles files;
  if (Status s = PlanOutputs(&files, {{input, "the input take"}}, {{output, "the output"}});
      !s.ok()) {
    fmt::print(stderr, "mocap convert: {}\n", s.message());
    return RefusalExitCode(s);
  }
  Result<TakeRead> read = ReadTake(input, ReadOptionsFromFlags(units));
  if (!read.ok()) {
    fmt::print(stderr, "mocap convert: {}\n", read.status().ToString());
    return 1;
  }
  for (const std::string& w : read->warnings) fmt::print(stderr, "mocap convert: warning: {}\n", w);
  std::vector<std::string> warnings;
  Result<std::string> bytes = FormatTake(read->take, output, &warnings);
  Status s = bytes.ok() ? files.Stage(output, *bytes) : bytes.status();
  if (s.ok()) s = files.Commit();
  for (const std::string& w : warnings)
    fmt::print(stderr, "mocap convert: warning: {}: {}\n", output, w);
  if (!s.ok()) {
    fmt::print(stderr, "mocap convert: {}\n", s.ToString());
    return 1;
  }
  const std::string others = NonMarkerCountsText(read->take);
  fmt::print(stderr, "mocap convert: {} ({}) -> {} ({}), {} markers{}, {} frames\n", input,
             read->take.source_format, output, TakeFormatName(FormatForPath(output)),
             MarkerCount(read->take), others.empty() ? "" : " and " + others + " (kept as read)",
             read->take.FrameCount());
  return 0;
}

}  // namespace

Command AddConvert(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto units = std::make_shared<ReadFlags>();
  CLI::App* sub = app.add_subcommand(
      "convert", "Convert a take between formats, chosen by the file extensions");
  sub->add_option("input", *input, "Input take (.c3d, .trc, .bvh, .csv)")->required();
  sub->add_option("output", *output, "Output take; written atomically")->required();
  AddReadOptions(sub, units.get());
  return [input, output, units] {
    return RunGuarded("mocap convert", *input, [&] { return RunConvert(*input, *output, *units); });
  };
}

}  // namespace mocap::tool
