// build/bin/mocap: motion-capture cleanup and editing. `mocap --help` lists the subcommands.
#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "commands.h"
#include "huge_pages.h"

int main(int argc, char** argv) {
  mocap::tool::ReexecForLargeInput(argv);  // huge pages when the input is large
  CLI::App app{"mocap: clean and edit motion-capture takes on space-time curves"};
  app.set_version_flag("--version", std::string("mocap 0.1.0"));
  app.require_subcommand(1);
  std::map<const CLI::App*, mocap::tool::Command> commands;
  auto add = [&](mocap::tool::Command (*adder)(CLI::App&)) {
    mocap::tool::Command run = adder(app);
    commands[app.get_subcommands({}).back()] = std::move(run);
  };
  add(&mocap::tool::AddInfo);
  add(&mocap::tool::AddConvert);
  add(&mocap::tool::AddFit);
  add(&mocap::tool::AddResample);
  add(&mocap::tool::AddEdit);
  add(&mocap::tool::AddClean);
  add(&mocap::tool::AddBatch);
  add(&mocap::tool::AddPlot);
  add(&mocap::tool::AddView);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // usage errors exit 2
  }
  for (const CLI::App* sub : app.get_subcommands()) return commands.at(sub)();
  return 2;
}
