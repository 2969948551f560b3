// Loading the home-dynamic example for the executive tests.
#pragma once

#include <string>

#include "diag/diagnostic.h"
#include "lang/loader.h"
#include "lang/model.h"
#include "exec/events.h"
#include "priority/table.h"

namespace chop::exec::test {

inline std::string example(const std::string& file) { return std::string(CHOP_SOURCE_DIR) + "/examples/home-dynamic/" + file; }

struct Home {
  lang::Model model;
  priority::PriorityTable table;
  Home() {
    diag::DiagnosticSink sink;
    lang::load_domain_file(model, example("domain.jshop"), sink);
    lang::load_problem_file(model, example("problem.jshop"), sink);
    table = priority::read_priorities_file(example("home.priorities"));
  }
  lang::TermId term(const std::string& text) {
    // A ground term written as text, through the events reader's term syntax.
    auto ev = read_events_text("t", "(defevents t home-dynamic (at 0 " + text + "))", *model.terms);
    return ev.events.at(0).task;
  }
};

}  // namespace chop::exec::test
