#!/usr/bin/python3
"""Two robots, and r2's skill server is missing: r2's actions fail cleanly (each after
the node's ~server_wait, with the server's name in the reason), its requests are given
up after ~max_action_failures, and r1 works on unaffected, its server receiving only r1's
actions. The executive is not told that r2 is absent (it has no call for that): it keeps
giving r2 the requests r2 would finish first, and the node fails them instead of waiting.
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
        self.assertEqual({r.robot: r.connected for r in schedule().robots}, {"r1": True, "r2": False})
        wait_until(lambda: world.get_num_connections() > 0, 10)

        # Only r2 cleans: its mop waits for /r2/execute, fails, is tried again, and the
        # request is given up. Meanwhile Anna falls: r1 serves her (r2 counts as mopping).
        sent = time.monotonic()
        cleaning = requests.send("(clean lounge)")
        n = len(log.of_kind("change"))
        world.publish(WorldChange(add=["(on-floor anna)"], source="camera"))
        self.assertTrue(wait_until(lambda: len(log.of_kind("change")) > n, 10), "the node saw no world change")
        emergency = requests.send("(emergency_fall anna)")
        # A request pinned to r2 fails the same way.
        tv = requests.send("(switch_on tv)", robot="r2")
        for h in (cleaning, tv):
            result = Requests.finished(h, 30)
            self.assertIsNotNone(result, "a request for r2 hung")
            self.assertEqual(result.outcome, "failed", result.reason)
            self.assertEqual(result.reason, "gave up after 2 failed actions")
            self.assertEqual(result.failures, 2)
        # Four actions of r2, one after the other, each failing after the wait (and not
        # much later: the node never waits on a missing server beyond it).
        self.assertLess(time.monotonic() - sent, 4 * SERVER_WAIT + 8)
        fails = [(t, e) for t, e in log.of_kind("fail")]
        self.assertEqual(len(fails), 4, [e.text for _, e in fails])
        for t, e in fails:
            self.assertEqual(e.robot, "r2", e.text)
            self.assertIn("no skill server '/r2/execute' (waited 1.0", e.text)
        starts = {e.seq: t for t, e in log.of_kind("start") if e.robot == "r2"}
        for (failed, e), start in zip(fails, sorted(starts.values())):
            self.assertGreaterEqual(failed - start, SERVER_WAIT - 0.05)
            self.assertLess(failed - start, SERVER_WAIT + 2.0)

        result = Requests.finished(emergency, 30)
        self.assertIsNotNone(result, "the emergency did not finish")
        self.assertEqual(result.outcome, "done", result.reason)
        self.assertEqual(list(result.robots), ["r1"])
        self.assertEqual(r1.texts(), ["(!go r1 dock room1)", "(!lift r1 anna)", "(!call-nurse r1 anna)"])
        self.assertTrue(all(g.robot == "r1" for g in r1.received()))
        # The node is idle again, nothing left running on either robot.
        self.assertTrue(wait_until(lambda: all(r.running == "" for r in schedule().robots), 10))


if __name__ == "__main__":
    rospy.init_node("test_fleet_missing_server")
    rostest.rosrun("chop_ros", "fleet_missing_server", FleetMissingServer, sys.argv)
