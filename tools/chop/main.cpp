// chop: the command-line tool. Each subcommand lives in its own file; this file
// registers them (cli.cpp maps every outcome to an exit code). `chop serve` is the
// server program chop-serve, run in this process's place (serve_launcher.h).
#include <cstring>

#include "cli.h"
#include "serve_launcher.h"

int main(int argc, char** argv) {
  using namespace chop::tool;
  if (argc > 1 && std::strcmp(argv[1], "serve") == 0) return exec_server(argv);
  return run_commands({{"check", check_command},
                       {"plan", plan_command},
                       {"validate", validate_command},
                       {"run", run_command},
                       {"serve", [argv] { return serve_launcher(argv); }},
                       {"convert", convert_command}},
                      argc, argv);
}
