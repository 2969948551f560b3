// What an executive knows of its requests: each request's state and times, the table
// that holds them (with the window of finished ones kept), the log's lines, and the
// schedule built from them. Shared by the one-robot executive (exec/executive.h) and the
// fleet (exec/fleet.h).
#pragma once

#include <climits>
#include <cstdint>
#include <deque>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "lang/model.h"
#include "priority/table.h"

namespace chop::exec {

// How an executive orders its requests (exec/executive.h says what each does).
enum class Policy : uint8_t { PRIORITY, ARRIVAL, JSHOP2 };
const char* policy_name(Policy p);  // "priority", "arrival", "jshop2"

enum class RequestStatus : uint8_t {
  WAITING,     // not started yet, or preempted and waiting to resume
  RUNNING,     // one of its actions has run and it is not finished
  DONE,
  IMPOSSIBLE,  // could not be planned when its turn came; see `reason`
  CANCELLED,   // cancelled by the caller before it finished
};
const char* status_name(RequestStatus s);  // "waiting", "running", "done", "impossible", "cancelled"

struct Request {
  uint32_t id = 0;             // position in arrival order
  lang::TermId task = 0;
  double arrival = 0.0;
  double deadline = -1.0;      // when it should be done by; -1: no deadline
  std::string category;        // empty when the table does not list the task
  int rank = 0;                // 0 when unlisted (ordered after every category)
  double table_time = 0.0;     // execution time from the table (0 when unlisted)
  RequestStatus status = RequestStatus::WAITING;
  double start = -1.0;         // its first action started (or it was found to need none)
  double finish = -1.0;        // done, or found impossible
  std::string reason;          // IMPOSSIBLE: why
  uint32_t actions = 0;        // actions executed for it
  uint32_t failures = 0;       // of them, failed
  uint32_t preemptions = 0;    // times an emergency took the robot from it
  bool preempts = false;       // of a preempting category
  std::vector<lang::TermId> work;  // remaining work as of the last plan (task terms)
  // With several robots (exec/fleet.h): the robots that ran its actions, in the order they
  // first did (indices into the roster), and the robot it is given to now (-1: none).
  std::vector<uint32_t> robots;
  int robot = -1;
  int pinned = -1;  // the only robot that may serve it (-1: any)
};

// The requests an executive holds, by id: every unfinished one, and the finished ones not
// yet retired (ExecutiveOptions::keep_finished). Ids are never reused; a retired id is one
// given out that is no longer held. Iterates in id (arrival) order.
class RequestTable {
  using Map = std::map<uint32_t, Request>;

public:
  class const_iterator {
  public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Request;
    using difference_type = std::ptrdiff_t;
    using pointer = const Request*;
    using reference = const Request&;
    explicit const_iterator(Map::const_iterator it) : it_(it) {}
    const Request& operator*() const { return it_->second; }
    const Request* operator->() const { return &it_->second; }
    const_iterator& operator++() {
      ++it_;
      return *this;
    }
    bool operator==(const const_iterator& o) const { return it_ == o.it_; }
    bool operator!=(const const_iterator& o) const { return it_ != o.it_; }

  private:
    Map::const_iterator it_;
  };

  uint32_t issued() const { return issued_; }          // ids 0 .. issued()-1 were given out
  std::size_t size() const { return by_id_.size(); }   // requests held
  const Request* find(uint32_t id) const;              // null when never issued or retired
  bool retired(uint32_t id) const { return id < issued_ && !find(id); }
  // The request with this id; throws std::out_of_range when it is not held.
  const Request& operator[](uint32_t id) const;
  Request& operator[](uint32_t id);
  Request& add(Request r);  // gives it the next id
  void retire(uint32_t id);
  const_iterator begin() const { return const_iterator(by_id_.begin()); }
  const_iterator end() const { return const_iterator(by_id_.end()); }

private:
  Map by_id_;
  uint32_t issued_ = 0;
};

enum class LogKind : uint8_t { ARRIVE, REPLAN, PREEMPT, START, FINISH, FAIL, CHANGE, DONE, IMPOSSIBLE, NOTE, CANCEL };
const char* log_kind_name(LogKind k);  // "arrive", "replan", ...

struct LogEntry {
  double time = 0.0;
  LogKind kind = LogKind::ARRIVE;
  int request = -1;  // the request concerned, or -1
  std::string text;
  int robot = -1;    // with several robots: the robot concerned (roster index), or -1
};

// The action a robot is to run now.
struct NextAction {
  lang::TermId action = 0;
  double cost = 0.0;
  uint32_t request = 0;
};

// One request as the schedule shows it. Unfinished requests have projected times.
struct ScheduleEntry {
  uint32_t request = 0;
  lang::TermId task = 0;
  std::string category;
  int rank = 0;
  RequestStatus status = RequestStatus::WAITING;
  double arrival = 0.0, start = -1.0, finish = -1.0;
  double response = -1.0;   // finish - arrival, for requests done
  double deadline = -1.0;   // -1: none
  double lateness = 0.0;    // with a deadline: finish - deadline (negative: done that much early)
  bool met = false, missed = false;  // with a deadline: done by it; done after it, or open past it (as the totals count)
  bool projected = false;   // start/finish are a forecast from the current plan
  std::string reason;
  uint32_t actions = 0, failures = 0, preemptions = 0;
  std::vector<uint32_t> robots;  // with several robots: those that worked on it (roster indices)
  int robot = -1;                // with several robots: the one it is given to now, if unfinished
};

struct ScheduleTotals {
  std::size_t requests = 0, done = 0, impossible = 0, cancelled = 0, unfinished = 0;
  double total_response = 0.0, mean_response = 0.0, max_response = 0.0;
  double makespan = 0.0;     // last finish
  std::size_t deadlines = 0, met = 0, missed = 0;  // requests with a deadline; done by it; not
  double total_lateness = 0.0;                     // over the missed ones (unfinished: to now)
  struct Category {
    std::string name;
    int rank = 0;
    std::size_t done = 0;
    double total_response = 0.0;
    std::size_t missed = 0;
    double lateness = 0.0;
  };
  std::vector<Category> categories;  // by rank
};

struct ExecSchedule {
  Policy policy = Policy::PRIORITY;
  std::vector<ScheduleEntry> entries;  // the requests held, in arrival order
  ScheduleTotals totals;               // over every request, retired ones included
  std::size_t retired = 0;             // finished requests no longer held (not in entries)
};

// The finished requests an executive still holds, oldest first, and the schedule's totals
// over those it has retired (ExecutiveOptions::keep_finished).
class FinishedWindow {
public:
  // The totals count per category of the table (may be null).
  void set_categories(const priority::PriorityTable* table);
  void add(uint32_t request) { held_.push_back(request); }  // it just finished
  bool over(std::size_t keep) const { return keep > 0 && held_.size() > keep; }
  // Retires the oldest finished requests beyond `keep`, except those `named` (the current
  // plan still refers to them: a cancelled one whose action is running, say).
  void retire(RequestTable& requests, std::size_t keep, std::vector<uint32_t> named, double now);
  const ScheduleTotals& retired_totals() const { return totals_; }
  std::size_t retired() const { return retired_; }

private:
  std::deque<uint32_t> held_;
  ScheduleTotals totals_;
  std::size_t retired_ = 0;
};

// Done, impossible or cancelled.
inline bool is_finished(RequestStatus s) { return s == RequestStatus::DONE || s == RequestStatus::IMPOSSIBLE || s == RequestStatus::CANCELLED; }

// A request as a row of the schedule, before any forecast.
ScheduleEntry entry_of(const Request& q);

// Counts one request into the totals; an open one's lateness runs to `now`.
void add_to_totals(ScheduleTotals& totals, const ScheduleEntry& entry, double now);

// Sets each entry's met/missed/lateness and sums the totals over `schedule.entries` on top of
// `retired` (the totals of the requests no longer held); `issued` is how many requests came.
void finish_schedule(ExecSchedule& schedule, const ScheduleTotals& retired, std::size_t issued, double now);

// Times in the log to the millisecond: a live robot's clock gives 19.559927806, which no
// one reading the log wants.
std::string fmt_time(double t);

// The rank a request is ordered by: its category's, or after every category when the
// table does not list it.
inline int rank_key(const Request& q) { return q.rank > 0 ? q.rank : INT_MAX; }

// Whether `t` is a ground task atom, (name args...), that a request can ask for.
bool is_task_term(const lang::TermStore& ts, lang::TermId t);

// Fills a new request's category, rank, table time and whether it preempts (its rank at or
// under `preempt_rank`) from `table`, and returns the arrival line's detail:
// " [daily, rank 3, time 10]" or " [not in the priority table]", then ", deadline T".
std::string classify_request(Request& r, const lang::Model& model, const priority::PriorityTable* table, int preempt_rank);

}  // namespace chop::exec
