// JSHOP2's plain text plan output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lang/terms.h"
#include "search/plan.h"

namespace chop::io {

// Exactly what JSHOP2 prints, without its "Time Used" line.
std::string jshop2_text(const lang::TermStore& terms, const std::vector<search::Plan>& plans);

// The same in pieces, for writing plans as they are found: the header (which needs
// the count, so it is written last and put in front), each plan, the closing line.
std::string jshop2_header(uint64_t plan_count);
std::string jshop2_plan(const lang::TermStore& terms, const search::Plan& plan, uint64_t number);
std::string jshop2_footer();

}  // namespace chop::io
