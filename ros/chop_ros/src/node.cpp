#include "node.h"

#include <algorithm>
#include <cctype>
#include <boost/make_shared.hpp>
#include <functional>
#include <stdexcept>

namespace chop_ros {
namespace {

chop::ExecPolicy parse_policy(const std::string& s) {
  if (s == "priority") return chop::ExecPolicy::PRIORITY;
  if (s == "arrival") return chop::ExecPolicy::ARRIVAL;
  if (s == "jshop2") return chop::ExecPolicy::JSHOP2;
  throw std::invalid_argument("~policy: expected priority, arrival or jshop2, found '" + s + "'");
}

chop::RequestOrder parse_order(const std::string& s) {
  if (s == "table") return chop::RequestOrder::TABLE;
  if (s == "optimal") return chop::RequestOrder::OPTIMAL;
  throw std::invalid_argument("~order: expected table or optimal, found '" + s + "'");
}

// ROS names allow letters, digits and '_': "!power-on" -> "power_on".
std::string ros_name(const std::string& op) {
  std::string out;
  for (char c : op) {
    if (c == '!') continue;
    out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return out;
}

bool finished(chop::RequestState s) {
  return s == chop::RequestState::DONE || s == chop::RequestState::IMPOSSIBLE || s == chop::RequestState::CANCELLED;
}

chop_msgs::RequestResult result_of(const chop::RequestInfo& info, const std::string& outcome, const std::string& reason) {
  chop_msgs::RequestResult r;
  r.outcome = outcome;
  r.reason = reason;
  r.request = static_cast<int32_t>(info.id);
  r.arrival = info.arrival;
  r.finish = info.finish;
  r.actions = info.actions;
  r.failures = info.failures;
  r.robots = info.robots;
  return r;
}

// ~robot_servers: a dictionary of strings, {r1: /r1/execute, ...}.
std::map<std::string, std::string> read_robot_servers(ros::NodeHandle& pnh) {
  std::map<std::string, std::string> out;
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam("robot_servers", v)) return out;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::invalid_argument("~robot_servers: expected a dictionary {robot: action server}, found another type");
  for (auto& [robot, server] : v) {
    if (server.getType() != XmlRpc::XmlRpcValue::TypeString)
      throw std::invalid_argument("~robot_servers: expected an action server name for robot '" + robot + "', found another type");
    out[robot] = static_cast<std::string>(server);
  }
  return out;
}

std::string robot_list(const std::vector<std::string>& robots) {
  std::string out;
  for (const std::string& r : robots) out += (out.empty() ? "" : ", ") + r;
  return out;
}

}  // namespace

NodeConfig read_config(ros::NodeHandle& pnh) {
  NodeConfig c;
  if (!pnh.getParam("domain", c.domain) || !pnh.getParam("problem", c.problem))
    throw std::invalid_argument("parameters ~domain and ~problem (file paths) are required");
  pnh.getParam("priorities", c.priorities);
  pnh.getParam("durations", c.durations);
  pnh.getParam("skill_server", c.skill_server);
  pnh.getParam("skill_server_prefix", c.skill_server_prefix);
  c.robot_servers = read_robot_servers(pnh);
  pnh.getParam("execute_timeout", c.execute_timeout);
  pnh.getParam("server_wait", c.server_wait);
  pnh.getParam("max_action_failures", c.max_action_failures);
  pnh.getParam("time_unit", c.time_unit);
  if (c.time_unit <= 0) throw std::invalid_argument("~time_unit must be positive");
  std::string policy = "priority", order = "table";
  pnh.getParam("policy", policy);
  pnh.getParam("order", order);
  c.options.policy = parse_policy(policy);
  c.options.order = parse_order(order);
  pnh.getParam("preempt_rank", c.options.preempt_rank);
  pnh.getParam("problem_tasks", c.options.submit_problem_tasks);
  pnh.getParam("replan_every_action", c.options.replan_every_action);
  c.options.keep_log = false;  // the log goes out on the events topic instead
  return c;
}

Node::Node(ros::NodeHandle& nh, const NodeConfig& config) : nh_(nh), config_(config) {
  ex_.load_domain_file(config_.domain);
  ex_.load_problem_file(config_.problem);
  if (!config_.priorities.empty()) ex_.load_priorities_file(config_.priorities);
  if (!config_.durations.empty()) ex_.load_durations_file(config_.durations);
  for (const chop::Diagnostic& w : ex_.warnings()) ROS_WARN_STREAM(w.rendered);

  events_ = nh_.advertise<chop_msgs::Event>("events", 1000);
  ex_.subscribe([this](const chop::Event& e) { on_event(e); });
  // Under simulated time (/use_sim_time) the clock is 0 until /clock is published.
  ros::Time::waitForValid();
  start_ = ros::Time::now();
  ex_.start(config_.options);
  set_up_robots();  // the executive knows the robots once started

  world_ = nh_.subscribe("world", 100, &Node::on_world, this);
  schedule_ = nh_.advertiseService("schedule", &Node::on_schedule, this);
  requests_ = std::make_unique<RequestServer>(
      nh_, "request", [this](GoalHandle g) { on_goal(g); }, [this](GoalHandle g) { on_cancel(g); }, false);
  requests_->start();
  // Waits for skill servers and timeouts run off this wall-clock tick, so that neither
  // depends on a simulated clock that may stand still.
  tick_ = nh_.createSteadyTimer(ros::WallDuration(0.01), &Node::on_tick, this);
  servers_checked_at_ = ros::SteadyTime::now() + ros::WallDuration(config_.server_wait);
  pump();
}

void Node::warn_missing_servers() {
  servers_checked_ = true;
  for (const std::string& robot : robots_) {
    if (robot.empty()) continue;
    const std::string& server = config_.robot_servers.at(robot);
    if (!client(server).isServerConnected())
      ROS_WARN_STREAM("robot " << robot << ": no skill server '" << server << "' after " << config_.server_wait
                               << " s; its actions fail until one appears");
  }
}

void Node::set_up_robots() {
  robots_ = ex_.robots();
  if (robots_.empty()) {
    if (!config_.robot_servers.empty())
      throw std::invalid_argument("~robot_servers is set, but the problem names no robots (no (robot NAME) atoms)");
    robots_ = {""};
    return;
  }
  for (const auto& [robot, server] : config_.robot_servers)
    if (std::find(robots_.begin(), robots_.end(), robot) == robots_.end())
      throw std::invalid_argument("~robot_servers: expected one of the problem's robots (" + robot_list(robots_) + "), found '" + robot + "'");
  if (!config_.skill_server_prefix.empty())
    ROS_WARN("~skill_server_prefix is ignored: the problem names robots, whose servers ~robot_servers gives");
  for (const std::string& robot : robots_) {
    std::string& server = config_.robot_servers[robot];
    if (server.empty()) server = "/" + robot + "/execute";
    ROS_INFO_STREAM("robot " << robot << ": actions go to " << server);
    client(server);  // connects now, so that the schedule can say which servers are there
  }
}

double Node::now() const { return (ros::Time::now() - start_).toSec() / config_.time_unit; }

void Node::on_goal(GoalHandle goal) {
  const std::string task = goal.getGoal()->task;
  const std::string pin = goal.getGoal()->robot;
  uint32_t id = 0;
  auto reject = [&](const std::string& why) {
    chop_msgs::RequestResult r;
    r.outcome = "rejected";
    r.reason = why;
    r.request = -1;
    ROS_WARN_STREAM("rejected request " << task << ":\n" << why);
    goal.setRejected(r, why);
  };
  try {
    id = ex_.submit(task, now(), "request", std::nullopt, pin);
  } catch (const chop::Error& e) {
    reject(e.what());
    return;
  } catch (const chop::StateError& e) {
    // A pin naming no robot of the problem (or any robot, when it names none).
    reject(e.what());
    return;
  }
  goal.setAccepted("request " + std::to_string(id));
  goals_[id] = goal;
  goal_requests_[goal.getGoalID().id] = id;
  pump();
  publish_feedback();
}

void Node::on_cancel(GoalHandle goal) {
  auto it = goal_requests_.find(goal.getGoalID().id);
  if (it == goal_requests_.end()) return;
  // The cancel event closes the goal (finish_goal); a running action of the request
  // goes on until its skill server reports it.
  ex_.cancel(it->second, now());
  pump();
}

void Node::on_world(const chop_msgs::WorldChange& msg) {
  chop::WorldChange change{msg.add, msg.del};
  try {
    ex_.update_world(change, now(), msg.source.empty() ? "world" : msg.source);
  } catch (const chop::Error& e) {
    ROS_ERROR_STREAM("ignored a world change:\n" << e.what());
    return;
  }
  pump();
}

bool Node::on_schedule(chop_msgs::GetSchedule::Request&, chop_msgs::GetSchedule::Response& res) {
  chop::Schedule s = ex_.schedule();
  for (const chop::ScheduleRow& row : s.rows) {
    chop_msgs::ScheduleRow m;
    m.request = row.request;
    m.task = row.task;
    m.category = row.category;
    m.rank = row.rank;
    m.state = chop::to_string(row.state);
    m.arrival = row.arrival;
    m.start = row.start;
    m.finish = row.finish;
    m.response = row.response;
    m.projected = row.projected;
    m.reason = row.reason;
    m.actions = row.actions;
    m.failures = row.failures;
    m.preemptions = row.preemptions;
    m.robot = row.robot;
    m.robots = row.robots;
    res.rows.push_back(m);
  }
  res.done = static_cast<uint32_t>(s.done);
  res.impossible = static_cast<uint32_t>(s.impossible);
  res.cancelled = static_cast<uint32_t>(s.cancelled);
  res.unfinished = static_cast<uint32_t>(s.unfinished);
  res.mean_response = s.mean_response;
  res.max_response = s.max_response;
  res.makespan = s.makespan;
  if (std::optional<chop::Action> running = ex_.running()) {
    res.running = running->text;
    res.running_action = running->id;
  }
  for (const chop::PlannedStep& step : ex_.plan()) {
    res.plan.push_back(step.action);
    res.plan_robots.push_back(step.robot);
  }
  for (const std::string& robot : robots_) {
    if (robot.empty()) break;
    chop_msgs::RobotState r;
    r.robot = robot;
    r.server = config_.robot_servers.at(robot);
    auto c = clients_.find(r.server);
    r.connected = c != clients_.end() && c->second->isServerConnected();
    r.running_request = -1;
    if (std::optional<chop::Action> running = ex_.running(robot)) {
      r.running = running->text;
      r.running_action = running->id;
      r.running_request = static_cast<int32_t>(running->request);
    }
    res.robots.push_back(r);
  }
  return true;
}

void Node::on_event(const chop::Event& event) {
  chop_msgs::Event m;
  m.seq = event.seq;
  m.time = event.time;
  m.kind = event.kind;
  m.request = event.request;
  m.text = event.text;
  m.robot = event.robot;
  events_.publish(m);
  if (event.request >= 0 && (event.kind == "done" || event.kind == "impossible" || event.kind == "cancel"))
    finish_goal(static_cast<uint32_t>(event.request), event.kind);
}

void Node::finish_goal(uint32_t request, const std::string& kind) {
  auto it = goals_.find(request);
  if (it == goals_.end()) return;
  GoalHandle goal = it->second;
  goals_.erase(it);
  goal_requests_.erase(goal.getGoalID().id);
  chop::RequestInfo info = ex_.request(request);
  if (kind == "done") {
    goal.setSucceeded(result_of(info, "done", ""));
  } else if (kind == "impossible") {
    goal.setAborted(result_of(info, "impossible", info.reason), info.reason);
  } else if (auto g = given_up_.find(request); g != given_up_.end()) {
    goal.setAborted(result_of(info, "failed", g->second), g->second);
  } else {
    goal.setCanceled(result_of(info, "cancelled", ""));
  }
}

void Node::pump() {
  if (pumping_) return;
  pumping_ = true;
  // Robot by robot in the problem's order; a robot's action may change what the next
  // robot is given (its deletions apply when it starts), which the executive accounts for.
  for (const std::string& robot : robots_) {
    if (flights_.count(robot)) continue;
    std::optional<chop::Action> action = robot.empty() ? ex_.next_action(now()) : ex_.next_action(robot, now());
    if (action) start_flight(*action);
  }
  pumping_ = false;
}

void Node::start_flight(const chop::Action& action) {
  InFlight f;
  f.action = action;
  f.server = server_for(action.robot, action.name);
  f.client = &client(f.server);
  InFlight& flight = flights_[action.robot] = f;
  if (flight.client->isServerConnected()) {
    send(flight);
  } else {
    flight.deadline = ros::SteadyTime::now() + ros::WallDuration(config_.server_wait);
  }
}

void Node::send(InFlight& f) {
  chop_msgs::ExecuteGoal goal;
  goal.action_id = f.action.id;
  goal.name = f.action.name;
  goal.args = f.action.args;
  goal.text = f.action.text;
  goal.duration = f.action.duration;
  goal.request = f.action.request;
  goal.task = ex_.request(f.action.request).task;
  goal.robot = f.action.robot;
  const uint64_t id = f.action.id;
  const std::string robot = f.action.robot;
  f.goal = f.client->sendGoal(goal, [this, robot, id](SkillGoal g) { on_transition(robot, id, g); });
  f.sent = true;
  f.deadline = ros::SteadyTime::now() + ros::WallDuration(config_.execute_timeout + f.action.duration * config_.time_unit);
}

void Node::on_tick(const ros::SteadyTimerEvent&) {
  const ros::SteadyTime t = ros::SteadyTime::now();
  if (!servers_checked_ && t >= servers_checked_at_) warn_missing_servers();
  // A failure report pumps, which may give other robots actions: walk the robots, not the map.
  for (const std::string& robot : robots_) {
    auto it = flights_.find(robot);
    if (it == flights_.end()) continue;
    InFlight& f = it->second;
    if (!f.sent) {
      if (f.client->isServerConnected()) {
        send(f);
        publish_feedback();
      } else if (t >= f.deadline) {
        report_failure(robot, {}, "no skill server '" + f.server + "' (waited " + std::to_string(config_.server_wait) + " s)");
      }
    } else if (t >= f.deadline) {
      f.goal.cancel();
      report_failure(robot, {}, "skill server '" + f.server + "' did not answer in time");
    }
  }
}

namespace {
class Deferred : public ros::CallbackInterface {
public:
  explicit Deferred(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

private:
  std::function<void()> f_;
};
}  // namespace

void Node::defer(std::function<void()> f) { nh_.getCallbackQueue()->addCallback(boost::make_shared<Deferred>(std::move(f))); }

void Node::on_transition(const std::string& robot, uint64_t action, SkillGoal goal) {
  if (goal.getCommState() != actionlib::CommState::DONE) return;
  actionlib::TerminalState state = goal.getTerminalState();
  chop_msgs::ExecuteResultConstPtr result = goal.getResult();
  defer([this, robot, action, state, result] { on_result(robot, action, state, result); });
}

void Node::on_result(const std::string& robot, uint64_t action, const actionlib::TerminalState& state,
                     const chop_msgs::ExecuteResultConstPtr& result) {
  // A late result of an action already given up (timed out) is ignored.
  auto it = flights_.find(robot);
  if (it == flights_.end() || !it->second.sent || it->second.action.id != action) return;
  if (state == actionlib::TerminalState::SUCCEEDED && result && result->success) {
    flights_.erase(it);
    ex_.done(action, now());
    pump();
    publish_feedback();
    return;
  }
  chop::WorldChange changes;
  std::string why = "skill server: " + state.toString();
  if (result) {
    changes = {result->add, result->del};
    if (!result->message.empty()) why = result->message;
  }
  report_failure(robot, changes, why);
}

void Node::report_failure(const std::string& robot, const chop::WorldChange& changes, const std::string& why) {
  auto it = flights_.find(robot);
  const uint64_t action = it->second.action.id;
  const uint32_t request = it->second.action.request;
  ROS_WARN_STREAM("action " << it->second.action.text << (robot.empty() ? "" : " of " + robot) << " failed: " << why);
  flights_.erase(it);
  try {
    ex_.failed(action, changes, now(), why);
  } catch (const chop::Error& e) {
    // The skill server's world changes do not read: the failure still counts.
    ROS_ERROR_STREAM("ignored the world changes of a failed action:\n" << e.what());
    ex_.failed(action, {}, now(), why);
  }
  give_up_if_failing(request);
  pump();
  publish_feedback();
}

void Node::give_up_if_failing(uint32_t request) {
  if (config_.max_action_failures <= 0) return;
  chop::RequestInfo info = ex_.request(request);
  if (finished(info.state) || info.failures < static_cast<uint32_t>(config_.max_action_failures)) return;
  given_up_[request] = "gave up after " + std::to_string(info.failures) + " failed actions";
  ex_.note("giving up " + info.task + ": " + given_up_[request], now());
  ex_.cancel(request, now());
}

void Node::publish_feedback() {
  if (goals_.empty()) return;
  // Each robot's requests in the order its part of the plan serves them.
  std::map<std::string, std::vector<uint32_t>> order;
  for (const chop::PlannedStep& step : ex_.plan()) {
    std::vector<uint32_t>& o = order[step.robot];
    if (std::find(o.begin(), o.end(), step.request) == o.end()) o.push_back(step.request);
  }
  for (auto& [id, goal] : goals_) {
    chop::RequestInfo info = ex_.request(id);
    chop_msgs::RequestFeedback fb;
    fb.status = chop::to_string(info.state);
    fb.request = static_cast<int32_t>(id);
    fb.robot = info.robot;
    const std::vector<uint32_t>& o = order[info.robot];
    auto pos = std::find(o.begin(), o.end(), id);
    fb.queue_position = pos == o.end() ? -1 : static_cast<int32_t>(pos - o.begin());
    fb.category = info.category;
    if (const InFlight* f = flight_of_request(id)) fb.action = f->action.text;
    goal.publishFeedback(fb);
  }
}

const Node::InFlight* Node::flight_of_request(uint32_t request) const {
  for (const auto& [robot, f] : flights_)
    if (f.action.request == request) return &f;
  return nullptr;
}

std::string Node::server_for(const std::string& robot, const std::string& op) const {
  if (!robot.empty()) return config_.robot_servers.at(robot);
  return config_.skill_server_prefix.empty() ? config_.skill_server : config_.skill_server_prefix + ros_name(op);
}

Node::SkillClient& Node::client(const std::string& server) {
  std::unique_ptr<SkillClient>& c = clients_[server];
  // On the node's callback queue: its callbacks run in ros::spin()'s thread, like everything else.
  if (!c) c = std::make_unique<SkillClient>(nh_, server);
  return *c;
}

}  // namespace chop_ros
