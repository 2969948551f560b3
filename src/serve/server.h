// `chop serve`: the public executive behind an HTTP/1.1 server (cpp-httplib), with a
// journal, leases, bearer-token access and a live page. See docs/serve.md.
#pragma once

#include <string>

#include "chop/executive.h"

namespace chop::serve {

struct ServerOptions {
  std::string listen = "127.0.0.1";
  int port = 8080;                // 0: a free port, printed
  std::string journal;            // empty: none
  std::string token_file;         // read, or written with a new token when missing: one admin credential
  std::string tokens_file;        // credentials, one a line 'ROLE NAME sha256:HEX' (credentials.h)
  std::string tls_cert, tls_key;  // PEM files: serve HTTPS
  double lease_min = 30;
  double lease_factor = 3;
  int threads = 160;              // at least 20; each open connection (a live /events stream
                                  // too) holds one; a quarter (at least 16) is kept for calls
};

// Starts `ex` (loaded, not started) with `exec_options` and serves it until SIGINT or
// SIGTERM. Prints the address and where the credentials are on standard output. Returns
// the process's exit code.
int run_server(Executive& ex, const ExecutiveOptions& exec_options, const ServerOptions& options);

// The token in `path` (its first line), or a new one (32 random bytes as hex) written
// to `path` with mode 0600 when it does not exist. Throws std::runtime_error.
std::string load_or_make_token(const std::string& path);

// `chop serve --new-credential ROLE NAME --tokens FILE`: appends a new credential's line
// to FILE and prints its token (only it) on standard output. Returns the exit code.
int print_new_credential(const std::string& role, const std::string& name, const std::string& tokens_file);

}  // namespace chop::serve
