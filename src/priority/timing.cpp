#include "priority/timing.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace chop::priority {

namespace {

ScheduledTask base(const RequestedTask& t) {
  ScheduledTask s;
  s.request_index = t.request_index;
  s.task = t.task;
  s.label = t.label;
  s.category = t.category;
  s.rank = t.rank;
  s.duration = t.time;
  return s;
}

void set_steps(ScheduledTask& s, std::vector<uint32_t> steps) {
  s.steps = std::move(steps);
  s.step_count = static_cast<uint32_t>(s.steps.size());
  s.first_step = s.steps.empty() ? 0 : s.steps.front();
}

double cost_of(const search::Plan& plan, const std::vector<uint32_t>& steps) {
  double c = 0;
  for (uint32_t i : steps) c += plan.steps[i].cost;
  return c;
}

// Totals per category in rank order, the unlisted tasks last; waiting summed.
void finish(Schedule& s, const std::vector<RequestedTask>& tasks) {
  std::map<std::pair<int, std::string>, CategoryTotal> by;  // (rank or INT_MAX, name) -> total
  for (const auto& t : tasks) {
    std::pair<int, std::string> key{t.listed ? t.rank : INT32_MAX, t.listed ? t.category : std::string()};
    auto& c = by[key];
    c.category = t.listed ? t.category : "(unlisted)";
    c.rank = t.rank;
  }
  s.total_waiting = 0;
  s.makespan = 0;
  for (uint32_t i = 0; i < s.tasks.size(); ++i) {
    auto& st = s.tasks[i];
    st.position = i + 1;
    st.waiting = st.finish;
    s.total_waiting += st.waiting;
    s.makespan = std::max(s.makespan, st.finish);
    const auto& t = tasks[st.request_index];
    auto& c = by[{t.listed ? t.rank : INT32_MAX, t.listed ? t.category : std::string()}];
    c.tasks += 1;
    c.waiting += st.waiting;
  }
  s.totals.clear();
  for (auto& [k, c] : by) s.totals.push_back(c);
}

// Whole numbers without a fraction, others with two decimals; never exponents.
std::string num(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return fmt::format("{:.0f}", v);
  return fmt::format("{:.2f}", v);
}

}  // namespace

Schedule sequential_schedule(std::string name, const std::vector<RequestedTask>& tasks, const std::vector<uint32_t>& order,
                             const search::Plan* plan, DurationSource durations) {
  Schedule s;
  s.order = std::move(name);
  s.planned = plan != nullptr;
  std::vector<std::vector<uint32_t>> steps;
  if (plan) steps = task_steps(*plan, tasks, order);
  double clock = 0;
  for (uint32_t t : order) {
    ScheduledTask st = base(tasks[t]);
    if (plan) {
      set_steps(st, steps[t]);
      if (durations == DurationSource::COST) st.duration = cost_of(*plan, st.steps);
    }
    st.start = clock;
    st.finish = clock + st.duration;
    clock = st.finish;
    s.tasks.push_back(std::move(st));
  }
  finish(s, tasks);
  return s;
}

Schedule interleaved_schedule(std::string name, const std::vector<RequestedTask>& tasks, const search::Plan& plan, DurationSource durations) {
  Schedule s;
  s.order = std::move(name);
  auto steps = task_steps(plan, tasks, request_order(tasks));
  // When each action starts, running along the plan.
  std::vector<double> at(plan.steps.size() + 1, 0.0);
  for (std::size_t i = 0; i < plan.steps.size(); ++i) at[i + 1] = at[i] + plan.steps[i].cost;
  std::vector<uint32_t> order = request_order(tasks);
  auto last = [&](uint32_t t) { return steps[t].empty() ? -1 : static_cast<long>(steps[t].back()); };
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return last(a) < last(b); });
  double clock = 0;
  for (uint32_t t : order) {
    ScheduledTask st = base(tasks[t]);
    set_steps(st, steps[t]);
    if (durations == DurationSource::COST) {
      st.duration = cost_of(plan, st.steps);
      st.start = st.steps.empty() ? 0.0 : at[st.steps.front()];
      st.finish = st.steps.empty() ? 0.0 : at[st.steps.back() + 1];
    } else {
      st.start = clock;
      st.finish = clock + st.duration;
      clock = st.finish;
    }
    s.tasks.push_back(std::move(st));
  }
  finish(s, tasks);
  return s;
}

std::string schedule_table(const std::vector<RequestedTask>& tasks, const std::vector<Schedule>& schedules, DurationSource durations) {
  std::size_t label_w = 4, cat_w = 8;
  for (const auto& t : tasks) {
    label_w = std::max(label_w, t.label.size());
    cat_w = std::max(cat_w, t.listed ? t.category.size() : std::string("(unlisted)").size());
  }
  for (const auto& s : schedules)
    for (const auto& c : s.totals) label_w = std::max(label_w, c.category.size() + 9 + std::to_string(c.rank).size());
  label_w = std::max<std::size_t>(label_w, 13);
  const std::size_t block_w = 4 + 4 * 8;  // "   #" then time, start, finish, wait
  std::string out = fmt::format("Schedule (durations: {}; every request waits from time 0 until its task is done)\n\n",
                                durations == DurationSource::TABLE ? "the priority table's execution times" : "the costs of each task's actions");
  std::string head1 = fmt::format("{:<{}}  {:<{}}", "", label_w, "", cat_w);
  std::string head2 = fmt::format("{:<{}}  {:<{}}", "task", label_w, "category", cat_w);
  for (const auto& s : schedules) {
    std::string title = s.order + (s.planned ? "" : " (no plan)");
    head1 += fmt::format(" | {:<{}}", title, block_w);
    head2 += fmt::format(" | {:>4}{:>8}{:>8}{:>8}{:>8}", "#", "time", "start", "finish", "wait");
  }
  out += head1 + "\n" + head2 + "\n";
  for (const auto& t : tasks) {
    std::string row = fmt::format("{:<{}}  {:<{}}", t.label, label_w, t.listed ? t.category : "(unlisted)", cat_w);
    for (const auto& s : schedules) {
      auto it = std::find_if(s.tasks.begin(), s.tasks.end(), [&](const ScheduledTask& x) { return x.request_index == t.request_index; });
      if (it == s.tasks.end()) {
        row += fmt::format(" | {:<{}}", "", block_w);
        continue;
      }
      row += fmt::format(" | {:>4}{:>8}{:>8}{:>8}{:>8}", it->position, num(it->duration), num(it->start), num(it->finish), num(it->waiting));
    }
    out += row + "\n";
  }
  if (!schedules.empty()) {
    out += "\n";
    out += fmt::format("{:<{}}  {:<{}}", "waiting by category", label_w, "tasks", cat_w);
    for (std::size_t i = 0; i < schedules.size(); ++i) out += fmt::format(" | {:<{}}", "", block_w);
    out += "\n";
    for (std::size_t c = 0; c < schedules.front().totals.size(); ++c) {
      const auto& first = schedules.front().totals[c];
      std::string name = first.rank > 0 ? fmt::format("{} (rank {})", first.category, first.rank) : first.category;
      std::string row = fmt::format("{:<{}}  {:<{}}", name, label_w, first.tasks, cat_w);
      for (const auto& s : schedules) row += fmt::format(" | {:>{}}", num(s.totals[c].waiting), block_w);
      out += row + "\n";
    }
    std::string total = fmt::format("{:<{}}  {:<{}}", "total waiting", label_w, tasks.size(), cat_w);
    std::string span = fmt::format("{:<{}}  {:<{}}", "makespan", label_w, "", cat_w);
    for (const auto& s : schedules) {
      total += fmt::format(" | {:>{}}", num(s.total_waiting), block_w);
      span += fmt::format(" | {:>{}}", num(s.makespan), block_w);
    }
    out += total + "\n" + span + "\n";
  }
  // No trailing blanks.
  std::string trimmed;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i] != '\n') continue;
    std::size_t end = i;
    while (end > line_start && out[end - 1] == ' ') --end;
    trimmed.append(out, line_start, end - line_start).push_back('\n');
    line_start = i + 1;
  }
  return trimmed;
}

}  // namespace chop::priority
