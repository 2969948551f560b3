// The live page `GET /` serves, and the page that asks for the token (with `note`, a
// line saying why the last attempt was refused, or "").
#pragma once

#include <string>

namespace chop::serve {

const std::string& live_page_html();
std::string login_page_html(const std::string& note);

}  // namespace chop::serve
