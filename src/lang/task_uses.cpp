#include "lang/task_uses.h"

#include <set>

namespace chop::lang {

namespace {

// "2", "1 or 2", "0, 1 or 3"
std::string counts_text(const std::set<uint32_t>& arities) {
  std::string out;
  std::size_t k = 0;
  for (uint32_t a : arities) {
    out += k == 0 ? "" : k + 1 == arities.size() ? " or " : ", ";
    out += std::to_string(a);
    ++k;
  }
  return out;
}

}  // namespace

TaskUseFault task_use_fault(const Model& model, SymbolId symbol, const std::string& name, uint32_t arity) {
  const Domain& d = model.domain;
  std::set<uint32_t> takes;
  auto collect = [&](const auto& by_name, const auto& items) {
    if (symbol == kNoSymbol) return;
    if (auto it = by_name.find(symbol); it != by_name.end())
      for (uint32_t k : it->second) takes.insert(items[k].arity);
  };
  collect(d.operators_by_name, d.operators);
  collect(d.methods_by_name, d.methods);
  TaskUseFault fault;
  if (takes.empty()) {
    fault.kind = TaskUseFault::Kind::UNKNOWN;
    fault.message = "unknown task '" + name + "': no " + (is_primitive_name(name) ? "operator" : "method") + " has this name";
  } else if (!takes.count(arity)) {
    fault.kind = TaskUseFault::Kind::ARITY;
    bool one = takes.size() == 1 && *takes.begin() == 1;
    fault.message = "expected " + counts_text(takes) + (one ? " argument" : " arguments") + " for task '" + name + "', found " + std::to_string(arity);
  }
  return fault;
}

}  // namespace chop::lang
