// Conversion between terms and the public chop::Value of user functions.
#pragma once

#include "chop/plugin.h"
#include "logic/functions.h"

namespace chop::logic {

Value to_value(const lang::TermStore& terms, lang::TermId t);
lang::TermId from_value(lang::TermStore& terms, const Value& v);

// Adapts the public registry interface to a FunctionTable.
class TableRegistry : public FunctionRegistry {
public:
  explicit TableRegistry(FunctionTable& table) : table_(table) {}
  void define(const std::string& name, Function f) override;
  void define_comparator(const std::string& name, Comparator c) override;

private:
  FunctionTable& table_;
};

}  // namespace chop::logic
