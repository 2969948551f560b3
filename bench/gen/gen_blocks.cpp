// gen_blocks N SEED [blocks|stack]
//
// A random blocks-world problem of N blocks: random initial towers, random goal
// towers. "blocks" (the default) writes the format of ../shared/bench/blocks
// (JSHOP2's blocks domain, goals passed to achieve-goals); "stack" writes a
// problem for bench/domains/stack.jshop (goals as goal-on / goal-on-table facts).
#include <string>
#include <vector>

#include "gen_common.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: gen_blocks N SEED [blocks|stack]\n");
    return 2;
  }
  const long n = chop_bench::parse_count(argv[1], "N");
  const long seed = chop_bench::parse_count(argv[2], "SEED");
  const std::string style = argc == 4 ? argv[3] : "blocks";
  if (style != "blocks" && style != "stack") {
    std::fprintf(stderr, "error: style must be 'blocks' or 'stack', found '%s'\n", style.c_str());
    return 2;
  }
  chop_bench::Rng rng(static_cast<std::uint64_t>(seed));
  std::vector<std::string> blocks;
  // (not "b" + to_string(i): g++ 12 -O3 reports a false -Wrestrict there)
  for (long i = 1; i <= n; ++i) blocks.push_back(std::string(1, 'b').append(std::to_string(i)));
  const auto initial = chop_bench::random_towers(blocks, rng);
  const auto goal = chop_bench::random_towers(blocks, rng);

  auto print_towers = [](const std::vector<std::vector<std::string>>& towers, bool as_goal_facts) {
    for (const auto& tower : towers) {
      std::printf(" ");
      for (std::size_t i = 0; i < tower.size(); ++i) {
        if (as_goal_facts) {
          if (i == 0) std::printf(" (goal-on-table %s)", tower[i].c_str());
          else std::printf(" (goal-on %s %s)", tower[i].c_str(), tower[i - 1].c_str());
        } else {
          if (i == 0) std::printf(" (on-table %s)", tower[i].c_str());
          else std::printf(" (on %s %s)", tower[i].c_str(), tower[i - 1].c_str());
        }
      }
      if (!as_goal_facts) std::printf(" (clear %s)", tower.back().c_str());
      std::printf("\n");
    }
  };

  const char* domain = style == "blocks" ? "blocks" : "stack";
  std::printf("(defproblem bw_%ld_%ld %s\n (\n", n, seed, domain);
  for (const auto& b : blocks) std::printf("  (block %s)\n", b.c_str());
  print_towers(initial, false);
  if (style == "stack") print_towers(goal, true);
  std::printf(" )\n (\n");
  if (style == "blocks") {
    std::printf("  (achieve-goals (\n");
    print_towers(goal, false);
    std::printf("  ))\n");
  } else {
    std::printf("  (solve)\n");
  }
  std::printf(" )\n)\n");
  return 0;
}
