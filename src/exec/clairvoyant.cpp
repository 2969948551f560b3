#include "exec/clairvoyant.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

namespace chop::exec {

namespace {

constexpr double kEps = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The objective, compared lexicographically.
struct Score {
  double not_done = kInf, lateness = kInf, response = kInf;
  bool operator<(const Score& o) const {
    if (not_done != o.not_done) return not_done < o.not_done;
    if (lateness < o.lateness - kEps) return true;
    if (lateness > o.lateness + kEps) return false;
    return response < o.response - kEps;
  }
};

Score score_of(const SimResult& r) {
  const ScheduleTotals& t = r.schedule.totals;
  return {static_cast<double>(t.requests - t.done), t.total_lateness, t.total_response};
}

// A bound on every schedule that makes the same choices up to this moment: requests done
// keep their figures, and every open one waits at least until now.
Score bound_at(const Executive& ex, double now) {
  Score s{0, 0, 0};
  for (const Request& q : ex.requests()) {
    if (q.status == RequestStatus::IMPOSSIBLE) {
      s.not_done += 1;
    } else if (q.status == RequestStatus::DONE) {
      s.response += q.finish - q.arrival;
      if (q.deadline >= 0) s.lateness += std::max(0.0, q.finish - q.deadline);
    } else {
      s.response += now - q.arrival;
      if (q.deadline >= 0) s.lateness += std::max(0.0, now - q.deadline);
    }
  }
  return s;
}

struct Moment {
  std::vector<uint32_t> candidates;
  Score bound;
};

class Search {
public:
  Search(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
         const std::vector<lang::TermId>& world, const std::vector<lang::TermId>& tasks, const std::vector<Event>& events,
         const ClairvoyantOptions& options)
      : model_(model), functions_(functions), table_(table), world_(world), tasks_(tasks), events_(events), options_(options) {
    sim_ = options.sim;
    sim_.policy = Policy::PRIORITY;
    sim_.order = Order::TABLE;
    sim_.log = false;
    sim_.record_worlds = false;
  }

  // Every schedule whose choices start with `prefix`, depth first.
  void explore(const std::vector<uint32_t>& prefix) {
    if (runs_ >= limit_ || (options_.node_budget && nodes_ >= options_.node_budget)) {
      complete_ = false;
      return;
    }
    std::vector<Moment> moments;
    std::vector<uint32_t> taken;
    SimOptions so = sim_;
    so.choose = [&](const Executive& ex, const std::vector<uint32_t>& candidates, double now) {
      std::size_t k = taken.size();
      uint32_t pick = candidates.front();
      if (k < prefix.size() && std::find(candidates.begin(), candidates.end(), prefix[k]) != candidates.end()) pick = prefix[k];
      if (k >= prefix.size()) moments.push_back({candidates, bound_at(ex, now)});
      else moments.push_back({{}, {}});
      taken.push_back(pick);
      return pick;
    };
    SimResult r = simulate(model_, functions_, table_, world_, tasks_, events_, so);
    ++runs_;
    nodes_ += r.stats.nodes;
    note_robot_time(r);
    Score s = score_of(r);
    if (s < best_score_) {
      best_score_ = s;
      best_choices_ = taken;
    }
    for (std::size_t d = prefix.size(); d < moments.size(); ++d) {
      const Moment& m = moments[d];
      for (std::size_t i = 1; i < m.candidates.size(); ++i) {
        if (!(m.bound < best_score_)) {
          ++pruned_;
          break;
        }
        std::vector<uint32_t> child(taken.begin(), taken.begin() + static_cast<std::ptrdiff_t>(d));
        child.push_back(m.candidates[i]);
        explore(child);
        if (!complete_) return;
      }
    }
  }

  void set_limit(uint64_t runs) { limit_ = runs; }
  bool complete() const { return complete_; }
  uint64_t runs() const { return runs_; }
  uint64_t nodes() const { return nodes_; }
  uint64_t pruned() const { return pruned_; }
  const std::vector<uint32_t>& best_choices() const { return best_choices_; }
  // request -> the least robot time it took in a schedule where it was done
  const std::map<uint32_t, double>& least_robot_time() const { return least_; }

private:
  void note_robot_time(const SimResult& r) {
    std::map<uint32_t, double> spent;
    for (const ExecutedAction& a : r.actions) spent[a.request] += a.finish - a.start;
    for (const Request& q : r.requests) {
      if (q.status != RequestStatus::DONE) continue;
      double t = spent.count(q.id) ? spent[q.id] : 0.0;
      auto [it, added] = least_.try_emplace(q.id, t);
      if (!added) it->second = std::min(it->second, t);
    }
  }

  const lang::Model& model_;
  const logic::FunctionTable& functions_;
  const priority::PriorityTable* table_;
  const std::vector<lang::TermId>& world_;
  const std::vector<lang::TermId>& tasks_;
  const std::vector<Event>& events_;
  const ClairvoyantOptions& options_;
  SimOptions sim_;
  uint64_t limit_ = 0, runs_ = 0, pruned_ = 0, nodes_ = 0;
  bool complete_ = true;
  Score best_score_;
  std::vector<uint32_t> best_choices_;
  std::map<uint32_t, double> least_;
};

std::string plural(uint64_t n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

}  // namespace

double preemptive_response_bound(std::vector<std::pair<double, double>> jobs) {
  std::sort(jobs.begin(), jobs.end());
  std::vector<std::pair<double, double>> open;  // (remaining, arrival)
  double now = 0, total = 0;
  std::size_t next = 0;
  while (next < jobs.size() || !open.empty()) {
    if (open.empty()) now = std::max(now, jobs[next].first);
    while (next < jobs.size() && jobs[next].first <= now + kEps) {
      open.push_back({std::max(0.0, jobs[next].second), jobs[next].first});
      ++next;
    }
    auto it = std::min_element(open.begin(), open.end());
    // Run the shortest until it is done or the next job arrives.
    double until = next < jobs.size() ? jobs[next].first : kInf;
    double run = std::min(it->first, until - now);
    now += run;
    it->first -= run;
    if (it->first <= kEps) {
      total += now - it->second;
      open.erase(it);
    }
  }
  return total;
}

double yardstick_ratio(double policy, double yardstick) {
  if (std::abs(yardstick) <= kEps) return std::abs(policy) <= kEps ? 1.0 : -1.0;
  return policy / yardstick;
}

std::vector<YardstickFigure> run_figures(const SimResult& run) {
  const ScheduleTotals& t = run.schedule.totals;
  std::vector<YardstickFigure> out{{"", 0, t.total_response}};
  for (const auto& c : t.categories) out.push_back({c.name, c.rank, c.total_response});
  return out;
}

SimResult replay_choices(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                         const std::vector<lang::TermId>& initial_world, const std::vector<lang::TermId>& initial_tasks,
                         const std::vector<Event>& events, const SimOptions& options, const std::vector<uint32_t>& choices) {
  SimOptions so = options;
  so.policy = Policy::PRIORITY;
  so.order = Order::TABLE;
  std::size_t k = 0;
  so.choose = [&](const Executive&, const std::vector<uint32_t>& candidates, double) {
    uint32_t pick = k < choices.size() ? choices[k] : candidates.front();
    ++k;
    return pick;
  };
  SimResult r = simulate(model, functions, table, initial_world, initial_tasks, events, so);
  r.label = "clairvoyant";
  return r;
}

Clairvoyant clairvoyant(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                        const std::vector<lang::TermId>& initial_world, const std::vector<lang::TermId>& initial_tasks,
                        const std::vector<Event>& events, const ClairvoyantOptions& options) {
  auto t0 = std::chrono::steady_clock::now();
  std::size_t requests = initial_tasks.size();
  for (const Event& e : events) requests += e.kind == EventKind::REQUEST ? 1 : 0;
  bool small = requests <= options.exact_max_requests;
  Search search(model, functions, table, initial_world, initial_tasks, events, options);
  search.set_limit(small ? options.max_runs : options.bound_runs);
  search.explore({});
  Clairvoyant out;
  out.runs = search.runs();
  out.pruned = search.pruned();
  out.nodes = search.nodes();
  out.choices = search.best_choices();
  out.run = replay_choices(model, functions, table, initial_world, initial_tasks, events, options.sim, out.choices);
  out.exact = search.complete();
  std::string tried = plural(out.runs, "schedule", "schedules") + " simulated, " + plural(out.pruned, "moment", "moments") + " cut by the bound";
  if (out.exact) {
    out.method = "exact: branch and bound over the choices of request, " + tried;
    out.figures = run_figures(out.run);
  } else {
    out.method = std::string("lower bound: ") +
                 (small ? (options.node_budget && search.nodes() >= options.node_budget
                               ? "the search stopped at its budget of " + std::to_string(options.node_budget) + " planner nodes"
                               : "the search stopped at " + plural(options.max_runs, "schedule", "schedules"))
                        : "more than " + std::to_string(options.exact_max_requests) + " requests") +
                 ", so the figures are the preemptive relaxation (shortest remaining robot time first), each request at the least "
                 "robot time it took in the " + tried + "; the schedule shown is the best of those";
    // The total, and each category on its own (other requests can only delay it).
    std::map<std::string, std::vector<std::pair<double, double>>> by_category;
    std::vector<std::pair<double, double>> all;
    for (const auto& [id, robot] : search.least_robot_time()) {
      const Request& q = out.run.requests.at(id);
      if (q.status != RequestStatus::DONE) continue;
      all.push_back({q.arrival, robot});
      by_category[q.category].push_back({q.arrival, robot});
    }
    std::vector<YardstickFigure> figs = run_figures(out.run);
    double sum = 0;
    for (std::size_t i = 1; i < figs.size(); ++i) {
      figs[i].response = preemptive_response_bound(by_category[figs[i].category]);
      sum += figs[i].response;
    }
    figs[0].response = std::max(sum, preemptive_response_bound(all));
    out.figures = std::move(figs);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace chop::exec
