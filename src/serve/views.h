// The JSON the API gives for the public executive's types (docs/serve-api.yaml's
// schemas), and the robots' view of GET /robots. A name of a robot is null in a
// problem without robots (one implicit robot that nothing names).
#pragma once

#include <functional>
#include <string>
#include <nlohmann/json.hpp>

#include "chop/executive.h"

namespace chop::serve {

// The end of a running action's lease, on the executive's clock.
using LeaseEnd = std::function<double(const Action&)>;

nlohmann::json robot_json(const std::string& robot);  // null for ""
nlohmann::json request_json(const RequestInfo& r);
nlohmann::json action_object(const Action& a, double lease_end);
nlohmann::json event_object(const Event& e);
nlohmann::json schedule_object(const Schedule& s);
nlohmann::json plan_steps(const std::vector<PlannedStep>& steps);

// GET /robots: each robot (one, named null, without robots), with the atoms of the world
// that name it, its running action and request, and its queue (what the plan has for
// it after the running action, and the unfinished requests given to it).
nlohmann::json robots_object(const Executive& ex, const LeaseEnd& lease_end);

// The atoms of `world` that have `robot` among their arguments, but for the roster's
// own `(PREDICATE robot)`: where the world says the robot is, what it holds, what it can.
std::vector<std::string> atoms_naming(const std::vector<std::string>& world, const std::string& robot, const std::string& roster_predicate);

}  // namespace chop::serve
