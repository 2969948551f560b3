#include "io/run_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "lang/printer.h"

namespace chop::io {

namespace {

std::string num(double v) {
  if (v < 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string pad(std::string s, std::size_t w) {
  if (s.size() < w) s.append(w - s.size(), ' ');
  return s;
}

std::string lpad(std::string s, std::size_t w) {
  if (s.size() < w) s.insert(0, w - s.size(), ' ');
  return s;
}

std::string ratio_text(double r) { return r < 0 ? "inf" : fmt::format("{:.2f}", r); }

std::string label_of(const exec::SimResult& r) { return r.label.empty() ? exec::policy_name(r.policy) : r.label; }

std::string row(const std::string& name, const std::vector<std::string>& cells, std::size_t first, std::size_t width) {
  std::string out = "  " + fmt::format("{:<{}}", name, first);
  for (const auto& c : cells) out += fmt::format("{:>{}}", c, width);
  return out + "\n";
}

void print_schedule(std::string& out, const lang::TermStore& ts, const exec::SimResult& r) {
  const auto& sch = r.schedule;
  const bool fleet = !r.robots.empty();
  out += "schedule (" + label_of(r) + "):\n";
  std::size_t w = 8, rw = 6;
  for (const auto& e : sch.entries) w = std::max(w, lang::term_text(ts, e.task).size());
  for (const auto& e : sch.entries) rw = std::max(rw, robots_text(e.robots, r.robots).size());
  out += "  " + pad("request", w) + "  " + pad("category", 10) + lpad("arrival", 8) + lpad("start", 8) + lpad("finish", 8) + lpad("response", 10) +
         (fleet ? "  " + pad("robots", rw) : "") + "  status\n";
  for (const auto& e : sch.entries) {
    out += "  " + pad(lang::term_text(ts, e.task), w) + "  " + pad(e.category.empty() ? "-" : e.category, 10) + lpad(num(e.arrival), 8) +
           lpad(num(e.start), 8) + lpad(num(e.finish), 8) + lpad(num(e.response), 10) + (fleet ? "  " + pad(robots_text(e.robots, r.robots), rw) : "") +
           "  " + exec::status_name(e.status);
    if (e.preemptions) out += ", preempted " + std::to_string(e.preemptions) + "x";
    if (e.failures) out += ", " + std::to_string(e.failures) + " failed action" + (e.failures == 1 ? "" : "s");
    if (!e.reason.empty()) out += ": " + e.reason;
    if (e.deadline >= 0) out += "; deadline " + deadline_note(e);
    out += "\n";
  }
  const auto& t = sch.totals;
  out += "  total: " + std::to_string(t.done) + " done, " + std::to_string(t.impossible) + " impossible";
  if (t.cancelled) out += ", " + std::to_string(t.cancelled) + " cancelled";
  if (t.unfinished) out += ", " + std::to_string(t.unfinished) + " unfinished";
  out += "; response total " + num(t.total_response) + ", mean " + num(t.mean_response) + ", max " + num(t.max_response) + "; makespan " + num(t.makespan) + "\n";
  if (t.deadlines) out += "  deadlines: " + std::to_string(t.met) + " met, " + std::to_string(t.missed) + " missed, lateness total " + num(t.total_lateness) + "\n";
  for (const auto& c : t.categories)
    if (c.done) out += "  " + c.name + ": " + std::to_string(c.done) + " done, response total " + num(c.total_response) + "\n";
}

}  // namespace

std::string robots_text(const std::vector<uint32_t>& robots, const std::vector<std::string>& names) {
  std::string out;
  for (uint32_t r : robots) out += (out.empty() ? "" : ", ") + names[r];
  return out.empty() ? "-" : out;
}

nlohmann::json schedule_json(const lang::TermStore& ts, const exec::ExecSchedule& schedule, uint64_t replans, const std::vector<std::string>& robots) {
  nlohmann::json j;
  j["policy"] = exec::policy_name(schedule.policy);
  j["requests"] = nlohmann::json::array();
  auto opt = [](double v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  for (const auto& e : schedule.entries) {
    j["requests"].push_back({{"request", e.request},
                             {"task", lang::term_text(ts, e.task)},
                             {"category", e.category},
                             {"rank", e.rank},
                             {"status", exec::status_name(e.status)},
                             {"arrival", e.arrival},
                             {"start", opt(e.start)},
                             {"finish", opt(e.finish)},
                             {"response", opt(e.response)},
                             {"deadline", opt(e.deadline)},
                             {"lateness", e.deadline < 0 || e.finish < 0 ? nlohmann::json(nullptr) : nlohmann::json(e.lateness)},
                             {"projected", e.projected},
                             {"reason", e.reason},
                             {"actions", e.actions},
                             {"failures", e.failures},
                             {"preemptions", e.preemptions}});
    if (!robots.empty()) {
      nlohmann::json names = nlohmann::json::array();
      for (uint32_t r : e.robots) names.push_back(robots[r]);
      j["requests"].back()["robots"] = names;
    }
  }
  const auto& t = schedule.totals;
  nlohmann::json cats = nlohmann::json::array();
  for (const auto& c : t.categories) cats.push_back({{"category", c.name}, {"rank", c.rank}, {"done", c.done}, {"total_response", c.total_response}});
  j["totals"] = {{"requests", t.requests}, {"done", t.done}, {"impossible", t.impossible}, {"cancelled", t.cancelled},
                 {"unfinished", t.unfinished}, {"total_response", t.total_response}, {"mean_response", t.mean_response},
                 {"max_response", t.max_response}, {"makespan", t.makespan}, {"deadlines", t.deadlines}, {"met", t.met},
                 {"missed", t.missed}, {"total_lateness", t.total_lateness}, {"categories", cats}};
  j["replans"] = replans;
  return j;
}

std::string run_json_text(const lang::TermStore& ts, const std::string& events_name, const std::vector<exec::SimResult>& runs,
                          const exec::Clairvoyant* yardstick, const exec::FleetBound* bound) {
  nlohmann::json j;
  j["events"] = events_name;
  const std::vector<std::string> no_robots;
  const std::vector<std::string>& robots = runs.empty() ? no_robots : runs[0].robots;
  if (!robots.empty()) j["robots"] = robots;
  j["log"] = nlohmann::json::array();
  j["actions"] = nlohmann::json::array();
  auto robot_json = [&](int r) { return r >= 0 ? nlohmann::json(robots[static_cast<std::size_t>(r)]) : nlohmann::json(nullptr); };
  if (!runs.empty()) {
    for (const auto& e : runs[0].log) {
      j["log"].push_back({{"time", e.time}, {"event", exec::log_kind_name(e.kind)}, {"request", e.request}, {"text", e.text}});
      if (!robots.empty()) j["log"].back()["robot"] = robot_json(e.robot);
    }
    for (const auto& x : runs[0].actions) {
      j["actions"].push_back({{"start", x.start}, {"finish", x.finish}, {"action", lang::term_text(ts, x.action)}, {"request", x.request}, {"failed", x.failed}});
      if (!robots.empty()) j["actions"].back()["robot"] = robot_json(x.robot);
    }
  }
  j["schedules"] = nlohmann::json::array();
  for (const auto& r : runs) {
    j["schedules"].push_back(schedule_json(ts, r.schedule, r.stats.replans, r.robots));
    j["schedules"].back()["label"] = label_of(r);
  }
  if (bound) j["bound"] = bound_json(runs, *bound);
  if (yardstick) {
    j["clairvoyant"] = yardstick_json(runs, *yardstick);
    j["clairvoyant"]["schedule"] = schedule_json(ts, yardstick->run.schedule, yardstick->run.stats.replans);
  }
  return j.dump(2) + "\n";
}

std::string run_text(const lang::TermStore& ts, const std::string& events_name, const std::vector<exec::SimResult>& runs,
                     const exec::Clairvoyant* yardstick, const exec::FleetBound* bound) {
  if (runs.empty()) return "";
  const std::vector<std::string>& robots = runs[0].robots;
  std::string out = "event log (" + label_of(runs[0]) + " policy, events '" + events_name + "'";
  if (!robots.empty()) {
    std::vector<uint32_t> all(robots.size());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    out += ", robots " + robots_text(all, robots);
  }
  out += "):\n";
  std::size_t rw = 5;
  for (const auto& name : robots) rw = std::max(rw, name.size());
  for (const auto& e : runs[0].log) {
    out += lpad(num(e.time), 6) + "  " + pad(exec::log_kind_name(e.kind), 10) + "  ";
    if (!robots.empty()) out += pad(e.robot >= 0 ? robots[static_cast<std::size_t>(e.robot)] : "", rw) + "  ";
    out += e.text + "\n";
  }
  out += "\n";
  for (const auto& r : runs) {
    print_schedule(out, ts, r);
    out += "\n";
  }
  std::size_t lw = 10;
  for (const auto& r : runs) lw = std::max(lw, label_of(r).size() + 2);
  out += "compared (same events):\n  " + pad("policy", lw) + lpad("done", 6) + lpad("impossible", 12) + lpad("response", 10) + lpad("mean", 8) +
         lpad("max", 8) + lpad("makespan", 10) + lpad("replans", 9) + "\n";
  for (const auto& r : runs) {
    const auto& t = r.schedule.totals;
    out += "  " + pad(label_of(r), lw) + lpad(std::to_string(t.done), 6) + lpad(std::to_string(t.impossible), 12) +
           lpad(num(t.total_response), 10) + lpad(num(t.mean_response), 8) + lpad(num(t.max_response), 8) + lpad(num(t.makespan), 10) +
           lpad(std::to_string(r.stats.replans), 9) + "\n";
  }
  if (yardstick) out += "\n" + yardstick_text(runs, *yardstick);
  if (bound) out += "\n" + bound_text(runs, *bound);
  return out;
}

std::string deadline_note(const exec::ScheduleEntry& e) {
  if (e.deadline < 0) return "-";
  std::string d = "by " + num(e.deadline) + ": ";
  if (e.status == exec::RequestStatus::IMPOSSIBLE) return d + "not done";
  if (e.finish < 0) return d + "open";
  bool done = e.status == exec::RequestStatus::DONE;
  if (e.lateness > 1e-9) return d + (done ? "missed by " : "forecast late by ") + num(e.lateness);
  std::string early = e.lateness < -1e-9 ? ", " + num(-e.lateness) + " early" : "";
  return d + (done ? "met" : "forecast met") + early;
}

namespace {

// Each run's response per category and in total, a yardstick's row under them, then each
// run's ratio to the yardstick.
std::string against(const std::vector<exec::SimResult>& runs, const std::vector<exec::YardstickFigure>& figures, const std::string& heading,
                    const std::string& yardstick_row, const std::string& method, const std::string& ratio_heading) {
  std::vector<std::string> heads{"total"};
  for (std::size_t i = 1; i < figures.size(); ++i) heads.push_back(figures[i].category);
  std::size_t first = 22, width = 11;
  for (const auto& r : runs) first = std::max(first, label_of(r).size() + 2);
  for (const auto& h : heads) width = std::max(width, h.size() + 2);
  std::string out = heading + "\n";
  out += row("policy", heads, first, width);
  for (const auto& r : runs) {
    std::vector<std::string> cells;
    for (const auto& f : exec::run_figures(r)) cells.push_back(num(f.response));
    out += row(label_of(r), cells, first, width);
  }
  std::vector<std::string> cells;
  for (const auto& f : figures) cells.push_back(num(f.response));
  out += row(yardstick_row, cells, first, width);
  out += "  (" + method + ")\n";
  out += ratio_heading + "\n";
  for (const auto& r : runs) {
    std::vector<std::string> ratios;
    auto figs = exec::run_figures(r);
    for (std::size_t i = 0; i < figs.size() && i < figures.size(); ++i) ratios.push_back(ratio_text(exec::yardstick_ratio(figs[i].response, figures[i].response)));
    out += row(label_of(r), ratios, first, width);
  }
  return out;
}

}  // namespace

std::string yardstick_text(const std::vector<exec::SimResult>& runs, const exec::Clairvoyant& y) {
  return against(runs, y.figures, "response per category, against the clairvoyant schedule (every event known in advance, same rules):",
                 y.exact ? "clairvoyant" : "clairvoyant >=", y.method,
                 "price of not knowing the future (policy / clairvoyant" + std::string(y.exact ? "" : " lower bound") + "):");
}

std::string bound_text(const std::vector<exec::SimResult>& runs, const exec::FleetBound& b) {
  return against(runs, b.figures, "response per category, against a lower bound on any schedule of these robots:", "lower bound", b.method,
                 "ratio to the lower bound (policy / bound):");
}

nlohmann::json bound_json(const std::vector<exec::SimResult>& runs, const exec::FleetBound& b) {
  nlohmann::json j;
  j["method"] = b.method;
  j["sum_shortest"] = b.sum_shortest;
  j["srpt"] = b.srpt;
  j["figures"] = nlohmann::json::array();
  for (const auto& f : b.figures)
    j["figures"].push_back({{"category", f.category.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.category)}, {"response", f.response}});
  j["ratios"] = nlohmann::json::array();
  for (const auto& r : runs) {
    auto figs = exec::run_figures(r);
    double total = exec::yardstick_ratio(figs[0].response, b.figures[0].response);
    j["ratios"].push_back({{"policy", label_of(r)}, {"total", total < 0 ? nlohmann::json(nullptr) : nlohmann::json(total)}});
  }
  return j;
}

nlohmann::json yardstick_json(const std::vector<exec::SimResult>& runs, const exec::Clairvoyant& y) {
  nlohmann::json j;
  j["method"] = y.method;
  j["exact"] = y.exact;
  j["schedules_simulated"] = y.runs;
  j["seconds"] = y.seconds;
  j["figures"] = nlohmann::json::array();
  for (const auto& f : y.figures)
    j["figures"].push_back({{"category", f.category.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.category)}, {"response", f.response}});
  j["choices"] = y.choices;
  j["ratios"] = nlohmann::json::array();
  for (const auto& r : runs) {
    auto figs = exec::run_figures(r);
    nlohmann::json cats = nlohmann::json::object();
    for (std::size_t i = 1; i < figs.size() && i < y.figures.size(); ++i) {
      double q = exec::yardstick_ratio(figs[i].response, y.figures[i].response);
      cats[figs[i].category] = q < 0 ? nlohmann::json(nullptr) : nlohmann::json(q);
    }
    double total = exec::yardstick_ratio(figs[0].response, y.figures[0].response);
    j["ratios"].push_back({{"policy", label_of(r)}, {"total", total < 0 ? nlohmann::json(nullptr) : nlohmann::json(total)}, {"categories", cats}});
  }
  return j;
}

}  // namespace chop::io
