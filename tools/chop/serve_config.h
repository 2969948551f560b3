// `--config FILE` for a subcommand: its options read from a TOML file (chop serve
// --config /etc/chop/serve.toml, as the systemd unit starts it).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "commands.h"

namespace chop::tool {

// Adds `--config FILE` to `command`. Each key of the file is the
// long name of one of the command's options without its dashes, or a positional
// argument's name (`domain = "home.jshop"`, `port = 8080`, `plugin = ["a.so", "b.so"]`).
// The keys are the command's own option list, so an option added to the command later is a
// key too; `->configurable(false)` keeps one out. An option given on the command line
// overrides its key. A malformed file, an unknown key or a bad value throws
// diag::InputError positioned in the file.
CLI::Option* add_config_option(CLI::App& command);

// `command`, whose add() makes the subcommand `name`, with add_config_option() on it.
Command with_config_option(Command command, std::string name);

}  // namespace chop::tool
