// chop::Executive and chop::Simulation: the public executive over exec::Executive.
#include "chop/executive.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "api/session_impl.h"
#include "exec/events.h"
#include "exec/executive.h"
#include "exec/simulation.h"
#include "io/json_writer.h"
#include "io/run_html.h"
#include "io/run_report.h"
#include "lang/checks.h"
#include "lang/loader.h"
#include "lang/printer.h"
#include "priority/table.h"

namespace chop {

const char* to_string(ExecPolicy p) { return exec::policy_name(static_cast<exec::Policy>(p)); }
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

  // Cross-checks once everything is loaded; warnings go to the sink. First the static
  // checks of `chop check`, as every path runs them (lang/checks.h).
  void check() {
    guarded([&] {
      lang::require_valid_model(model, sink);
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
  std::unique_ptr<exec::Executive> ex;
  std::chrono::steady_clock::time_point started_at;
  std::optional<Action> running;
  uint64_t actions_given = 0;  // ids 1..actions_given have been given out
  uint64_t events_made = 0;
  std::vector<Event> log;
  std::vector<exec::LogEntry> internal_log;    // with keep_log, for report()
  std::vector<exec::ExecutedAction> executed;  // with keep_log, for report()
  lang::TermId running_term = 0;
  std::map<uint64_t, EventHandler> handlers;
  uint64_t subscriptions_made = 0;

  void need_loading() const {
    if (ex) throw StateError(StateError::Kind::NOT_STARTED, "the executive has started: load everything before start()");
  }
  exec::Executive& live() {
    if (!ex) throw StateError(StateError::Kind::NOT_STARTED, "the executive has not started: call start() first");
    return *ex;
  }
  const exec::Executive& live() const { return const_cast<Impl*>(this)->live(); }

  double clock() const { return ex ? std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at).count() : 0.0; }
  double at(std::optional<double> t) const { return t ? *t : clock(); }
  std::string text(lang::TermId t) const { return lang::term_text(*in.model.terms, t); }

  void emit(const exec::LogEntry& e) {
    Event ev{++events_made, e.time, exec::log_kind_name(e.kind), e.request, e.text};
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

  void check_running(uint64_t action, const char* call) const {
    if (action == 0 || action > actions_given)
      throw StateError(StateError::Kind::UNKNOWN_ACTION, std::string(call) + ": no action has id " + std::to_string(action));
    if (!running || running->id != action)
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
    return r;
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
  m.in.check();
  m.options = options;
  eo.log = false;  // the public log is kept here, as Events
  eo.duration = [&in = m.in](lang::TermId a, double cost) { return in.duration(a, cost); };
  eo.on_log = [&m](const exec::LogEntry& e) { m.emit(e); };
  m.ex = std::make_unique<exec::Executive>(m.in.model, m.in.functions, m.in.table ? &*m.in.table : nullptr, part.atoms, std::move(eo));
  m.started_at = std::chrono::steady_clock::now();
  if (options.submit_problem_tasks)
    for (lang::TermId t : exec::task_atoms(part.tasks)) m.ex->submit(t, 0.0);
}

bool Executive::started() const { return impl_->ex != nullptr; }
const ExecutiveOptions& Executive::options() const { return impl_->options; }
std::vector<Diagnostic> Executive::warnings() const { return impl_->in.warnings(); }

uint32_t Executive::submit(const std::string& task, std::optional<double> time, const std::string& source, std::optional<double> deadline) {
  Impl& m = *impl_;
  exec::Executive& ex = m.live();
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
  return ex.submit(t, m.at(time), deadline ? *deadline : -1.0);
}

bool Executive::cancel(uint32_t request, std::optional<double> time) {
  Impl& m = *impl_;
  exec::Executive& ex = m.live();
  if (request >= ex.requests().issued()) throw StateError(StateError::Kind::UNKNOWN_REQUEST, "no request has id " + std::to_string(request));
  return ex.cancel(request, m.at(time));
}

std::optional<Action> Executive::next_action(std::optional<double> time) {
  Impl& m = *impl_;
  exec::Executive& ex = m.live();
  if (m.running) return m.running;
  double t = m.at(time);
  std::optional<exec::NextAction> a = ex.next_action(t);
  if (!a) return std::nullopt;
  const lang::TermStore& ts = *m.in.model.terms;
  Action out;
  out.id = ++m.actions_given;
  out.text = m.text(a->action);
  out.name = m.in.model.name(ts.symbol_of(ts.head(a->action)));
  const auto& items = ts.elements(a->action);
  for (std::size_t i = 1; i < items.size(); ++i) out.args.push_back(m.text(items[i]));
  out.cost = a->cost;
  out.duration = m.in.duration(a->action, a->cost);
  out.request = a->request;
  out.start = t;
  m.running = out;
  m.running_term = a->action;
  return out;
}

void Executive::done(uint64_t action, std::optional<double> time) {
  Impl& m = *impl_;
  exec::Executive& ex = m.live();
  m.check_running(action, "done");
  double t = m.at(time);
  ex.action_done(t);
  if (m.options.keep_log) m.executed.push_back({m.running->start, t, m.running_term, m.running->request, false, {}});
  m.running.reset();
}

void Executive::failed(uint64_t action, const WorldChange& changes, std::optional<double> time, const std::string& why) {
  Impl& m = *impl_;
  exec::Executive& ex = m.live();
  m.check_running(action, "failed");
  exec::WorldChange c = m.read_change(changes, "failed");
  double t = m.at(time);
  ex.action_failed(c, t, why);
  if (m.options.keep_log) m.executed.push_back({m.running->start, t, m.running_term, m.running->request, true, {}});
  m.running.reset();
}

void Executive::update_world(const WorldChange& changes, std::optional<double> time, const std::string& source) {
  Impl& m = *impl_;
  exec::Executive& ex = m.live();
  exec::WorldChange c = m.read_change(changes, source);
  ex.change_world(c, m.at(time));
}

void Executive::note(const std::string& text, std::optional<double> time) {
  Impl& m = *impl_;
  m.live().note(m.at(time), text);
}

std::optional<Action> Executive::running() const { return impl_->running; }

std::vector<RequestInfo> Executive::requests() const {
  std::vector<RequestInfo> out;
  for (const exec::Request& q : impl_->live().requests()) out.push_back(impl_->info(q));
  return out;
}

RequestInfo Executive::request(uint32_t id) const {
  const exec::RequestTable& rs = impl_->live().requests();
  if (id >= rs.issued()) throw StateError(StateError::Kind::UNKNOWN_REQUEST, "no request has id " + std::to_string(id));
  if (rs.retired(id))
    throw StateError(StateError::Kind::RETIRED, "request " + std::to_string(id) + " has finished and was retired from the working set (the " +
                                                    std::to_string(impl_->options.keep_finished) + " most recently finished are kept)");
  return impl_->info(rs[id]);
}

Schedule Executive::schedule() const { return to_public(*impl_->in.model.terms, impl_->live().schedule()); }

std::vector<PlannedStep> Executive::plan() const {
  std::vector<PlannedStep> out;
  for (const auto& s : impl_->live().planned_steps())
    out.push_back({impl_->text(s.action), s.request, s.cost, impl_->in.duration(s.action, s.cost), s.running});
  return out;
}

std::string Executive::plan_json() const {
  const Impl& m = *impl_;
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  std::size_t number = 0;
  for (const exec::Executive::Segment& s : m.live().agenda())
    parts.push_back({{"requests", s.requests}, {"roots", s.roots}, {"executed", s.executed},
                     {"plan", io::plan_object_json(m.in.model, s.plan, ++number)}});
  return parts.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::vector<std::string> Executive::world() const {
  std::vector<std::string> out;
  for (lang::TermId a : impl_->live().world()) out.push_back(impl_->text(a));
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

bool Executive::idle() const { return impl_->live().idle(); }

std::string Executive::report(const std::string& format, const std::string& title) const {
  const Impl& m = *impl_;
  const exec::Executive& ex = m.live();
  std::vector<exec::SimResult> runs(1);
  exec::SimResult& r = runs[0];
  r.policy = static_cast<exec::Policy>(m.options.policy);
  r.log = m.internal_log;
  r.schedule = ex.schedule();
  r.requests.assign(ex.requests().begin(), ex.requests().end());
  r.actions = m.executed;
  r.final_world = ex.world();
  r.stats = ex.stats();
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
  // The clairvoyant yardstick of the last run, worked out when a report needs it.
  mutable std::optional<exec::Clairvoyant> yardstick;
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

std::vector<Simulation::Result> Simulation::run(const ExecutiveOptions& options, const std::vector<ExecPolicy>& policies) {
  Impl& m = *impl_;
  const lang::ProblemPart& part = m.in.world_part();
  internal_options(options);  // rejects what the executive cannot do
  m.in.check();
  static const std::vector<exec::Event> no_events;
  const std::vector<exec::Event>& events = m.events ? m.events->events : no_events;
  std::vector<lang::TermId> tasks = options.submit_problem_tasks ? exec::task_atoms(part.tasks) : std::vector<lang::TermId>{};
  m.runs.clear();
  m.yardstick.reset();
  m.tasks = tasks;
  std::vector<Result> out;
  const lang::TermStore& ts = *m.in.model.terms;
  for (ExecPolicy p : policies) {
    exec::SimOptions so;
    so.policy = static_cast<exec::Policy>(p);
    so.order = options.order == RequestOrder::OPTIMAL ? exec::Order::OPTIMAL : exec::Order::TABLE;
    so.preempt_rank = options.preempt_rank;
    so.durations = m.in.durations ? &*m.in.durations : nullptr;
    so.log = options.keep_log;
    so.limits = search::SearchLimits{1, options.time_limit_seconds, options.node_limit, options.max_depth};
    m.base = so;
    m.runs.push_back(exec::simulate(m.in.model, m.in.functions, m.in.table ? &*m.in.table : nullptr, part.atoms, tasks, events, so));
    const exec::SimResult& r = m.runs.back();
    Result res;
    res.policy = p;
    uint64_t seq = 0;
    for (const auto& e : r.log) res.log.push_back({++seq, e.time, exec::log_kind_name(e.kind), e.request, e.text});
    res.schedule = to_public(ts, r.schedule);
    res.replans = r.stats.replans;
    res.stopped = r.stopped;
    out.push_back(std::move(res));
  }
  m.title = m.in.model.problems.front().name + " / " + (m.events ? m.events->name : std::string("no events"));
  return out;
}

std::string Simulation::report(const std::string& format) const {
  const Impl& m = *impl_;
  const lang::TermStore& ts = *m.in.model.terms;
  std::string events_name = m.events ? m.events->name : "";
  if (format != "html" && format != "json" && format != "text") api::throw_plain("unknown report format '" + format + "' (text, json or html)");
  const exec::Clairvoyant* y = m.runs.empty() ? nullptr : &m.clairvoyant();
  if (format == "html") return io::run_html(ts, m.title, m.runs, y);
  if (format == "json") return io::run_json_text(ts, events_name, m.runs, y);
  if (format == "text") return io::run_text(ts, events_name, m.runs, y);
  api::throw_plain("unknown report format '" + format + "' (text, json or html)");
}

}  // namespace chop
