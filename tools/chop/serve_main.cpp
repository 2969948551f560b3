// chop-serve: the server program of `chop serve` (serve_command.cpp), the one chop
// program that links the HTTP server (src/serve, cpp-httplib and what it loads: TLS,
// compression). chop runs it with chop's own arguments (`serve ARGS...`, argv[0] as typed),
// so its help reads as `chop serve`'s.
#include "cli.h"

int main(int argc, char** argv) { return chop::tool::run_commands({{"serve", chop::tool::serve_command}}, argc, argv); }
