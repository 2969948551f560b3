// User functions that two JSHOP2 examples call, written for chop's plugin interface.
//   test:     (call MyFunc 1 1) sums its numeric arguments; (:sort-by ?t MyComparator ...)
//             compares by the integer value of the sort variable: -1 if the first is odd,
//             else +1 if the second is odd, else 0 (not a consistent order on purpose).
//   freecell: (call CheckNull ?s x) returns x when ?s is nil, 0 otherwise.
#include <cmath>

#include "chop/plugin.h"

namespace {

bool is_odd(const chop::Value& v) {
  return v.kind() == chop::Value::Kind::NUMBER && static_cast<long long>(v.as_number()) % 2 != 0;
}

}  // namespace

extern "C" void chop_register(chop::FunctionRegistry& registry) {
  registry.define("MyFunc", [](const std::vector<chop::Value>& args) {
    double sum = 0;
    for (const auto& a : args) sum += a.as_number();
    return chop::Value::number(sum);
  });
  registry.define_comparator("MyComparator", [](const chop::Value& a, const chop::Value& b) {
    if (is_odd(a)) return -1;
    if (is_odd(b)) return 1;
    return 0;
  });
  registry.define("CheckNull", [](const std::vector<chop::Value>& args) {
    if (args.size() == 2 && args[0].is_nil()) return args[1];
    return chop::Value::number(0);
  });
}
