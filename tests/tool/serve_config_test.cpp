// chop serve --config FILE: every option of `chop serve` is a key of the TOML file, the
// command line overrides the file, and a bad file, key or value is an error at its
// position. The command lines are parsed with the tool's own subcommand definitions.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "commands.h"
#include "diag/diagnostic.h"

namespace {

namespace fs = std::filesystem;
using chop::tool::Command;

// The tool as main.cpp builds it.
struct Tool {
  CLI::App app{"chop"};
  std::vector<Command> commands = chop::tool::all_commands();

  Tool() {
    app.require_subcommand(1);
    for (auto& c : commands) c.add(app);
  }
  CLI::App& serve() { return *app.get_subcommand("serve"); }
  void parse(std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());  // CLI11 takes the words last first
    app.parse(args);
  }
  std::vector<std::string> results(const std::string& name) { return serve().get_option(name)->results(); }
};

class ServeConfigTest : public testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("chop_serve_config_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // The rendered error that parsing `serve --config FILE` with `text` gives.
  std::string error_of(const std::string& text) {
    std::string path = write("bad.toml", text);
    Tool tool;
    try {
      tool.parse({"serve", "--config", path});
    } catch (const chop::diag::InputError& e) {
      std::string rendered = chop::diag::render(e.diagnostic());
      std::string prefix = path + ":";
      EXPECT_EQ(rendered.rfind(prefix, 0), 0u) << rendered;
      return rendered.substr(prefix.size());
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }

  fs::path dir_;
};

// A value for every key, and the command-line words it must give its option.
struct KeyCase {
  std::string toml;
  std::vector<std::string> words;
};

const std::map<std::string, KeyCase>& every_key() {
  static const std::map<std::string, KeyCase> cases = {
      {"domain", {"\"/robot/domain.jshop\"", {"/robot/domain.jshop"}}},
      {"problem", {"\"/robot/problem.jshop\"", {"/robot/problem.jshop"}}},
      {"priorities", {"\"/robot/home.priorities\"", {"/robot/home.priorities"}}},
      {"durations", {"\"/robot/home.durations\"", {"/robot/home.durations"}}},
      {"listen", {"\"0.0.0.0\"", {"0.0.0.0"}}},
      {"port", {"9090", {"9090"}}},
      {"journal", {"\"/var/lib/chop/journal.jsonl\"", {"/var/lib/chop/journal.jsonl"}}},
      {"token-file", {"\"/var/lib/chop/token\"", {"/var/lib/chop/token"}}},
      {"tokens", {"\"/etc/chop/ward.tokens\"", {"/etc/chop/ward.tokens"}}},
      {"tls-cert", {"\"/etc/chop/server.pem\"", {"/etc/chop/server.pem"}}},
      {"tls-key", {"\"/etc/chop/server.key\"", {"/etc/chop/server.key"}}},
      {"lease-min", {"12.5", {"12.5"}}},
      {"lease-factor", {"4", {"4"}}},  // an integer where a number is wanted
      {"threads", {"64", {"64"}}},
      {"order", {"\"optimal\"", {"optimal"}}},
      {"preempt-rank", {"2", {"2"}}},
      {"keep-finished", {"0", {"0"}}},
      {"plugin", {"[\"/robot/a.so\", \"/robot/b.so\"]", {"/robot/a.so", "/robot/b.so"}}},
  };
  return cases;
}

// The options of `chop serve` a config file must be able to set: all but --help, --config and
// those the command marks not configurable (an action rather than a setting).
std::vector<std::string> serve_keys(CLI::App& serve) {
  std::vector<std::string> keys;
  for (const CLI::Option* option : serve.get_options()) {
    if (option == serve.get_help_ptr() || option->get_name() == "--config" || !option->get_configurable()) continue;
    keys.push_back(option->get_lnames().empty() ? option->get_name() : option->get_lnames().front());
  }
  return keys;
}

TEST_F(ServeConfigTest, EveryOptionOfServeIsAKey) {
  Tool tool;
  std::string text = "# every option of chop serve\n";
  for (const std::string& key : serve_keys(tool.serve())) {
    auto it = every_key().find(key);
    ASSERT_NE(it, every_key().end()) << "chop serve has an option '" << key << "' that this test gives no value: add one to every_key()";
    text += key + " = " + it->second.toml + "\n";
  }
  tool.parse({"serve", "--config", write("serve.toml", text)});
  for (const std::string& key : serve_keys(tool.serve())) {
    const CLI::Option* option = tool.serve().get_option_no_throw("--" + key);
    if (!option) option = tool.serve().get_option(key);  // a positional argument
    EXPECT_EQ(option->results(), every_key().at(key).words) << key;
  }
}

TEST_F(ServeConfigTest, TheCommandLineOverridesTheFile) {
  std::string path = write("serve.toml",
                           "domain = \"file.jshop\"\nproblem = \"file-problem.jshop\"\npriorities = \"file.priorities\"\n"
                           "port = 9000\nplugin = [\"file-a.so\", \"file-b.so\"]\norder = \"optimal\"\n");
  Tool tool;
  tool.parse({"serve", "flag.jshop", "--config", path, "--port", "9001", "--plugin", "flag.so"});
  EXPECT_EQ(tool.results("domain"), std::vector<std::string>{"flag.jshop"});
  EXPECT_EQ(tool.results("problem"), std::vector<std::string>{"file-problem.jshop"});
  EXPECT_EQ(tool.results("--port"), std::vector<std::string>{"9001"});
  EXPECT_EQ(tool.results("--plugin"), std::vector<std::string>{"flag.so"});
  EXPECT_EQ(tool.results("--order"), std::vector<std::string>{"optimal"});
}

TEST_F(ServeConfigTest, RequiredOptionsStayRequired) {
  std::string path = write("serve.toml", "domain = \"d.jshop\"\nproblem = \"p.jshop\"\n");
  Tool tool;
  EXPECT_THROW(tool.parse({"serve", "--config", path}), CLI::RequiredError);  // --priorities is in neither
}

TEST_F(ServeConfigTest, AnUnknownKeyIsAnErrorAtTheKey) {
  std::string e = error_of("# chop serve\nport = 8080\n  prot = 8081\n");
  EXPECT_EQ(e.rfind("3:3: error: expected an option of 'chop serve' (domain, problem, priorities, durations, listen, port, ", 0), 0u) << e;
  EXPECT_NE(e.find(", plugin), found key 'prot'\n  " "  prot = 8081\n    ^\n"), std::string::npos) << e;
  // --config itself is no key: a file does not name another.
  e = error_of("config = \"other.toml\"\n");
  EXPECT_EQ(e.rfind("1:1: error: expected an option of 'chop serve' (", 0), 0u) << e;
  EXPECT_NE(e.find(", plugin), found key 'config'\n"), std::string::npos) << e;
}

TEST_F(ServeConfigTest, AValueOfTheWrongTypeIsAnErrorAtTheValue) {
  EXPECT_EQ(error_of("port = \"eighty\"\n"), "1:8: error: expected an integer for 'port', found a string\n  port = \"eighty\"\n         ^\n");
  EXPECT_EQ(error_of("domain = \"d\"\nthreads = 2.5\n"),
            "2:11: error: expected an integer for 'threads', found a floating-point number\n  threads = 2.5\n            ^\n");
  EXPECT_EQ(error_of("listen = 127\n"), "1:10: error: expected a string for 'listen', found an integer\n  listen = 127\n           ^\n");
  EXPECT_EQ(error_of("port = [1, 2]\n"), "1:8: error: expected an integer for 'port', found an array\n  port = [1, 2]\n         ^\n");
  EXPECT_EQ(error_of("plugin = [\"a.so\", 3]\n"),
            "1:19: error: expected a string for 'plugin', found an integer\n  plugin = [\"a.so\", 3]\n                    ^\n");
  EXPECT_EQ(error_of("journal = { path = \"j\" }\n"),
            "1:11: error: expected a string for 'journal', found a table\n  journal = { path = \"j\" }\n            ^\n");
}

TEST_F(ServeConfigTest, AValueTheOptionRefusesIsAnErrorAtTheValue) {
  std::string e = error_of("order = \"fastest\"\n");
  EXPECT_EQ(e.rfind("1:9: error: bad value for 'order': ", 0), 0u) << e;
  EXPECT_NE(e.find("fastest not in {table,optimal}"), std::string::npos) << e;
  EXPECT_EQ(error_of("port = 99999999999\n"),
            "1:8: error: bad value for 'port': Could not convert: --port = 99999999999\n  port = 99999999999\n         ^\n");
}

TEST_F(ServeConfigTest, MalformedTomlIsAnErrorAtItsPosition) {
  // toml++ counts columns in code points; the position is in bytes, like chop's others ('é' is two).
  std::string e = error_of("domain = \"d\"\nlisten = \"\xC3\xA9\" x\n");
  EXPECT_EQ(e.rfind("2:15: error: ", 0), 0u) << e;
  EXPECT_NE(e.find("\n  listen = \"\xC3\xA9\" x\n                ^\n"), std::string::npos) << e;
  EXPECT_EQ(error_of("port = 8080\nport = 8081\n"),
            "2:8: error: Error while parsing key-value pair: cannot redefine existing integer 'port'\n  port = 8081\n         ^\n");
}

// Through the tool itself: the message on standard error and exit code 20 (input error).
int run_tool(const std::string& args, std::string& output) {
  FILE* p = popen((std::string(CHOP_TOOL) + " serve " + args + " 2>&1").c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(ServeConfigTest, TheToolPrintsTheErrorAndExitsWithAnInputError) {
  std::string path = write("bad.toml", "port = 8080\nprot = 8081\n");
  std::string out;
  EXPECT_EQ(run_tool("--config " + path, out), 20);
  EXPECT_EQ(out.rfind(path + ":2:1: error: expected an option of 'chop serve' (", 0), 0u) << out;
  out.clear();
  std::string missing = (dir_ / "missing.toml").string();
  EXPECT_EQ(run_tool("--config " + missing, out), 20);
  EXPECT_EQ(out, missing + ": error: cannot open '" + missing + "': No such file or directory\n");
}

}  // namespace
