// `chop serve` in the chop tool: the server is a program of its own, chop-serve
// (tools/chop/serve_main.cpp), so that the planner's subcommands load no HTTP or TLS
// library. chop runs it in its own process (exec, as git runs its subcommands), with
// the same arguments: `chop serve --help`, the exit codes and the signals are the
// server's own.
#pragma once

#include <string>

#include "commands.h"

namespace chop::tool {

// Where chop-serve is: beside the running chop (the build tree), else in the install's
// libexec folder relative to it (${prefix}/bin/chop -> ${prefix}/libexec/chop/chop-serve).
// Empty when neither exists.
std::string server_program();

// Replaces this process with chop-serve and `argv` (argv[0] kept, argv[1] "serve").
// Returns only when that fails, with the exit code after printing why.
int exec_server(char** argv);

// The "serve" entry of `chop --help`; selected, it runs exec_server(argv).
Command serve_launcher(char** argv);

}  // namespace chop::tool
