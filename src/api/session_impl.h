// The state behind chop::Session, shared by the implementations of the public headers.
#pragma once

#include "chop/chop.h"
#include "diag/diagnostic.h"
#include "lang/model.h"
#include "logic/functions.h"
#include "logic/values.h"
#include "search/planner.h"

namespace chop {

struct Session::Impl {
  lang::Model model;
  diag::DiagnosticSink sink;
  logic::FunctionTable functions;
  logic::TableRegistry registry{functions};
  // The static checks passed on the model as loaded now, with chop's semantics and with
  // JSHOP2's; every load clears them.
  bool checked[2] = {false, false};
};

namespace api {
Diagnostic to_public(const diag::Diagnostic& d);
Plan to_public(const lang::Model& model, const search::Plan& plan);
PlanResult to_public(const lang::Model& model, const search::SearchResult& result);
search::SearchLimits search_limits(const PlanOptions& options);
[[noreturn]] void rethrow_input(const diag::InputError& e);
// A chop::Error for an error met while planning, with the place in the domain when known.
[[noreturn]] void rethrow_planning(const search::PlanningError& e);
// A chop::Error for a mistake that has no position in any file.
[[noreturn]] void throw_plain(const std::string& message);
// The static checks of `chop check` (lang::check_model) before planning, once per loaded
// model and semantics: throws chop::Error with the first error.
void require_checked(Session::Impl& impl, Compat compat);
}  // namespace api

}  // namespace chop
