// gen_logistics N SEED
//
// A random logistics problem with N packages for JSHOP2's logistics domain
// (../shared/conformance/jshop2/logistics/domain.jshop), in the format of its
// example problem: cities of three locations (the first is the airport), one
// truck per city, airplanes at random airports, packages with random origins
// and destinations, goals as one :unordered list of (obj-at package location).
// The world grows with N: N/2 cities (at least 2) and N/5 airplanes (at least 1).
#include <string>

#include "gen_common.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: gen_logistics N SEED\n");
    return 2;
  }
  const long n = chop_bench::parse_count(argv[1], "N");
  const long seed = chop_bench::parse_count(argv[2], "SEED");
  chop_bench::Rng rng(static_cast<std::uint64_t>(seed));
  const long cities = n / 2 < 2 ? 2 : n / 2;
  const long planes = n / 5 < 1 ? 1 : n / 5;
  auto loc = [](long city, long place) { return "loc" + std::to_string(city) + "-" + std::to_string(place); };
  auto random_loc = [&] { return loc(1 + static_cast<long>(rng.below(cities)), 1 + static_cast<long>(rng.below(3))); };

  std::printf("(defproblem logistics_%ld_%ld logistics\n (\n", n, seed);
  for (long p = 1; p <= planes; ++p)
    std::printf("  (airplane-at plane%ld %s)\n", p, loc(1 + static_cast<long>(rng.below(cities)), 1).c_str());
  for (long c = 1; c <= cities; ++c) {
    std::printf("  (airport %s)\n", loc(c, 1).c_str());
    std::printf("  (truck truck%ld-1 city%ld)\n", c, c);
    std::printf("  (truck-at truck%ld-1 %s)\n", c, loc(c, 1).c_str());
    for (long place = 1; place <= 3; ++place) std::printf("  (in-city %s city%ld)\n", loc(c, place).c_str(), c);
  }
  std::vector<std::string> goals;
  for (long i = 1; i <= n; ++i) {
    std::printf("  (obj-at package%ld %s)\n", i, random_loc().c_str());
    goals.push_back("(obj-at package" + std::to_string(i) + " " + random_loc() + ")");
  }
  std::printf(" )\n\n (:unordered\n");
  for (const auto& g : goals) std::printf("  %s\n", g.c_str());
  std::printf(" )\n)\n");
  return 0;
}
