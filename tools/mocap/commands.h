// The mocap subcommands. Each Add* function registers one subcommand on the app and returns
// the function that runs it (its exit code: 0 success, 1 failure, 2 usage error).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace mocap::tool {

using Command = std::function<int()>;

Command AddInfo(CLI::App& app);
Command AddConvert(CLI::App& app);
Command AddFit(CLI::App& app);
Command AddResample(CLI::App& app);
Command AddEdit(CLI::App& app);
Command AddClean(CLI::App& app);
Command AddBatch(CLI::App& app);
Command AddPlot(CLI::App& app);
Command AddView(CLI::App& app);

}  // namespace mocap::tool
