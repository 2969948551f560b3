#!/usr/bin/python3
"""A ~robot_servers that does not fit the problem stops the node at start with exit code
30 and a message saying what was expected: a robot the problem does not name, the
parameter on a problem without robots, a list where a dictionary belongs.
bad_parameters.launch starts one node for each under roslaunch, with a master of its own
on a free port; roslaunch stays up after its nodes died, so the test stops it once it has
reported all three."""
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import unittest

LAUNCH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_parameters.launch")
EXPECTED = {
    "unknown_robot": "~robot_servers: expected one of the problem's robots (r1, r2, r3), found 'r9'",
    "no_robots": "~robot_servers is set, but the problem names no robots (no (robot NAME) atoms)",
    "not_a_dictionary": "~robot_servers: expected a dictionary {robot: action server}, found another type",
}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run_launch(timeout=60):
    """roslaunch's output until every node of the launch file died (or the timeout)."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    proc = subprocess.Popen(["/usr/bin/python3", "/usr/bin/roslaunch", "-p", str(port), LAUNCH], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace")
    lines = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
    reader.start()
    end = time.monotonic() + timeout
    while time.monotonic() < end and sum("process has died" in line for line in list(lines)) < len(EXPECTED):
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    reader.join(timeout=5)
    return "".join(lines)


class BadParameters(unittest.TestCase):
    def test_robot_servers_that_do_not_fit(self):
        log = run_launch()
        for node, message in EXPECTED.items():
            self.assertIn("chop_ros: " + message + "\n", log, log)
            died = re.search(r"\[%s-\d+\] process has died \[pid \d+, exit code (-?\d+)" % node, log)
            self.assertIsNotNone(died, "%s did not stop:\n%s" % (node, log))
            self.assertEqual(died.group(1), "30", node)


if __name__ == "__main__":
    unittest.main(argv=sys.argv, verbosity=2)
