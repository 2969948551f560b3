// chop: the command-line tool. Each subcommand lives in its own file; this file
// registers them and maps every outcome to an exit code.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.h"
#include "exit_codes.h"

int main(int argc, char** argv) {
  using namespace chop::tool;
  CLI::App app{"chop: a SHOP2/JSHOP2-compatible HTN planner for service robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "chop " CHOP_VERSION);
  std::vector<Command> commands = all_commands();
  for (auto& c : commands) c.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return USAGE_ERROR;
  } catch (const chop::diag::InputError& e) {  // a file an option reads while parsing (serve --config)
    std::fputs(chop::diag::render(e.diagnostic()).c_str(), stderr);
    return INPUT_ERROR;
  }
  try {
    for (auto& c : commands)
      if (c.selected()) return c.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "chop: internal error: %s\n", e.what());
    return INTERNAL_ERROR;
  }
  return USAGE_ERROR;
}
