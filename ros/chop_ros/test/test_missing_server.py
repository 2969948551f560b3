#!/usr/bin/python3
"""A skill server that is not there, or one that never answers, fails its action within
the node's limits; the node replans, and gives the request up after repeated failures
instead of hanging."""
import os
import sys
import time
import unittest

import rospy
import rostest
from chop_msgs.msg import WorldChange

sys.path.insert(0, os.path.dirname(__file__))
from chop_ros_testing import EventLog, Requests, wait_until  # noqa: E402

SERVER_WAIT = 2.0      # the node's ~server_wait in missing_server.test
EXECUTE_TIMEOUT = 1.0  # its ~execute_timeout; time_unit 0.01 adds 0.01 s per unit of duration


class MissingServer(unittest.TestCase):
    def setUp(self):
        self.log = EventLog()
        self.requests = Requests()

    def fails_with(self, text):
        return [(t, e) for t, e in self.log.of_kind("fail") if text in e.text]

    def test_missing_server_fails_within_wait(self):
        sent = time.monotonic()
        h = self.requests.send("(open_tv tv)")
        result = Requests.finished(h, 30)
        self.assertIsNotNone(result, "the request hung")
        self.assertEqual(result.outcome, "failed", result.reason)
        self.assertEqual(result.failures, 2)
        # The result and the log's events come on different topics: the second failure's
        # event may arrive just after the result.
        wait_until(lambda: len(self.fails_with("no skill server 'skill/power_on'")) >= 2, 5)
        fails = self.fails_with("no skill server 'skill/power_on'")
        self.assertEqual(len(fails), 2, [e.text for _, e in self.log.of_kind("fail")])
        starts = [t for t, e in self.log.of_kind("start") if "(!power-on tv)" in e.text]
        for (start, (failed, _)) in zip(starts, fails):
            self.assertLess(failed - start, SERVER_WAIT + 2.0)
            self.assertGreaterEqual(failed - start, SERVER_WAIT - 0.05)
        self.assertLess(time.monotonic() - sent, 2 * (SERVER_WAIT + 2.0) + 10)

    def test_silent_server_times_out(self):
        world = rospy.Publisher("world", WorldChange, queue_size=10)
        wait_until(lambda: world.get_num_connections() > 0, 10)
        n = len(self.log.of_kind("change"))
        world.publish(WorldChange(add=["(on-floor person2)"], source="camera"))
        self.assertTrue(wait_until(lambda: len(self.log.of_kind("change")) > n, 10))
        h = self.requests.send("(emergency_fall person2)")
        result = Requests.finished(h, 30)
        self.assertIsNotNone(result, "the request hung")
        self.assertEqual(result.outcome, "failed", result.reason)
        wait_until(lambda: len(self.fails_with("did not answer in time")) >= 2, 5)
        fails = self.fails_with("did not answer in time")
        self.assertEqual(len(fails), 2, [e.text for _, e in self.log.of_kind("fail")])
        starts = [t for t, e in self.log.of_kind("start") if "(!lift person2)" in e.text]
        for (start, (failed, _)) in zip(starts, fails):
            self.assertLess(failed - start, EXECUTE_TIMEOUT + 2.0)
            self.assertGreaterEqual(failed - start, EXECUTE_TIMEOUT - 0.05)


if __name__ == "__main__":
    rospy.init_node("test_missing_server")
    rostest.rosrun("chop_ros", "missing_server", MissingServer, sys.argv)
