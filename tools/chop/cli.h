// The command-line front shared by the chop tool and its server program, chop-serve
// (tools/chop/serve_main.cpp): one CLI11 application holding the given subcommands,
// every outcome mapped to an exit code.
#pragma once

#include <functional>
#include <vector>

#include "commands.h"

namespace chop::tool {

// A subcommand by its name, made only when needed: declaring a subcommand's options
// costs CLI11 time and memory that grow with their number (about half of
// `chop --version` once the libraries are loaded).
struct CommandEntry {
  const char* name;  // as the command's add() names its subcommand
  std::function<Command()> make;
};

// Parses argv and runs the selected subcommand; returns the exit code. When argv[1]
// names one of `entries`, only that subcommand is declared; for `--version` alone,
// none; otherwise (--help, a mistake) all of them, so help and errors list them all.
int run_commands(const std::vector<CommandEntry>& entries, int argc, char** argv);

}  // namespace chop::tool
