#!/usr/bin/python3
"""Robot skills for chop_ros as actionlib servers of chop_msgs/Execute.

Each action "runs" for its expected duration times ~time_scale seconds (scaled-down
sleeps) and succeeds, except:
  ~fail_action  the action text to fail, e.g. "(!vacuum kitchen)"; empty: none
  ~fail_times   how many times it fails (default 1)
  ~fail_add     atoms the failure adds to the world, e.g. ["(blocked kitchen)"]
  ~fail_message why, for the executive's log (default "the skill failed")
  ~hang         operators whose goals are never answered (to show the node's timeout)
  ~robot        with several robots: the robot these skills belong to; a goal for another
                robot (the goal's `robot`) is aborted, never run
Servers: one named ~server (default "skill") for every operator, or, with ~prefix set,
one per operator in ~operators: prefix + name without '!' and with '-' as '_'.
"""
import threading
import time

import actionlib
import rospy
from chop_msgs.msg import ExecuteAction, ExecuteResult


def ros_name(op):
    return "".join(c if c.isalnum() else "_" for c in op.lstrip("!"))


class Skills:
    def __init__(self):
        self.time_scale = float(rospy.get_param("~time_scale", 0.05))
        self.fail_action = rospy.get_param("~fail_action", "")
        self.fails_left = int(rospy.get_param("~fail_times", 1))
        self.fail_add = list(rospy.get_param("~fail_add", []))
        self.fail_message = rospy.get_param("~fail_message", "the skill failed")
        self.hang = set(rospy.get_param("~hang", []))
        self.robot = rospy.get_param("~robot", "")
        self.lock = threading.Lock()
        prefix = rospy.get_param("~prefix", "")
        if prefix:
            names = [prefix + ros_name(op) for op in rospy.get_param("~operators", [])]
        else:
            names = [rospy.get_param("~server", "skill")]
        self.servers = []
        for name in names:
            server = actionlib.SimpleActionServer(name, ExecuteAction, execute_cb=self.make_cb(name), auto_start=False)
            server.start()
            self.servers.append(server)
            rospy.loginfo("skill server %s ready", name)

    def make_cb(self, name):
        return lambda goal: self.execute(name, goal)

    def server(self, name):
        return next(s for s in self.servers if s.action_server.ns == name)

    def execute(self, name, goal):
        server = self.server(name)
        if self.robot and goal.robot != self.robot:
            rospy.logerr("%s: %s is for robot '%s', these are %s's skills", name, goal.text, goal.robot, self.robot)
            server.set_aborted(ExecuteResult(success=False, message="sent to %s's skill server" % self.robot))
            return
        if goal.name in self.hang:
            rospy.loginfo("%s: not answering %s", name, goal.text)
            while not rospy.is_shutdown() and not server.is_preempt_requested():
                time.sleep(0.01)
            server.set_preempted()
            return
        end = time.monotonic() + goal.duration * self.time_scale
        while time.monotonic() < end:
            if server.is_preempt_requested() or rospy.is_shutdown():
                server.set_preempted(ExecuteResult(success=False, message="preempted"))
                return
            time.sleep(min(0.01, max(0.0, end - time.monotonic())))
        with self.lock:
            failing = goal.text == self.fail_action and self.fails_left > 0
            if failing:
                self.fails_left -= 1
        if failing:
            rospy.loginfo("%s: %s fails", name, goal.text)
            server.set_aborted(ExecuteResult(success=False, add=self.fail_add, message=self.fail_message))
        else:
            server.set_succeeded(ExecuteResult(success=True))


if __name__ == "__main__":
    rospy.init_node("skill_server")
    Skills()
    rospy.spin()
