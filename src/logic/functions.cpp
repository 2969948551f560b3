#include "logic/functions.h"

#include <algorithm>
#include <cmath>

#include "sexpr/reader.h"

namespace chop::logic {

const UserFunction* FunctionTable::find(const std::string& name) const {
  auto it = functions_.find(name);
  if (it == functions_.end()) it = functions_.find(sexpr::fold_case(name));
  return it == functions_.end() ? nullptr : &it->second;
}

const UserComparator* FunctionTable::find_comparator(const std::string& name) const {
  auto it = comparators_.find(name);
  if (it == comparators_.end()) it = comparators_.find(sexpr::fold_case(name));
  return it == comparators_.end() ? nullptr : &it->second;
}

std::vector<std::string> FunctionTable::function_names() const {
  std::vector<std::string> out;
  for (auto& [k, v] : functions_) out.push_back(k);
  std::sort(out.begin(), out.end());
  return out;
}

bool is_builtin(const std::string& n) {
  static const char* names[] = {"+", "-", "*", "/", "^", "<", "<=", ">", ">=", "=", "!=", "member"};
  for (const char* b : names)
    if (n == b) return true;
  return false;
}

namespace {

std::string show(const TermStore& ts, TermId t) {
  switch (ts.kind(t)) {
    case lang::TermKind::SYMBOL: return "symbol '" + ts.symbols().name(ts.symbol_of(t)) + "'";
    case lang::TermKind::NIL: return "the empty list";
    case lang::TermKind::CONS: return "a list";
    case lang::TermKind::VAR: return "an unbound variable";
    default: return "a non-number";
  }
}

double num(const TermStore& ts, TermId t, const std::string& fn) {
  if (ts.kind(t) != lang::TermKind::NUMBER) throw EvalError("'" + fn + "' expects numbers, found " + show(ts, t));
  return ts.number_of(t);
}


}  // namespace

TermId call_function(TermStore& ts, const FunctionTable& table, const std::string& name, const std::vector<TermId>& args) {
  std::string f = sexpr::fold_case(name);
  if (is_builtin(f)) {
    if (f == "member") {
      if (args.size() != 2) throw EvalError("'member' takes 2 arguments, found " + std::to_string(args.size()));
      for (TermId l = args[1]; ts.kind(l) == lang::TermKind::CONS; l = ts.tail(l))
        if (ts.head(l) == args[0]) return ts.number(1.0);
      return TermStore::kNil;
    }
    if (args.empty()) throw EvalError("'" + f + "' needs at least one argument");
    if (f == "=" || f == "!=") {
      for (std::size_t i = 1; i < args.size(); ++i)
        if ((args[i - 1] == args[i]) != (f == "=")) return TermStore::kNil;
      return ts.number(1.0);
    }
    if (f == "<" || f == "<=" || f == ">" || f == ">=") {
      for (std::size_t i = 1; i < args.size(); ++i) {
        double a = num(ts, args[i - 1], f), b = num(ts, args[i], f);
        bool ok = f == "<" ? a < b : f == "<=" ? a <= b : f == ">" ? a > b : a >= b;
        if (!ok) return TermStore::kNil;
      }
      if (args.size() == 1) num(ts, args[0], f);
      return ts.number(1.0);
    }
    double acc = num(ts, args[0], f);
    if (args.size() == 1 && f == "-") return ts.number(-acc);
    for (std::size_t i = 1; i < args.size(); ++i) {
      double b = num(ts, args[i], f);
      if (f == "+") acc += b;
      else if (f == "-") acc -= b;
      else if (f == "*") acc *= b;
      else if (f == "/") acc /= b;
      else acc = std::pow(acc, b);
    }
    return ts.number(acc);
  }
  if (const UserFunction* uf = table.find(name)) return (*uf)(ts, args);
  throw EvalError("call to unknown function '" + name + "' (user functions are registered through the library or loaded with --plugin)");
}

}  // namespace chop::logic
