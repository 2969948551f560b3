#include "serve_launcher.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "exit_codes.h"

namespace chop::tool {

namespace {

namespace fs = std::filesystem;

// The folder of the running executable; argv[0]'s when /proc is not mounted.
fs::path own_folder(const char* argv0) {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec && argv0 && std::strchr(argv0, '/')) self = fs::absolute(argv0, ec);
  return ec ? fs::path{} : self.parent_path();
}

std::string server_program_from(const fs::path& folder) {
  if (folder.empty()) return {};
  for (const fs::path& candidate : {folder / CHOP_SERVER_NAME, folder / CHOP_SERVER_FROM_BINDIR / CHOP_SERVER_NAME})
    if (access(candidate.c_str(), X_OK) == 0) return candidate.lexically_normal().string();
  return {};
}

}  // namespace

std::string server_program() { return server_program_from(own_folder(nullptr)); }

int exec_server(char** argv) {
  fs::path folder = own_folder(argv[0]);
  std::string program = server_program_from(folder);
  if (program.empty()) {
    std::fprintf(stderr,
                 "chop: error: chop serve needs the server program %s, found neither beside chop (%s) nor in %s; "
                 "it is built and installed with chop (CHOP_BUILD_TOOLS)\n",
                 CHOP_SERVER_NAME, folder.c_str(), (folder / CHOP_SERVER_FROM_BINDIR).lexically_normal().c_str());
    return INSTALLATION_ERROR;
  }
  execv(program.c_str(), argv);
  std::fprintf(stderr, "chop: error: cannot run the server program '%s': %s\n", program.c_str(), std::strerror(errno));
  return INSTALLATION_ERROR;
}

Command serve_launcher(char** argv) {
  auto app = std::make_shared<CLI::App*>(nullptr);
  Command c;
  c.add = [app](CLI::App& parent) {
    *app = parent.add_subcommand("serve", SERVE_SUMMARY);
    (*app)->prefix_command();  // every argument is chop-serve's to read
    (*app)->set_help_flag();
  };
  c.selected = [app] { return (*app)->parsed(); };
  c.run = [argv] { return exec_server(argv); };
  return c;
}

}  // namespace chop::tool
