// chop::Executive and chop::Simulation: the public executive over exec::Executive.
#include "chop/executive.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cctype>
#include <map>

#include "api/session_impl.h"
#include "exec/events.h"
#include "exec/executive.h"
#include "exec/fleet.h"
#include "exec/fleet_bound.h"
#include "exec/fleet_simulation.h"
#include "exec/robots.h"
#include "exec/simulation.h"
#include "io/json_writer.h"
#include "io/run_html.h"
#include "io/run_report.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "priority/table.h"

namespace chop {

const char* to_string(ExecPolicy p) {
  switch (p) {
    case ExecPolicy::QUICKEST_FINISH: return "quickest-finish";
    case ExecPolicy::ONE_ROBOT: return "one-robot";
    default: return exec::policy_name(static_cast<exec::Policy>(p));
  }
}
const char* to_string(RequestOrder o) { return o == RequestOrder::TABLE ? "table" : "optimal"; }
const char* to_string(RequestState s) { return exec::status_name(static_cast<exec::RequestStatus>(s)); }

static_assert(static_cast<int>(ExecPolicy::JSHOP2) == static_cast<int>(exec::Policy::JSHOP2));
static_assert(static_cast<int>(RequestState::CANCELLED) == static_cast<int>(exec::RequestStatus::CANCELLED));

namespace {

// What both the live executive and the simulation load before they start.
struct Inputs {
  lang::Model model;
  diag::DiagnosticSink sink;
  logic::FunctionTable functions;
  logic::TableRegistry registry{functions};
  std::optional<priority::PriorityTable> table;
  std::optional<exec::Durations> durations;
  bool has_domain = false;

  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const diag::InputError& e) {
      api::rethrow_input(e);
    }
  }

  void need_domain(const char* what) const {
    if (!has_domain) api::throw_plain(std::string("load the domain before the ") + what);
  }

  const lang::ProblemPart& world_part() const {
    if (!has_domain) api::throw_plain("no domain loaded");
    if (model.problems.empty()) api::throw_plain("no problem loaded: the problem gives the initial world");
    const lang::Problem& p = model.problems.front();
    if (p.parts.empty()) api::throw_plain("problem '" + p.name + "' has no initial state");
    return p.parts.front();
  }

  // Cross-checks once everything is loaded; warnings go to the sink.
  void check() {
    guarded([&] {
      if (table) priority::check_priorities(*table, model, sink);
      if (durations) exec::check_durations(*durations, model, sink);
    });
  }

  double duration(lang::TermId action, double cost) const {
    return exec::action_duration(*model.terms, durations ? &*durations : nullptr, action, cost);
  }

  std::vector<Diagnostic> warnings() const {
    std::vector<Diagnostic> out;
    for (const auto& d : sink.items()) out.push_back(api::to_public(d));
    return out;
  }
};

ScheduleRow to_public(const lang::TermStore& ts, const exec::ScheduleEntry& e) {
  ScheduleRow r;
  r.request = e.request;
  r.task = lang::term_text(ts, e.task);
  r.category = e.category;
  r.rank = e.rank;
  r.state = static_cast<RequestState>(e.status);
  r.arrival = e.arrival;
  r.start = e.start;
  r.finish = e.finish;
  r.response = e.response;
  r.projected = e.projected;
  r.deadline = e.deadline;
  r.met = e.met;
  r.missed = e.missed;
  r.lateness = e.lateness;
  r.reason = e.reason;
  r.actions = e.actions;
  r.failures = e.failures;
  r.preemptions = e.preemptions;
  return r;
}

Schedule to_public(const lang::TermStore& ts, const exec::ExecSchedule& s) {
  Schedule out;
  out.policy = static_cast<ExecPolicy>(s.policy);
  for (const auto& e : s.entries) out.rows.push_back(to_public(ts, e));
  const auto& t = s.totals;
  out.requests = t.requests;
  out.done = t.done;
  out.impossible = t.impossible;
  out.cancelled = t.cancelled;
  out.unfinished = t.unfinished;
  out.total_response = t.total_response;
  out.mean_response = t.mean_response;
  out.max_response = t.max_response;
  out.makespan = t.makespan;
  out.deadlines = t.deadlines;
  out.met = t.met;
  out.missed = t.missed;
  out.total_lateness = t.total_lateness;
  for (const auto& c : t.categories) out.categories.push_back({c.name, c.rank, c.done, c.total_response, c.missed, c.lateness});
  out.retired = s.retired;
  return out;
}

std::string fold(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ARRIVAL and JSHOP2 are one robot's baselines; QUICKEST_FINISH and ONE_ROBOT need robots.
void check_policy_fits(ExecPolicy p, const exec::Roster& roster) {
  bool fleet_only = p == ExecPolicy::QUICKEST_FINISH || p == ExecPolicy::ONE_ROBOT;
  bool single_only = p == ExecPolicy::ARRIVAL || p == ExecPolicy::JSHOP2;
  if (fleet_only && roster.implicit())
    api::throw_plain(std::string("the policy '") + to_string(p) + "' shares requests among robots, and the problem names none (no robot atoms)");
  if (single_only && !roster.implicit())
    api::throw_plain(std::string("the policy '") + to_string(p) + "' is for one robot, and the problem names " + std::to_string(roster.robots.size()) +
                     " robots (use priority, one-robot or quickest-finish)");
}

exec::ExecutiveOptions internal_options(const ExecutiveOptions& o) {
  exec::ExecutiveOptions eo;
  eo.policy = static_cast<exec::Policy>(o.policy);
  eo.order = o.order == RequestOrder::OPTIMAL ? exec::Order::OPTIMAL : exec::Order::TABLE;
  eo.preempt_rank = o.preempt_rank;
  eo.replan_every_action = o.replan_every_action;
  eo.keep_finished = o.keep_finished;
  eo.limits = search::SearchLimits{1, o.time_limit_seconds, o.node_limit, o.max_depth};
  return eo;
}

}  // namespace

// ---------------------------------------------------------------------------------
// Executive

struct Executive::Impl {
  Inputs in;
  ExecutiveOptions options;
  exec::Roster roster;                   // empty: one implicit robot
  std::unique_ptr<exec::Executive> ex;   // one implicit robot
  std::unique_ptr<exec::Fleet> fleet;    // several robots
  std::chrono::steady_clock::time_point started_at;
  std::vector<std::optional<Action>> running;  // per robot (one slot for the implicit robot)
  std::vector<lang::TermId> running_term;
  uint64_t actions_given = 0;  // ids 1..actions_given have been given out
  uint64_t events_made = 0;
  std::vector<Event> log;
  std::vector<exec::LogEntry> internal_log;    // with keep_log, for report()
  std::vector<exec::ExecutedAction> executed;  // with keep_log, for report()
  std::map<uint64_t, EventHandler> handlers;
  uint64_t subscriptions_made = 0;

  void need_loading() const {
    if (started()) throw StateError(StateError::Kind::NOT_STARTED, "the executive has started: load everything before start()");
  }
  bool started() const { return ex || fleet; }
  void need_started() const {
    if (!started()) throw StateError(StateError::Kind::NOT_STARTED, "the executive has not started: call start() first");
  }
  const exec::RequestTable& table() const {
    need_started();
    return ex ? ex->requests() : fleet->requests();
  }

  double clock() const { return started() ? std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at).count() : 0.0; }
  double at(std::optional<double> t) const { return t ? *t : clock(); }
  std::string text(lang::TermId t) const { return lang::term_text(*in.model.terms, t); }
  std::string robot_name(int robot) const { return robot >= 0 && !roster.implicit() ? roster.robots[static_cast<std::size_t>(robot)].text : ""; }
  std::vector<std::string> robot_names(const std::vector<uint32_t>& robots) const {
    std::vector<std::string> out;
    for (uint32_t r : robots) out.push_back(robot_name(static_cast<int>(r)));
    return out;
  }

  // The slot of the robot a call names: an empty name is the only robot there is.
  std::size_t slot(const std::string& robot, const char* call) const {
    if (roster.implicit()) {
      if (robot.empty()) return 0;
      throw StateError(StateError::Kind::UNKNOWN_ROBOT, std::string(call) + ": the problem names no robots, so there is no robot '" + robot + "'");
    }
    if (robot.empty()) {
      if (roster.robots.size() == 1) return 0;
      throw StateError(StateError::Kind::ROBOT_NEEDED, std::string(call) + ": the problem has " + std::to_string(roster.robots.size()) +
                                                           " robots (" + robot_list() + "): say which");
    }
    int i = roster.find(robot);
    if (i < 0) throw StateError(StateError::Kind::UNKNOWN_ROBOT, std::string(call) + ": no robot is called '" + robot + "' (the robots: " + robot_list() + ")");
    return static_cast<std::size_t>(i);
  }
  std::string robot_list() const {
    std::string out;
    for (const auto& r : roster.robots) out += (out.empty() ? "" : ", ") + r.text;
    return out;
  }

  void emit(const exec::LogEntry& e) {
    Event ev{++events_made, e.time, exec::log_kind_name(e.kind), e.request, e.text, robot_name(e.robot)};
    if (options.keep_log) {
      log.push_back(ev);
      internal_log.push_back(e);
    }
    // A handler may unsubscribe itself (or others) while it runs: walk a copy of the keys.
    std::vector<uint64_t> keys;
    for (const auto& [k, h] : handlers) keys.push_back(k);
    for (uint64_t k : keys)
      if (auto it = handlers.find(k); it != handlers.end()) it->second(ev);
  }

  exec::WorldChange read_change(const WorldChange& c, const std::string& source) {
    exec::WorldChange out;
    lang::TermStore& ts = *in.model.terms;
    in.guarded([&] {
      for (std::size_t i = 0; i < c.add.size(); ++i) out.add.push_back(exec::read_atom_text(ts, source + ".add[" + std::to_string(i) + "]", c.add[i]));
      for (std::size_t i = 0; i < c.del.size(); ++i) out.del.push_back(exec::read_atom_text(ts, source + ".delete[" + std::to_string(i) + "]", c.del[i]));
    });
    return out;
  }

  // The slot running `action`; throws when no robot runs it.
  std::size_t running_slot(uint64_t action, const char* call) const {
    if (action == 0 || action > actions_given)
      throw StateError(StateError::Kind::UNKNOWN_ACTION, std::string(call) + ": no action has id " + std::to_string(action));
    for (std::size_t i = 0; i < running.size(); ++i)
      if (running[i] && running[i]->id == action) return i;
    throw StateError(StateError::Kind::NOT_RUNNING, std::string(call) + ": action " + std::to_string(action) + " is not running (it was already reported)");
  }

  RequestInfo info(const exec::Request& q) const {
    RequestInfo r;
    r.id = q.id;
    r.task = text(q.task);
    r.category = q.category;
    r.rank = q.rank;
    r.table_time = q.table_time;
    r.state = static_cast<RequestState>(q.status);
    r.arrival = q.arrival;
    r.deadline = q.deadline;
    r.start = q.start;
    r.finish = q.finish;
    r.reason = q.reason;
    r.actions = q.actions;
    r.failures = q.failures;
    r.preemptions = q.preemptions;
    r.robot = exec::is_finished(q.status) ? "" : robot_name(q.robot);
    r.robots = robot_names(q.robots);
    r.pinned = robot_name(q.pinned);
    return r;
  }

  Schedule schedule() const {
    const lang::TermStore& ts = *in.model.terms;
    exec::ExecSchedule s = ex ? ex->schedule() : fleet->schedule();
    Schedule out = to_public(ts, s);
    for (std::size_t i = 0; i < s.entries.size(); ++i) {
      out.rows[i].robots = robot_names(s.entries[i].robots);
      out.rows[i].robot = robot_name(s.entries[i].robot);
    }
    return out;
  }
};

Executive::Executive() : impl_(std::make_unique<Impl>()) {}
Executive::~Executive() = default;

void Executive::load_domain_file(const std::string& path) {
  impl_->need_loading();
  impl_->in.guarded([&] { lang::load_domain_file(impl_->in.model, path, impl_->in.sink); });
  impl_->in.has_domain = true;
}
void Executive::load_domain_text(const std::string& name, const std::string& text) {
  impl_->need_loading();
  impl_->in.guarded([&] { lang::load_domain_text(impl_->in.model, name, text, impl_->in.sink); });
  impl_->in.has_domain = true;
}
void Executive::load_problem_file(const std::string& path) {
  impl_->need_loading();
  impl_->in.need_domain("problem");
  impl_->in.guarded([&] { lang::load_problem_file(impl_->in.model, path, impl_->in.sink); });
}
void Executive::load_problem_text(const std::string& name, const std::string& text) {
  impl_->need_loading();
  impl_->in.need_domain("problem");
  impl_->in.guarded([&] { lang::load_problem_text(impl_->in.model, name, text, impl_->in.sink); });
}
void Executive::load_priorities_file(const std::string& path) {
  impl_->need_loading();
  impl_->in.guarded([&] { impl_->in.table = priority::read_priorities_file(path); });
}
void Executive::load_priorities_text(const std::string& name, const std::string& text) {
  impl_->need_loading();
  impl_->in.guarded([&] { impl_->in.table = priority::read_priorities_text(name, text); });
}
void Executive::load_durations_file(const std::string& path) {
  impl_->need_loading();
  impl_->in.guarded([&] { impl_->in.durations = exec::read_durations_file(path); });
}
void Executive::load_durations_text(const std::string& name, const std::string& text) {
  impl_->need_loading();
  impl_->in.guarded([&] { impl_->in.durations = exec::read_durations_text(name, text); });
}
FunctionRegistry& Executive::functions() { return impl_->in.registry; }

void Executive::start(const ExecutiveOptions& options) {
  Impl& m = *impl_;
  m.need_loading();
  const lang::ProblemPart& part = m.in.world_part();
  exec::ExecutiveOptions eo = internal_options(options);
  m.in.guarded([&] { m.roster = exec::read_roster(*m.in.model.terms, m.in.model.problems.front(), part, fold(options.robot_predicate)); });
  check_policy_fits(options.policy, m.roster);
  m.in.check();
  m.options = options;
  eo.log = false;  // the public log is kept here, as Events
  eo.duration = [&in = m.in](lang::TermId a, double cost) { return in.duration(a, cost); };
  eo.on_log = [&m](const exec::LogEntry& e) { m.emit(e); };
  const priority::PriorityTable* table = m.in.table ? &*m.in.table : nullptr;
  if (m.roster.implicit()) {
    m.ex = std::make_unique<exec::Executive>(m.in.model, m.in.functions, table, part.atoms, std::move(eo));
  } else {
    if (options.policy == ExecPolicy::ONE_ROBOT) m.roster.robots.resize(1);
    exec::FleetOptions fo;
    fo.base = std::move(eo);
    fo.policy = options.policy == ExecPolicy::QUICKEST_FINISH ? exec::FleetPolicy::QUICKEST_FINISH : exec::FleetPolicy::PRIORITY;
    m.fleet = std::make_unique<exec::Fleet>(m.in.model, m.in.functions, table, m.roster, part.atoms, std::move(fo));
  }
  m.running.assign(m.roster.size(), std::nullopt);
  m.running_term.assign(m.roster.size(), 0);
  m.started_at = std::chrono::steady_clock::now();
  if (options.submit_problem_tasks)
    for (lang::TermId t : exec::task_atoms(part.tasks)) m.ex ? m.ex->submit(t, 0.0) : m.fleet->submit(t, 0.0);
}

bool Executive::started() const { return impl_->started(); }
const ExecutiveOptions& Executive::options() const { return impl_->options; }
std::vector<Diagnostic> Executive::warnings() const { return impl_->in.warnings(); }

uint32_t Executive::submit(const std::string& task, std::optional<double> time, const std::string& source, std::optional<double> deadline,
                           const std::string& robot) {
  Impl& m = *impl_;
  m.need_started();
  int pinned = robot.empty() ? -1 : static_cast<int>(m.slot(robot, "submit"));
  lang::TermId t = 0;
  m.in.guarded([&] { t = exec::read_task_text(m.in.model, *m.in.model.terms, source, task); });
  if (deadline && !(*deadline >= 0 && std::isfinite(*deadline))) {
    Diagnostic d;
    d.severity = "error";
    d.file = source;
    char found[32];
    std::snprintf(found, sizeof found, "%g", *deadline);
    d.message = std::string("expected a deadline: a time of the executive's clock, 0 or more, found ") + found;
    d.rendered = source + ": error: " + d.message;
    throw Error(std::move(d));
  }
  double due = deadline ? *deadline : -1.0;
  return m.ex ? m.ex->submit(t, m.at(time), due) : m.fleet->submit(t, m.at(time), due, pinned);
}

bool Executive::cancel(uint32_t request, std::optional<double> time) {
  Impl& m = *impl_;
  if (request >= m.table().issued()) throw StateError(StateError::Kind::UNKNOWN_REQUEST, "no request has id " + std::to_string(request));
  return m.ex ? m.ex->cancel(request, m.at(time)) : m.fleet->cancel(request, m.at(time));
}

std::optional<Action> Executive::next_action(std::optional<double> time) { return next_action("", time); }

std::optional<Action> Executive::next_action(const std::string& robot, std::optional<double> time) {
  Impl& m = *impl_;
  m.need_started();
  std::size_t i = m.slot(robot, "next_action");
  if (m.running[i]) return m.running[i];
  double t = m.at(time);
  std::optional<exec::NextAction> a = m.ex ? m.ex->next_action(t) : m.fleet->next_action(i, t);
  if (!a) return std::nullopt;
  const lang::TermStore& ts = *m.in.model.terms;
  Action out;
  out.id = ++m.actions_given;
  out.text = m.text(a->action);
  out.name = m.in.model.name(ts.symbol_of(ts.head(a->action)));
  const auto& items = ts.elements(a->action);
  for (std::size_t k = 1; k < items.size(); ++k) out.args.push_back(m.text(items[k]));
  out.cost = a->cost;
  out.duration = m.in.duration(a->action, a->cost);
  out.request = a->request;
  out.start = t;
  out.robot = m.robot_name(m.roster.implicit() ? -1 : static_cast<int>(i));
  m.running[i] = out;
  m.running_term[i] = a->action;
  return out;
}

void Executive::done(uint64_t action, std::optional<double> time) {
  Impl& m = *impl_;
  m.need_started();
  std::size_t i = m.running_slot(action, "done");
  double t = m.at(time);
  if (m.ex) m.ex->action_done(t);
  else m.fleet->action_done(i, t);
  const Action& a = *m.running[i];
  if (m.options.keep_log) m.executed.push_back({a.start, t, m.running_term[i], a.request, false, {}, m.fleet ? static_cast<int>(i) : -1});
  m.running[i].reset();
}

void Executive::failed(uint64_t action, const WorldChange& changes, std::optional<double> time, const std::string& why) {
  Impl& m = *impl_;
  m.need_started();
  std::size_t i = m.running_slot(action, "failed");
  exec::WorldChange c = m.read_change(changes, "failed");
  double t = m.at(time);
  if (m.ex) m.ex->action_failed(c, t, why);
  else m.fleet->action_failed(i, c, t, why);
  const Action& a = *m.running[i];
  if (m.options.keep_log) m.executed.push_back({a.start, t, m.running_term[i], a.request, true, {}, m.fleet ? static_cast<int>(i) : -1});
  m.running[i].reset();
}

void Executive::update_world(const WorldChange& changes, std::optional<double> time, const std::string& source, const std::string& robot) {
  Impl& m = *impl_;
  m.need_started();
  int who = robot.empty() ? -1 : static_cast<int>(m.slot(robot, "update_world"));
  exec::WorldChange c = m.read_change(changes, source);
  if (m.ex) m.ex->change_world(c, m.at(time));
  else m.fleet->change_world(c, m.at(time), who);
}

void Executive::note(const std::string& text, std::optional<double> time) {
  Impl& m = *impl_;
  m.need_started();
  if (m.ex) m.ex->note(m.at(time), text);
  else m.fleet->note(m.at(time), text);
}

std::vector<std::string> Executive::robots() const {
  std::vector<std::string> out;
  for (const auto& r : impl_->roster.robots) out.push_back(r.text);
  return out;
}

std::optional<Action> Executive::running() const {
  std::optional<Action> first;
  for (const auto& a : impl_->running)
    if (a && (!first || a->id < first->id)) first = a;
  return first;
}

std::optional<Action> Executive::running(const std::string& robot) const { return impl_->running.at(impl_->slot(robot, "running")); }

std::vector<Action> Executive::running_actions() const {
  std::vector<Action> out;
  for (const auto& a : impl_->running)
    if (a) out.push_back(*a);
  return out;
}

std::vector<RequestInfo> Executive::requests() const {
  std::vector<RequestInfo> out;
  for (const exec::Request& q : impl_->table()) out.push_back(impl_->info(q));
  return out;
}

RequestInfo Executive::request(uint32_t id) const {
  const exec::RequestTable& rs = impl_->table();
  if (id >= rs.issued()) throw StateError(StateError::Kind::UNKNOWN_REQUEST, "no request has id " + std::to_string(id));
  if (rs.retired(id))
    throw StateError(StateError::Kind::RETIRED, "request " + std::to_string(id) + " has finished and was retired from the working set (the " +
                                                    std::to_string(impl_->options.keep_finished) + " most recently finished are kept)");
  return impl_->info(rs[id]);
}

Schedule Executive::schedule() const {
  impl_->need_started();
  return impl_->schedule();
}

std::vector<PlannedStep> Executive::plan() const {
  const Impl& m = *impl_;
  m.need_started();
  std::vector<PlannedStep> out;
  if (m.ex)
    for (const auto& s : m.ex->planned_steps()) out.push_back({m.text(s.action), s.request, s.cost, m.in.duration(s.action, s.cost), s.running, ""});
  else
    for (const auto& s : m.fleet->planned_steps())
      out.push_back({m.text(s.action), s.request, s.cost, m.in.duration(s.action, s.cost), s.running, m.robot_name(static_cast<int>(s.robot))});
  return out;
}

std::string Executive::plan_json() const {
  const Impl& m = *impl_;
  m.need_started();
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  std::size_t number = 0;
  auto part = [&](const exec::Segment& s, const std::string& robot) {
    nlohmann::ordered_json j;
    if (!robot.empty()) j["robot"] = robot;
    j["requests"] = s.requests;
    j["roots"] = s.roots;
    j["executed"] = s.executed;
    j["plan"] = io::plan_object_json(m.in.model, s.plan, ++number);
    parts.push_back(std::move(j));
  };
  if (m.ex) {
    for (const exec::Segment& s : m.ex->agenda()) part(s, "");
  } else {
    for (std::size_t i = 0; i < m.fleet->robots(); ++i)
      for (uint32_t r : m.fleet->queue(i).requests)
        if (const exec::Segment* s = m.fleet->plan_of(r)) part(*s, m.roster.robots[i].text);
  }
  return parts.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::vector<std::string> Executive::world() const {
  const Impl& m = *impl_;
  m.need_started();
  std::vector<std::string> out;
  for (lang::TermId a : m.ex ? m.ex->world() : m.fleet->world()) out.push_back(m.text(a));
  return out;
}

std::vector<Event> Executive::log() const { return impl_->log; }

std::vector<TaskKind> Executive::task_kinds() const {
  const Inputs& in = impl_->in;
  std::vector<TaskKind> out;
  for (const lang::Method& me : in.model.domain.methods) {
    std::string name = in.model.name(me.name);
    bool seen = std::any_of(out.begin(), out.end(), [&](const TaskKind& k) { return k.name == name && k.arity == me.arity; });
    if (seen) continue;
    TaskKind k{name, me.arity, "", 0, 0.0};
    if (in.table) {
      priority::TaskPriority p = in.table->find(name);
      if (p.category) {
        k.category = p.category->name;
        k.rank = p.category->rank;
        k.table_time = p.entry->time;
      }
    }
    out.push_back(std::move(k));
  }
  return out;
}

bool Executive::idle() const {
  impl_->need_started();
  return impl_->ex ? impl_->ex->idle() : impl_->fleet->idle();
}

std::string Executive::report(const std::string& format, const std::string& title) const {
  const Impl& m = *impl_;
  m.need_started();
  std::vector<exec::SimResult> runs(1);
  exec::SimResult& r = runs[0];
  r.policy = m.ex ? static_cast<exec::Policy>(m.options.policy) : exec::Policy::PRIORITY;
  r.log = m.internal_log;
  r.schedule = m.ex ? m.ex->schedule() : m.fleet->schedule();
  r.requests.assign(m.table().begin(), m.table().end());
  r.actions = m.executed;
  r.final_world = m.ex ? m.ex->world() : m.fleet->world();
  r.stats = m.ex ? m.ex->stats() : m.fleet->stats();
  for (const auto& robot : m.roster.robots) r.robots.push_back(robot.text);
  if (m.fleet) r.label = to_string(m.options.policy);
  const lang::TermStore& ts = *m.in.model.terms;
  if (format == "html") return io::run_html(ts, title, runs);
  if (format == "json") return io::run_json_text(ts, title, runs);
  if (format == "text") return io::run_text(ts, title, runs);
  api::throw_plain("unknown report format '" + format + "' (text, json or html)");
}
double Executive::now() const { return impl_->clock(); }

uint64_t Executive::subscribe(EventHandler handler) {
  uint64_t id = ++impl_->subscriptions_made;
  impl_->handlers.emplace(id, std::move(handler));
  return id;
}

void Executive::unsubscribe(uint64_t subscription) { impl_->handlers.erase(subscription); }

// ---------------------------------------------------------------------------------
// Simulation

struct Simulation::Impl {
  Inputs in;
  std::optional<exec::EventsFile> events;
  std::vector<exec::SimResult> runs;
  std::string title;
  exec::SimOptions base;  // of the last run, for the yardstick
  std::vector<lang::TermId> tasks;
  exec::Roster roster;  // of the last run; empty: one implicit robot
  // The clairvoyant yardstick of the last run (one robot), worked out when a report needs it.
  mutable std::optional<exec::Clairvoyant> yardstick;
  // With several robots: the lower bound under the first run's events.
  std::optional<exec::FleetBound> bound;
  const exec::Clairvoyant& clairvoyant() const {
    if (!yardstick) {
      static const std::vector<exec::Event> no_events;
      exec::ClairvoyantOptions co;
      co.sim = base;
      yardstick = exec::clairvoyant(in.model, in.functions, in.table ? &*in.table : nullptr, in.world_part().atoms, tasks,
                                    events ? events->events : no_events, co);
    }
    return *yardstick;
  }
};

Simulation::Simulation() : impl_(std::make_unique<Impl>()) {}
Simulation::~Simulation() = default;

void Simulation::load_domain_file(const std::string& path) {
  impl_->in.guarded([&] { lang::load_domain_file(impl_->in.model, path, impl_->in.sink); });
  impl_->in.has_domain = true;
}
void Simulation::load_problem_file(const std::string& path) {
  impl_->in.need_domain("problem");
  impl_->in.guarded([&] { lang::load_problem_file(impl_->in.model, path, impl_->in.sink); });
}
void Simulation::load_priorities_file(const std::string& path) {
  impl_->in.guarded([&] { impl_->in.table = priority::read_priorities_file(path); });
}
void Simulation::load_durations_file(const std::string& path) {
  impl_->in.guarded([&] { impl_->in.durations = exec::read_durations_file(path); });
}
void Simulation::load_events_file(const std::string& path) {
  Inputs& in = impl_->in;
  in.need_domain("events");
  in.guarded([&] {
    impl_->events = exec::read_events_file(path, *in.model.terms);
    exec::check_events(*impl_->events, in.model, in.sink);
  });
}
FunctionRegistry& Simulation::functions() { return impl_->in.registry; }
std::vector<Diagnostic> Simulation::warnings() const { return impl_->in.warnings(); }

namespace {

Simulation::Result public_result(const lang::TermStore& ts, ExecPolicy policy, const exec::SimResult& r) {
  Simulation::Result res;
  res.policy = policy;
  uint64_t seq = 0;
  for (const auto& e : r.log)
    res.log.push_back({++seq, e.time, exec::log_kind_name(e.kind), e.request, e.text, e.robot >= 0 ? r.robots[static_cast<std::size_t>(e.robot)] : ""});
  res.schedule = to_public(ts, r.schedule);
  for (std::size_t i = 0; i < r.schedule.entries.size(); ++i) {
    for (uint32_t k : r.schedule.entries[i].robots) res.schedule.rows[i].robots.push_back(r.robots[k]);
    int k = r.schedule.entries[i].robot;
    if (k >= 0) res.schedule.rows[i].robot = r.robots[static_cast<std::size_t>(k)];
  }
  res.replans = r.stats.replans;
  res.stopped = r.stopped;
  return res;
}

}  // namespace

std::vector<std::string> Simulation::robots() const {
  Impl& m = *impl_;
  const lang::ProblemPart& part = m.in.world_part();
  exec::Roster roster;
  m.in.guarded([&] { roster = exec::read_roster(*m.in.model.terms, m.in.model.problems.front(), part); });
  std::vector<std::string> out;
  for (const auto& r : roster.robots) out.push_back(r.text);
  return out;
}

std::vector<Simulation::Result> Simulation::run(const ExecutiveOptions& options, const std::vector<ExecPolicy>& asked) {
  Impl& m = *impl_;
  const lang::ProblemPart& part = m.in.world_part();
  internal_options(options);  // rejects what the executive cannot do
  lang::TermStore& ts = *m.in.model.terms;
  m.in.guarded([&] { m.roster = exec::read_roster(ts, m.in.model.problems.front(), part, fold(options.robot_predicate)); });
  std::vector<ExecPolicy> policies = asked;
  if (policies.empty())
    policies = m.roster.implicit() ? std::vector<ExecPolicy>{ExecPolicy::PRIORITY, ExecPolicy::ARRIVAL, ExecPolicy::JSHOP2}
                                   : std::vector<ExecPolicy>{ExecPolicy::PRIORITY, ExecPolicy::ONE_ROBOT, ExecPolicy::QUICKEST_FINISH};
  for (ExecPolicy p : policies) check_policy_fits(p, m.roster);
  if (!m.roster.implicit() && options.order == RequestOrder::OPTIMAL)
    api::throw_plain("--order optimal is for one robot; with several robots the requests go by the table's order");
  std::vector<std::string> names;
  for (const auto& r : m.roster.robots) names.push_back(r.text);
  if (m.events) m.in.guarded([&] { exec::check_event_robots(*m.events, ts, names); });
  m.in.check();
  static const std::vector<exec::Event> no_events;
  const std::vector<exec::Event>& events = m.events ? m.events->events : no_events;
  std::vector<lang::TermId> tasks = options.submit_problem_tasks ? exec::task_atoms(part.tasks) : std::vector<lang::TermId>{};
  m.runs.clear();
  m.yardstick.reset();
  m.bound.reset();
  m.tasks = tasks;
  std::vector<Result> out;
  const priority::PriorityTable* table = m.in.table ? &*m.in.table : nullptr;
  const exec::Durations* durations = m.in.durations ? &*m.in.durations : nullptr;
  search::SearchLimits limits{1, options.time_limit_seconds, options.node_limit, options.max_depth};
  for (ExecPolicy p : policies) {
    if (m.roster.implicit()) {
      exec::SimOptions so;
      so.policy = static_cast<exec::Policy>(p);
      so.order = options.order == RequestOrder::OPTIMAL ? exec::Order::OPTIMAL : exec::Order::TABLE;
      so.preempt_rank = options.preempt_rank;
      so.durations = durations;
      so.log = options.keep_log;
      so.limits = limits;
      m.base = so;
      m.runs.push_back(exec::simulate(m.in.model, m.in.functions, table, part.atoms, tasks, events, so));
    } else {
      exec::FleetSimOptions fo;
      fo.policy = p == ExecPolicy::QUICKEST_FINISH ? exec::FleetPolicy::QUICKEST_FINISH : exec::FleetPolicy::PRIORITY;
      fo.preempt_rank = p == ExecPolicy::QUICKEST_FINISH ? 0 : options.preempt_rank;
      fo.durations = durations;
      fo.log = options.keep_log;
      fo.limits = limits;
      fo.record_worlds = m.runs.empty();  // the bound needs the first run's arrivals
      exec::Roster roster = m.roster;
      if (p == ExecPolicy::ONE_ROBOT) roster.robots.resize(1);
      m.runs.push_back(exec::simulate_fleet(m.in.model, m.in.functions, table, roster, part.atoms, tasks, events, fo));
      if (p == ExecPolicy::ONE_ROBOT) m.runs.back().label = "one robot (" + roster.robots.front().text + ")";
    }
    out.push_back(public_result(ts, p, m.runs.back()));
  }
  if (!m.roster.implicit() && !m.runs.empty()) m.bound = exec::fleet_bound(m.in.model, m.in.functions, m.roster, m.runs.front(), durations, limits);
  m.title = m.in.model.problems.front().name + " / " + (m.events ? m.events->name : std::string("no events"));
  return out;
}

std::string Simulation::report(const std::string& format) const {
  const Impl& m = *impl_;
  const lang::TermStore& ts = *m.in.model.terms;
  std::string events_name = m.events ? m.events->name : "";
  if (format != "html" && format != "json" && format != "text") api::throw_plain("unknown report format '" + format + "' (text, json or html)");
  const exec::Clairvoyant* y = m.runs.empty() || !m.roster.implicit() ? nullptr : &m.clairvoyant();
  const exec::FleetBound* b = m.bound ? &*m.bound : nullptr;
  if (format == "html") return io::run_html(ts, m.title, m.runs, y, b);
  if (format == "json") return io::run_json_text(ts, events_name, m.runs, y, b);
  if (format == "text") return io::run_text(ts, events_name, m.runs, y, b);
  api::throw_plain("unknown report format '" + format + "' (text, json or html)");
}

}  // namespace chop
