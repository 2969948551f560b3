// JSHOP2's plain text plan output.
#pragma once

#include <string>
#include <vector>

#include "lang/terms.h"
#include "search/plan.h"

namespace chop::io {

// Exactly what JSHOP2 prints, without its "Time Used" line.
std::string jshop2_text(const lang::TermStore& terms, const std::vector<search::Plan>& plans);

}  // namespace chop::io
