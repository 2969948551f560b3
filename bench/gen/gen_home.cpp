// gen_home N SEED
//
// A request of N tasks for bench/domains/home.jshop: fetch an object for a
// person, bring a person water, clean a room, switch a device on, in random
// order with random arguments. The house grows with N: max(4, N/8) rooms,
// one tap in room 1, N/4 objects, cups, persons and devices each.
#include <string>
#include <vector>

#include "gen_common.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: gen_home N SEED\n");
    return 2;
  }
  const long n = chop_bench::parse_count(argv[1], "N");
  const long seed = chop_bench::parse_count(argv[2], "SEED");
  chop_bench::Rng rng(static_cast<std::uint64_t>(seed));
  const long rooms = n / 8 < 4 ? 4 : n / 8;
  const long each = n / 4 + 1;
  auto room = [&] { return "room" + std::to_string(1 + rng.below(static_cast<std::size_t>(rooms))); };

  std::printf("(defproblem home_%ld_%ld home\n (\n", n, seed);
  for (long r = 1; r <= rooms; ++r) std::printf("  (room room%ld)\n", r);
  std::printf("  (robot-at room1) (hand-empty) (water-tap room1)\n");
  for (long r = 1; r <= rooms; ++r)
    if (rng.chance(60)) std::printf("  (dirty room%ld)\n", r);
  for (long i = 1; i <= each; ++i) {
    std::printf("  (at obj%ld %s)\n", i, room().c_str());
    std::printf("  (cup cup%ld) (at cup%ld %s)\n", i, i, room().c_str());
    std::printf("  (person-at person%ld %s)\n", i, room().c_str());
    std::printf("  (device-at dev%ld %s)\n", i, room().c_str());
  }
  std::printf(" )\n (\n");
  // Each object and cup is requested at most once, so every request can be met.
  long next_obj = 1, next_cup = 1;
  for (long t = 0; t < n; ++t) {
    auto person = [&] { return "person" + std::to_string(1 + rng.below(static_cast<std::size_t>(each))); };
    switch (rng.below(4)) {
      case 0:
        if (next_obj <= each) {
          std::printf("  (fetch obj%ld %s)\n", next_obj++, person().c_str());
          break;
        }
        [[fallthrough]];
      case 1:
        if (next_cup <= each) {
          next_cup++;
          std::printf("  (bring-water %s)\n", person().c_str());
          break;
        }
        [[fallthrough]];
      case 2:
        std::printf("  (clean %s)\n", room().c_str());
        break;
      default:
        std::printf("  (switch-on dev%ld)\n", 1 + static_cast<long>(rng.below(static_cast<std::size_t>(each))));
        break;
    }
  }
  std::printf(" )\n)\n");
  return 0;
}
