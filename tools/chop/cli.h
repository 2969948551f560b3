// The command-line front shared by the chop tool and its server program, chop-serve
// (tools/chop/serve_main.cpp): one CLI11 application named "chop" holding the given
// subcommands, every outcome mapped to an exit code.
#pragma once

#include <vector>

#include "commands.h"

namespace chop::tool {

// The text of `chop --version`.
inline constexpr const char* VERSION_TEXT = "chop 0.1.0";

// Parses argv among `commands` and runs the selected one; returns the exit code.
int run_commands(std::vector<Command> commands, int argc, char** argv);

}  // namespace chop::tool
