// The reject corpus (tests/lang/reject, tests/hddl/reject) through every path that reads
// a domain: each subcommand of the chop binary (check, plan, validate, run with events,
// run with a journal, serve, convert), and the C++ API's Session, Executive and
// Simulation. Each must stop with the same positioned diagnostic, `file:line:col:
// message`, that the library's own reading and static checks give (lang/checks.h),
// and the binary with exit code 20. The Python module is run over the same corpus by
// python/tests/test_reject_paths.py. test_reject.cpp and hddl_test.cpp pin the messages.
//
// A domain file of the corpus is given with a problem that requests every task its
// methods define (written here), so that every method is reached and the problem does
// not change what is reported first; a problem file of the corpus with its base domain.
// A JSHOP2 domain file also goes, with the same problem naming two robots, through the
// paths of several robots (docs/fleet.md): chop run, Executive and Simulation then share
// the requests among the robots (exec::Fleet), and must refuse the domain as well.
// One test per language and kind of file; each prints a line per file saying, for each
// path, whether it gave the same error (the table of docs/jshop2-compat.md's note).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "chop/chop.h"
#include "chop/executive.h"
#include "diag/diagnostic.h"
#include "lang/checks.h"
#include "lang/loader.h"

extern char** environ;

namespace chop {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = CHOP_SOURCE_DIR;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::path(CHOP_BINARY_DIR) / "test-scratch" / ("reject-paths-" + std::to_string(::getpid()));
    fs::create_directories(d);
    write_text(d / "none.priorities", "(defpriorities none (:category any 1))\n");
    write_text(d / "none.events", "(defevents none any)\n");
    write_text(d / "empty.plan", "");
    return d;
  }();
  return dir;
}

struct Input {
  std::string name;    // the corpus file, "lang/arity_mismatch.jshop"
  fs::path domain, problem;
  bool hddl = false;
};


// "file:line:col: message" of a library diagnostic.
std::string positioned(const diag::Diagnostic& d) { return d.pos.to_string() + ": " + d.message; }
std::string positioned(const Diagnostic& d) {
  return d.file + ":" + std::to_string(d.line) + ":" + std::to_string(d.column) + ": " + d.message;
}

struct Reference {
  std::string error;           // the first error, positioned; "" when none
  bool from_checks = false;    // found by the static checks, the files read fine
};

// The first error the library's reading and static checks give.
Reference reference(const fs::path& domain, const std::optional<fs::path>& problem) {
  lang::Model model;
  diag::DiagnosticSink sink;
  try {
    lang::load_domain_file(model, domain.string(), sink);
    if (problem) lang::load_problem_file(model, problem->string(), sink);
  } catch (const diag::InputError& e) {
    return {positioned(e.diagnostic()), false};
  }
  lang::check_model(model, sink);
  for (const auto& d : sink.items())
    if (d.severity == diag::Severity::ERROR) return {positioned(d), true};
  return {};
}

// A problem requesting every task the domain's methods define, with made-up constants.
// For a domain that cannot be read, any problem: it is never read.
// With `robots`, its initial state names two robots, (robot r1) (robot r2).
fs::path reaching_problem(const fs::path& domain, bool hddl, bool robots = false) {
  const fs::path out = scratch() / (domain.stem().string() + (hddl ? ".problem.hddl" : robots ? ".robots.problem.jshop" : ".problem.jshop"));
  if (hddl) {
    write_text(out, "(define (problem p) (:domain any) (:htn :ordered-subtasks (and)) (:init))\n");
    return out;
  }
  lang::Model model;
  diag::DiagnosticSink sink;
  std::string tasks;
  try {
    lang::load_domain_file(model, domain.string(), sink);
    for (const auto& m : model.domain.methods) {
      std::string task = "(" + model.name(m.name);
      for (uint32_t i = 0; i < m.arity; ++i) task += " c" + std::to_string(i);
      tasks += task + ") ";
    }
  } catch (const diag::InputError&) {
  }
  const std::string atoms = robots ? "((robot r1) (robot r2))" : "()";
  write_text(out, "(defproblem reach " + (model.domain.name.empty() ? std::string("any") : model.domain.name) + " " + atoms + " (" + tasks + "))\n");
  return out;
}

// The sanitizer build starts the binary several times slower: there the subcommands run
// on the files the static checks reject and on the first file of each kind of reading
// error; the C++ API on every file. The optimised build runs everything on every file.
#ifdef CHOP_SANITIZED_BUILD
constexpr bool kEveryFileThroughTheBinary = false;
#else
constexpr bool kEveryFileThroughTheBinary = true;
#endif

std::vector<Input> corpus() {
  std::vector<Input> out;
  const fs::path jshop = kSource / "tests/lang/reject", hddl = kSource / "tests/hddl/reject";
  const fs::path jshop_base = kSource / "tests/lang/accept/base_domain.jshop", hddl_base = hddl / "base_domain.hddl";
  for (const auto& e : fs::directory_iterator(jshop)) {
    if (e.path().extension() != ".jshop") continue;
    const std::string file = e.path().filename().string();
    Input in{"lang/" + file, e.path(), {}, false};
    if (file.rfind("problem_", 0) == 0) {
      in.domain = jshop_base;
      in.problem = e.path();
    }
    out.push_back(in);
  }
  for (const auto& e : fs::directory_iterator(hddl)) {
    const std::string file = e.path().filename().string();
    if (e.path().extension() != ".hddl" || file == "base_domain.hddl") continue;
    Input in{"hddl/" + file, e.path(), {}, true};
    if (file.rfind("p_", 0) == 0) {
      in.domain = hddl_base;
      in.problem = e.path();
    }
    out.push_back(in);
  }
  std::sort(out.begin(), out.end(), [](const Input& a, const Input& b) { return a.name < b.name; });
  return out;
}

struct Exit {
  int exit_code = -1;  // -1: killed after the timeout, or a signal
  std::string err;
};

// The binary with `args`, stdout dropped, stderr kept; started now, waited for by wait().
class Process {
public:
  Process(const std::vector<std::string>& args, const fs::path& err_file) : err_file_(err_file) {
    std::vector<std::string> argv_s{CHOP_TOOL};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, CHOP_TOOL, &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }

  Exit wait(std::chrono::seconds timeout) {
    Exit r;
    if (pid_ < 0) return r;
    const auto end = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);  // a server that did not refuse its input listens on
        waitpid(pid_, &status, 0);
        r.err = read_text(err_file_);
        return r;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = read_text(err_file_);
    return r;
  }

private:
  pid_t pid_ = -1;
  fs::path err_file_;
};

// The first "X: error: M" line of a run's stderr, as "X: M".
std::string first_error(const std::string& err) {
  static const std::string marker = ": error: ";
  std::istringstream in(err);
  for (std::string l; std::getline(in, l);)
    if (std::size_t at = l.find(marker); at != std::string::npos) return l.substr(0, at) + ": " + l.substr(at + marker.size());
  return "";
}

// Holds ":LINE:COL: " somewhere: a positioned message.
bool positioned_text(const std::string& s) {
  for (std::size_t at = s.find(':'); at != std::string::npos; at = s.find(':', at + 1)) {
    std::size_t i = at + 1, line_digits = 0, col_digits = 0;
    for (; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) ++line_digits;
    if (line_digits == 0 || i >= s.size() || s[i] != ':') continue;
    for (++i; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i) ++col_digits;
    if (col_digits > 0 && s.compare(i, 2, ": ") == 0) return true;
  }
  return false;
}

template <class F>
std::string api_error(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return positioned(e.diagnostic());
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  }
  return "";
}

// The first file, by name, of its language and kind (domain or problem).
bool first_of_its_kind(const Input& in) {
  for (const Input& other : corpus())
    if (other.hddl == in.hddl && other.problem.empty() == in.problem.empty()) return other.name == in.name;
  return false;
}

// One file's paths: the reference error, the subcommands to run, what each gave.
struct FileRun {
  Input in;
  fs::path problem;
  fs::path robots_problem;  // a JSHOP2 domain file's problem with two robots; empty otherwise
  Reference ref;
  std::vector<std::pair<std::string, std::vector<std::string>>> commands;  // "chop plan" -> arguments
  std::map<std::string, std::string> got;                                 // path -> its first error
};

FileRun prepare(const Input& in) {
  FileRun f{in, in.problem.empty() ? reaching_problem(in.domain, in.hddl) : in.problem, {}, {}, {}, {}};
  if (in.problem.empty() && !in.hddl) f.robots_problem = reaching_problem(in.domain, false, true);
  f.ref = reference(in.domain, f.problem);
  const bool through_the_binary = kEveryFileThroughTheBinary || f.ref.from_checks || first_of_its_kind(in);
  if (!through_the_binary) return f;
  const std::string d = in.domain.string(), p = f.problem.string(), dir = scratch().string(), tag = in.name.substr(in.name.find('/') + 1);
  const std::string priorities = dir + "/none.priorities";
  f.commands = {
      {"chop check", {"check", d, p}},
      {"chop plan", {"plan", d, p}},
      {"chop validate", {"validate", d, p, dir + "/empty.plan"}},
      {"chop run --events", {"run", d, p, "--priorities", priorities, "--events", dir + "/none.events"}},
      {"chop run --journal", {"run", d, p, "--priorities", priorities, "--journal", dir + "/" + tag + ".no-journal"}},
      {"chop serve", {"serve", d, p, "--priorities", priorities, "--port", "0", "--token-file", dir + "/" + tag + ".token"}},
      {"chop convert", {"convert", "--to", in.hddl ? "jshop2" : "hddl", d, p}},
  };
  if (!f.robots_problem.empty())
    f.commands.push_back({"chop run, 2 robots", {"run", d, f.robots_problem.string(), "--priorities", priorities, "--events", dir + "/none.events"}});
  return f;
}

// The C++ API's paths, in this process.
void run_api(FileRun& f) {
  const std::string d = f.in.domain.string(), p = f.problem.string(), dir = scratch().string();
  const std::string priorities = dir + "/none.priorities";
  f.got["Session"] = api_error([&] {
    Session s;
    s.load_domain_file(d);
    s.load_problem_file(p);
    s.plan();
  });
  f.got["Executive"] = api_error([&] {
    Executive ex;
    ex.load_domain_file(d);
    ex.load_problem_file(p);
    ex.load_priorities_file(priorities);
    ex.start();
  });
  f.got["Simulation"] = api_error([&] {
    Simulation sim;
    sim.load_domain_file(d);
    sim.load_problem_file(p);
    sim.load_priorities_file(priorities);
    sim.load_events_file(dir + "/none.events");
    sim.run(ExecutiveOptions{});
  });
  if (f.robots_problem.empty()) return;
  const std::string rp = f.robots_problem.string();
  f.got["Executive, 2 robots"] = api_error([&] {
    Executive ex;
    ex.load_domain_file(d);
    ex.load_problem_file(rp);
    ex.load_priorities_file(priorities);
    ex.start();
  });
  f.got["Simulation, 2 robots"] = api_error([&] {
    Simulation sim;
    sim.load_domain_file(d);
    sim.load_problem_file(rp);
    sim.load_priorities_file(priorities);
    sim.load_events_file(dir + "/none.events");
    sim.run(ExecutiveOptions{});
  });
}

// The subcommands of every file, many processes at a time: most of each one's time is
// starting up. Each must exit with 20.
void run_binary(std::vector<FileRun>& files) {
  constexpr std::size_t kAtOnce = 32;
  std::vector<std::pair<FileRun*, std::size_t>> jobs;  // a file and its command's index
  for (auto& f : files)
    for (std::size_t i = 0; i < f.commands.size(); ++i) jobs.emplace_back(&f, i);
  for (std::size_t from = 0; from < jobs.size(); from += kAtOnce) {
    std::vector<Process> window;
    const std::size_t to = std::min(jobs.size(), from + kAtOnce);
    for (std::size_t j = from; j < to; ++j) window.emplace_back(jobs[j].first->commands[jobs[j].second].second, scratch() / (std::to_string(j) + ".err"));
    for (std::size_t j = from; j < to; ++j) {
      FileRun& f = *jobs[j].first;
      const std::string& path = f.commands[jobs[j].second].first;
      Exit r = window[j - from].wait(std::chrono::seconds(60));
      EXPECT_EQ(r.exit_code, 20) << path << " on " << f.in.name << ":\n" << r.err;
      f.got[path] = first_error(r.err);
    }
  }
}

// A language and a kind of file: JSHOP2 or HDDL, domains or problems of the corpus.
struct Group {
  const char* name;
  bool hddl, problems;
};

void PrintTo(const Group& g, std::ostream* os) { *os << g.name; }

class RejectPaths : public testing::TestWithParam<Group> {};

TEST_P(RejectPaths, EveryPathGivesTheSamePositionedError) {
  const Group& g = GetParam();
  std::vector<FileRun> files;
  for (const Input& in : corpus())
    if (in.hddl == g.hddl && in.problem.empty() != g.problems) files.push_back(prepare(in));
  ASSERT_FALSE(files.empty());
  run_binary(files);
  for (FileRun& f : files) {
    const std::string& expected = f.ref.error;
    EXPECT_TRUE(positioned_text(expected)) << f.in.name << " is not rejected with a position: '" << expected << "'";
    if (f.in.problem.empty()) {
      EXPECT_EQ(reference(f.in.domain, std::nullopt).error, expected) << f.in.name << ": the problem written here changes the first error";
    }
    if (!f.robots_problem.empty()) {
      EXPECT_EQ(reference(f.in.domain, f.robots_problem).error, expected) << f.in.name << ": the robots change the first error";
    }
    run_api(f);
    std::string row = f.in.name + ":";
    for (const auto& [path, message] : f.got) {
      EXPECT_EQ(message, expected) << path << " on " << f.in.name;
      row += " " + path + "=" + (message == expected ? "same" : "DIFFERENT");
    }
    std::cout << row << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, RejectPaths,
                         testing::Values(Group{"jshop2_domains", false, false}, Group{"jshop2_problems", false, true},
                                         Group{"hddl_domains", true, false}, Group{"hddl_problems", true, true}),
                         [](const testing::TestParamInfo<Group>& group) { return std::string(group.param.name); });

// A warning of the checks (an unknown subtask in a method of a task that another
// method can do) goes to Session::warnings() and to stderr; stdout keeps JSHOP2's text alone.
TEST(StaticCheckWarnings, GoToWarningsAndStderrNeverStdout) {
  const std::string domain =
      "(defdomain w ((:operator (!go) () () ((gone)))\n"
      "  (:method (trip) () ((!fly))) (:method (trip) () ((!go)))))\n";
  const fs::path d = scratch() / "warned.jshop", p = scratch() / "warned-problem.jshop";
  write_text(d, domain);
  write_text(p, "(defproblem wp w () ((trip)))\n");
  const std::string warning = d.string() + ":2:23: warning: unknown task '!fly': no operator has this name, so this branch always fails";
  Session s;
  s.load_domain_file(d.string());
  s.load_problem_file(p.string());
  std::vector<Diagnostic> warnings = s.warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rendered.substr(0, warnings[0].rendered.find('\n')), warning);
  EXPECT_EQ(s.plan().plans.size(), 1u);

  const fs::path out = scratch() / "warned.out", err = scratch() / "warned.err";
  const std::string cmd = std::string(CHOP_TOOL) + " plan " + d.string() + " " + p.string() + " >" + out.string() + " 2>" + err.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read_text(out), "\n1 plan(s) were found:\n\nPlan #1:\nPlan cost: 1.0\n\n(!go)\n--------------------\n\n\n");
  EXPECT_EQ(read_text(err).substr(0, read_text(err).find('\n')), warning);
}

// The problem written with two robots does take the paths of several robots: on a domain
// the checks accept, the executive and the simulation name both robots.
TEST(RejectPathsCorpus, TheRobotsProblemTakesTheFleetPaths) {
  const fs::path d = kSource / "tests/lang/accept/base_domain.jshop", p = reaching_problem(d, false, true);
  const std::string priorities = (scratch() / "none.priorities").string();
  Executive ex;
  ex.load_domain_file(d.string());
  ex.load_problem_file(p.string());
  ex.load_priorities_file(priorities);
  ex.start();
  EXPECT_EQ(ex.robots(), (std::vector<std::string>{"r1", "r2"}));
  Simulation sim;
  sim.load_domain_file(d.string());
  sim.load_problem_file(p.string());
  sim.load_priorities_file(priorities);
  sim.load_events_file((scratch() / "none.events").string());
  sim.run(ExecutiveOptions{});
  EXPECT_EQ(sim.robots(), (std::vector<std::string>{"r1", "r2"}));
}

TEST(RejectPathsCorpus, HoldsBothCorpora) {
  std::size_t jshop = 0, hddl = 0;
  for (const Input& in : corpus()) (in.hddl ? hddl : jshop) += 1;
  EXPECT_GE(jshop, 70u);
  EXPECT_GE(hddl, 45u);
}

}  // namespace
}  // namespace chop
