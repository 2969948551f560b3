#include "carehome.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gen_common.h"

namespace chop_bench {

namespace {

std::string format_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", t);
  std::string s = buf;
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

// Each robot's abilities: lift, carry, clean.
using Abilities = std::array<bool, 3>;

std::vector<Abilities> abilities(std::uint64_t seed, int robots) {
  if (robots <= 1) return {Abilities{true, true, true}};
  Rng rng(seed * 31 + static_cast<std::uint64_t>(robots));
  for (;;) {
    std::vector<Abilities> out;
    for (int r = 0; r < robots; ++r) {
      Abilities a{true, true, true};
      a[rng.below(3)] = false;  // two of the three jobs
      out.push_back(a);
    }
    bool covered = true;
    for (int job = 0; job < 3; ++job)
      covered = covered && std::any_of(out.begin(), out.end(), [job](const Abilities& a) { return a[static_cast<std::size_t>(job)]; });
    if (covered) return out;
  }
}

}  // namespace

CarehomeMorning random_carehome_morning(std::uint64_t seed, int robots, int requests) {
  Rng rng(seed);
  CarehomeMorning m;
  const std::vector<std::string> places{"dock", "hall", "kitchen", "lounge", "room1", "room2", "room3", "room4", "room5", "room6"};
  std::vector<std::pair<int, int>> at;
  // Places on a 6 x 6 grid of a care home's floor; a robot walks two cells a minute, so a
  // move takes 1 to 5 minutes.
  for (std::size_t p = 0; p < places.size(); ++p) at.push_back({static_cast<int>(rng.below(6)), static_cast<int>(rng.below(6))});
  auto any_place = [&] { return places[1 + rng.below(places.size() - 1)]; };
  const std::vector<std::string> rooms{"hall", "kitchen", "lounge", "room1", "room2", "room3", "room4", "room5", "room6"};

  std::string atoms;
  // Three robots' places always drawn, so robot rK stands where it stands for any count.
  std::vector<std::string> robot_at;
  for (int r = 0; r < 3; ++r) robot_at.push_back(places[rng.below(places.size())]);
  std::vector<Abilities> can = abilities(seed, robots);
  for (int r = 0; r < robots; ++r) {
    std::string name = std::string(1, 'r').append(std::to_string(r + 1));  // not "r" + ...: a false -Wrestrict of g++ 12
    atoms += "  (robot " + name + ") (at " + name + " " + robot_at[static_cast<std::size_t>(r)] + ") (hand-free " + name + ")";
    if (can[static_cast<std::size_t>(r)][0]) atoms += " (can-lift " + name + ")";
    if (can[static_cast<std::size_t>(r)][1]) atoms += " (can-carry " + name + ")";
    if (can[static_cast<std::size_t>(r)][2]) atoms += " (can-clean " + name + ")";
    atoms += "\n";
  }
  const int residents = 6;
  std::vector<std::string> home;
  for (int h = 1; h <= residents; ++h) {
    home.push_back(rooms[3 + rng.below(6)]);
    atoms += "  (resident-at res" + std::to_string(h) + " " + home.back() + ")";
  }
  atoms += "\n  (tap kitchen) (device tv lounge) (device radio " + any_place() + ") (device lamp " + any_place() + ")\n";
  for (std::size_t a = 0; a < places.size(); ++a) {
    atoms += " ";
    for (std::size_t b = 0; b < places.size(); ++b) {
      if (a == b) continue;
      int d = (std::abs(at[a].first - at[b].first) + std::abs(at[a].second - at[b].second) + 1) / 2;
      atoms += " (dist " + places[a] + " " + places[b] + " " + std::to_string(d < 1 ? 1 : d) + ")";
    }
    atoms += "\n";
  }

  // The requests: 8 to 14 in all, 2 of them present at time 0; one or two are falls.
  m.requests = requests > 0 ? requests : 8 + static_cast<int>(seed % 7);
  m.falls = 1 + static_cast<int>(rng.below(2));
  std::vector<double> times;
  double t = 0;
  for (int i = 0; i < m.requests; ++i) {
    if (i >= 2) t += 1 + static_cast<double>(rng.below(12));  // about one request every 6.5 minutes
    times.push_back(t);
  }
  std::vector<int> fall_at;  // which requests are falls (never the two at time 0)
  while (static_cast<int>(fall_at.size()) < m.falls) {
    int i = 2 + static_cast<int>(rng.below(static_cast<std::size_t>(m.requests - 2)));
    if (std::find(fall_at.begin(), fall_at.end(), i) == fall_at.end()) fall_at.push_back(i);
  }
  std::string tasks, events;
  int objects = 0;
  std::vector<int> fallen;
  std::vector<std::string> to_clean = rooms;  // each room cleaned at most once a morning
  rng.shuffle(to_clean);
  for (int i = 0; i < m.requests; ++i) {
    bool fall = std::find(fall_at.begin(), fall_at.end(), i) != fall_at.end();
    std::string task, change;
    if (fall) {
      int h = 0;
      do h = 1 + static_cast<int>(rng.below(residents));
      while (std::find(fallen.begin(), fallen.end(), h) != fallen.end());
      fallen.push_back(h);
      change = "(on-floor res" + std::to_string(h) + ")";
      task = "(emergency_fall res" + std::to_string(h) + ")";
    } else {
      std::size_t kind = rng.below(10);
      if (kind >= 7 && to_clean.empty()) kind = 0;
      if (kind < 5) {  // bring: each request its own object, so no request needs another's
        std::string o = "item" + std::to_string(++objects);
        atoms += "  (obj-at " + o + " " + any_place() + ")\n";
        task = "(bring " + o + " res" + std::to_string(1 + rng.below(residents)) + ")";
      } else if (kind < 7) {
        const char* devices[] = {"tv", "radio", "lamp"};
        task = std::string("(switch_on ") + devices[rng.below(3)] + ")";
      } else {
        std::string room = to_clean.back();
        to_clean.pop_back();
        change = "(dirty " + room + ")";
        task = "(clean " + room + ")";
      }
    }
    if (times[static_cast<std::size_t>(i)] == 0) {
      if (!change.empty()) atoms += "  " + change + "\n";
      tasks += " " + task;
    } else {
      std::string when = format_time(times[static_cast<std::size_t>(i)]);
      if (!change.empty()) events += "  (at " + when + " (change (add " + change + ")))\n";
      events += "  (at " + when + " " + task + ")\n";
    }
  }
  // Sometimes a robot's mop fails: its bucket is empty, so it refills at the tap.
  if (rng.chance(40)) {
    int r = 1 + static_cast<int>(rng.below(static_cast<std::size_t>(robots)));
    if (can[static_cast<std::size_t>(r - 1)][2])
      events += "  (at " + format_time(static_cast<double>(rng.below(40))) + " (fails !mop (add (bucket-empty r" + std::to_string(r) + "))) :robot r" +
                std::to_string(r) + ")\n";
  }
  std::string name = "carehome-" + std::to_string(seed);
  m.problem = "(defproblem " + name + " carehome\n (\n" + atoms + " )\n (" + tasks + "))\n";
  m.events = "(defevents " + name + " carehome\n" + events + ")\n";
  return m;
}

}  // namespace chop_bench
