// Writing user functions and comparators for chop.
//
// A JSHOP2 domain may call functions that JSHOP2 implements as Java classes, e.g.
// (call CheckNull ?s 1) or (:sort-by ?t MyComparator ...). In chop they are C++
// functions, registered on a Planner or loaded by `chop plan --plugin lib.so` from a
// shared library that exports
//
//     extern "C" void chop_register(chop::FunctionRegistry& registry);
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace chop {

// A ground term as a user function sees it.
class Value {
public:
  enum class Kind { NIL, SYMBOL, NUMBER, LIST };

  Value() = default;  // the empty list, JSHOP2's false
  static Value symbol(std::string name);
  static Value number(double v);
  static Value list(std::vector<Value> items);
  static Value truth(bool b) { return b ? number(1.0) : Value(); }

  Kind kind() const { return kind_; }
  bool is_nil() const { return kind_ == Kind::NIL; }
  const std::string& name() const { return name_; }        // SYMBOL
  double as_number() const { return number_; }             // NUMBER
  const std::vector<Value>& items() const { return items_; }  // LIST

private:
  Kind kind_ = Kind::NIL;
  std::string name_;
  double number_ = 0.0;
  std::vector<Value> items_;
};

using Function = std::function<Value(const std::vector<Value>& args)>;
// Negative, zero or positive, like Java's Comparator.compare, on the two values of
// the :sort-by variable.
using Comparator = std::function<int(const Value& a, const Value& b)>;

class FunctionRegistry {
public:
  virtual ~FunctionRegistry() = default;
  // Names are matched as written in the domain, then lower-cased.
  virtual void define(const std::string& name, Function f) = 0;
  virtual void define_comparator(const std::string& name, Comparator c) = 0;
};

}  // namespace chop

extern "C" {
typedef void (*chop_register_fn)(chop::FunctionRegistry& registry);
}
