// `chop plan --format json|dot|html|tree` on the JSHOP2 conformance problems and the home
// scenario: every JSON document conforms to docs/plan.schema.json and agrees with its own
// tree, the DOT graph renders with one SVG node and edge per tree node, and the HTML page
// shows the plan's counts once its script has run in a real browser.
#include <gtest/gtest.h>

#include "support/skip.h"
#include "support/ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- running commands ----

struct Problem;
void PrintTo(const Problem& p, std::ostream* os);

struct Output {
  int code = -1;
  std::string out;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Output run(const std::string& cmd) {
  Output r;
  if (FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r")) {
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    int st = ::pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  return r;
}

bool have(const std::string& program) { return run("command -v " + program + " >/dev/null && echo yes").out == "yes\n"; }

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path out_dir() {
  fs::path d = fs::path(CHOP_BINARY_DIR) / "tests" / "io" / "out";
  fs::create_directories(d);
  return d;
}

// ---- the problems ----

struct Problem {
  std::string name;
  fs::path domain, problem;
  std::string plans = "1";
  bool plugin = false;
};

void PrintTo(const Problem& p, std::ostream* os) { *os << p.problem << " --plans " << p.plans; }

std::string sanitize(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// Every conformance problem with each --plans mode it has an expected file for, every
// home scenario problem (first plan), and chop's own home example.
std::vector<Problem> problems() {
  std::vector<Problem> out;
  fs::path jshop2 = fs::path(CHOP_SHARED_DIR) / "conformance" / "jshop2";
  if (fs::is_directory(jshop2)) {
    std::vector<fs::path> files;
    for (const auto& d : fs::recursive_directory_iterator(jshop2))
      if (d.path().extension() == ".expected") files.push_back(d.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::string stem = f.stem().string();
      auto dot = stem.rfind('.');
      if (dot == std::string::npos) continue;
      std::string base = stem.substr(0, dot), mode = stem.substr(dot + 1);
      Problem p;
      if (mode == "first") p.plans = "1";
      else if (mode == "all") p.plans = "all";
      else if (mode.size() > 1 && mode[0] == 'r') p.plans = mode.substr(1);
      else continue;
      fs::path dir = f.parent_path();
      p.name = sanitize(dir.filename().string() + "_" + base + "_" + mode);
      p.domain = dir / "domain.jshop";
      p.problem = dir / (base + ".jshop");
      p.plugin = dir.filename() == "test" || dir.filename() == "freecell";
      out.push_back(p);
    }
  }
  fs::path home = fs::path(CHOP_SHARED_DIR) / "scenarios" / "home";
  if (fs::is_directory(home)) {
    std::vector<fs::path> files;
    for (const auto& d : fs::directory_iterator(home))
      if (d.path().extension() == ".jshop" && d.path().filename() != "domain.jshop") files.push_back(d.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) out.push_back({sanitize("home_" + f.stem().string()), home / "domain.jshop", f, "1", false});
  }
  // Not silently fewer cases: a case that reports itself skipped (a failure under CI=true).
  if (!fs::is_directory(jshop2) || !fs::is_directory(home)) out.push_back({"shared_files_absent", {}, {}, "1", false});
  // chop's own example: the suite runs even where ../shared is absent.
  fs::path example = fs::path(CHOP_SOURCE_DIR) / "examples" / "home";
  out.push_back({"example_home", example / "domain.jshop", example / "problem.jshop", "1", false});
  return out;
}

std::string plan_command(const Problem& p, const std::string& format, const std::string& extra = "") {
  std::string cmd = quote(CHOP_TOOL) + " plan " + quote(p.domain.string()) + " " + quote(p.problem.string()) + " --plans " + p.plans +
                    " --format " + format;
  if (p.plugin) cmd += " --plugin " + quote(CHOP_TEST_PLUGIN);
  return cmd + " " + extra;
}

// ---- a JSON Schema check for the keywords docs/plan.schema.json uses ----
// type (one or several), enum, minimum, required, properties, items, anyOf and local $ref.

class SchemaCheck {
public:
  explicit SchemaCheck(json root) : root_(std::move(root)) {}

  // Empty when `value` conforms; else the first failure with its JSON pointer.
  std::string check(const json& value) const { return check(root_, value, ""); }

private:
  static bool has_type(const json& v, const std::string& t) {
    if (t == "null") return v.is_null();
    if (t == "boolean") return v.is_boolean();
    if (t == "object") return v.is_object();
    if (t == "array") return v.is_array();
    if (t == "string") return v.is_string();
    if (t == "number") return v.is_number();
    if (t == "integer") return v.is_number_integer() || (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
    return false;
  }

  const json& resolve(const std::string& ref) const {
    if (ref.rfind("#/", 0) != 0) throw std::runtime_error("unsupported $ref " + ref);
    return root_.at(json::json_pointer(ref.substr(1)));
  }

  std::string check(const json& s, const json& v, const std::string& at) const {
    for (const auto& [key, rule] : s.items()) {
      static const std::vector<std::string> known = {"$schema", "$id", "title", "description", "$defs", "type", "enum", "minimum",
                                                     "required", "properties", "items", "anyOf", "$ref"};
      if (std::find(known.begin(), known.end(), key) == known.end()) return at + ": schema keyword '" + key + "' is not supported";
    }
    if (s.contains("$ref")) {
      std::string e = check(resolve(s["$ref"]), v, at);
      if (!e.empty()) return e;
    }
    if (s.contains("type")) {
      bool ok = false;
      if (s["type"].is_string()) ok = has_type(v, s["type"]);
      else
        for (const auto& t : s["type"]) ok = ok || has_type(v, t);
      if (!ok) return at + ": expected type " + s["type"].dump() + ", found " + v.dump().substr(0, 60);
    }
    if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), v) == s["enum"].end())
      return at + ": " + v.dump() + " is not one of " + s["enum"].dump();
    if (s.contains("minimum") && v.is_number() && v.get<double>() < s["minimum"].get<double>())
      return at + ": " + v.dump() + " is below the minimum " + s["minimum"].dump();
    if (s.contains("anyOf")) {
      std::string first;
      bool ok = false;
      for (const auto& alt : s["anyOf"]) {
        std::string e = check(alt, v, at);
        if (e.empty()) ok = true;
        else if (first.empty()) first = e;
      }
      if (!ok) return at + ": matches no anyOf alternative (" + first + ")";
    }
    if (v.is_object()) {
      if (s.contains("required"))
        for (const auto& k : s["required"])
          if (!v.contains(k.get<std::string>())) return at + ": missing required '" + k.get<std::string>() + "'";
      if (s.contains("properties"))
        for (const auto& [k, sub] : s["properties"].items())
          if (v.contains(k)) {
            std::string e = check(sub, v[k], at + "/" + k);
            if (!e.empty()) return e;
          }
    }
    if (v.is_array() && s.contains("items"))
      for (std::size_t i = 0; i < v.size(); ++i) {
        std::string e = check(s["items"], v[i], at + "/" + std::to_string(i));
        if (!e.empty()) return e;
      }
    return {};
  }

  json root_;
};

const SchemaCheck& schema() {
  static const SchemaCheck s(json::parse(read_file(fs::path(CHOP_SOURCE_DIR) / "docs" / "plan.schema.json")));
  return s;
}

// ---- what the tree says ----

struct TreeCounts {
  std::size_t nodes = 0, tasks = 0, edges = 0;
  std::vector<int> steps;  // step numbers of the primitive nodes
  std::string error;       // the first inconsistency found
};

// Walks the flat node list from the roots, checking ids, parents and each node's steps.
TreeCounts count(const json& tree) {
  TreeCounts c;
  const json& nodes = tree["nodes"];
  std::vector<int> seen(nodes.size(), 0);
  std::vector<std::pair<std::size_t, json>> todo;
  for (const auto& r : tree["roots"]) todo.push_back({r.get<std::size_t>(), nullptr});
  while (!todo.empty()) {
    auto [id, parent] = todo.back();
    todo.pop_back();
    if (id >= nodes.size() || seen[id]++) {
      if (c.error.empty()) c.error = "node " + std::to_string(id) + " is missing or reached twice";
      continue;
    }
    const json& n = nodes[id];
    ++c.nodes;
    if (c.error.empty() && (n["id"] != id || n["parent"] != parent)) c.error = "node " + std::to_string(id) + ": wrong id or parent";
    std::vector<int> below;
    if (n["primitive"].get<bool>()) {
      if (!n["step"].is_null()) c.steps.push_back(n["step"].get<int>()), below.push_back(n["step"].get<int>());
    } else {
      ++c.tasks;
    }
    for (const auto& ch : n["children"]) {
      ++c.edges;
      todo.push_back({ch.get<std::size_t>(), id});
      if (ch.get<std::size_t>() < nodes.size())
        for (const auto& s : nodes[ch.get<std::size_t>()]["steps"]) below.push_back(s.get<int>());
    }
    std::sort(below.begin(), below.end());
    if (c.error.empty() && json(below) != n["steps"])
      c.error = "node " + std::to_string(id) + ": steps " + n["steps"].dump() + " but its children hold " + json(below).dump();
  }
  if (c.error.empty() && c.nodes != nodes.size()) c.error = "some nodes are not reachable from the roots";
  return c;
}

// ---- the tests ----

class PlanFormats : public ::testing::TestWithParam<Problem> {};

TEST_P(PlanFormats, JsonConformsToTheSchemaAndToItsTree) {
  const Problem& p = GetParam();
  if (p.domain.empty()) CHOP_SKIP() << "shared JSHOP2 files not found under " << CHOP_SHARED_DIR;
  Output r = run(plan_command(p, "json"));
  json doc = json::parse(r.out);
  EXPECT_EQ(r.code, doc["plans"].empty() ? 1 : 0) << plan_command(p, "json");  // 1: no plan
  EXPECT_EQ(schema().check(doc), "");
  for (const auto& plan : doc["plans"]) {
    TreeCounts c = count(plan["tree"]);
    EXPECT_EQ(c.error, "");
    EXPECT_EQ(plan["counts"]["actions"].get<std::size_t>(), plan["steps"].size());
    EXPECT_EQ(plan["counts"]["tasks"].get<std::size_t>(), c.tasks);
    EXPECT_EQ(plan["counts"]["nodes"].get<std::size_t>(), c.nodes);
    // Every action appears exactly once in the tree.
    std::sort(c.steps.begin(), c.steps.end());
    std::vector<int> all(plan["steps"].size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i + 1);
    EXPECT_EQ(c.steps, all);
    double cost = 0;
    for (const auto& s : plan["steps"]) cost += s["cost"].get<double>();
    EXPECT_NEAR(plan["cost"].get<double>(), cost, 1e-9);
  }
}

TEST_P(PlanFormats, TreeListsEveryActionInOrder) {
  const Problem& p = GetParam();
  if (p.domain.empty()) CHOP_SKIP() << "shared JSHOP2 files not found under " << CHOP_SHARED_DIR;
  Output j = run(plan_command(p, "json"));
  Output t = run(plan_command(p, "tree"));
  json doc = json::parse(j.out);
  ASSERT_EQ(t.code, j.code);
  if (doc["plans"].empty()) {
    EXPECT_EQ(t.out, "No plan found.\n");
  }
  for (const auto& plan : doc["plans"]) {
    EXPECT_NE(t.out.find("Plan " + plan["number"].dump() + " of " + std::to_string(doc["plans"].size()) + ": "), std::string::npos);
    for (const auto& s : plan["steps"]) EXPECT_NE(t.out.find(s["number"].dump() + ". " + s["action"].get<std::string>()), std::string::npos);
  }
}

TEST_P(PlanFormats, DotRendersOneSvgNodePerTreeNode) {
  if (!have("dot")) CHOP_SKIP() << "Graphviz dot is not installed";
  const Problem& p = GetParam();
  if (p.domain.empty()) CHOP_SKIP() << "shared JSHOP2 files not found under " << CHOP_SHARED_DIR;
  fs::path dot = out_dir() / (p.name + ".dot"), svg = out_dir() / (p.name + ".svg");
  ASSERT_LE(run(plan_command(p, "dot", "-o " + quote(dot.string()))).code, 1);
  ASSERT_EQ(run("dot -Tsvg " + quote(dot.string()) + " -o " + quote(svg.string())).code, 0);
  std::string text = read_file(svg);
  auto occurrences = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  json doc = json::parse(run(plan_command(p, "json")).out);
  std::size_t nodes = doc["plans"].empty() ? 1 : 0, edges = 0, plans = doc["plans"].size();  // "no plan found" node
  for (const auto& plan : doc["plans"]) {
    TreeCounts c = count(plan["tree"]);
    nodes += c.nodes + 1;                            // each plan hangs from a "Plan k" node
    edges += c.edges + plan["tree"]["roots"].size();  // tree edges, and one to each requested task
  }
  EXPECT_EQ(occurrences("class=\"node\""), nodes);
  EXPECT_EQ(occurrences("class=\"edge\""), edges);
  EXPECT_EQ(occurrences("class=\"cluster\""), plans > 1 ? plans : 0);
}

INSTANTIATE_TEST_SUITE_P(Shared, PlanFormats, ::testing::ValuesIn(problems()),
                         [](const ::testing::TestParamInfo<Problem>& i) { return i.param.name; });

// ---- the HTML page in a browser ----

std::string chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (have(name)) return name;
  return {};
}

std::string browser_command(const std::string& browser, const std::string& action, const fs::path& page) {
  fs::path profile = out_dir() / ("chromium-profile-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
  return "timeout 90 " + browser +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
         " --disable-component-update --disable-sync --user-data-dir=" +
         quote(profile.string()) + " " + action + " " + quote("file://" + fs::absolute(page).string());
}

// The text of the element with this id in a dumped DOM (up to its first child). Plain
// string search: std::regex trips g++ 12's -Wmaybe-uninitialized in the sanitizer build.
std::string element_text(const std::string& dom, const std::string& id) {
  std::size_t at = dom.find("id=\"" + id + "\"");
  std::size_t open = at == std::string::npos ? at : dom.find('>', at);
  if (open == std::string::npos) return "(no element with id '" + id + "')";
  std::size_t close = dom.find('<', open);
  return dom.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
}

Problem home_plain() {
  fs::path home = fs::path(CHOP_SHARED_DIR) / "scenarios" / "home";
  return {"home_plain", home / "domain.jshop", home / "home_plain.jshop", "1", false};
}

TEST(HtmlPage, ShowsTheCountsOfTheHomePlanAfterItsScriptRan) {
  std::string browser = chromium();
  if (browser.empty()) CHOP_SKIP() << "chromium is not installed";
  Problem p = home_plain();
  if (!fs::exists(p.problem)) CHOP_SKIP() << "shared home scenario not found";
  fs::path page = out_dir() / "home.html";
  ASSERT_EQ(run(plan_command(p, "html", "-o " + quote(page.string()))).code, 0);
  std::string html = read_file(page);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg")) << "the page must not fetch anything";
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  json doc = json::parse(run(plan_command(p, "json")).out);
  const auto& counts = doc["plans"][0]["counts"];
  std::string expected = counts["actions"].dump() + " actions, " + counts["tasks"].dump() + " tasks";

  EXPECT_EQ(element_text(html, "summary"), "") << "the counts come from the script, not the server";
  Output dom = run(browser_command(browser, "--dump-dom", page));
  ASSERT_EQ(dom.code, 0);
  EXPECT_EQ(element_text(dom.out, "summary"), expected);
  // The numbered plan lists every action.
  for (const auto& s : doc["plans"][0]["steps"]) EXPECT_NE(dom.out.find(s["action"].get<std::string>()), std::string::npos);

  fs::path shot = fs::path(CHOP_BINARY_DIR) / "tests" / "io" / "home.png";
  fs::remove(shot);
  run(browser_command(browser, "--screenshot=" + quote(shot.string()) + " --window-size=1200,900", page));
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 10000u);
}

TEST(HtmlPage, HasASelectorWhenThereAreSeveralPlans) {
  std::string browser = chromium();
  if (browser.empty()) CHOP_SKIP() << "chromium is not installed";
  fs::path dir = fs::path(CHOP_SHARED_DIR) / "conformance" / "jshop2" / "forall";
  if (!fs::exists(dir / "problem.jshop")) CHOP_SKIP() << "shared conformance files not found";
  Problem p{"forall_all", dir / "domain.jshop", dir / "problem.jshop", "all", false};
  json doc = json::parse(run(plan_command(p, "json")).out);
  ASSERT_GT(doc["plans"].size(), 1u);
  fs::path page = out_dir() / "forall_all.html";
  ASSERT_EQ(run(plan_command(p, "html", "-o " + quote(page.string()))).code, 0);
  Output dom = run(browser_command(browser, "--dump-dom", page));
  ASSERT_EQ(dom.code, 0);
  std::size_t options = 0;
  for (std::size_t at = dom.out.find("<option"); at != std::string::npos; at = dom.out.find("<option", at + 1)) ++options;
  EXPECT_EQ(options, doc["plans"].size());
}

// chop's own home example (examples/home), planned by priority: one bar per task, and
// axis labels at round values (0, 20, 40 for a makespan of 81, not 0, 10.125, 20.25).
TEST(HtmlPage, DrawsTheScheduleAsAGanttChart) {
  std::string browser = chromium();
  if (browser.empty()) CHOP_SKIP() << "chromium is not installed";
  fs::path home = fs::path(CHOP_SOURCE_DIR) / "examples" / "home";
  Problem p{"home_example", home / "domain.jshop", home / "problem.jshop", "1", false};
  const std::string priorities = "--priorities " + quote((home / "home.priorities").string());
  Output j = run(plan_command(p, "json", priorities));
  ASSERT_EQ(j.code, 0) << plan_command(p, "json", priorities);
  json doc = json::parse(j.out);
  EXPECT_EQ(schema().check(doc), "");
  ASSERT_TRUE(doc["schedule"].is_object());
  fs::path page = out_dir() / "home_priorities.html";
  ASSERT_EQ(run(plan_command(p, "html", priorities + " -o " + quote(page.string()))).code, 0);
  Output dom = run(browser_command(browser, "--dump-dom", page));
  ASSERT_EQ(dom.code, 0);
  std::size_t bars = 0;
  for (std::size_t at = dom.out.find("class=\"bar\""); at != std::string::npos; at = dom.out.find("class=\"bar\"", at + 1)) ++bars;
  EXPECT_EQ(bars, doc["schedule"]["tasks"].size());
  std::vector<double> ticks = chop::test::tick_values(dom.out);
  EXPECT_EQ(chop::test::round_ticks_problem(ticks), "") << testing::PrintToString(ticks);
  ASSERT_FALSE(ticks.empty());
  const double makespan = doc["schedule"]["makespan"].get<double>();
  EXPECT_LE(ticks.back(), makespan);
  EXPECT_GT(ticks.back() + (ticks[1] - ticks[0]), makespan) << "the ticks stop short of the makespan";
  run(browser_command(browser, "--screenshot=" + quote((fs::path(CHOP_BINARY_DIR) / "tests" / "io" / "home_schedule.png").string()) +
                                   " --window-size=1200,1400",
                      page));
}

}  // namespace
