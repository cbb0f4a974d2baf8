// patchlight: renders Bézier patches and subdivision surfaces with exact normals.
//
//   patchlight render [MODEL|SCENE.json] [-o FILE] ...   an image
//   patchlight eval MODEL [--uv FILE]                   points, derivatives and normals as CSV
//   patchlight info MODEL                               what a model holds
//   patchlight merge -o OUT IN...                       region images into their frame
#include "samples/cli.h"

#include <cstdio>
#include <exception>
#include <iostream>
#include <vector>

namespace patchlight {

int Fail(const std::string& message) {
  std::cerr << "patchlight: " << message << "\n";
  return 1;
}

}  // namespace patchlight

int main(int argc, char** argv) {
  using namespace patchlight;
  CLI::App app{
      "patchlight renders Bezier patches and subdivision surfaces with the Phong illumination "
      "model, lighting every visible sample with the exact surface normal at its own (u,v).",
      "patchlight"};
  app.require_subcommand(1, 1);
  app.set_help_all_flag("--help-all", "Print the help of every subcommand");

  struct Entry {
    CLI::App* command;
    CommandRunner run;
  };
  std::vector<Entry> commands;
  auto add = [&](CommandRunner (*adder)(CLI::App&)) {
    size_t before = app.get_subcommands({}).size();
    CommandRunner run = adder(app);
    commands.push_back({app.get_subcommands({})[before], std::move(run)});
  };
  add(AddRenderCommand);
  add(AddEvalCommand);
  add(AddInfoCommand);
  add(AddStudyCommand);
  add(AddMergeCommand);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Usage errors: one line, exit status 2.
    std::cerr << "patchlight: " << e.what() << " (see 'patchlight --help')\n";
    return 2;
  }

  try {
    for (const Entry& entry : commands)
      if (entry.command->parsed()) return entry.run();
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what());
  }
  return Fail("no subcommand ran");
}
