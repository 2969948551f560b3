#include "exec/events.h"

#include <algorithm>
#include <cmath>

#include "lang/printer.h"

namespace chop::exec {

namespace {

using lang::TermId;
using sexpr::NodeRef;

using sexpr::expected;
using sexpr::is_name;
using sexpr::missing;

bool is_plain_list(const NodeRef& n) { return n.is_list() && !n.is_dotted(); }

std::string time_text(double t) {
  std::string s = lang::format_number(t);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

class EventsReader {
public:
  explicit EventsReader(lang::TermStore& terms) : terms_(terms) {}

  // A ground term: a symbol, a number, or a list of ground terms.
  TermId term(const NodeRef& n) {
    if (n.is_number()) return terms_.number(n.number());
    if (n.is_symbol()) {
      if (n.is_symbol("nil")) return lang::TermStore::kNil;
      if (!is_name(n)) expected(n, "a constant (events hold no variables or keywords)");
      return terms_.symbol(terms_.symbols().intern(n.folded()));
    }
    if (n.is_dotted()) expected(n, "a list without a dotted tail");
    std::vector<TermId> items;
    for (const NodeRef& c : n.children()) items.push_back(term(c));
    return terms_.list(items);
  }

  // (pred args...)
  TermId atom(const NodeRef& n, const char* what) {
    if (!is_plain_list(n) || n.size() == 0) expected(n, std::string(what) + " '(predicate args...)'");
    if (!is_name(n[0]) || n[0].text()[0] == '!') expected(n[0], "a predicate name");
    return term(n);
  }

  // (add atoms...) or (del atoms...), any number of each, in any order.
  void changes(const NodeRef& list, std::size_t from, WorldChange& out) {
    for (std::size_t i = from; i < list.size(); ++i) {
      NodeRef c = list[i];
      if (!is_plain_list(c) || c.size() == 0 || !(c[0].is_symbol("add") || c[0].is_symbol("del")))
        expected(c, "'(add atoms...)' or '(del atoms...)'");
      bool add = c[0].is_symbol("add");
      for (std::size_t k = 1; k < c.size(); ++k) (add ? out.add : out.del).push_back(atom(c[k], "an atom"));
    }
  }

  Event event(const NodeRef& n) {
    if (!is_plain_list(n) || n.size() == 0) expected(n, "an event '(at time what)'");
    if (!n[0].is_symbol("at")) expected(n[0], "'at'");
    Event e;
    e.pos = n.pos();
    if (n.size() < 2) missing(n, "the time of the event");
    NodeRef time = n[1];
    if (!time.is_number() || !(time.number() >= 0) || !std::isfinite(time.number())) expected(time, "a time (a number, 0 or more)");
    e.time = time.number();
    if (n.size() < 3) missing(n, "a request, '(fails ...)' or '(change ...)'");
    NodeRef what = n[2];
    if (!is_plain_list(what) || what.size() == 0) expected(what, "a request '(task args...)', '(fails !operator ...)' or '(change ...)'");
    NodeRef head = what[0];
    if (head.is_symbol("fails")) {
      e.kind = EventKind::FAIL;
      if (what.size() < 2) missing(what, "the name of the operator that fails");
      NodeRef op = what[1];
      if (!is_name(op) || op.text()[0] != '!') expected(op, "an operator name '!name'");
      e.op = terms_.symbols().intern(op.folded());
      changes(what, 2, e.change);
    } else if (head.is_symbol("change")) {
      e.kind = EventKind::CHANGE;
      if (what.size() < 2) missing(what, "'(add atoms...)' or '(del atoms...)'");
      changes(what, 1, e.change);
    } else {
      if (!is_name(head)) expected(head, "a task name, 'fails' or 'change'");
      e.kind = EventKind::REQUEST;
      e.task = term(what);
    }
    options(n, e);
    return e;
  }

  // What may follow the event's subject: `:deadline D` once, for a request only;
  // `:robot NAME` once.
  void options(const NodeRef& n, Event& e) {
    for (std::size_t i = 3; i < n.size(); i += 2) {
      NodeRef key = n[i];
      bool may_have_deadline = e.kind == EventKind::REQUEST && e.deadline < 0;
      bool may_name_robot = e.robot == 0;
      if (may_name_robot && key.is_symbol(":robot")) {
        if (i + 1 >= n.size()) missing(n, "the robot's name after ':robot'");
        NodeRef name = n[i + 1];
        if (!name.is_symbol() || !is_name(name)) expected(name, "a robot's name");
        e.robot = terms_.symbol(terms_.symbols().intern(name.folded()));
        e.robot_pos = name.pos();
        continue;
      }
      if (!may_have_deadline || !key.is_symbol(":deadline")) {
        std::string what = may_have_deadline && may_name_robot ? "':deadline time', ':robot name' or ')' closing the request at time " + time_text(e.time)
                           : may_have_deadline                 ? "':deadline time' or ')' closing the request at time " + time_text(e.time)
                           : may_name_robot                    ? "':robot name' or ')' closing the " + std::string(e.kind == EventKind::REQUEST ? "request" : "event") + " at time " + time_text(e.time)
                                                               : "')' closing the " + std::string(e.kind == EventKind::REQUEST ? "request" : "event") + " at time " + time_text(e.time);
        expected(key, what);
      }
      if (i + 1 >= n.size()) missing(n, "the time of the deadline after ':deadline'");
      NodeRef due = n[i + 1];
      if (!due.is_number() || !std::isfinite(due.number())) expected(due, "a deadline (the time the request should be done by)");
      if (due.number() < e.time) expected(due, "a deadline at or after the request's arrival at " + time_text(e.time));
      e.deadline = due.number();
    }
  }

private:
  lang::TermStore& terms_;
};

const NodeRef& top_form(const sexpr::Tree& tree, std::vector<NodeRef>& forms, const char* keyword, const std::string& shape) {
  forms = tree.forms();
  if (forms.empty()) diag::fail(diag::SourcePos{tree.file(), 0}, "expected '" + shape + "', found the end of the file");
  const NodeRef& form = forms[0];
  if (!is_plain_list(form) || form.size() == 0) expected(form, "'" + shape + "'");
  if (!form[0].is_symbol(keyword)) expected(form[0], std::string("'") + keyword + "'");
  if (forms.size() > 1) expected(forms[1], std::string("the end of the file after the ") + (keyword[3] == 'e' ? "events" : "durations"));
  return form;
}

}  // namespace

EventsFile read_events(const sexpr::Tree& tree, lang::TermStore& terms) {
  std::vector<NodeRef> forms;
  const NodeRef& form = top_form(tree, forms, "defevents", "(defevents name domain (at time what)...)");
  EventsFile f;
  f.pos = form.pos();
  if (form.size() < 2) missing(form, "a name for the events");
  if (!is_name(form[1])) expected(form[1], "a name for the events");
  f.name = form[1].folded();
  if (form.size() < 3) missing(form, "the name of the domain");
  if (!is_name(form[2])) expected(form[2], "the name of the domain");
  f.domain = form[2].folded();
  EventsReader r(terms);
  for (std::size_t i = 3; i < form.size(); ++i) f.events.push_back(r.event(form[i]));
  std::stable_sort(f.events.begin(), f.events.end(), [](const Event& a, const Event& b) { return a.time < b.time; });
  return f;
}

namespace {

const NodeRef& only_form(const sexpr::Tree& tree, std::vector<NodeRef>& forms, const std::string& what) {
  forms = tree.forms();
  if (forms.empty()) diag::fail(diag::SourcePos{tree.file(), 0}, "expected " + what + ", found the end of the text");
  if (forms.size() > 1) expected(forms[1], "the end of the text after " + what);
  return forms[0];
}

}  // namespace

TermId read_task_text(const lang::Model& model, lang::TermStore& terms, std::string source, std::string text) {
  sexpr::Tree tree = sexpr::read_string(std::move(source), std::move(text));
  std::vector<NodeRef> forms;
  const NodeRef& n = only_form(tree, forms, "a task '(name args...)'");
  if (!is_plain_list(n) || n.size() == 0) expected(n, "a task '(name args...)'");
  if (!is_name(n[0])) expected(n[0], "a task name");
  for (std::size_t i = 1; i < n.size(); ++i)
    if (n[i].is_symbol() && !is_name(n[i])) expected(n[i], "a constant (a request holds no variables or keywords)");
  std::string name = n[0].folded();
  lang::SymbolId sym = terms.symbols().find(name);
  const auto& d = model.domain;
  auto arities = [&](const auto& by_name, const auto& items, std::vector<uint32_t>& out) {
    if (sym == UINT32_MAX) return;
    if (auto it = by_name.find(sym); it != by_name.end())
      for (uint32_t k : it->second) out.push_back(items[k].arity);
  };
  std::vector<uint32_t> takes;
  arities(d.methods_by_name, d.methods, takes);
  arities(d.operators_by_name, d.operators, takes);
  if (takes.empty()) expected(n[0], "a task of domain '" + d.name + "' (no method or operator does '" + name + "')");
  uint32_t given = static_cast<uint32_t>(n.size() - 1);
  if (std::find(takes.begin(), takes.end(), given) == takes.end()) {
    std::sort(takes.begin(), takes.end());
    takes.erase(std::unique(takes.begin(), takes.end()), takes.end());
    std::string counts;
    for (std::size_t i = 0; i < takes.size(); ++i) counts += (i ? (i + 1 == takes.size() ? " or " : ", ") : "") + std::to_string(takes[i]);
    bool one = takes.size() == 1 && takes[0] == 1;
    diag::fail(n.pos(), "expected " + counts + (one ? " argument" : " arguments") + " for task '" + name + "', found " + std::to_string(given));
  }
  return EventsReader(terms).term(n);
}

TermId read_atom_text(lang::TermStore& terms, std::string source, std::string text) {
  sexpr::Tree tree = sexpr::read_string(std::move(source), std::move(text));
  std::vector<NodeRef> forms;
  return EventsReader(terms).atom(only_form(tree, forms, "an atom '(predicate args...)'"), "an atom");
}

EventsFile read_events_file(const std::string& path, lang::TermStore& terms) {
  const sexpr::Tree tree = sexpr::read_file(path);
  EventsFile events = read_events(tree, terms);
  tree.file()->check_unchanged();
  return events;
}

EventsFile read_events_text(std::string name, std::string text, lang::TermStore& terms) {
  return read_events(sexpr::read_string(std::move(name), std::move(text)), terms);
}

void check_event_robots(const EventsFile& events, const lang::TermStore& terms, const std::vector<std::string>& robots) {
  for (const Event& e : events.events) {
    if (e.robot == 0) continue;
    std::string name = lang::term_text(terms, e.robot);
    if (std::find(robots.begin(), robots.end(), name) != robots.end()) continue;
    if (robots.empty()) diag::fail(e.robot_pos, "expected no ':robot' (the problem names no robots: it has one implicit robot), found '" + name + "'");
    std::string list;
    for (const auto& r : robots) list += (list.empty() ? "" : ", ") + r;
    diag::fail(e.robot_pos, "expected one of the problem's robots (" + list + "), found '" + name + "'");
  }
}

void check_events(const EventsFile& events, const lang::Model& model, diag::DiagnosticSink& sink) {
  const lang::TermStore& ts = *model.terms;
  if (!model.domain.name.empty() && events.domain != model.domain.name)
    sink.warn(events.pos, "the events '" + events.name + "' are for domain '" + events.domain + "', not '" + model.domain.name + "'");
  for (const auto& e : events.events) {
    if (e.kind == EventKind::REQUEST) {
      lang::SymbolId s = ts.symbol_of(ts.head(e.task));
      if (!model.domain.methods_by_name.count(s) && !model.domain.operators_by_name.count(s))
        sink.warn(e.pos, "no method or operator of domain '" + model.domain.name + "' does the task '" + model.name(s) + "'; it will be reported impossible");
    } else if (e.kind == EventKind::FAIL && !model.domain.operators_by_name.count(e.op)) {
      sink.warn(e.pos, "domain '" + model.domain.name + "' has no operator '" + model.name(e.op) + "'; this failure never happens");
    }
  }
}

Durations read_durations(const sexpr::Tree& tree) {
  std::vector<NodeRef> forms;
  const NodeRef& form = top_form(tree, forms, "defdurations", "(defdurations name (!operator time)...)");
  Durations d;
  d.pos = form.pos();
  if (form.size() < 2) missing(form, "a name for the durations");
  if (!is_name(form[1])) expected(form[1], "a name for the durations");
  d.name = form[1].folded();
  for (std::size_t i = 2; i < form.size(); ++i) {
    NodeRef n = form[i];
    if (!is_plain_list(n) || n.size() == 0) expected(n, "an operator and its duration '(!operator time)'");
    if (!is_name(n[0]) || n[0].text()[0] != '!') expected(n[0], "an operator name '!name'");
    std::string op = n[0].folded();
    if (n.size() < 2) missing(n, "the duration of '" + op + "'");
    NodeRef t = n[1];
    if (!t.is_number() || !(t.number() >= 0) || !std::isfinite(t.number())) expected(t, "a duration (a number, 0 or more)");
    if (n.size() > 2) expected(n[2], "')' after the duration of '" + op + "'");
    if (auto it = d.where.find(op); it != d.where.end()) {
      diag::Diagnostic dg{diag::Severity::ERROR, n.pos(), "operator '" + op + "' is listed twice", {it->second.to_string() + ": first listed here"}};
      throw diag::InputError(std::move(dg));
    }
    d.by_operator[op] = t.number();
    d.where[op] = n.pos();
  }
  return d;
}

Durations read_durations_file(const std::string& path) {
  const sexpr::Tree tree = sexpr::read_file(path);
  Durations durations = read_durations(tree);
  tree.file()->check_unchanged();
  return durations;
}

Durations read_durations_text(std::string name, std::string text) { return read_durations(sexpr::read_string(std::move(name), std::move(text))); }

void check_durations(const Durations& durations, const lang::Model& model, diag::DiagnosticSink& sink) {
  for (const auto& [op, pos] : durations.where) {
    lang::SymbolId s = model.terms->symbols().find(op);
    if (s == UINT32_MAX || !model.domain.operators_by_name.count(s))
      sink.warn(pos, "domain '" + model.domain.name + "' has no operator '" + op + "'");
  }
}

}  // namespace chop::exec
