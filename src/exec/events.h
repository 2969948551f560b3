// The events of a dynamic run, read from `(defevents name domain (at T what)...)`:
// requests that arrive (optionally `(at T (task args...) :deadline D)`: done by time D),
// action failures with what they changed, and world changes. docs/events-format.md.
// Also the per-operator durations of `(defdurations name (!op time)...)`.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "diag/diagnostic.h"
#include "lang/model.h"
#include "sexpr/reader.h"

namespace chop::exec {

enum class EventKind : uint8_t {
  REQUEST,  // (at T (task args...)) or (at T (task args...) :deadline D)
  FAIL,     // (at T (fails !op (add atoms...) (del atoms...)))
  CHANGE,   // (at T (change (add atoms...) (del atoms...)))
};

// Atoms that appear and disappear in the world.
struct WorldChange {
  std::vector<lang::TermId> add;
  std::vector<lang::TermId> del;
};

struct Event {
  EventKind kind = EventKind::REQUEST;
  double time = 0.0;
  lang::TermId task = 0;        // REQUEST: the task term
  double deadline = -1.0;       // REQUEST: when it should be done by (absolute time); -1: none
  lang::SymbolId op = 0;        // FAIL: the operator name, e.g. !vacuum
  WorldChange change;           // FAIL, CHANGE
  // With `:robot NAME`: the robot it concerns (REQUEST: only that robot may serve it;
  // FAIL: only that robot's next action of the operator fails; CHANGE: for the log). 0:
  // none named. Checked against the problem's robots
  // when the run starts (check_event_robots()).
  lang::TermId robot = 0;
  diag::SourcePos robot_pos;
  diag::SourcePos pos;
};

struct EventsFile {
  std::string name;
  std::string domain;
  diag::SourcePos pos;
  std::vector<Event> events;  // in time order; events at the same time in file order
};

// Throw diag::InputError: "file:line:col: error: expected ..., found ...". Terms are
// interned in `terms` (lower-cased, as the domain loader does).
EventsFile read_events(const sexpr::Tree& tree, lang::TermStore& terms);
EventsFile read_events_file(const std::string& path, lang::TermStore& terms);
EventsFile read_events_text(std::string name, std::string text, lang::TermStore& terms);

// One request given as text, e.g. "(emergency_fall grandma)", as a server or a program
// submits it: a ground task of the domain (a method's or an operator's task) with the
// right number of arguments. `source` names the text in messages ("request:1:17: error:
// expected 1 argument for task 'emergency_fall', found 2"). Throws diag::InputError.
lang::TermId read_task_text(const lang::Model& model, lang::TermStore& terms, std::string source, std::string text);
// One ground atom given as text, e.g. "(blocked kitchen)". Throws diag::InputError.
lang::TermId read_atom_text(lang::TermStore& terms, std::string source, std::string text);

// Every robot an event names is one of `robots` (the problem's, as text); else an input
// error at the name: "ev.events:4:40: error: expected one of the problem's robots (r1, r2),
// found 'r9'".
void check_event_robots(const EventsFile& events, const lang::TermStore& terms, const std::vector<std::string>& robots);

// Warns about events for another domain, requests that name no task of the domain,
// and failures of operators the domain does not have.
void check_events(const EventsFile& events, const lang::Model& model, diag::DiagnosticSink& sink);

// How long each operator's actions last; operators not listed last their cost.
struct Durations {
  std::string name;
  diag::SourcePos pos;
  std::unordered_map<std::string, double> by_operator;  // "!move" -> time
  std::unordered_map<std::string, diag::SourcePos> where;
};

Durations read_durations(const sexpr::Tree& tree);
Durations read_durations_file(const std::string& path);
Durations read_durations_text(std::string name, std::string text);
void check_durations(const Durations& durations, const lang::Model& model, diag::DiagnosticSink& sink);

}  // namespace chop::exec
