#!/usr/bin/python3
"""Two robots, and r2's skill server is missing at the start: ~server_wait after the
start the node takes r2 out of service (the executive gives it nothing), so no action is
sent to a server that is not there and nothing fails. Anna's fall goes to r1; the cleaning
that only r2 can do, and a request pinned to r2, wait (never impossible, never failed).
When r2's server appears, r2 is back in service and serves them, its server receiving
only r2's actions.
"""
import os
import sys
import time
import unittest

import rospy
import rostest
from chop_msgs.msg import WorldChange
from chop_msgs.srv import GetSchedule

sys.path.insert(0, os.path.dirname(__file__))
from chop_ros_testing import EventLog, Requests, RobotSkills, wait_until  # noqa: E402

TIME_UNIT = 0.1    # fleet_missing_server.test's ~time_unit
SERVER_WAIT = 1.0  # its ~server_wait


class FleetMissingServer(unittest.TestCase):
    def test_missing_robot_server(self):
        r1 = RobotSkills("/r1/execute", TIME_UNIT)
        log = EventLog()
        self.assertTrue(wait_until(lambda: log.sub.get_num_connections() > 0, 10), "no events topic")
        requests = Requests()
        world = rospy.Publisher("world", WorldChange, queue_size=10)
        rospy.wait_for_service("schedule", 30)
        schedule = rospy.ServiceProxy("schedule", GetSchedule)
        self.assertTrue(wait_until(lambda: any(r.connected for r in schedule().robots), 20))
        # ~server_wait after the start, r2 (no server) is out of service.
        self.assertTrue(wait_until(lambda: {r.robot: r.in_service for r in schedule().robots} == {"r1": True, "r2": False}, 20),
                        [(r.robot, r.connected, r.in_service) for r in schedule().robots])
        self.assertEqual({r.robot: r.connected for r in schedule().robots}, {"r1": True, "r2": False})
        self.assertTrue(any(e.robot == "r2" and e.text.startswith("r2 out of service") for _, e in log.of_kind("note")),
                        [e.text for _, e in log.of_kind("note")])
        wait_until(lambda: world.get_num_connections() > 0, 10)

        cleaning = requests.send("(clean lounge)")   # only r2 cleans
        tv = requests.send("(switch_on tv)", robot="r2")
        n = len(log.of_kind("change"))
        world.publish(WorldChange(add=["(on-floor anna)"], source="camera"))
        self.assertTrue(wait_until(lambda: len(log.of_kind("change")) > n, 10), "the node saw no world change")
        emergency = requests.send("(emergency_fall anna)")
        result = Requests.finished(emergency, 30)
        self.assertIsNotNone(result, "the emergency did not finish")
        self.assertEqual(result.outcome, "done", result.reason)
        self.assertEqual(list(result.robots), ["r1"])
        self.assertEqual(r1.texts(), ["(!go r1 dock room1)", "(!lift r1 anna)", "(!call-nurse r1 anna)"])
        # r2's requests wait for it: nothing was sent to /r2/execute, nothing failed.
        rows = {row.task: row for row in schedule().rows}
        for task in ("(clean lounge)", "(switch_on tv)"):
            self.assertEqual(rows[task].state, "waiting", (task, rows[task].state, rows[task].reason))
        self.assertEqual(log.of_kind("fail"), [])
        self.assertFalse(any(e.robot == "r2" for _, e in log.of_kind("start")))

        # r2's server appears: r2 is back and serves what waited for it.
        r2 = RobotSkills("/r2/execute", TIME_UNIT)
        for h in (cleaning, tv):
            result = Requests.finished(h, 60)
            self.assertIsNotNone(result, "a request for r2 did not finish once r2 was back")
            self.assertEqual(result.outcome, "done", result.reason)
            self.assertEqual(list(result.robots), ["r2"])
        self.assertTrue(any(e.text == "r2 back in service" for _, e in log.of_kind("note")))
        self.assertTrue(r2.received())
        self.assertTrue(all(g.robot == "r2" for g in r2.received()))
        self.assertTrue(all(g.robot == "r1" for g in r1.received()))
        self.assertEqual(log.of_kind("fail"), [])
        self.assertTrue(wait_until(lambda: all(r.running == "" for r in schedule().robots), 10))


if __name__ == "__main__":
    rospy.init_node("test_fleet_missing_server")
    rostest.rosrun("chop_ros", "fleet_missing_server", FleetMissingServer, sys.argv)
