// chop_ros: chop's public executive (chop/executive.h) as a ROS 1 node.
//
// Requests arrive as goals of the `request` action; each action of the plan goes as an
// `Execute` goal to a skill server, and its result goes back to the executive, which
// replans between actions. With several robots (the problem's `(robot NAME)` atoms),
// each robot has its own Execute server ("/r1/execute") and its own control loop: the
// node asks the executive for that robot's next action whenever the robot is free.
// A skill server that is not there, or a goal that outlives its timeout, is a failed
// action: the executive replans, the node never waits forever.
//
// The node is single-threaded: every callback runs in ros::spin()'s thread, so the
// executive (which is not thread-safe) needs no lock.
#pragma once

#include <actionlib/client/action_client.h>
#include <actionlib/server/action_server.h>
#include <ros/ros.h>

#include <chop_msgs/Event.h>
#include <chop_msgs/ExecuteAction.h>
#include <chop_msgs/GetSchedule.h>
#include <chop_msgs/RequestAction.h>
#include <chop_msgs/WorldChange.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "chop/executive.h"

namespace chop_ros {

// What the node reads from its private parameters (~domain, ~problem, ...).
struct NodeConfig {
  std::string domain, problem, priorities, durations;
  // One skill server for every operator, or (prefix set) one per operator:
  // prefix + the operator's name without '!' and with '-' as '_' ("skill/power_on").
  std::string skill_server = "skill";
  std::string skill_server_prefix;
  // With several robots: robot -> its Execute server; a robot not listed gets "/ROBOT/execute".
  std::map<std::string, std::string> robot_servers;
  double execute_timeout = 30;   // seconds (wall clock) beyond the action's expected duration
  double server_wait = 2;        // seconds to wait for a skill server to appear
  int max_action_failures = 5;   // a request whose actions failed this often is given up; 0: never
  double time_unit = 1;          // ROS seconds per unit of the executive's time (durations, priorities)
  chop::ExecutiveOptions options;
};

NodeConfig read_config(ros::NodeHandle& private_nh);

class Node {
public:
  Node(ros::NodeHandle& nh, const NodeConfig& config);
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

private:
  using RequestServer = actionlib::ActionServer<chop_msgs::RequestAction>;
  using GoalHandle = RequestServer::GoalHandle;
  using SkillClient = actionlib::ActionClient<chop_msgs::ExecuteAction>;
  using SkillGoal = SkillClient::GoalHandle;

  // The action given to a skill server and not yet reported to the executive: at most
  // one per robot.
  struct InFlight {
    chop::Action action;  // action.robot: the robot running it (empty: the one implicit robot)
    SkillClient* client = nullptr;
    std::string server;
    bool sent = false;  // false: waiting for the server to appear
    SkillGoal goal;    ros::SteadyTime deadline;
  };

  double now() const;  // the executive's time: ROS time since start, in time units
  void on_goal(GoalHandle goal);
  void on_cancel(GoalHandle goal);
  void on_world(const chop_msgs::WorldChange& msg);
  bool on_schedule(chop_msgs::GetSchedule::Request& req, chop_msgs::GetSchedule::Response& res);
  void on_event(const chop::Event& event);
  void finish_goal(uint32_t request, const std::string& kind);

  // Gives each free robot its next action, sent to that robot's skill server.
  void pump();
  void start_flight(const chop::Action& action);
  void send(InFlight& flight);
  void on_tick(const ros::SteadyTimerEvent&);
  void on_transition(const std::string& robot, uint64_t action, SkillGoal goal);
  void on_result(const std::string& robot, uint64_t action, const actionlib::TerminalState& state,
                 const chop_msgs::ExecuteResultConstPtr& result);
  // Runs `f` from the callback queue after the current callback: a goal handle must
  // not be released, nor the next goal sent, inside the handle's own callback.
  void defer(std::function<void()> f);
  void report_failure(const std::string& robot, const chop::WorldChange& changes, const std::string& why);
  void give_up_if_failing(uint32_t request);
  void publish_feedback();

  // robots_: the problem's robots, or one empty name for its one implicit robot; each
  // robot's server from ~robot_servers (checked against the problem), connected at once.
  void set_up_robots();
  // Once, ~server_wait after start: a warning for each robot whose server is not there.
  void warn_missing_servers();
  std::string server_for(const std::string& robot, const std::string& op) const;
  const InFlight* flight_of_request(uint32_t request) const;
  SkillClient& client(const std::string& server);

  ros::NodeHandle& nh_;
  NodeConfig config_;
  chop::Executive ex_;
  ros::Time start_;
  ros::Publisher events_;
  ros::Subscriber world_;
  ros::ServiceServer schedule_;
  std::unique_ptr<RequestServer> requests_;
  std::map<std::string, std::unique_ptr<SkillClient>> clients_;
  std::map<uint32_t, GoalHandle> goals_;          // request id -> its goal
  std::map<std::string, uint32_t> goal_requests_; // goal id -> request id
  std::map<uint32_t, std::string> given_up_;      // request id -> why the node gave it up
  std::vector<std::string> robots_;               // in the problem's order; {""}: one implicit robot
  std::map<std::string, InFlight> flights_;       // robot -> its action given out
  ros::SteadyTimer tick_;
  ros::SteadyTime servers_checked_at_;
  bool servers_checked_ = false;
  bool pumping_ = false;
};

}  // namespace chop_ros
