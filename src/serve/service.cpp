#include "serve/service.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>
#include <nlohmann/json.hpp>

#include "serve/page.h"
#include "serve/positioned.h"

namespace chop::serve {

using nlohmann::json;

namespace {

constexpr const char* BODY = "request body";

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json time_or_null(double t) { return t < 0 ? json(nullptr) : json(t); }

json request_json(const RequestInfo& r) {
  return {{"id", r.id},          {"task", r.task},
          {"category", r.category}, {"rank", r.rank},
          {"table_time", r.table_time}, {"status", to_string(r.state)},
          {"arrival", r.arrival}, {"start", time_or_null(r.start)},
          {"finish", time_or_null(r.finish)}, {"reason", r.reason},
          {"actions", r.actions}, {"failures", r.failures},
          {"preemptions", r.preemptions}, {"deadline", time_or_null(r.deadline)}};
}

json action_object(const Action& a, double lease_end) {
  return {{"id", a.id},       {"action", a.text},     {"name", a.name}, {"args", a.args},
          {"request", a.request}, {"cost", a.cost},   {"duration", a.duration},
          {"start", a.start}, {"lease_end", lease_end}};
}

Reply error_reply(int status, const Diagnostic& d) {
  Reply r;
  r.status = status;
  r.body = error_json(d);
  return r;
}
Reply error_reply(int status, const std::string& message) { return error_reply(status, call_error(message)); }

Reply json_reply(int status, const json& j) {
  Reply r;
  r.status = status;
  r.body = dump(j);
  return r;
}

int state_status(const StateError& e) {
  switch (e.kind()) {
    case StateError::Kind::UNKNOWN_REQUEST:
    case StateError::Kind::UNKNOWN_ACTION:
    case StateError::Kind::UNKNOWN_ROBOT: return 404;
    case StateError::Kind::ROBOT_NEEDED: return 400;
    case StateError::Kind::NOT_RUNNING: return 409;
    case StateError::Kind::RETIRED: return 410;
    case StateError::Kind::NOT_STARTED: return 503;
  }
  return 500;
}

std::string cookie_value(const std::string& header, const std::string& name) {
  std::size_t pos = 0;
  while (pos < header.size()) {
    while (pos < header.size() && (header[pos] == ' ' || header[pos] == ';')) ++pos;
    std::size_t end = header.find(';', pos);
    if (end == std::string::npos) end = header.size();
    std::string item = header.substr(pos, end - pos);
    if (item.size() > name.size() && item.compare(0, name.size(), name) == 0 && item[name.size()] == '=') return item.substr(name.size() + 1);
    pos = end + 1;
  }
  return "";
}

// "/requests/12/x" -> {"requests", "12", "x"}
std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    std::size_t end = path.find('/', pos);
    if (end == std::string::npos) end = path.size();
    out.push_back(path.substr(pos, end - pos));
    pos = end + 1;
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

std::optional<uint64_t> parse_id(const std::string& s) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<uint64_t>(c - '0');
  }
  return v;
}

bool is_json_type(const std::string& content_type) {
  std::string t = content_type.substr(0, content_type.find(';'));
  t.erase(std::remove(t.begin(), t.end(), ' '), t.end());
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return t == "application/json";
}

// A JSON body as an object, or the reply that refuses it. An empty body is {} when
// `optional`.
std::variant<json, Reply> read_body(const Call& call, bool optional, const std::vector<std::string>& fields) {
  if (call.body.empty()) {
    if (optional) return json::object();
    return error_reply(400, diagnostic_at(BODY, call.body, 0, "expected a JSON object, found an empty body"));
  }
  if (!is_json_type(call.content_type))
    return error_reply(415, "expected Content-Type: application/json, found '" + call.content_type.substr(0, 100) + "'");
  json j;
  try {
    j = json::parse(call.body);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's text is "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
    std::size_t colon = what.find(": ", what.find("column"));
    std::string message = "malformed JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2));
    return error_reply(400, diagnostic_at(BODY, call.body, e.byte > 0 ? e.byte - 1 : 0, message));
  } catch (const json::out_of_range& e) {
    // A number no double holds (1e400): nlohmann quotes it but gives no position.
    std::string what = e.what();
    std::size_t open = what.find('\''), close = what.rfind('\'');
    std::string number = open < close ? what.substr(open + 1, close - open - 1) : "";
    std::size_t at = number.empty() ? std::string::npos : call.body.find(number);
    return error_reply(400, diagnostic_at(BODY, call.body, at == std::string::npos ? 0 : at,
                                          "malformed JSON: the number " + number.substr(0, 40) + " is out of range"));
  }
  if (!j.is_object()) return error_reply(400, diagnostic_at(BODY, call.body, 0, std::string("expected a JSON object, found ") + j.type_name()));
  for (const auto& [k, v] : j.items())
    if (std::find(fields.begin(), fields.end(), k) == fields.end()) {
      std::size_t at = call.body.find("\"" + k + "\"");
      return error_reply(400, diagnostic_at(BODY, call.body, at == std::string::npos ? 0 : at, "unknown field '" + k.substr(0, 100) + "'"));
    }
  return j;
}

std::optional<Reply> read_atoms(const Call& call, const json& j, const char* field, std::vector<std::string>& out) {
  if (!j.contains(field)) return std::nullopt;
  std::size_t at = call.body.find(std::string("\"") + field + "\"");
  if (at == std::string::npos) at = 0;
  if (!j[field].is_array()) return error_reply(400, diagnostic_at(BODY, call.body, at, std::string("'") + field + "' must be an array of atoms, such as [\"(blocked kitchen)\"]"));
  for (const auto& a : j[field]) {
    if (!a.is_string()) return error_reply(400, diagnostic_at(BODY, call.body, at, std::string("'") + field + "' must be an array of atoms given as strings"));
    out.push_back(a.get<std::string>());
  }
  return std::nullopt;
}

// 410: the request finished long enough ago to have left the working set. The body
// is an error, with the id and "status": "retired" for a program to tell it from 404.
Reply retired_reply(uint32_t id, const StateError& e) {
  json j = json::parse(error_json(call_error(e.what())));
  j["id"] = id;
  j["status"] = "retired";
  return json_reply(410, j);
}

Reply unauthorized_reply() {
  Reply r = error_reply(401, "missing or unknown token: send 'Authorization: Bearer TOKEN'");
  r.headers = {{"WWW-Authenticate", "Bearer"}};
  return r;
}

std::string roles_text(const std::vector<Role>& roles) {
  std::string out;
  for (std::size_t i = 0; i < roles.size(); ++i) out += (i == 0 ? "" : i + 1 == roles.size() ? " or " : ", ") + std::string(role_name(roles[i]));
  return out;
}

// 403: the credential is known, its role may not make this call. The body says which
// roles may, for the caller (a person reading the page, a robot's log) to see.
Reply forbidden_reply(const Credential& who, const std::vector<Role>& needs, const std::string& message) {
  json j = json::parse(error_json(call_error(message)));
  j["role"] = role_name(who.role);
  j["name"] = who.name;
  j["needs"] = json::array();
  for (Role r : needs) j["needs"].push_back(role_name(r));
  return json_reply(403, j);
}

std::optional<Reply> forbid(const Credential& who, Permission p) {
  if (role_may(who.role, p)) return std::nullopt;
  std::vector<Role> needs = roles_that_may(p);
  return forbidden_reply(who, needs, "the credential '" + who.name + "' has the role " + role_name(who.role) + "; this call (" + permission_name(p) +
                                         ") needs the role " + roles_text(needs));
}

// The action routes: the role, then whether the credential controls the robot whose
// action it is (`robot`: the one the call or the action names; "" for the sole robot).
std::optional<Reply> forbid_actions(const Credential& who, const std::string& robot) {
  if (auto r = forbid(who, Permission::ACTIONS)) return r;
  // The executive drives one robot: its actions name none, and every robot credential
  // controls it (controls_robot's sole_robot).
  if (controls_robot(who, robot, true)) return std::nullopt;
  return forbidden_reply(who, {Role::ADMIN}, "the credential '" + who.name + "' does not control the robot '" + robot + "'");
}

}  // namespace

std::string error_json(const Diagnostic& d) {
  return dump({{"error", {{"message", d.message}, {"file", d.file}, {"line", d.line}, {"column", d.column}, {"rendered", d.rendered}}}});
}

std::string action_json(const Action& a, double lease_end) { return dump(action_object(a, lease_end)); }

Service::Service(Executive& ex, ServiceOptions options) : ex_(ex), options_(std::move(options)) {
  clock_ = [this] { return ex_.now(); };
  subscription_ = ex_.subscribe([this](const Event& e) {
    ++events_seen_;
    json j = {{"seq", e.seq}, {"time", e.time}, {"kind", e.kind}, {"request", e.request}, {"text", e.text}};
    std::lock_guard<std::mutex> lock(events_mutex_);
    events_.emplace_back(e.seq, dump(j));
    while (events_.size() > options_.event_buffer) events_.pop_front();
    events_cv_.notify_all();
  });
}

Service::~Service() {
  stop_events();
  ex_.unsubscribe(subscription_);
}

std::string Service::open_journal() {
  if (options_.journal.empty()) return "";
  std::lock_guard<std::mutex> lock(mutex_);
  JournalContents contents = read_journal(options_.journal);
  replay_journal(ex_, options_.journal, contents);
  for (const Op& op : contents.ops) {
    last_time_ = std::max(last_time_, op.time);
    if (!op.key.empty()) remember(op.key, reply_for(op));
  }
  replayed_ = contents.ops.size();
  journal_.open(options_.journal, contents.good_bytes);
  if (contents.torn_tail)
    return options_.journal + ":" + std::to_string(contents.ops.empty() ? 1 : contents.line_numbers.back() + 1) +
           ": warning: the last line was written only in part (the server stopped while writing it); it is dropped";
  return "";
}

double Service::now() {
  last_time_ = std::max(last_time_, clock_());
  return last_time_;
}

const Credential* Service::credential_of(const Call& call, bool allow_query_token) const {
  const std::string bearer = "Bearer ";
  if (call.authorization.size() > bearer.size() && call.authorization.compare(0, bearer.size(), bearer) == 0)
    return options_.credentials.find(call.authorization.substr(bearer.size()));
  if (!call.cookie.empty()) {
    std::string c = cookie_value(call.cookie, "chop_token");
    if (!c.empty()) return options_.credentials.find(c);
  }
  return allow_query_token ? options_.credentials.find(call.query_token) : nullptr;
}

std::optional<Reply> Service::refusal(const Call& call, Permission p, bool allow_query_token) const {
  const Credential* who = credential_of(call, allow_query_token);
  if (!who) return unauthorized_reply();
  return forbid(*who, p);
}

Reply Service::handle(const Call& call) {
  try {
    Reply r = route(call);
    // A call that may have changed something is answered only once every line written
    // before its answer is on disk (its own, and those its answer depends on).
    if (call.method != "GET" && journal_.is_open()) journal_.sync_through(journal_.written());
    return r;
  } catch (const std::system_error&) {
    throw;  // the journal: the caller stops
  } catch (const std::exception& e) {
    return error_reply(500, std::string("internal error: ") + e.what());
  }
}

Reply Service::route(const Call& call) {
  const std::vector<std::string> s = segments(call.path);
  const std::string& m = call.method;
  if (call.path == "/health") {
    if (m != "GET") return error_reply(405, "GET /health only");
    return health();
  }
  if (call.path == "/" || call.path == "/login" || call.path == "/logout") return page(call);
  const Credential* caller = credential_of(call, call.path == "/events" && m == "GET");
  if (!caller) return unauthorized_reply();
  const Credential& who = *caller;
  auto method_not_allowed = [&](const char* allowed) {
    Reply r = error_reply(405, std::string("method ") + m.substr(0, 20) + " is not allowed here; allowed: " + allowed);
    r.headers = {{"Allow", allowed}};
    return r;
  };
  if (s.size() == 1 && s[0] == "requests") {
    if (m != "POST" && m != "GET") return method_not_allowed("GET, POST");
    if (auto r = forbid(who, m == "POST" ? Permission::SUBMIT : Permission::READ)) return *r;
    return m == "POST" ? submit(call) : list_requests();
  }
  if (s.size() == 2 && s[0] == "requests") {
    std::optional<uint64_t> id = parse_id(s[1]);
    if (m != "GET" && m != "DELETE") return method_not_allowed("GET, DELETE");
    if (auto r = forbid(who, m == "GET" ? Permission::READ : Permission::CANCEL)) return *r;
    if (!id || *id > UINT32_MAX) return error_reply(404, "no request has id '" + s[1].substr(0, 40) + "'");
    if (m == "GET") return get_request(static_cast<uint32_t>(*id));
    return cancel(static_cast<uint32_t>(*id), call);
  }
  if (s.size() == 2 && s[0] == "actions" && s[1] == "next") {
    if (m != "POST") return method_not_allowed("POST");
    if (auto r = forbid_actions(who, "")) return *r;
    return next_action();
  }
  if (s.size() == 3 && s[0] == "actions" && (s[2] == "done" || s[2] == "failed")) {
    if (m != "POST") return method_not_allowed("POST");
    if (auto r = forbid_actions(who, "")) return *r;
    std::optional<uint64_t> id = parse_id(s[1]);
    if (!id) return error_reply(404, "no action has id '" + s[1].substr(0, 40) + "'");
    return report(*id, s[2] == "done", call);
  }
  if (s.size() == 1 && s[0] == "world") {
    if (m != "POST") return method_not_allowed("POST");
    if (auto r = forbid(who, Permission::WORLD)) return *r;
    return world(call);
  }
  if (s.size() == 1 && (s[0] == "plan" || s[0] == "schedule" || s[0] == "task-kinds" || s[0] == "axis")) {
    if (m != "GET") return method_not_allowed("GET");
    if (auto r = forbid(who, Permission::READ)) return *r;
    return s[0] == "plan" ? plan() : s[0] == "schedule" ? schedule() : s[0] == "axis" ? axis(call) : task_kinds();
  }
  if (call.path == "/me") {
    if (m != "GET") return method_not_allowed("GET");
    return me(who);
  }
  return error_reply(404, "no such route: " + m.substr(0, 20) + " " + call.path.substr(0, 200));
}

// The page and its sign-in. A token given in the address (GET /?token=) or the form
// (POST /login) moves into a cookie the page's scripts cannot read. A credential whose
// role cannot read (a robot's) is refused the page: 403, with the sign-in form.
Reply Service::page(const Call& call) const {
  const std::string& m = call.method;
  Reply r;
  r.content_type = "text/html; charset=utf-8";
  if (call.path == "/logout") {
    if (m != "POST") return error_reply(405, "POST /logout only");
    r.status = 303;
    r.headers = {{"Location", "/"}, {"Set-Cookie", "chop_token=; HttpOnly; SameSite=Strict; Path=/; Max-Age=0"}};
    return r;
  }
  std::string given = call.query_token;
  if (call.path == "/login" && m == "POST") {
    std::size_t at = call.body.find("token=");
    if (at != std::string::npos) given = call.body.substr(at + 6, call.body.find('&', at) - at - 6);
  } else if (m != "GET") {
    return error_reply(405, "GET / only");
  }
  const bool signing_in = !given.empty();
  const Credential* who = signing_in ? options_.credentials.find(given) : call.path == "/" ? credential_of(call, false) : nullptr;
  if (!who) {
    r.status = 401;
    r.body = login_page_html(signing_in ? "This token is not known here." : "");
    return r;
  }
  if (!role_may(who->role, Permission::READ)) {
    r.status = 403;
    r.body = login_page_html("The credential '" + who->name + "' has the role " + role_name(who->role) + ": the page needs the role " +
                             roles_text(roles_that_may(Permission::READ)) + ".");
    return r;
  }
  if (signing_in) {
    r.status = 303;
    r.headers = {{"Location", "/"}, {"Set-Cookie", "chop_token=" + given + "; HttpOnly; SameSite=Strict; Path=/" + (options_.secure_cookie ? "; Secure" : "")}};
    return r;
  }
  r.body = live_page_html();
  return r;
}

// Who the caller is and what it may do: the page shows it and hides what the role may not.
Reply Service::me(const Credential& who) const {
  json may = json::array();
  for (Permission p : permissions_of(who.role)) may.push_back(permission_name(p));
  return json_reply(200, {{"role", role_name(who.role)}, {"name", who.name}, {"may", may}});
}

// The labels of the page's time axis from 0 to ?end=, by the rule of the run page's
// axis (chop::axis_ticks), so that the two pages tick alike.
Reply Service::axis(const Call& call) const {
  auto it = call.query.find("end");
  const std::string given = it == call.query.end() ? "" : it->second;
  double end = -1;
  try {
    std::size_t used = 0;
    end = std::stod(given, &used);
    if (used != given.size()) end = -1;
  } catch (const std::exception&) {
    end = -1;
  }
  if (!(end >= 0) || !std::isfinite(end) || end > 1e12)
    return error_reply(400, "expected ?end=SECONDS, a number from 0 to 1e12, found '" + given.substr(0, 40) + "'");
  return json_reply(200, {{"end", end}, {"ticks", axis_ticks(end, 10)}});
}

std::optional<Reply> Service::replayed_reply(const std::string& key) const {
  if (key.empty()) return std::nullopt;
  auto it = replies_.find(key);
  if (it == replies_.end()) return std::nullopt;
  Reply r = it->second;
  r.status = 200;
  r.headers.emplace_back("Idempotent-Replayed", "true");
  return r;
}

void Service::remember(const std::string& key, const Reply& reply) {
  if (key.empty() || options_.idempotency_keys == 0) return;
  if (replies_.emplace(key, reply).second) reply_order_.push_back(key);
  while (reply_order_.size() > options_.idempotency_keys) {
    replies_.erase(reply_order_.front());
    reply_order_.pop_front();
  }
}

Reply Service::reply_for(const Op& op) const {
  switch (op.kind) {
    case Op::Kind::SUBMIT: return json_reply(201, {{"id", op.id}, {"status", "waiting"}});
    case Op::Kind::CANCEL: return json_reply(200, {{"id", op.id}, {"status", "cancelled"}});
    case Op::Kind::DONE: return json_reply(200, {{"action", op.id}, {"status", "done"}});
    case Op::Kind::FAILED: return json_reply(200, {{"action", op.id}, {"status", "failed"}});
    case Op::Kind::WORLD: return json_reply(200, {{"status", "accepted"}});
    case Op::Kind::NEXT: break;
  }
  return json_reply(200, json::object());
}

void Service::commit(Op& op) {
  op.time = now();
  if (op.within >= 0) op.deadline = op.time + op.within;
  apply_op(ex_, op);  // throws, changing nothing, for input that does not fit
  if (journal_.is_open()) journal_.write(op);  // made durable by handle() before the reply
  remember(op.key, reply_for(op));
}

Reply Service::submit(const Call& call) {
  auto body = read_body(call, false, {"task", "within"});
  if (auto* r = std::get_if<Reply>(&body)) return *r;
  const json& j = std::get<json>(body);
  if (!j.contains("task") || !j["task"].is_string())
    return error_reply(400, diagnostic_at(BODY, call.body, 0, "expected a field \"task\" with a task, such as {\"task\": \"(send_water person1)\"}"));
  double within = -1;
  if (j.contains("within")) {
    const json& w = j["within"];
    if (!w.is_number() || !std::isfinite(w.get<double>()) || w.get<double>() < 0) {
      std::size_t at = call.body.find("\"within\"");
      return error_reply(400, diagnostic_at(BODY, call.body, at == std::string::npos ? 0 : at,
                                            "expected \"within\" to be a number of seconds, 0 or more, found " + dump(w).substr(0, 100)));
    }
    within = w.get<double>();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto r = replayed_reply(call.idempotency_key)) return *r;
  Op op;
  op.kind = Op::Kind::SUBMIT;
  op.task = j["task"].get<std::string>();
  op.key = call.idempotency_key;
  op.within = within;
  try {
    commit(op);
  } catch (const Error& e) {
    return error_reply(422, e.diagnostic());
  }
  Reply r = reply_for(op);
  r.headers.emplace_back("Location", "/requests/" + std::to_string(op.id));
  return r;
}

Reply Service::cancel(uint32_t id, const Call& call) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto r = replayed_reply(call.idempotency_key)) return *r;
  try {
    RequestInfo info = ex_.request(id);
    if (info.state == RequestState::DONE || info.state == RequestState::IMPOSSIBLE || info.state == RequestState::CANCELLED)
      return error_reply(409, "request " + std::to_string(id) + " has finished (" + to_string(info.state) + "); nothing to cancel");
    Op op;
    op.kind = Op::Kind::CANCEL;
    op.id = id;
    op.key = call.idempotency_key;
    commit(op);
    return reply_for(op);
  } catch (const StateError& e) {
    if (e.kind() == StateError::Kind::RETIRED) return retired_reply(id, e);
    return error_reply(state_status(e), e.what());
  }
}

Reply Service::next_action() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto lease_end = [&](const Action& a) { return a.start + std::max(options_.lease_min, options_.lease_factor * a.duration); };
  if (std::optional<Action> a = ex_.running()) return json_reply(200, action_object(*a, lease_end(*a)));
  Op op;
  op.kind = Op::Kind::NEXT;
  op.time = now();
  const uint64_t events_before = events_seen_;
  apply_op(ex_, op);
  // A call that gave nothing but replanned (a request found impossible, say) changed
  // the executive too: it is journaled, so a replay makes the same decisions.
  if ((op.id != 0 || events_seen_ != events_before) && journal_.is_open()) journal_.write(op);
  std::optional<Action> a = ex_.running();
  if (!a) {
    Reply r;
    r.status = 204;
    return r;
  }
  return json_reply(200, action_object(*a, lease_end(*a)));
}

Reply Service::report(uint64_t action, bool ok, const Call& call) {
  Op op;
  op.kind = ok ? Op::Kind::DONE : Op::Kind::FAILED;
  op.id = action;
  op.key = call.idempotency_key;
  if (!ok) {
    auto body = read_body(call, true, {"add", "delete", "why"});
    if (auto* r = std::get_if<Reply>(&body)) return *r;
    const json& j = std::get<json>(body);
    if (auto r = read_atoms(call, j, "add", op.change.add)) return *r;
    if (auto r = read_atoms(call, j, "delete", op.change.del)) return *r;
    if (j.contains("why")) {
      if (!j["why"].is_string()) return error_reply(400, diagnostic_at(BODY, call.body, call.body.find("\"why\""), "'why' must be a string"));
      op.why = j["why"].get<std::string>();
    }
  } else if (!call.body.empty()) {
    auto body = read_body(call, true, {});
    if (auto* r = std::get_if<Reply>(&body)) return *r;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto r = replayed_reply(call.idempotency_key)) return *r;
  try {
    commit(op);
  } catch (const StateError& e) {
    return error_reply(state_status(e), e.what());
  } catch (const Error& e) {
    return error_reply(422, e.diagnostic());
  }
  return reply_for(op);
}

Reply Service::world(const Call& call) {
  auto body = read_body(call, false, {"add", "delete"});
  if (auto* r = std::get_if<Reply>(&body)) return *r;
  const json& j = std::get<json>(body);
  Op op;
  op.kind = Op::Kind::WORLD;
  op.key = call.idempotency_key;
  if (auto r = read_atoms(call, j, "add", op.change.add)) return *r;
  if (auto r = read_atoms(call, j, "delete", op.change.del)) return *r;
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto r = replayed_reply(call.idempotency_key)) return *r;
  try {
    commit(op);
  } catch (const Error& e) {
    return error_reply(422, e.diagnostic());
  }
  return reply_for(op);
}

Reply Service::list_requests() const {
  std::lock_guard<std::mutex> lock(mutex_);
  json list = json::array();
  for (const RequestInfo& r : ex_.requests()) list.push_back(request_json(r));
  return json_reply(200, {{"requests", list}, {"retired", ex_.schedule().retired}});
}

Reply Service::get_request(uint32_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    return json_reply(200, request_json(ex_.request(id)));
  } catch (const StateError& e) {
    if (e.kind() == StateError::Kind::RETIRED) return retired_reply(id, e);
    return error_reply(state_status(e), e.what());
  }
}

Reply Service::plan() const {
  std::lock_guard<std::mutex> lock(mutex_);
  json steps = json::array();
  for (const PlannedStep& s : ex_.plan())
    steps.push_back({{"action", s.action}, {"request", s.request}, {"cost", s.cost}, {"duration", s.duration}, {"running", s.running}});
  json running = nullptr;
  if (std::optional<Action> a = ex_.running())
    running = action_object(*a, a->start + std::max(options_.lease_min, options_.lease_factor * a->duration));
  // The decomposition, in the JSON of `chop plan --format json`, written by the executive.
  return json_reply(200, {{"running", running}, {"steps", steps}, {"plans", json::parse(ex_.plan_json())}});
}

Reply Service::schedule() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Schedule s = ex_.schedule();
  json rows = json::array();
  for (const ScheduleRow& r : s.rows)
    rows.push_back({{"request", r.request}, {"task", r.task}, {"category", r.category}, {"rank", r.rank},
                    {"status", to_string(r.state)}, {"arrival", r.arrival}, {"start", time_or_null(r.start)},
                    {"finish", time_or_null(r.finish)}, {"response", time_or_null(r.response)}, {"projected", r.projected},
                    {"reason", r.reason}, {"actions", r.actions}, {"failures", r.failures}, {"preemptions", r.preemptions},
                    {"deadline", time_or_null(r.deadline)}, {"met", r.met}, {"missed", r.missed},
                    {"lateness", r.deadline >= 0 && r.finish >= 0 ? json(r.lateness) : json(nullptr)}});
  json cats = json::array();
  for (const auto& c : s.categories) cats.push_back({{"name", c.name}, {"rank", c.rank}, {"done", c.done}, {"total_response", c.total_response},
                    {"missed", c.missed}, {"lateness", c.lateness}});
  return json_reply(200, {{"policy", to_string(s.policy)}, {"rows", rows}, {"requests", s.requests}, {"done", s.done},
                          {"impossible", s.impossible}, {"cancelled", s.cancelled}, {"unfinished", s.unfinished},
                          {"total_response", s.total_response}, {"mean_response", s.mean_response},
                          {"max_response", s.max_response}, {"makespan", s.makespan}, {"categories", cats},
                          {"retired", s.retired}, {"deadlines", s.deadlines}, {"met", s.met}, {"missed", s.missed},
                          {"total_lateness", s.total_lateness}});
}

Reply Service::health() const {
  // Anyone may ask: it says only that the server is up.
  return json_reply(200, {{"status", "ok"}});
}

Reply Service::task_kinds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  json kinds = json::array();
  for (const TaskKind& k : ex_.task_kinds())
    kinds.push_back({{"name", k.name}, {"arity", k.arity}, {"category", k.category}, {"rank", k.rank}, {"table_time", k.table_time}});
  return json_reply(200, {{"kinds", kinds}});
}

std::optional<double> Service::expire_leases() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<Action> a = ex_.running();
    if (!a) return std::nullopt;
    const double lease = std::max(options_.lease_min, options_.lease_factor * a->duration);
    const double end = a->start + lease;
    if (now() < end) return end;
    Op op;
    op.kind = Op::Kind::FAILED;
    op.id = a->id;
    char why[96];
    std::snprintf(why, sizeof why, "lease expired: not reported within %.3g s", lease);
    op.why = why;
    commit(op);
  }
  if (journal_.is_open()) journal_.sync_through(journal_.written());
  return std::nullopt;
}

std::vector<std::pair<uint64_t, std::string>> Service::events_after(uint64_t seq, int wait_ms, bool& lost) {
  std::unique_lock<std::mutex> lock(events_mutex_);
  auto ready = [&] { return events_stopped_ || (!events_.empty() && events_.back().first > seq); };
  if (!ready()) events_cv_.wait_for(lock, std::chrono::milliseconds(wait_ms), ready);
  std::vector<std::pair<uint64_t, std::string>> out;
  lost = seq > 0 && !events_.empty() && events_.front().first > seq + 1;
  auto it = std::upper_bound(events_.begin(), events_.end(), seq, [](uint64_t s, const auto& e) { return s < e.first; });
  for (; it != events_.end() && out.size() < 1000; ++it) out.push_back(*it);
  return out;
}

void Service::stop_events() {
  std::lock_guard<std::mutex> lock(events_mutex_);
  events_stopped_ = true;
  events_cv_.notify_all();
}

}  // namespace chop::serve
