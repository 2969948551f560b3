#include "serve/views.h"

namespace chop::serve {

using nlohmann::json;

namespace {

json time_or_null(double t) { return t < 0 ? json(nullptr) : json(t); }

// "(at r1 (room 2))" -> {"at", "r1", "room", "2"}: the atom's words, its predicate first.
std::vector<std::string> words(const std::string& atom) {
  std::vector<std::string> out;
  std::string word;
  for (char c : atom) {
    if (c == '(' || c == ')' || c == ' ' || c == '\t' || c == '\n') {
      if (!word.empty()) out.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) out.push_back(word);
  return out;
}

}  // namespace

json robot_json(const std::string& robot) { return robot.empty() ? json(nullptr) : json(robot); }

json request_json(const RequestInfo& r) {
  return {{"id", r.id},          {"task", r.task},
          {"category", r.category}, {"rank", r.rank},
          {"table_time", r.table_time}, {"status", to_string(r.state)},
          {"arrival", r.arrival}, {"start", time_or_null(r.start)},
          {"finish", time_or_null(r.finish)}, {"reason", r.reason},
          {"actions", r.actions}, {"failures", r.failures},
          {"preemptions", r.preemptions}, {"deadline", time_or_null(r.deadline)},
          {"robot", robot_json(r.robot)}, {"robots", r.robots}, {"pinned", robot_json(r.pinned)}};
}

json action_object(const Action& a, double lease_end) {
  return {{"id", a.id},       {"action", a.text},     {"name", a.name}, {"args", a.args},
          {"request", a.request}, {"cost", a.cost},   {"duration", a.duration},
          {"start", a.start}, {"lease_end", lease_end}, {"robot", robot_json(a.robot)}};
}

json event_object(const Event& e) {
  return {{"seq", e.seq}, {"time", e.time}, {"kind", e.kind}, {"request", e.request}, {"text", e.text}, {"robot", robot_json(e.robot)}};
}

json schedule_object(const Schedule& s) {
  json rows = json::array();
  for (const ScheduleRow& r : s.rows)
    rows.push_back({{"request", r.request}, {"task", r.task}, {"category", r.category}, {"rank", r.rank},
                    {"status", to_string(r.state)}, {"arrival", r.arrival}, {"start", time_or_null(r.start)},
                    {"finish", time_or_null(r.finish)}, {"response", time_or_null(r.response)}, {"projected", r.projected},
                    {"reason", r.reason}, {"actions", r.actions}, {"failures", r.failures}, {"preemptions", r.preemptions},
                    {"deadline", time_or_null(r.deadline)}, {"met", r.met}, {"missed", r.missed},
                    {"lateness", r.deadline >= 0 && r.finish >= 0 ? json(r.lateness) : json(nullptr)},
                    {"robot", robot_json(r.robot)}, {"robots", r.robots}});
  json cats = json::array();
  for (const auto& c : s.categories) cats.push_back({{"name", c.name}, {"rank", c.rank}, {"done", c.done}, {"total_response", c.total_response},
                    {"missed", c.missed}, {"lateness", c.lateness}});
  return {{"policy", to_string(s.policy)}, {"rows", rows}, {"requests", s.requests}, {"done", s.done},
          {"impossible", s.impossible}, {"cancelled", s.cancelled}, {"unfinished", s.unfinished},
          {"total_response", s.total_response}, {"mean_response", s.mean_response},
          {"max_response", s.max_response}, {"makespan", s.makespan}, {"categories", cats},
          {"retired", s.retired}, {"deadlines", s.deadlines}, {"met", s.met}, {"missed", s.missed},
          {"total_lateness", s.total_lateness}};
}

json plan_steps(const std::vector<PlannedStep>& steps) {
  json out = json::array();
  for (const PlannedStep& s : steps)
    out.push_back({{"action", s.action}, {"request", s.request}, {"cost", s.cost}, {"duration", s.duration}, {"running", s.running},
                   {"robot", robot_json(s.robot)}});
  return out;
}

std::vector<std::string> atoms_naming(const std::vector<std::string>& world, const std::string& robot, const std::string& roster_predicate) {
  std::vector<std::string> out;
  if (robot.empty()) return out;
  for (const std::string& atom : world) {
    const std::vector<std::string> w = words(atom);
    if (w.size() == 2 && w[0] == roster_predicate) continue;
    for (std::size_t i = 1; i < w.size(); ++i)
      if (w[i] == robot) {
        out.push_back(atom);
        break;
      }
  }
  return out;
}

json robots_object(const Executive& ex, const LeaseEnd& lease_end) {
  std::vector<std::string> names = ex.robots();
  if (names.empty()) names.push_back("");  // the implicit robot
  const std::vector<std::string> world = ex.world();
  const std::vector<PlannedStep> steps = ex.plan();
  const std::vector<RequestInfo> requests = ex.requests();
  json out = json::array();
  for (const std::string& name : names) {
    const std::optional<Action> running = ex.running(name);
    json queue = json::array();
    for (const PlannedStep& s : steps)
      if (!s.running && (name.empty() || s.robot == name)) queue.push_back({{"action", s.action}, {"request", s.request}, {"duration", s.duration}});
    json given = json::array();
    for (const RequestInfo& r : requests)
      if ((r.state == RequestState::WAITING || r.state == RequestState::RUNNING) && (name.empty() || r.robot == name)) given.push_back(r.id);
    out.push_back({{"name", robot_json(name)},
                   {"atoms", atoms_naming(world, name, ex.options().robot_predicate)},
                   {"running", running ? action_object(*running, lease_end(*running)) : json(nullptr)},
                   {"request", running ? json(running->request) : json(nullptr)},
                   {"queue", queue},
                   {"requests", given}});
  }
  return {{"robots", out}};
}

}  // namespace chop::serve
