// Seeded random care-home mornings for the fleet (examples/carehome's domain): ten places
// on a grid 1 to 5 minutes apart, six residents, requests of every kind arriving over the morning (objects to
// bring, devices to switch on, rooms to clean), one or two falls, sometimes a mop that
// fails, and 1 to 3 robots of mixed abilities. The requests and the world depend on the
// seed only, so the same morning is served by 1, 2 and 3 robots; the robots' places come
// from the seed too (robot rK stands at the same place whatever the count), their
// abilities from the seed and the count: one robot can do everything, each of two or
// three can do two of the three jobs (lift, carry, clean), every job by some robot.
#pragma once

#include <cstdint>
#include <string>

namespace chop_bench {

struct CarehomeMorning {
  std::string problem;  // (defproblem carehome-SEED carehome ...)
  std::string events;   // (defevents carehome-SEED carehome ...)
  int requests = 0;
  int falls = 0;
};

// `requests` > 0: that many requests instead of 8 to 14 (bench/fleet_bench's replan timing).
CarehomeMorning random_carehome_morning(std::uint64_t seed, int robots, int requests = 0);

}  // namespace chop_bench
