#include "exec/requests.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace chop::exec {

const char* policy_name(Policy p) {
  switch (p) {
    case Policy::PRIORITY: return "priority";
    case Policy::ARRIVAL: return "arrival";
    case Policy::JSHOP2: return "jshop2";
  }
  return "?";
}

const char* status_name(RequestStatus s) {
  switch (s) {
    case RequestStatus::WAITING: return "waiting";
    case RequestStatus::RUNNING: return "running";
    case RequestStatus::DONE: return "done";
    case RequestStatus::IMPOSSIBLE: return "impossible";
    case RequestStatus::CANCELLED: return "cancelled";
  }
  return "?";
}

const char* log_kind_name(LogKind k) {
  switch (k) {
    case LogKind::ARRIVE: return "arrive";
    case LogKind::REPLAN: return "replan";
    case LogKind::PREEMPT: return "preempt";
    case LogKind::START: return "start";
    case LogKind::FINISH: return "finish";
    case LogKind::FAIL: return "fail";
    case LogKind::CHANGE: return "change";
    case LogKind::DONE: return "done";
    case LogKind::IMPOSSIBLE: return "impossible";
    case LogKind::NOTE: return "note";
    case LogKind::CANCEL: return "cancel";
  }
  return "?";
}

std::string fmt_time(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

ScheduleEntry entry_of(const Request& q) {
  ScheduleEntry e;
  e.request = q.id;
  e.task = q.task;
  e.category = q.category;
  e.rank = q.rank;
  e.status = q.status;
  e.arrival = q.arrival;
  e.deadline = q.deadline;
  e.start = q.start;
  e.finish = q.finish;
  e.reason = q.reason;
  e.actions = q.actions;
  e.failures = q.failures;
  e.preemptions = q.preemptions;
  if (q.status == RequestStatus::DONE) e.response = q.finish - q.arrival;
  return e;
}

void add_to_totals(ScheduleTotals& tot, const ScheduleEntry& e, double now) {
  if (e.deadline >= 0 && e.status != RequestStatus::IMPOSSIBLE && e.status != RequestStatus::CANCELLED) {
    ++tot.deadlines;
    // Done late, or still open (its forecast finish, else now) past the deadline.
    double end = e.finish >= 0 ? e.finish : now;
    if (end > e.deadline + 1e-9) {
      ++tot.missed;
      tot.total_lateness += end - e.deadline;
      for (auto& c : tot.categories)
        if (c.name == e.category) {
          ++c.missed;
          c.lateness += end - e.deadline;
        }
    } else if (e.status == RequestStatus::DONE) {
      ++tot.met;
    }
  }
  if (e.status == RequestStatus::DONE) {
    ++tot.done;
    tot.total_response += e.response;
    tot.max_response = std::max(tot.max_response, e.response);
    tot.makespan = std::max(tot.makespan, e.finish);
    for (auto& c : tot.categories)
      if (c.name == e.category) {
        ++c.done;
        c.total_response += e.response;
      }
  } else if (e.status == RequestStatus::IMPOSSIBLE) {
    ++tot.impossible;
  } else if (e.status == RequestStatus::CANCELLED) {
    ++tot.cancelled;
  } else {
    ++tot.unfinished;
  }
}

const Request* RequestTable::find(uint32_t id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &it->second;
}

const Request& RequestTable::operator[](uint32_t id) const {
  const Request* q = find(id);
  if (!q) throw std::out_of_range(retired(id) ? "request " + std::to_string(id) + " was retired" : "no request " + std::to_string(id));
  return *q;
}

Request& RequestTable::operator[](uint32_t id) { return const_cast<Request&>(static_cast<const RequestTable&>(*this)[id]); }

Request& RequestTable::add(Request r) {
  r.id = issued_++;
  return by_id_.emplace_hint(by_id_.end(), r.id, std::move(r))->second;
}

void RequestTable::retire(uint32_t id) { by_id_.erase(id); }

void FinishedWindow::set_categories(const priority::PriorityTable* table) {
  totals_.categories.clear();
  if (table)
    for (const auto& c : table->categories()) totals_.categories.push_back({c.name, c.rank, 0, 0.0, 0, 0.0});
  std::sort(totals_.categories.begin(), totals_.categories.end(), [](const auto& a, const auto& b) { return a.rank < b.rank; });
}

void FinishedWindow::retire(RequestTable& requests, std::size_t keep, std::vector<uint32_t> named, double now) {
  if (!over(keep)) return;
  std::sort(named.begin(), named.end());
  std::size_t excess = held_.size() - keep;
  for (auto it = held_.begin(); it != held_.end() && excess > 0;) {
    if (!requests.find(*it)) {  // listed twice (found impossible after it had finished): gone already
      it = held_.erase(it);
      --excess;
      continue;
    }
    if (std::binary_search(named.begin(), named.end(), *it)) {
      ++it;
      continue;
    }
    add_to_totals(totals_, entry_of(requests[*it]), now);
    requests.retire(*it);
    ++retired_;
    it = held_.erase(it);
    --excess;
  }
}

void finish_schedule(ExecSchedule& schedule, const ScheduleTotals& retired, std::size_t issued, double now) {
  for (ScheduleEntry& e : schedule.entries)
    if (e.deadline >= 0 && e.finish >= 0) e.lateness = e.finish - e.deadline;
  ScheduleTotals& tot = schedule.totals;
  tot = retired;
  tot.requests = issued;
  for (ScheduleEntry& e : schedule.entries) {
    if (e.deadline >= 0 && e.status != RequestStatus::IMPOSSIBLE && e.status != RequestStatus::CANCELLED) {
      // Done late, or still open (its forecast finish, else now) past the deadline.
      const double end = e.finish >= 0 ? e.finish : now;
      e.missed = end > e.deadline + 1e-9;
      e.met = !e.missed && e.status == RequestStatus::DONE;
    }
    add_to_totals(tot, e, now);
  }
  if (tot.done) tot.mean_response = tot.total_response / static_cast<double>(tot.done);
}

bool is_task_term(const lang::TermStore& ts, lang::TermId t) {
  return ts.kind(t) == lang::TermKind::CONS && ts.kind(ts.head(t)) == lang::TermKind::SYMBOL && ts.ground(t);
}

std::string classify_request(Request& r, const lang::Model& model, const priority::PriorityTable* table, int preempt_rank) {
  const lang::TermStore& ts = *model.terms;
  std::string detail = " [not in the priority table]";
  if (table && is_task_term(ts, r.task)) {
    priority::TaskPriority p = table->find(model.name(ts.symbol_of(ts.head(r.task))));
    if (p.category) {
      r.category = p.category->name;
      r.rank = p.category->rank;
      r.table_time = p.entry->time;
      r.preempts = preempt_rank > 0 && r.rank <= preempt_rank;
      detail = " [" + r.category + ", rank " + std::to_string(r.rank) + ", time " + fmt_time(r.table_time) + "]";
    }
  }
  if (r.deadline >= 0) detail += ", deadline " + fmt_time(r.deadline);
  return detail;
}

}  // namespace chop::exec
