#!/usr/bin/python3
"""Two robots, two skill servers: each robot's actions go to its own server, an emergency
goes to the robot that would finish it first, a pinned request to its robot only.

carehome2/problem.jshop: r1 (lifts, carries) waits at the dock; r2 (lifts, cleans) is in
the lounge, two minutes from Anna's room, where r1 is six away. r2 starts mopping the
lounge (20 minutes, carehome2/fleet.durations). Anna falls a minute later: r1 would be done
helping her after 6 + 3 + 1 = 10 minutes, r2 only after its mop and then 2 + 3 + 1, so
the emergency goes to r1, the robot farther away but free. When both are free again the
TV, pinned to r1, goes to r1 (r2 stands next to it), and the radio to r2.
The actions each server receives are those `chop run` gives each robot on the same events
(carehome2/morning.events).
"""
import json
import os
import subprocess
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from chop_msgs.msg import WorldChange
from chop_msgs.srv import GetSchedule

sys.path.insert(0, os.path.dirname(__file__))
from chop_ros_testing import EventLog, Requests, RobotSkills, wait_until  # noqa: E402

TIME_UNIT = 0.1  # fleet.test's ~time_unit: ROS seconds per minute of the tables
HERE = os.path.dirname(os.path.abspath(__file__))
CAREHOME = os.path.join(os.environ.get("CHOP_SOURCE_DIR", ""), "examples", "carehome")
SERVERS = {"r1": "/lifter/execute", "r2": "/r2/execute"}  # fleet.test's ~robot_servers, and r2's default

R1_ACTIONS = ["(!go r1 dock room1)", "(!lift r1 anna)", "(!call-nurse r1 anna)", "(!go r1 room1 lounge)", "(!open r1 tv)"]
R2_ACTIONS = ["(!mop r2 lounge)", "(!go r2 lounge room1)", "(!open r2 radio)"]


def chop_run_actions_by_robot():
    """The actions `chop run` gives each robot on carehome2's morning, in order."""
    cmd = [os.environ["CHOP_TOOL"], "run", CAREHOME + "/domain.jshop", HERE + "/carehome2/problem.jshop",
           "--priorities", CAREHOME + "/carehome.priorities", "--durations", HERE + "/carehome2/fleet.durations",
           "--events", HERE + "/carehome2/morning.events", "--format", "json"]
    doc = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    by_robot = {}
    for e in doc["log"]:
        if e["event"] == "start":
            by_robot.setdefault(e["robot"], []).append(e["text"].split(" for ")[0][len("start "):])
    return by_robot


class Fleet(unittest.TestCase):
    def test_two_robots(self):
        skills = {robot: RobotSkills(name, TIME_UNIT) for robot, name in SERVERS.items()}
        log = EventLog()
        self.assertTrue(wait_until(lambda: log.sub.get_num_connections() > 0, 10), "no events topic")
        requests = Requests()
        world = rospy.Publisher("world", WorldChange, queue_size=10)
        rospy.wait_for_service("schedule", 30)
        schedule = rospy.ServiceProxy("schedule", GetSchedule)
        self.assertTrue(wait_until(lambda: all(r.connected for r in schedule().robots), 20),
                        "the node did not connect to both skill servers")
        self.assertEqual({r.robot: r.server for r in schedule().robots}, SERVERS)
        wait_until(lambda: world.get_num_connections() > 0, 10)

        cleaning = requests.send("(clean lounge)")
        self.assertTrue(wait_until(lambda: skills["r2"].texts(), 20), "r2 was not sent the mopping")
        n = len(log.of_kind("change"))
        world.publish(WorldChange(add=["(on-floor anna)"], source="camera"))
        self.assertTrue(wait_until(lambda: len(log.of_kind("change")) > n, 10), "the node saw no world change")
        emergency = requests.send("(emergency_fall anna)")
        result = Requests.finished(emergency, 30)
        self.assertIsNotNone(result, "the emergency did not finish")
        self.assertEqual(result.outcome, "done", result.reason)
        self.assertEqual(list(result.robots), ["r1"])
        # r2's mop alone lasts 20 minutes from its start: r1 was the one to finish first.
        mop_start = [r for r in schedule().rows if r.task == "(clean lounge)"][0].start
        self.assertLess(result.finish, mop_start + 20)
        self.assertIn("r1", [fb.robot for fb in requests.feedback_of(emergency)])
        self.assertEqual(skills["r2"].texts(), ["(!mop r2 lounge)"], "r2 was preempted or given the emergency")
        result = Requests.finished(cleaning, 30)
        self.assertEqual(result.outcome, "done", result.reason)
        self.assertEqual(list(result.robots), ["r2"])

        # A pin that names no robot is rejected with the executive's message.
        bad = requests.send("(switch_on tv)", robot="r9")
        result = Requests.finished(bad, 10)
        self.assertEqual(bad.get_goal_status(), GoalStatus.REJECTED)
        self.assertEqual(result.outcome, "rejected")
        self.assertIn("no robot is called 'r9' (the robots: r1, r2)", result.reason)

        tv = requests.send("(switch_on tv)", robot="r1")
        radio = requests.send("(switch_on radio)")
        for h, robot in ((tv, "r1"), (radio, "r2")):
            result = Requests.finished(h, 30)
            self.assertIsNotNone(result, "a request did not finish")
            self.assertEqual(result.outcome, "done", result.reason)
            self.assertEqual(list(result.robots), [robot])

        print("r1's server: " + " ".join(skills["r1"].texts()))
        print("r2's server: " + " ".join(skills["r2"].texts()))
        self.assertEqual(skills["r1"].texts(), R1_ACTIONS)
        self.assertEqual(skills["r2"].texts(), R2_ACTIONS)
        # Each server got only its own robot's actions: the goal names the robot, and so
        # does the action's first argument (the domain's operators take the robot first).
        for robot, server in skills.items():
            for g in server.received():
                self.assertEqual(g.robot, robot, g.text)
                self.assertEqual(g.args[0], robot, g.text)
        self.assertEqual(chop_run_actions_by_robot(), {"r1": R1_ACTIONS, "r2": R2_ACTIONS})
        # The log names the robot of every action it starts.
        starts = {e.text.split(" for ")[0][len("start "):]: e.robot for _, e in log.of_kind("start")}
        for robot, actions in (("r1", R1_ACTIONS), ("r2", R2_ACTIONS)):
            for a in actions[1:]:
                self.assertEqual(starts.get(a), robot, a)
        rows = {r.task: r for r in schedule().rows}
        self.assertEqual(list(rows["(emergency_fall anna)"].robots), ["r1"])
        self.assertEqual(list(rows["(switch_on radio)"].robots), ["r2"])


if __name__ == "__main__":
    rospy.init_node("test_fleet")
    rostest.rosrun("chop_ros", "fleet", Fleet, sys.argv)
