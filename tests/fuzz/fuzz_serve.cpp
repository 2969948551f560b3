// libFuzzer target for the request decoding of `chop serve`: each input is one HTTP
// call (method, path, content type, body; the first bytes choose them) answered by the
// service on the home example, without the network. Every reply must be a status the
// contract allows with a JSON body where one is due; nothing may throw or crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "chop/executive.h"
#include "serve/service.h"

namespace {

struct Fixture {
  chop::Executive ex;
  std::unique_ptr<chop::serve::Service> service;
  Fixture() {
    const std::string dir = CHOP_SOURCE_DIR "/examples/home-dynamic/";
    ex.load_domain_file(dir + "domain.jshop");
    ex.load_problem_file(dir + "problem.jshop");
    ex.load_priorities_file(dir + "home.priorities");
    ex.load_durations_file(dir + "home.durations");
    chop::ExecutiveOptions o;
    o.keep_log = false;
    ex.start(o);
    chop::serve::ServiceOptions so;
    chop::serve::Credential admin;
    admin.role = chop::serve::Role::ADMIN;
    admin.name = "fuzz";
    admin.digest = chop::serve::sha256("0123456789abcdef0123456789abcdef");
    so.credentials.add(admin);
    so.lease_min = 1e9;
    service = std::make_unique<chop::serve::Service>(ex, so);
    double t = 0;
    service->set_clock([t]() mutable { return t += 0.5; });
  }
};

const char* const ROUTES[] = {"/requests", "/requests/0", "/requests/1", "/actions/next", "/actions/1/done",
                              "/actions/1/failed", "/actions/2/failed", "/world", "/plan", "/schedule",
                              "/task-kinds", "/health", "/", "/login", "/requests/x", "/actions/x/done",
                              "/me", "/axis", "/logout"};
const char* const METHODS[] = {"GET", "POST", "DELETE", "PUT"};
const char* const TYPES[] = {"application/json", "application/json; charset=utf-8", "text/plain", ""};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static Fixture* f = new Fixture;
  if (size < 2) return 0;
  chop::serve::Call c;
  c.method = METHODS[data[0] & 3];
  c.content_type = TYPES[(data[0] >> 2) & 3];
  const bool good_token = (data[0] & 0x30) != 0;
  c.authorization = good_token ? "Bearer 0123456789abcdef0123456789abcdef" : "Bearer 0123456789abcdef0123456789abcdeg";
  std::string rest(reinterpret_cast<const char*>(data + 2), size - 2);
  if ((data[0] & 0xc0) == 0xc0) {
    // A path of the input's own, up to the first newline.
    std::size_t nl = rest.find('\n');
    c.path = "/" + rest.substr(0, nl);
    rest = nl == std::string::npos ? "" : rest.substr(nl + 1);
  } else {
    c.path = ROUTES[data[1] % (sizeof ROUTES / sizeof *ROUTES)];
  }
  c.body = rest;
  chop::serve::Reply r = f->service->handle(c);
  if (r.status < 200 || r.status >= 600 || r.status == 500) std::abort();
  if (r.content_type == "application/json" && !r.body.empty() && !nlohmann::json::accept(r.body)) std::abort();
  if (!good_token && c.path != "/health" && c.path != "/" && c.path != "/login" && c.path != "/logout" && r.status != 401 && r.status != 404)
    std::abort();
  return 0;
}
