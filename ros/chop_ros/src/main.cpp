// chop_ros: the node's entry point. Exit codes as chop's (docs/exit-codes.md):
// 20 bad input (domain, problem, tables), 30 bad parameters, 40 internal error.
#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "chop_ros");
  if (!std::getenv("ROS_IP") && !std::getenv("ROS_HOSTNAME"))
    ROS_WARN("neither ROS_IP nor ROS_HOSTNAME is set: the node advertises this machine's host name, "
             "and ROS 1 has no authentication; run it on a trusted network (see docs/ros.md)");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  chop_ros::NodeConfig config;
  try {
    config = chop_ros::read_config(private_nh);
  } catch (const std::exception& e) {
    std::cerr << "chop_ros: " << e.what() << "\n";
    return 30;
  }
  try {
    chop_ros::Node node(nh, config);
    ros::spin();
  } catch (const chop::Error& e) {
    std::cerr << e.what();
    return 20;
  } catch (const std::invalid_argument& e) {
    // A parameter that does not fit the problem (~robot_servers naming no robot of it).
    std::cerr << "chop_ros: " << e.what() << "\n";
    return 30;
  } catch (const std::exception& e) {
    // A call the executive refused (chop::StateError) is a bug of the node.
    std::cerr << "chop_ros: internal error: " << e.what() << "\n";
    return 40;
  }
  return 0;
}
