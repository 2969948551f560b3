#include "cli.h"

#include <cstdio>
#include <cstring>
#include <exception>

#include "exit_codes.h"

namespace chop::tool {

int run_commands(const std::vector<CommandEntry>& entries, int argc, char** argv) {
  // Unnamed: CLI11 names it after argv[0], which `chop serve` hands on to chop-serve.
  CLI::App app{"chop: a SHOP2/JSHOP2-compatible HTN planner for service robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "chop " CHOP_VERSION);
  std::vector<Command> commands;
  for (const auto& e : entries)
    if (argc > 1 && std::strcmp(argv[1], e.name) == 0) commands.push_back(e.make());
  const bool version_only = argc == 2 && std::strcmp(argv[1], "--version") == 0;
  if (commands.empty() && !version_only)
    for (const auto& e : entries) commands.push_back(e.make());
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
  } catch (const diag::InputError& e) {  // a file an option reads while parsing (serve --config)
    std::fputs(diag::render(e.diagnostic()).c_str(), stderr);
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

}  // namespace chop::tool
