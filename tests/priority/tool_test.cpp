// chop plan --priorities, end to end: the demo example, the schedule table, exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {

struct Output {
  int code = -1;
  std::string out;
};

Output run(const std::string& args) {
  std::string cmd = std::string(CHOP_TOOL) + " " + args + " 2>&1";
  Output o;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  int status = pclose(p);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

const std::string kExample = std::string(CHOP_SOURCE_DIR) + "/examples/home/";

TEST(PriorityTool, ExamplePlanKeepsEachTaskTogether) {
  Output o = run("plan " + kExample + "domain.jshop " + kExample + "problem.jshop --priorities " + kExample + "home.priorities");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_EQ(o.out,
            "\n1 plan(s) were found:\n\nPlan #1:\nPlan cost: 38.0\n\n"
            "(!drive hall bedroom)\n(!lift grandma)\n(!phone family grandma)\n"
            "(!drive bedroom study)\n(!phone ambulance grandpa)\n(!stay-with grandpa)\n"
            "(!drive study lounge)\n(!power-on tv)\n(!draw-back curtain)\n"
            "(!drive lounge kitchen)\n(!pick glass1 kitchen)\n(!fill glass1)\n(!drive kitchen lounge)\n(!give glass1 visitor)\n"
            "(!vacuum lounge)\n(!drive lounge bedroom)\n(!vacuum bedroom)\n(!drive bedroom study)\n(!vacuum study)\n"
            "--------------------\n\n\n");
}

TEST(PriorityTool, ScheduleTableFollowsThePlan) {
  Output o = run("plan " + kExample + "domain.jshop " + kExample + "problem.jshop --priorities " + kExample + "home.priorities --schedule");
  EXPECT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("(emergency_fall grandma)  emergency |    1       5       0       5       5 |    6       5      76      81      81 |"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("total waiting             6         |                                  156 |                                  410 |"), std::string::npos) << o.out;
  Output c = run("plan " + kExample + "domain.jshop " + kExample + "problem.jshop --priorities " + kExample + "home.priorities --schedule --durations cost");
  EXPECT_EQ(c.code, 0) << c.out;
  EXPECT_NE(c.out.find("durations: the costs of each task's actions"), std::string::npos) << c.out;
}

TEST(PriorityTool, BadTableIsAnInputError) {
  std::filesystem::path t = std::filesystem::temp_directory_path() / "chop_priority_tool_test.priorities";
  FILE* f = fopen(t.c_str(), "w");
  fputs("(defpriorities p (:category a one))\n", f);
  fclose(f);
  Output o = run("plan " + kExample + "domain.jshop " + kExample + "problem.jshop --priorities " + t.string());
  EXPECT_EQ(o.code, 20);
  EXPECT_EQ(o.out, t.string() + ":1:31: error: expected a rank (a whole number, 1 for the highest priority), found symbol 'one'\n"
                   "  (defpriorities p (:category a one))\n"
                   "                                ^\n");
  std::filesystem::remove(t);
}

TEST(PriorityTool, ScheduleNeedsPriorities) {
  Output o = run("plan " + kExample + "domain.jshop " + kExample + "problem.jshop --schedule");
  EXPECT_NE(o.code, 0);
}

}  // namespace
