// Random requests on the optimisation tests' home domain (data/home.jshop): places on
// a grid with Manhattan distances, the robot at the dock, and a mix of emergency,
// real-time and daily tasks. Shared by the brute-force test and bench/optimize_bench.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace chop::test {

struct HomeRequestSpec {
  std::size_t tasks = 5;
  std::size_t places = 6;       // the dock included
  bool one_category = false;    // only real-time tasks
  int grid = 10;                // coordinates in [0, grid)
};

// A problem for data/home.jshop with `spec.tasks` requested tasks, as JSHOP2 text.
inline std::string home_request(uint64_t seed, const HomeRequestSpec& spec) {
  std::mt19937_64 rng(seed);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<uint64_t>(n)); };
  std::vector<std::pair<int, int>> xy;
  std::vector<std::string> place{"dock"};
  xy.push_back({pick(spec.grid), pick(spec.grid)});
  for (std::size_t i = 1; i < spec.places; ++i) {
    place.push_back("room" + std::to_string(i));
    xy.push_back({pick(spec.grid), pick(spec.grid)});
  }
  auto some_place = [&] { return place[static_cast<std::size_t>(pick(static_cast<int>(place.size())))]; };
  std::string facts = "   (robot-at dock) (hand-empty)\n";
  std::string tasks;
  for (std::size_t t = 0; t < spec.tasks; ++t) {
    int kind = spec.one_category ? 1 + pick(4) : pick(7);
    std::string id = std::to_string(t);
    switch (kind) {
      case 0:
        facts += "   (person-at fallen" + id + " " + some_place() + ") (fallen fallen" + id + ")\n";
        tasks += " (help_up fallen" + id + ")";
        break;
      case 1:
        facts += "   (device-at dev" + id + " " + some_place() + ")\n";
        tasks += " (switch_on dev" + id + ")";
        break;
      case 2:
        facts += "   (device-at curtain" + id + " " + some_place() + ")\n";
        tasks += " (open_curtain curtain" + id + ")";
        break;
      case 3:
        facts += "   (device-at plant" + id + " " + some_place() + ")\n";
        tasks += " (water_plant plant" + id + ")";
        break;
      case 4:
        facts += "   (at obj" + id + " " + some_place() + ") (person-at person" + id + " " + some_place() + ")\n";
        tasks += " (bring obj" + id + " person" + id + ")";
        break;
      case 5:
      case 6: {
        std::string room = "room" + std::to_string(1 + pick(static_cast<int>(spec.places) - 1));
        if (facts.find("(dirty " + room + ")") == std::string::npos) facts += "   (dirty " + room + ")\n";
        if (tasks.find("(vacuum " + room + ")") != std::string::npos) {
          facts += "   (device-at dev" + id + " " + room + ")\n";
          tasks += " (switch_on dev" + id + ")";
        } else {
          tasks += " (vacuum " + room + ")";
        }
        break;
      }
    }
  }
  for (std::size_t a = 0; a < place.size(); ++a)
    for (std::size_t b = 0; b < place.size(); ++b)
      if (a != b) {
        int d = std::abs(xy[a].first - xy[b].first) + std::abs(xy[a].second - xy[b].second);
        facts += "   (distance " + place[a] + " " + place[b] + " " + std::to_string(d) + ")\n";
      }
  return "(defproblem random" + std::to_string(seed) + " optimize-home\n  (\n" + facts + "  )\n  (:unordered" + tasks + ")\n)\n";
}

}  // namespace chop::test
