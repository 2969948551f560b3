// `chop serve` is the server program chop-serve, run by chop in its own place: chop
// (plan, check, validate, run, convert) loads no HTTP or TLS library, while `chop serve`
// keeps its help, exit codes and process id.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "search/test_support.h"

namespace chop::test {
namespace {

namespace fs = std::filesystem;

// The shared libraries the dynamic loader maps for `program` (ldd: the whole closure).
std::string loaded_libraries(const std::string& program) {
  std::string text;
  if (FILE* p = ::popen(("ldd " + shell_quote(program) + " 2>&1").c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
    ::pclose(p);
  }
  return text;
}

const char* const kNetworkLibraries[] = {"libcpp-httplib", "libssl", "libcrypto", "libbrotli", "libz."};

TEST(ServerProgram, ChopLoadsNoHttpOrTlsLibrary) {
  std::string chop = loaded_libraries(CHOP_TOOL);
  ASSERT_NE(chop.find("libc.so"), std::string::npos) << chop;  // ldd did list something
  for (const char* lib : kNetworkLibraries) EXPECT_EQ(chop.find(lib), std::string::npos) << lib << " in\n" << chop;
  // The server has them: the names above are the ones cpp-httplib brings.
  std::string server = loaded_libraries(CHOP_SERVE_PROGRAM);
  for (const char* lib : {"libcpp-httplib", "libssl", "libcrypto"}) EXPECT_NE(server.find(lib), std::string::npos) << lib << " not in\n" << server;
}

TEST(ServerProgram, HelpListsServeAndServeHelpIsTheServers) {
  RunResult top = run_chop({"--help"}, "server-help-top");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("  serve  "), std::string::npos) << top.out;
  RunResult serve = run_chop({"serve", "--help"}, "server-help");
  EXPECT_EQ(serve.exit_code, 0) << serve.err;
  EXPECT_NE(serve.out.find(std::string(CHOP_TOOL) + " serve [OPTIONS] [domain] [problem]"), std::string::npos) << serve.out;
  EXPECT_NE(serve.out.find("--journal"), std::string::npos) << serve.out;
}

TEST(ServerProgram, ExitCodesAndMessagesAreTheServers) {
  RunResult usage = run_chop({"serve", "d", "p", "--priorities", "q", "--no-such-option"}, "server-usage");
  EXPECT_EQ(usage.exit_code, 30) << usage.err;
  EXPECT_NE(usage.err.find("--no-such-option"), std::string::npos) << usage.err;
  RunResult input = run_chop({"serve", "missing-domain.jshop", "missing-problem.jshop", "--priorities", "p"}, "server-input");
  EXPECT_EQ(input.exit_code, 20);
  EXPECT_NE(input.err.find("missing-domain.jshop: error: cannot open 'missing-domain.jshop'"), std::string::npos) << input.err;
}

TEST(ServerProgram, WithoutTheServerProgramServeSaysWhatIsMissing) {
  fs::path dir = scratch_dir("server-missing");
  fs::copy_file(CHOP_TOOL, dir / "chop", fs::copy_options::overwrite_existing);
  RunResult r;
  {
    std::string cmd = shell_quote((dir / "chop").string()) + " serve d p --priorities q >" + shell_quote((dir / "out").string()) + " 2>" +
                      shell_quote((dir / "err").string());
    int status = std::system(cmd.c_str());
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = read_text(dir / "err");
  }
  EXPECT_EQ(r.exit_code, 41);
  EXPECT_NE(r.err.find("chop: error: chop serve needs the server program chop-serve, found neither beside chop (" + dir.string() + ")"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("libexec/chop"), std::string::npos) << r.err;
  // The planner itself works alone.
  int status = std::system((shell_quote((dir / "chop").string()) + " --version >" + shell_quote((dir / "version").string())).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(read_text(dir / "version"), "chop 0.1.0\n");
}

// The server runs in the process chop was started as: a signal to that process id
// reaches the server, which stops cleanly (exit 0) and prints where it listened.
TEST(ServerProgram, ServeKeepsTheProcessIdAndServes) {
  fs::path dir = scratch_dir("server-pid");
  fs::path home = fs::path(CHOP_SOURCE_DIR) / "examples" / "home-dynamic";
  fs::path out = dir / "out";
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(out.c_str(), "w", stdout);
    std::freopen((dir / "err").c_str(), "w", stderr);
    std::string tool = CHOP_TOOL, domain = (home / "domain.jshop").string(), problem = (home / "problem.jshop").string(),
                priorities = (home / "home.priorities").string(), token = (dir / "token").string();
    std::vector<const char*> argv{tool.c_str(), "serve", domain.c_str(), problem.c_str(), "--priorities", priorities.c_str(),
                                  "--port", "0", "--token-file", token.c_str(), nullptr};
    ::execv(argv[0], const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  std::string printed;
  for (int i = 0; i < 200 && printed.find("listening") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    printed = read_text(out);
  }
  EXPECT_NE(printed.find("listening on http://127.0.0.1:"), std::string::npos) << printed << read_text(dir / "err");
  std::string cmdline = read_text("/proc/" + std::to_string(pid) + "/cmdline");
  EXPECT_EQ(fs::read_symlink("/proc/" + std::to_string(pid) + "/exe"), fs::path(CHOP_SERVE_PROGRAM).lexically_normal());
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status << read_text(dir / "err");
  // Its arguments are chop's, argv[0] included.
  EXPECT_EQ(cmdline.rfind(std::string(CHOP_TOOL) + '\0' + "serve" + '\0', 0), 0u) << cmdline;
}

}  // namespace
}  // namespace chop::test
