#include "exec/simulation.h"

#include <algorithm>
#include <deque>

#include "lang/printer.h"

namespace chop::exec {

using lang::TermId;

namespace {

void collect_atoms(const lang::TaskTree& t, std::vector<TermId>& out) {
  if (t.is_atom) {
    out.push_back(t.task);
    return;
  }
  for (const auto& c : t.children) collect_atoms(c, out);
}

}  // namespace

std::vector<TermId> task_atoms(const lang::TaskTree& tasks) {
  std::vector<TermId> out;
  collect_atoms(tasks, out);
  return out;
}

double action_duration(const lang::TermStore& terms, const Durations* durations, TermId action, double cost) {
  if (durations && terms.kind(action) == lang::TermKind::CONS) {
    auto it = durations->by_operator.find(terms.symbols().name(terms.symbol_of(terms.head(action))));
    if (it != durations->by_operator.end()) return it->second;
  }
  return std::max(0.0, cost);
}

std::string run_label(Policy policy, Order order) {
  std::string s = policy_name(policy);
  if (policy == Policy::PRIORITY && order != Order::TABLE) s += std::string(" (") + order_name(order) + ")";
  return s;
}

SimResult simulate(const lang::Model& model, const logic::FunctionTable& functions, const priority::PriorityTable* table,
                   const std::vector<TermId>& initial_world, const std::vector<TermId>& initial_tasks,
                   const std::vector<Event>& events, const SimOptions& options) {
  const lang::TermStore& ts = *model.terms;
  ExecutiveOptions eo;
  eo.policy = options.policy;
  eo.order = options.order;
  eo.optimal_exact_max = options.optimal_exact_max;
  eo.optimal_node_limit = options.optimal_node_limit;
  eo.choose = options.choose;
  eo.preempt_rank = options.preempt_rank;
  eo.log = options.log;
  eo.limits = options.limits;
  const Durations* durations = options.durations;
  eo.duration = [&ts, durations](TermId a, double cost) { return action_duration(ts, durations, a, cost); };
  Executive ex(model, functions, table, initial_world, std::move(eo));
  SimResult out;
  out.policy = options.policy;
  out.label = run_label(options.policy, options.order);
  for (TermId t : initial_tasks) ex.submit(t, 0.0);

  struct Armed {
    lang::SymbolId op;
    const WorldChange* change;
  };
  std::deque<Armed> armed;        // failures waiting for an action of their operator
  std::size_t ei = 0;
  double t = 0.0;
  bool running = false;
  double finish_at = 0.0;
  const WorldChange* fail_with = nullptr;  // the running action will fail at its end
  auto op_of = [&](TermId action) { return ts.symbol_of(ts.head(action)); };
  auto end_running = [&](double when, const WorldChange* failure) {
    ExecutedAction& a = out.actions.back();
    a.finish = when;
    a.failed = failure != nullptr;
    if (failure) ex.action_failed(*failure, when);
    else ex.action_done(when);
    running = false;
    fail_with = nullptr;
  };
  auto apply_event = [&](const Event& e) {
    switch (e.kind) {
      case EventKind::REQUEST: ex.submit(e.task, e.time, e.deadline); break;
      case EventKind::CHANGE: ex.change_world(e.change, e.time); break;
      case EventKind::FAIL:
        if (running && op_of(ex.running_action()->action) == e.op) {
          end_running(e.time, &e.change);
        } else {
          armed.push_back({e.op, &e.change});
          ex.note(e.time, "the next " + model.name(e.op) + " will fail");
        }
        break;
    }
  };
  while (true) {
    if (!running) {
      while (ei < events.size() && events[ei].time <= t) apply_event(events[ei++]);
      if (out.actions.size() >= options.max_actions) {
        out.stopped = true;
        break;
      }
      std::optional<NextAction> a = ex.next_action(t);
      if (!a) {
        if (ei == events.size()) break;
        t = events[ei].time;
        continue;
      }
      ExecutedAction rec;
      rec.start = t;
      rec.action = a->action;
      rec.request = a->request;
      if (options.record_worlds) rec.world_before = ex.world();
      out.actions.push_back(std::move(rec));
      finish_at = t + action_duration(ts, durations, a->action, a->cost);
      running = true;
      auto it = std::find_if(armed.begin(), armed.end(), [&](const Armed& f) { return f.op == op_of(a->action); });
      if (it != armed.end()) {
        fail_with = it->change;
        armed.erase(it);
      }
    } else if (ei < events.size() && events[ei].time < finish_at) {
      t = events[ei].time;
      apply_event(events[ei++]);
    } else {
      t = finish_at;
      end_running(t, fail_with);
    }
  }
  out.log = ex.log();
  out.schedule = ex.schedule();
  out.requests.assign(ex.requests().begin(), ex.requests().end());
  out.final_world = ex.world();
  out.stats = ex.stats();
  return out;
}

}  // namespace chop::exec
