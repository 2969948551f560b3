// The Python module chop._chop: chop's public API (include/chop/) for Python. The
// package's __init__.py re-exports it; __init__.pyi gives editors the types.
//
// The GIL. Planning and every executive call that may plan release it, so other Python
// threads run meanwhile; user functions and comparators written in Python take it back
// while they run. A Python exception raised inside one is kept, chop reports the
// failure with the task and the place in the domain (chop::Error), and the caller gets
// chop.Error with that message and the Python exception as its __cause__.
#include <pybind11/eval.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "chop/chop.h"
#include "chop/executive.h"
#include "chop/plugin.h"

namespace py = pybind11;

namespace {

// ---------------------------------------------------------------- errors

// Kept for the life of the process (never released: the interpreter may be gone when
// static destructors run).
py::handle error_type, state_error_type;

// A chop.Error instance carrying the diagnostic's parts as attributes.
py::object make_error(const chop::Diagnostic& d) {
  std::string text = d.rendered;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  py::object e = error_type(text);
  e.attr("file") = d.file;
  e.attr("line") = d.line;
  e.attr("column") = d.column;
  e.attr("message") = d.message;
  e.attr("severity") = d.severity;
  e.attr("context") = d.context;
  e.attr("rendered") = d.rendered;
  return e;
}

const char* state_kind(chop::StateError::Kind k) {
  switch (k) {
    case chop::StateError::Kind::NOT_STARTED: return "not_started";
    case chop::StateError::Kind::UNKNOWN_REQUEST: return "unknown_request";
    case chop::StateError::Kind::UNKNOWN_ACTION: return "unknown_action";
    case chop::StateError::Kind::NOT_RUNNING: return "not_running";
    case chop::StateError::Kind::RETIRED: return "retired";
    case chop::StateError::Kind::UNKNOWN_ROBOT: return "unknown_robot";
    case chop::StateError::Kind::ROBOT_NEEDED: return "robot_needed";
  }
  return "unknown";
}

// The first Python exception raised by a callback during one call into chop. Shared by
// the callbacks of one Session, Executive or Simulation; touched only with the GIL held.
struct PendingError {
  py::object exception;
};
using Pending = std::shared_ptr<PendingError>;

// Raises the chop::Error as chop.Error, with the callback's exception as its cause.
[[noreturn]] void raise_error(const chop::Error& err, const Pending& pending) {
  py::object e = make_error(err.diagnostic());
  if (pending && pending->exception) {
    PyException_SetCause(e.ptr(), pending->exception.release().ptr());  // steals the reference
    pending->exception = py::object();
  }
  PyErr_SetObject(error_type.ptr(), e.ptr());
  throw py::error_already_set();
}

// Runs `f` without the GIL; errors come back as chop.Error or chop.StateError.
template <class F>
auto without_gil(const Pending& pending, F&& f) -> decltype(f()) {
  if (pending) pending->exception = py::object();
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const chop::Error& e) {
    raise_error(e, pending);
  }
}

// ---------------------------------------------------------------- values

py::object to_python(const chop::Value& v) {
  switch (v.kind()) {
    case chop::Value::Kind::NIL: return py::list();
    case chop::Value::Kind::SYMBOL: return py::str(v.name());
    case chop::Value::Kind::NUMBER: return py::float_(v.as_number());
    case chop::Value::Kind::LIST: {
      py::list out;
      for (const auto& item : v.items()) out.append(to_python(item));
      return out;
    }
  }
  return py::none();
}

chop::Value from_python(const py::handle& o) {
  if (o.is_none()) return chop::Value();
  if (py::isinstance<py::bool_>(o)) return chop::Value::truth(o.cast<bool>());
  if (py::isinstance<py::int_>(o) || py::isinstance<py::float_>(o)) return chop::Value::number(o.cast<double>());
  if (py::isinstance<py::str>(o)) return chop::Value::symbol(o.cast<std::string>());
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    std::vector<chop::Value> items;
    for (auto item : o) items.push_back(from_python(item));
    return chop::Value::list(std::move(items));
  }
  throw py::type_error("a chop function must return None, a bool, a number, a str or a list of those, not " +
                       std::string(py::str(o.get_type().attr("__name__"))));
}

// A Python callable kept by a chop function table. Copies of the table (a simulation
// runs each policy on its own) share it without touching Python's reference counts;
// the last one lets go of it with the GIL held.
struct Callable {
  py::object fn;
  explicit Callable(py::object f) : fn(std::move(f)) {}
  ~Callable() {
    py::gil_scoped_acquire gil;
    fn = py::object();
  }
};

// Calls `fn` with the GIL; a Python exception is kept in `pending` and goes on as a C++
// exception that chop turns into its error message.
template <class F>
auto call_python(const Pending& pending, F&& fn) -> decltype(fn()) {
  py::gil_scoped_acquire gil;
  try {
    return fn();
  } catch (py::error_already_set& e) {
    std::string what = std::string(py::str(e.type().attr("__name__"))) + ": " + std::string(py::str(e.value()));
    if (!pending->exception) pending->exception = e.value();
    throw std::runtime_error(what);
  }
}

void define_function(chop::FunctionRegistry& registry, const Pending& pending, const std::string& name, py::function fn) {
  auto callable = std::make_shared<Callable>(std::move(fn));
  registry.define(name, [callable, pending](const std::vector<chop::Value>& args) {
    return call_python(pending, [&] {
      py::tuple pyargs(args.size());
      for (std::size_t i = 0; i < args.size(); ++i) pyargs[i] = to_python(args[i]);
      return from_python(callable->fn(*pyargs));
    });
  });
}

void define_comparator(chop::FunctionRegistry& registry, const Pending& pending, const std::string& name, py::function fn) {
  auto callable = std::make_shared<Callable>(std::move(fn));
  registry.define_comparator(name, [callable, pending](const chop::Value& a, const chop::Value& b) {
    return call_python(pending, [&] {
      py::object r = callable->fn(to_python(a), to_python(b));
      double x = r.cast<double>();
      return x < 0 ? -1 : (x > 0 ? 1 : 0);
    });
  });
}

// ---------------------------------------------------------------- plans

// An action of a plan, read from the plan when asked (a plan of thousands of actions
// costs one small object per action read, not its strings).
struct PyAction {
  std::shared_ptr<chop::Plan> plan;
  std::size_t index = 0;
  const std::string& text() const { return plan->actions[index]; }
  const std::string& name() const { return plan->steps[index].name; }
  const std::vector<std::string>& args() const { return plan->steps[index].args; }
  double cost() const { return index < plan->costs.size() ? plan->costs[index] : 0; }
};

// A node of a plan's decomposition tree; keeps its plan alive.
struct PyNode {
  std::shared_ptr<chop::Plan> plan;
  int index = 0;
  const chop::TreeNode& node() const { return plan->tree[static_cast<std::size_t>(index)]; }
};

PyAction action_of(const std::shared_ptr<chop::Plan>& p, std::size_t i) { return PyAction{p, i}; }

struct PySchedule {
  chop::TaskSchedule schedule;
  std::size_t plan = 0;  // index into the result's plans
};

struct PyResult {
  chop::Status status = chop::Status::COMPLETE;
  std::vector<std::shared_ptr<chop::Plan>> plans;
  chop::Stats stats;
  bool optimal = false;
  // With priorities.
  bool by_priority = false;
  std::vector<PySchedule> schedules;
  std::string schedule_text;
  std::vector<std::string> notes, failures;
  std::vector<chop::Diagnostic> warnings;
};

PyResult to_python_result(chop::PlanResult&& r) {
  PyResult out;
  out.status = r.status;
  for (auto& p : r.plans) out.plans.push_back(std::make_shared<chop::Plan>(std::move(p)));
  out.stats = r.stats;
  out.optimal = r.optimal;
  return out;
}

const char* status_name(chop::Status s) {
  switch (s) {
    case chop::Status::COMPLETE: return "complete";
    case chop::Status::TIME_LIMIT: return "time_limit";
    case chop::Status::NODE_LIMIT: return "node_limit";
    case chop::Status::DEPTH_LIMIT: return "depth_limit";
    case chop::Status::INCOMPLETE: return "incomplete";
    case chop::Status::MEMORY_LIMIT: return "memory_limit";
  }
  return "complete";
}

std::string jshop2_text(const PyResult& r) {
  std::vector<chop::Plan> plans;
  for (const auto& p : r.plans) plans.push_back(*p);
  return chop::jshop2_text(plans);
}

// ---------------------------------------------------------------- session

// The priority table as a dict: {"emergency": (1, {"emergency_fall": 5, ...}), ...}.
std::string table_text(const py::dict& table) {
  std::string out = "(defpriorities table";
  for (auto [category, entry] : table) {
    auto pair = entry.cast<py::tuple>();
    if (pair.size() != 2) throw py::value_error("a priority table entry is (rank, {task: time})");
    out += "\n  (:category " + std::string(py::str(category)) + " " + std::to_string(pair[0].cast<int>());
    for (auto [task, time] : pair[1].cast<py::dict>()) out += " (" + std::string(py::str(task)) + " " + std::string(py::repr(py::float_(time.cast<double>()))) + ")";
    out += ")";
  }
  return out + ")";
}

struct PySession {
  chop::Session session;
  Pending pending = std::make_shared<PendingError>();

  void load_domain(const py::object& path) {
    std::string p = py::str(py::module_::import("os").attr("fspath")(path));
    without_gil(pending, [&] { session.load_domain_file(p); });
  }
  void load_problem(const py::object& path) {
    std::string p = py::str(py::module_::import("os").attr("fspath")(path));
    without_gil(pending, [&] { session.load_problem_file(p); });
  }

  PyResult plan(std::optional<uint64_t> max_plans, std::optional<double> time_limit, std::optional<uint64_t> node_limit,
                std::optional<uint64_t> max_depth, bool optimize_cost, const py::object& priorities, const std::string& order,
                const std::string& durations, bool compare, std::size_t problem) {
    chop::PlanOptions o;
    o.max_plans = max_plans.value_or(0);
    o.time_limit_seconds = time_limit.value_or(0);
    o.node_limit = node_limit.value_or(0);
    o.max_depth = max_depth.value_or(0);
    o.optimize_cost = optimize_cost;
    if (priorities.is_none()) {
      chop::PlanResult r = without_gil(pending, [&] { return session.plan(o, problem); });
      return to_python_result(std::move(r));
    }
    chop::PriorityOptions po;
    po.plan = o;
    if (py::isinstance<py::dict>(priorities)) {
      po.table_text = table_text(priorities.cast<py::dict>());
      po.table_name = "<priority table>";
    } else {
      std::string s = py::str(py::module_::import("os").attr("fspath")(priorities));
      if (s.find('(') != std::string::npos) po.table_text = s;
      else po.table_file = s;
    }
    if (order == "optimal") po.order = chop::PriorityOptions::Order::OPTIMAL;
    else if (order != "table") throw py::value_error("order is 'table' or 'optimal', not '" + order + "'");
    if (durations == "cost") po.cost_durations = true;
    else if (durations != "table") throw py::value_error("durations is 'table' or 'cost', not '" + durations + "'");
    po.compare = compare;
    chop::PriorityResult r = without_gil(pending, [&] { return session.plan_by_priority(po, problem); });
    PyResult out = to_python_result(std::move(r.result));
    out.by_priority = true;
    for (std::size_t p = 0; p < r.schedules.size(); ++p)
      for (auto& s : r.schedules[p]) out.schedules.push_back({std::move(s), p});
    out.schedule_text = std::move(r.schedule_text);
    out.notes = std::move(r.notes);
    out.failures = std::move(r.failures);
    out.warnings = std::move(r.warnings);
    return out;
  }
};

// ---------------------------------------------------------------- executive

chop::WorldChange world_change(const std::vector<std::string>& add, const std::vector<std::string>& remove) { return {add, remove}; }

chop::ExecPolicy policy_of(const std::string& s) {
  if (s == "priority") return chop::ExecPolicy::PRIORITY;
  if (s == "arrival") return chop::ExecPolicy::ARRIVAL;
  if (s == "jshop2") return chop::ExecPolicy::JSHOP2;
  if (s == "quickest-finish") return chop::ExecPolicy::QUICKEST_FINISH;
  if (s == "one-robot") return chop::ExecPolicy::ONE_ROBOT;
  throw py::value_error("policy is 'priority', 'arrival', 'jshop2', 'quickest-finish' or 'one-robot', not '" + s + "'");
}

chop::ExecutiveOptions executive_options(const std::string& policy, const std::string& order, int preempt_rank, bool submit_problem_tasks,
                                         bool keep_log, bool replan_every_action, uint64_t node_limit, std::optional<double> time_limit,
                                         uint64_t max_depth, std::size_t keep_finished = 0, const std::string& robot_predicate = "robot") {
  chop::ExecutiveOptions o;
  o.robot_predicate = robot_predicate;
  o.policy = policy_of(policy);
  if (order == "optimal") o.order = chop::RequestOrder::OPTIMAL;
  else if (order != "table") throw py::value_error("order is 'table' or 'optimal', not '" + order + "'");
  o.preempt_rank = preempt_rank;
  o.submit_problem_tasks = submit_problem_tasks;
  o.keep_log = keep_log;
  o.replan_every_action = replan_every_action;
  o.node_limit = node_limit;
  o.time_limit_seconds = time_limit.value_or(0);
  o.max_depth = max_depth;
  o.keep_finished = keep_finished;
  return o;
}

struct PyExecutive {
  chop::Executive ex;
  Pending pending = std::make_shared<PendingError>();
  // Event handlers' exceptions: the first is raised when the call that caused it returns.
  std::vector<std::shared_ptr<Callable>> handlers;

  template <class F>
  auto call(F&& f) -> decltype(f()) {
    return without_gil(pending, std::forward<F>(f));
  }
  // A call that may run callbacks: a Python exception one of them raised (and that chop
  // handled, e.g. by reporting the request impossible) is raised once the call is over.
  template <class F>
  auto call_checked(F&& f) -> decltype(f()) {
    if constexpr (std::is_void_v<decltype(f())>) {
      call(std::forward<F>(f));
      raise_pending();
    } else {
      auto r = call(std::forward<F>(f));
      raise_pending();
      return r;
    }
  }
  void raise_pending() {
    if (!pending->exception) return;
    py::object e = pending->exception;
    pending->exception = py::object();
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e.ptr())), e.ptr());
    throw py::error_already_set();
  }
};

}  // namespace

PYBIND11_MODULE(_chop, m) {
  m.doc() = "chop, a JSHOP2-compatible HTN planner with priority ordering and an executive that replans.";

  // ---- exceptions
  py::object builtins = py::module_::import("builtins");
  py::dict ns;
  ns["__builtins__"] = builtins;
  py::exec(R"doc(
class Error(Exception):
    """Bad input or an error met while planning.

    Attributes: file, line, column (1-based; 0 when the error has no place in a file),
    message (the error alone), severity, context (innermost first) and rendered (the
    compiler-style text with the source line and a caret, which str() shows).
    A Python exception raised by a user function is the __cause__.
    """
    file = ""
    line = 0
    column = 0
    message = ""
    severity = "error"
    context = []
    rendered = ""

class StateError(Exception):
    """A call that does not fit the executive's state (kind: 'not_started',
    'unknown_request', 'unknown_action', 'not_running', 'retired', 'unknown_robot' or
    'robot_needed')."""
    kind = ""
)doc",
           ns);
  error_type = py::object(ns["Error"]).release();
  state_error_type = py::object(ns["StateError"]).release();
  error_type.attr("__module__") = "chop";
  state_error_type.attr("__module__") = "chop";
  m.attr("Error") = error_type;
  m.attr("StateError") = state_error_type;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const chop::Error& e) {
      PyErr_SetObject(error_type.ptr(), make_error(e.diagnostic()).ptr());
    } catch (const chop::StateError& e) {
      py::object inst = state_error_type(e.what());
      inst.attr("kind") = state_kind(e.kind());
      PyErr_SetObject(state_error_type.ptr(), inst.ptr());
    }
  });

  // ---- plans
  py::class_<PyAction>(m, "Action", "One action of a plan: name ('!move'), args (each as printed) and cost; str() is JSHOP2's form.")
      .def_property_readonly("name", &PyAction::name)
      .def_property_readonly("args", &PyAction::args)
      .def_property_readonly("cost", &PyAction::cost)
      .def("__str__", &PyAction::text)
      .def("__repr__", [](const PyAction& a) { return "<chop.Action " + a.text() + ">"; })
      .def("__eq__", [](const PyAction& a, const PyAction& b) { return a.text() == b.text() && a.cost() == b.cost(); });

  py::class_<PyNode>(m, "TreeNode", "A node of a plan's decomposition tree: a task, how it was decomposed, its children.")
      .def_property_readonly("task", [](const PyNode& n) { return n.node().task; }, "The task, e.g. '(send_water person1)'.")
      .def_property_readonly("primitive", [](const PyNode& n) { return n.node().primitive; })
      .def_property_readonly("method", [](const PyNode& n) { return n.node().method; }, "Compound tasks: the method's task name.")
      .def_property_readonly("branch", [](const PyNode& n) { return n.node().branch; }, "Compound tasks: the branch label, or 'branch N'.")
      .def_property_readonly(
          "step", [](const PyNode& n) -> std::optional<int> { return n.node().step < 0 ? std::nullopt : std::optional<int>(n.node().step); },
          "Primitive tasks: the index of its action in plan.actions.")
      .def_property_readonly(
          "action", [](const PyNode& n) -> std::optional<PyAction> {
            if (n.node().step < 0) return std::nullopt;
            return action_of(n.plan, static_cast<std::size_t>(n.node().step));
          })
      .def_property_readonly("children", [](const PyNode& n) {
        std::vector<PyNode> out;
        for (int c : n.node().children) out.push_back({n.plan, c});
        return out;
      })
      .def("walk", [](const PyNode& n) {
        std::vector<std::pair<int, PyNode>> out;
        auto visit = [&](auto&& self, const PyNode& x, int depth) -> void {
          out.push_back({depth, x});
          for (int c : x.node().children) self(self, PyNode{x.plan, c}, depth + 1);
        };
        visit(visit, n, 0);
        return out;
      }, "Every node under this one, depth first, as (depth, node) pairs.")
      .def("__repr__", [](const PyNode& n) { return "<chop.TreeNode " + n.node().task + ">"; });

  py::class_<chop::Plan, std::shared_ptr<chop::Plan>>(m, "Plan", "A plan: its actions, cost and decomposition tree; str() is JSHOP2's text of it.")
      .def_property_readonly("actions", [](const std::shared_ptr<chop::Plan>& p) {
        std::vector<PyAction> out;
        out.reserve(p->actions.size());
        for (std::size_t i = 0; i < p->actions.size(); ++i) out.push_back(action_of(p, i));
        return out;
      })
      .def_readonly("cost", &chop::Plan::cost)
      .def_property_readonly("tree", [](const std::shared_ptr<chop::Plan>& p) {
        std::vector<PyNode> out;
        for (int r : p->roots) out.push_back({p, r});
        return out;
      }, "The requested tasks' nodes, in request order; each has .children.")
      .def("chain", &chop::Plan::chain, py::arg("action"),
           "The chain from action i up to its requested task: '(!move a b)', then '(goto b) by goto/drive', ...")
      .def("__len__", [](const chop::Plan& p) { return p.actions.size(); })
      .def("__iter__", [](const std::shared_ptr<chop::Plan>& p) {
        py::list out;
        for (std::size_t i = 0; i < p->actions.size(); ++i) out.append(py::cast(action_of(p, i)));
        return py::iter(out);
      })
      .def("__str__", [](const chop::Plan& p) {
        std::string out;
        for (const auto& a : p.actions) out += a + "\n";
        return out;
      })
      .def("__repr__", [](const chop::Plan& p) {
        return "<chop.Plan " + std::to_string(p.actions.size()) + " actions, cost " + std::string(py::repr(py::float_(p.cost))) + ">";
      });

  py::class_<chop::Stats>(m, "Stats", "Search statistics.")
      .def_readonly("nodes", &chop::Stats::nodes)
      .def_readonly("backtracks", &chop::Stats::backtracks)
      .def_readonly("satisfier_checks", &chop::Stats::satisfier_checks)
      .def_readonly("max_depth", &chop::Stats::max_depth)
      .def_readonly("seconds", &chop::Stats::seconds)
      .def_readonly("pruned", &chop::Stats::pruned)
      .def_readonly("bound_improvements", &chop::Stats::bound_improvements);

  py::class_<chop::ScheduledTask>(m, "ScheduledTask", "A requested task in a schedule: when it starts, finishes, and how long its requester waited.")
      .def_readonly("request", &chop::ScheduledTask::request, "Its position in the problem's task list, 0-based.")
      .def_readonly("task", &chop::ScheduledTask::task)
      .def_readonly("category", &chop::ScheduledTask::category)
      .def_readonly("rank", &chop::ScheduledTask::rank)
      .def_readonly("position", &chop::ScheduledTask::position, "1-based place in execution order.")
      .def_readonly("duration", &chop::ScheduledTask::duration)
      .def_readonly("start", &chop::ScheduledTask::start)
      .def_readonly("finish", &chop::ScheduledTask::finish)
      .def_readonly("waiting", &chop::ScheduledTask::waiting, "From the request (time 0) until the task is done.")
      .def_readonly("steps", &chop::ScheduledTask::steps, "Its actions' indices in the plan.")
      .def("__repr__", [](const chop::ScheduledTask& t) {
        return "<chop.ScheduledTask " + t.task + " start " + std::string(py::repr(py::float_(t.start))) + " finish " +
               std::string(py::repr(py::float_(t.finish))) + ">";
      });

  py::class_<chop::TaskSchedule::Total>(m, "CategoryTotal", "A category's total waiting in a schedule.")
      .def_readonly("category", &chop::TaskSchedule::Total::category)
      .def_readonly("rank", &chop::TaskSchedule::Total::rank)
      .def_readonly("tasks", &chop::TaskSchedule::Total::tasks)
      .def_readonly("waiting", &chop::TaskSchedule::Total::waiting);

  py::class_<PySchedule>(m, "TaskSchedule", "The requested tasks of one plan in one order, with their times; iterable over its tasks.")
      .def_property_readonly("order", [](const PySchedule& s) { return s.schedule.order; }, "'priority', 'optimal', 'spt', 'request' or 'jshop2'.")
      .def_property_readonly("plan", [](const PySchedule& s) { return s.plan; }, "The index in result.plans of the plan it belongs to.")
      .def_property_readonly("planned", [](const PySchedule& s) { return s.schedule.planned; }, "False: this order has no plan (times from the table).")
      .def_property_readonly("tasks", [](const PySchedule& s) { return s.schedule.tasks; }, "In execution order.")
      .def_property_readonly("totals", [](const PySchedule& s) { return s.schedule.totals; })
      .def_property_readonly("total_waiting", [](const PySchedule& s) { return s.schedule.total_waiting; })
      .def_property_readonly("makespan", [](const PySchedule& s) { return s.schedule.makespan; })
      .def("__len__", [](const PySchedule& s) { return s.schedule.tasks.size(); })
      .def("__iter__", [](const PySchedule& s) { return py::iter(py::cast(s.schedule.tasks)); })
      .def("__repr__", [](const PySchedule& s) {
        return "<chop.TaskSchedule " + s.schedule.order + ", " + std::to_string(s.schedule.tasks.size()) + " tasks, total waiting " +
               std::string(py::repr(py::float_(s.schedule.total_waiting))) + ">";
      });

  py::class_<chop::Diagnostic>(m, "Diagnostic", "A warning or error with its place: file, line, column, message, rendered.")
      .def_readonly("severity", &chop::Diagnostic::severity)
      .def_readonly("file", &chop::Diagnostic::file)
      .def_readonly("line", &chop::Diagnostic::line)
      .def_readonly("column", &chop::Diagnostic::column)
      .def_readonly("message", &chop::Diagnostic::message)
      .def_readonly("context", &chop::Diagnostic::context)
      .def_readonly("rendered", &chop::Diagnostic::rendered)
      .def("__str__", [](const chop::Diagnostic& d) { return d.rendered; });

  py::class_<PyResult>(m, "Result",
                       "What Session.plan returns: plans, status ('complete', 'time_limit', 'node_limit', 'depth_limit', 'incomplete', 'memory_limit'), stats; "
                       "with priorities, the schedules. str() is the text `chop plan` prints.")
      .def_property_readonly("plans", [](const PyResult& r) { return r.plans; })
      .def_property_readonly("status", [](const PyResult& r) { return status_name(r.status); })
      .def_readonly("stats", &PyResult::stats)
      .def_readonly("optimal", &PyResult::optimal, "optimize_cost: the plans are proven the cheapest.")
      .def_property_readonly(
          "schedule", [](const PyResult& r) -> std::optional<PySchedule> {
            if (r.schedules.empty()) return std::nullopt;
            return r.schedules.front();
          },
          "With priorities: the first plan's schedule in the order planned (None otherwise).")
      .def_property_readonly("schedules", [](const PyResult& r) { return r.schedules; },
                             "With priorities: every schedule of every plan (see TaskSchedule.order and .plan).")
      .def_readonly("schedule_text", &PyResult::schedule_text, "compare=True: the table `chop plan --schedule` prints.")
      .def_readonly("notes", &PyResult::notes)
      .def_readonly("failures", &PyResult::failures, "With priorities: problem parts that have no order with a plan, and why.")
      .def_readonly("warnings", &PyResult::warnings)
      .def("__len__", [](const PyResult& r) { return r.plans.size(); })
      .def("__bool__", [](const PyResult& r) { return !r.plans.empty(); })
      .def("__iter__", [](const PyResult& r) { return py::iter(py::cast(r.plans)); })
      .def("__str__", &jshop2_text)
      .def("__repr__", [](const PyResult& r) {
        return "<chop.Result " + std::to_string(r.plans.size()) + " plan(s), " + status_name(r.status) + ">";
      });

  py::class_<PySession>(m, "Session", R"doc(A planning session: load a JSHOP2 domain and problems, register user
functions, plan.

    s = chop.Session()
    s.load_domain("domain.jshop")
    s.load_problem("problem.jshop")
    result = s.plan()                 # the first plan
    for action in result.plans[0].actions:
        print(action.name, action.args, action.cost)
    print(result)                     # exactly what `chop plan` prints

Bad input raises chop.Error with .file, .line, .column and .message. Planning
releases the GIL: other Python threads keep running.)doc")
      .def(py::init<>())
      .def("load_domain", &PySession::load_domain, py::arg("path"), "Loads a JSHOP2 domain file.")
      .def(
          "load_domain_text",
          [](PySession& s, const std::string& text, const std::string& name) { without_gil(s.pending, [&] { s.session.load_domain_text(name, text); }); },
          py::arg("text"), py::arg("name") = "domain", "Loads a domain from its text; `name` stands for the file in error messages.")
      .def("load_problem", &PySession::load_problem, py::arg("path"), "Loads a JSHOP2 problem file (defproblem or make-problem).")
      .def(
          "load_problem_text",
          [](PySession& s, const std::string& text, const std::string& name) { without_gil(s.pending, [&] { s.session.load_problem_text(name, text); }); },
          py::arg("text"), py::arg("name") = "problem")
      .def_property_readonly("problem_count", [](PySession& s) { return s.session.problem_count(); })
      .def_property_readonly("warnings", [](PySession& s) { return s.session.warnings(); }, "Warnings collected while loading.")
      .def(
          "function", [](PySession& s, const std::string& name, py::function fn) { define_function(s.session.functions(), s.pending, name, std::move(fn)); },
          py::arg("name"), py::arg("fn"),
          "Registers fn for (call name args...): it gets the arguments (str for symbols, float for numbers, list for lists, [] for nil) "
          "and returns None or False for false, True, a number, a str or a list. An exception it raises fails the plan with chop.Error "
          "naming the task and the place in the domain, the exception as __cause__.")
      .def(
          "comparator",
          [](PySession& s, const std::string& name, py::function fn) { define_comparator(s.session.functions(), s.pending, name, std::move(fn)); },
          py::arg("name"), py::arg("fn"),
          "Registers fn(a, b) for (:sort-by ?v name ...): negative, zero or positive, like Java's compare.")
      .def("plan", &PySession::plan, py::arg("max_plans") = 1, py::arg("time_limit") = py::none(), py::arg("node_limit") = py::none(),
           py::arg("max_depth") = 1'000'000, py::arg("optimize_cost") = false, py::kw_only(), py::arg("priorities") = py::none(),
           py::arg("order") = "table", py::arg("durations") = "table", py::arg("compare") = false, py::arg("problem") = 0,
           R"doc(Plans the problem (the first loaded, or `problem`).

max_plans: how many plans (None or 0: all). time_limit (seconds), node_limit,
max_depth: limits (None: none); when one is hit, result.status says which.
optimize_cost: the max_plans cheapest plans, cheapest first.

priorities: a priority table (a path, its text, or a dict
{"emergency": (1, {"emergency_fall": 5}), ...}): the requested tasks are planned
one after another by category rank, then shorter execution time, as
`chop plan --priorities` does; result.schedule then has every task's start,
finish and waiting. order="optimal": inside each category, the order with the
least total waiting. durations="cost": time tasks by their actions' costs.
compare=True: also the request-order and plain JSHOP2 schedules and
result.schedule_text, as `chop plan --schedule` prints it.

Releases the GIL while it plans.)doc");

  // ---- executive
  py::class_<chop::Action>(m, "ExecAction", "The action the robot is to run now: id, text, name, args, cost, duration, request, start.")
      .def_readonly("id", &chop::Action::id)
      .def_readonly("text", &chop::Action::text)
      .def_readonly("name", &chop::Action::name)
      .def_readonly("args", &chop::Action::args)
      .def_readonly("cost", &chop::Action::cost)
      .def_readonly("duration", &chop::Action::duration)
      .def_readonly("request", &chop::Action::request)
      .def_readonly("start", &chop::Action::start)
      .def_readonly("robot", &chop::Action::robot, "The robot that runs it; '' with one implicit robot.")
      .def("__str__", [](const chop::Action& a) { return a.text; })
      .def("__repr__", [](const chop::Action& a) { return "<chop.ExecAction " + std::to_string(a.id) + " " + a.text + ">"; });

  py::class_<chop::RequestInfo>(m, "Request", "A request the executive has: id, task, category, rank, state, arrival, start, finish, reason...")
      .def_readonly("id", &chop::RequestInfo::id)
      .def_readonly("task", &chop::RequestInfo::task)
      .def_readonly("category", &chop::RequestInfo::category)
      .def_readonly("rank", &chop::RequestInfo::rank)
      .def_readonly("table_time", &chop::RequestInfo::table_time)
      .def_property_readonly("state", [](const chop::RequestInfo& r) { return chop::to_string(r.state); },
                             "'waiting', 'running', 'done', 'impossible' or 'cancelled'.")
      .def_readonly("arrival", &chop::RequestInfo::arrival)
      .def_readonly("start", &chop::RequestInfo::start)
      .def_readonly("finish", &chop::RequestInfo::finish)
      .def_readonly("reason", &chop::RequestInfo::reason)
      .def_readonly("actions", &chop::RequestInfo::actions)
      .def_readonly("failures", &chop::RequestInfo::failures)
      .def_readonly("preemptions", &chop::RequestInfo::preemptions)
      .def_readonly("deadline", &chop::RequestInfo::deadline, "When it should be done by; -1: no deadline.")
      .def_readonly("robot", &chop::RequestInfo::robot, "With several robots: the one it is given to now ('' when none).")
      .def_readonly("robots", &chop::RequestInfo::robots, "With several robots: those that ran its actions.")
      .def_readonly("pinned", &chop::RequestInfo::pinned, "With several robots: the only one that may serve it, if submitted so.")
      .def("__repr__", [](const chop::RequestInfo& r) { return "<chop.Request " + std::to_string(r.id) + " " + r.task + " " + chop::to_string(r.state) + ">"; });

  py::class_<chop::Event>(m, "Event", "A line of the executive's log: seq, time, kind, request (-1: none), text.")
      .def_readonly("seq", &chop::Event::seq)
      .def_readonly("time", &chop::Event::time)
      .def_readonly("kind", &chop::Event::kind)
      .def_readonly("request", &chop::Event::request)
      .def_readonly("text", &chop::Event::text)
      .def_readonly("robot", &chop::Event::robot, "With several robots: the robot concerned ('' when none).")
      .def("__repr__", [](const chop::Event& e) { return "<chop.Event " + std::to_string(e.seq) + " " + e.kind + ": " + e.text + ">"; });

  py::class_<chop::ScheduleRow>(m, "ScheduleRow", "A request in the executive's schedule with its times; projected: forecast from the plan.")
      .def_readonly("request", &chop::ScheduleRow::request)
      .def_readonly("task", &chop::ScheduleRow::task)
      .def_readonly("category", &chop::ScheduleRow::category)
      .def_readonly("rank", &chop::ScheduleRow::rank)
      .def_property_readonly("state", [](const chop::ScheduleRow& r) { return chop::to_string(r.state); })
      .def_readonly("arrival", &chop::ScheduleRow::arrival)
      .def_readonly("start", &chop::ScheduleRow::start)
      .def_readonly("finish", &chop::ScheduleRow::finish)
      .def_readonly("response", &chop::ScheduleRow::response)
      .def_readonly("projected", &chop::ScheduleRow::projected)
      .def_readonly("reason", &chop::ScheduleRow::reason)
      .def_readonly("actions", &chop::ScheduleRow::actions)
      .def_readonly("failures", &chop::ScheduleRow::failures)
      .def_readonly("preemptions", &chop::ScheduleRow::preemptions)
      .def_readonly("deadline", &chop::ScheduleRow::deadline, "When it should be done by; -1: no deadline.")
      .def_readonly("met", &chop::ScheduleRow::met, "Done by its deadline.")
      .def_readonly("missed", &chop::ScheduleRow::missed, "Done after its deadline, or still open past it.")
      .def_readonly("lateness", &chop::ScheduleRow::lateness, "finish - deadline (negative: early).")
      .def_readonly("robots", &chop::ScheduleRow::robots, "With several robots: those that worked on it.")
      .def_readonly("robot", &chop::ScheduleRow::robot, "With several robots: the one it is given to, while unfinished.");

  py::class_<chop::Schedule>(m, "Schedule", "The executive's schedule: rows (in arrival order) and totals.")
      .def_property_readonly("policy", [](const chop::Schedule& s) { return chop::to_string(s.policy); })
      .def_readonly("rows", &chop::Schedule::rows)
      .def_readonly("requests", &chop::Schedule::requests)
      .def_readonly("done", &chop::Schedule::done)
      .def_readonly("impossible", &chop::Schedule::impossible)
      .def_readonly("cancelled", &chop::Schedule::cancelled)
      .def_readonly("unfinished", &chop::Schedule::unfinished)
      .def_readonly("total_response", &chop::Schedule::total_response)
      .def_readonly("mean_response", &chop::Schedule::mean_response)
      .def_readonly("max_response", &chop::Schedule::max_response)
      .def_readonly("makespan", &chop::Schedule::makespan)
      .def_readonly("retired", &chop::Schedule::retired, "Finished requests no longer held (not in rows; the totals count them).")
      .def_readonly("deadlines", &chop::Schedule::deadlines)
      .def_readonly("met", &chop::Schedule::met)
      .def_readonly("missed", &chop::Schedule::missed)
      .def_readonly("total_lateness", &chop::Schedule::total_lateness)
      .def("__iter__", [](const chop::Schedule& s) { return py::iter(py::cast(s.rows)); })
      .def("__len__", [](const chop::Schedule& s) { return s.rows.size(); });

  py::class_<chop::PlannedStep>(m, "PlannedStep", "A step of the executive's current plan: action, request, cost, duration, running.")
      .def_readonly("action", &chop::PlannedStep::action)
      .def_readonly("request", &chop::PlannedStep::request)
      .def_readonly("cost", &chop::PlannedStep::cost)
      .def_readonly("duration", &chop::PlannedStep::duration)
      .def_readonly("running", &chop::PlannedStep::running)
      .def_readonly("robot", &chop::PlannedStep::robot, "With several robots: the robot that will run it.");

  py::class_<chop::TaskKind>(m, "TaskKind", "A task the robot can be asked to do: name, arity, category, rank, table_time.")
      .def_readonly("name", &chop::TaskKind::name)
      .def_readonly("arity", &chop::TaskKind::arity)
      .def_readonly("category", &chop::TaskKind::category)
      .def_readonly("rank", &chop::TaskKind::rank)
      .def_readonly("table_time", &chop::TaskKind::table_time);

  using OptTime = std::optional<double>;
  using Strings = std::vector<std::string>;
  py::class_<PyExecutive>(m, "Executive", R"doc(chop's executive, for a robot's control loop.

    ex = chop.Executive()
    ex.load_domain("domain.jshop"); ex.load_problem("problem.jshop")
    ex.load_priorities("home.priorities")
    ex.start()
    ex.submit("(emergency_fall grandma)")
    while (action := ex.next_action()) is not None:
        if robot.run(action.name, action.args):
            ex.done(action.id)
        else:
            ex.failed(action.id, add=["(blocked kitchen)"])

Requests arrive at any time; between actions the executive replans from the world
as it is, ordered by the priority table; emergencies preempt at the next action
boundary. Every call that changes it takes an optional `time` in seconds (the
executive's own clock when left out): the same calls at the same times give the
same log as `chop run`. Calls that plan release the GIL. Not thread-safe: call it
from one thread at a time. Bad input raises chop.Error; a call that does not fit
the state (an unknown id, done() for an action not running) raises chop.StateError.)doc")
      .def(py::init<>())
      .def("load_domain", [](PyExecutive& e, const py::object& p) {
        std::string s = py::str(py::module_::import("os").attr("fspath")(p));
        e.call([&] { e.ex.load_domain_file(s); });
      }, py::arg("path"))
      .def("load_domain_text", [](PyExecutive& e, const std::string& text, const std::string& name) { e.call([&] { e.ex.load_domain_text(name, text); }); },
           py::arg("text"), py::arg("name") = "domain")
      .def("load_problem", [](PyExecutive& e, const py::object& p) {
        std::string s = py::str(py::module_::import("os").attr("fspath")(p));
        e.call([&] { e.ex.load_problem_file(s); });
      }, py::arg("path"), "The problem's first state is the initial world; its tasks become requests at time 0.")
      .def("load_problem_text", [](PyExecutive& e, const std::string& text, const std::string& name) { e.call([&] { e.ex.load_problem_text(name, text); }); },
           py::arg("text"), py::arg("name") = "problem")
      .def("load_priorities", [](PyExecutive& e, const py::object& p) {
        std::string s = py::str(py::module_::import("os").attr("fspath")(p));
        e.call([&] { e.ex.load_priorities_file(s); });
      }, py::arg("path"), "'(defpriorities name (:category c rank (task time)...)...)'.")
      .def("load_priorities_text", [](PyExecutive& e, const std::string& text, const std::string& name) { e.call([&] { e.ex.load_priorities_text(name, text); }); },
           py::arg("text"), py::arg("name") = "priorities")
      .def("load_durations", [](PyExecutive& e, const py::object& p) {
        std::string s = py::str(py::module_::import("os").attr("fspath")(p));
        e.call([&] { e.ex.load_durations_file(s); });
      }, py::arg("path"), "'(defdurations name (!operator time)...)'; other actions last their cost.")
      .def("load_durations_text", [](PyExecutive& e, const std::string& text, const std::string& name) { e.call([&] { e.ex.load_durations_text(name, text); }); },
           py::arg("text"), py::arg("name") = "durations")
      .def("function", [](PyExecutive& e, const std::string& name, py::function fn) { define_function(e.ex.functions(), e.pending, name, std::move(fn)); },
           py::arg("name"), py::arg("fn"), "Like Session.function; before start().")
      .def("comparator", [](PyExecutive& e, const std::string& name, py::function fn) { define_comparator(e.ex.functions(), e.pending, name, std::move(fn)); },
           py::arg("name"), py::arg("fn"), "Like Session.comparator; before start().")
      .def(
          "start",
          [](PyExecutive& e, const std::string& policy, const std::string& order, int preempt_rank, bool submit_problem_tasks, bool keep_log,
             bool replan_every_action, uint64_t node_limit, OptTime time_limit, uint64_t max_depth, std::size_t keep_finished,
             const std::string& robot_predicate) {
            auto o = executive_options(policy, order, preempt_rank, submit_problem_tasks, keep_log, replan_every_action, node_limit, time_limit, max_depth,
                                       keep_finished, robot_predicate);
            e.call_checked([&] { e.ex.start(o); });
          },
          py::kw_only(), py::arg("policy") = "priority", py::arg("order") = "table", py::arg("preempt_rank") = 1, py::arg("submit_problem_tasks") = true,
          py::arg("keep_log") = true, py::arg("replan_every_action") = false, py::arg("node_limit") = 200'000, py::arg("time_limit") = py::none(),
          py::arg("max_depth") = 1'000'000, py::arg("keep_finished") = 0, py::arg("robot_predicate") = "robot",
          "Checks what was loaded and starts the clock. The robots are the objects of the initial state's (robot NAME) atoms "
          "(robot_predicate names another); without them there is one implicit robot. policy: 'priority', 'arrival' or 'jshop2' "
          "(one robot), 'priority', 'quickest-finish' or 'one-robot' (several); order: 'table' or 'optimal'; "
          "categories of rank <= preempt_rank preempt (0: none); node_limit, time_limit, max_depth: limits of each planner call; "
          "keep_finished: finished requests held beyond this many are retired (0: all are held).")
      .def_property_readonly("started", [](PyExecutive& e) { return e.ex.started(); })
      .def_property_readonly("warnings", [](PyExecutive& e) { return e.ex.warnings(); })
      .def("submit", [](PyExecutive& e, const std::string& task, OptTime time, const std::string& source, OptTime deadline, const std::string& robot) {
             return e.call_checked([&] { return e.ex.submit(task, time, source, deadline, robot); });
           },
           py::arg("task"), py::kw_only(), py::arg("time") = py::none(), py::arg("source") = "request", py::arg("deadline") = py::none(),
           py::arg("robot") = "",
           "A request arrives, e.g. '(emergency_fall grandma)'; returns its id. deadline: when it should be done by, on the "
           "executive's clock; robot (several robots): only that robot may serve it. Raises chop.Error for a task that is not "
           "ground or unknown, or a negative deadline.")
      .def("cancel", [](PyExecutive& e, uint32_t request, OptTime time) { return e.call_checked([&] { return e.ex.cancel(request, time); }); },
           py::arg("request"), py::kw_only(), py::arg("time") = py::none(), "Cancels a request; False when it had already finished.")
      .def("next_action", [](PyExecutive& e, const std::string& robot, OptTime time) { return e.call_checked([&] { return e.ex.next_action(robot, time); }); },
           py::arg("robot") = "", py::kw_only(), py::arg("time") = py::none(),
           "The action to run now (an ExecAction), or None when there is nothing to do; the running one again while it runs. May plan. "
           "With several robots, name the robot (chop.StateError 'robot_needed' otherwise, 'unknown_robot' for a name that is none of them).")
      .def("done", [](PyExecutive& e, uint64_t action, OptTime time) { e.call_checked([&] { e.ex.done(action, time); }); }, py::arg("action"), py::kw_only(),
           py::arg("time") = py::none(), "The running action finished as planned: its effects now hold.")
      .def(
          "failed",
          [](PyExecutive& e, uint64_t action, const Strings& add, const Strings& remove, OptTime time, const std::string& why) {
            e.call_checked([&] { e.ex.failed(action, world_change(add, remove), time, why); });
          },
          py::arg("action"), py::kw_only(), py::arg("add") = Strings{}, py::arg("delete") = Strings{}, py::arg("time") = py::none(), py::arg("why") = "",
          "The running action failed: its effects do not hold; the atoms in add/delete ('(blocked kitchen)') change the world.")
      .def(
          "update_world",
          [](PyExecutive& e, const Strings& add, const Strings& remove, OptTime time, const std::string& source, const std::string& robot) {
            e.call_checked([&] { e.ex.update_world(world_change(add, remove), time, source, robot); });
          },
          py::kw_only(), py::arg("add") = Strings{}, py::arg("delete") = Strings{}, py::arg("time") = py::none(), py::arg("source") = "world",
          py::arg("robot") = "", "The sensors saw the world change (robot: whose sensors, for the log); the next action boundary replans.")
      .def(
          "set_in_service",
          [](PyExecutive& e, const std::string& robot, bool in_service, OptTime time) {
            e.call_checked([&] { e.ex.set_in_service(robot, in_service, time); });
          },
          py::arg("robot"), py::arg("in_service"), py::kw_only(), py::arg("time") = py::none(),
          "Takes a robot out of service (False) or puts it back (True): out of service it is given nothing, the others share its "
          "requests, and what only it can do waits for it.")
      .def("in_service", [](PyExecutive& e, const std::string& robot) { return e.call([&] { return e.ex.in_service(robot); }); }, py::arg("robot"),
           "Whether the robot is in service.")
      .def("note", [](PyExecutive& e, const std::string& text, OptTime time) { e.call_checked([&] { e.ex.note(text, time); }); }, py::arg("text"), py::kw_only(),
           py::arg("time") = py::none(), "A line of your own in the log.")
      .def_property_readonly("running", [](PyExecutive& e) { return e.call([&] { return e.ex.running(); }); },
                             "The action running now, or None; with several robots, the one given out first of those running.")
      .def("running_action", [](PyExecutive& e, const std::string& robot) { return e.call([&] { return e.ex.running(robot); }); }, py::arg("robot"),
           "That robot's running action, or None.")
      .def("running_actions", [](PyExecutive& e) { return e.call([&] { return e.ex.running_actions(); }); }, "Every robot's running action.")
      .def_property_readonly("robots", [](PyExecutive& e) { return e.ex.robots(); }, "The robots' names; [] with one implicit robot.")
      .def("requests", [](PyExecutive& e) { return e.call([&] { return e.ex.requests(); }); })
      .def("request", [](PyExecutive& e, uint32_t id) { return e.call([&] { return e.ex.request(id); }); }, py::arg("id"))
      .def("schedule", [](PyExecutive& e) { return e.call([&] { return e.ex.schedule(); }); }, "Every request with its times; unfinished ones forecast.")
      .def("plan", [](PyExecutive& e) { return e.call([&] { return e.ex.plan(); }); }, "The remaining steps of the current plan.")
      .def("world", [](PyExecutive& e) { return e.call([&] { return e.ex.world(); }); }, "The atoms that hold now.")
      .def("events", [](PyExecutive& e) { return e.call([&] { return e.ex.log(); }); }, "The log so far (with keep_log).")
      .def("task_kinds", [](PyExecutive& e) { return e.call([&] { return e.ex.task_kinds(); }); })
      .def_property_readonly("idle", [](PyExecutive& e) { return e.ex.idle(); }, "No action running and no request unfinished.")
      .def_property_readonly("now", [](PyExecutive& e) { return e.ex.now(); }, "The executive's clock, in seconds since start().")
      .def(
          "subscribe",
          [](PyExecutive& e, py::function fn) {
            auto callable = std::make_shared<Callable>(std::move(fn));
            Pending pending = e.pending;
            return e.ex.subscribe([callable, pending](const chop::Event& ev) {
              py::gil_scoped_acquire gil;
              try {
                callable->fn(ev);
              } catch (py::error_already_set& err) {
                if (!pending->exception) pending->exception = err.value();
              }
            });
          },
          py::arg("handler"),
          "Calls handler(event) for each event as it happens, inside the call that caused it; returns the subscription id. "
          "An exception it raises is raised by that call once the executive is done with it.")
      .def("unsubscribe", [](PyExecutive& e, uint64_t id) { e.ex.unsubscribe(id); }, py::arg("subscription"));

  py::class_<chop::Simulation::Result>(m, "SimulationResult", "One policy's run: policy, log, schedule, replans, stopped.")
      .def_property_readonly("policy", [](const chop::Simulation::Result& r) { return chop::to_string(r.policy); })
      .def_readonly("log", &chop::Simulation::Result::log)
      .def_readonly("schedule", &chop::Simulation::Result::schedule)
      .def_readonly("replans", &chop::Simulation::Result::replans)
      .def_readonly("stopped", &chop::Simulation::Result::stopped);

  struct PySimulation {
    chop::Simulation sim;
    Pending pending = std::make_shared<PendingError>();
  };
  auto load = [](void (chop::Simulation::*f)(const std::string&)) {
    return [f](PySimulation& s, const py::object& p) {
      std::string path = py::str(py::module_::import("os").attr("fspath")(p));
      without_gil(s.pending, [&] { (s.sim.*f)(path); });
    };
  };
  py::class_<PySimulation>(m, "Simulation", R"doc(`chop run`: the executive over a list of timed events in simulated time,
under each policy asked for.

    sim = chop.Simulation()
    sim.load_domain(...); sim.load_problem(...); sim.load_priorities(...)
    sim.load_events("morning.events")
    results = sim.run()               # priority, arrival, jshop2
    print(sim.report("text"))         # what `chop run` prints)doc")
      .def(py::init<>())
      .def("load_domain", load(&chop::Simulation::load_domain_file), py::arg("path"))
      .def("load_problem", load(&chop::Simulation::load_problem_file), py::arg("path"))
      .def("load_priorities", load(&chop::Simulation::load_priorities_file), py::arg("path"))
      .def("load_durations", load(&chop::Simulation::load_durations_file), py::arg("path"))
      .def("load_events", load(&chop::Simulation::load_events_file), py::arg("path"), "'(defevents name domain (at time what)...)'.")
      .def("function", [](PySimulation& s, const std::string& name, py::function fn) { define_function(s.sim.functions(), s.pending, name, std::move(fn)); },
           py::arg("name"), py::arg("fn"))
      .def("comparator", [](PySimulation& s, const std::string& name, py::function fn) { define_comparator(s.sim.functions(), s.pending, name, std::move(fn)); },
           py::arg("name"), py::arg("fn"))
      .def_property_readonly("warnings", [](PySimulation& s) { return s.sim.warnings(); })
      .def(
          "run",
          [](PySimulation& s, const Strings& policies, const std::string& order, int preempt_rank, bool replan_every_action, uint64_t node_limit,
             OptTime time_limit, uint64_t max_depth) {
            auto o = executive_options("priority", order, preempt_rank, true, true, replan_every_action, node_limit, time_limit, max_depth);
            std::vector<chop::ExecPolicy> ps;
            for (const auto& p : policies) ps.push_back(policy_of(p));
            return without_gil(s.pending, [&] { return s.sim.run(o, ps); });
          },
          py::arg("policies") = Strings{}, py::kw_only(), py::arg("order") = "table", py::arg("preempt_rank") = 1,
          py::arg("replan_every_action") = false, py::arg("node_limit") = 200'000, py::arg("time_limit") = py::none(), py::arg("max_depth") = 1'000'000,
          "Runs every policy (none given: priority, arrival, jshop2 with one robot; priority, one-robot, quickest-finish with several); "
          "the first is the one report() shows in detail.")
      .def("report", [](PySimulation& s, const std::string& format) { return without_gil(s.pending, [&] { return s.sim.report(format); }); },
           py::arg("format") = "text", "The last run as `chop run` prints it: 'text', 'json' or 'html'.");
}
