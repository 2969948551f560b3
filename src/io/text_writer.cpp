#include "io/text_writer.h"

#include "lang/printer.h"

namespace chop::io {

std::string jshop2_text(const lang::TermStore& terms, const std::vector<search::Plan>& plans) {
  std::string out = "\n" + std::to_string(plans.size()) + " plan(s) were found:\n\n";
  for (std::size_t i = 0; i < plans.size(); ++i) {
    out += "Plan #" + std::to_string(i + 1) + ":\n";
    out += "Plan cost: " + lang::format_number(plans[i].cost) + "\n\n";
    for (const auto& s : plans[i].steps) {
      lang::append_term(out, terms, s.action);
      out += '\n';
    }
    out += "--------------------\n\n";
  }
  if (plans.empty()) out += "\n";
  else out += "\n";
  return out;
}

}  // namespace chop::io
