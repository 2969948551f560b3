"""Helpers for chop_ros's rostest tests: the node's event log, request goals."""
import os
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from chop_msgs.msg import Event, ExecuteAction, ExecuteResult, RequestAction, RequestGoal

EXAMPLE = os.path.join(os.environ.get("CHOP_SOURCE_DIR", ""), "examples", "home-dynamic")


def wait_until(predicate, timeout, step=0.01):
    """Waits (wall clock) until predicate() holds; returns whether it did."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(step)
    return predicate()


class EventLog:
    """Every Event the node publishes on `events`, with the wall time it came."""

    def __init__(self):
        self.lock = threading.Lock()
        self.events = []
        self.sub = rospy.Subscriber("events", Event, self.on_event, queue_size=1000)

    def on_event(self, msg):
        with self.lock:
            self.events.append((time.monotonic(), msg))

    def of_kind(self, kind):
        with self.lock:
            return [(t, e) for t, e in self.events if e.kind == kind]

    def started(self):
        """The actions started, in order: "(!move dock hall)"."""
        return [e.text.split(" for ")[0][len("start "):] for _, e in self.of_kind("start")]


class Requests:
    """The node's `request` action, several goals at once."""

    def __init__(self):
        self.client = actionlib.ActionClient("request", RequestAction)
        if not self.client.wait_for_server(rospy.Duration(30)):
            raise RuntimeError("no request action server")
        self.feedback = {}

    def send(self, task, robot=""):
        """A request; `robot` pins it to that robot (several robots)."""
        return self.client.send_goal(RequestGoal(task=task, robot=robot), feedback_cb=self.on_feedback)

    @staticmethod
    def goal_id(handle):
        return handle.comm_state_machine.action_goal.goal_id.id

    def on_feedback(self, handle, fb):
        self.feedback.setdefault(self.goal_id(handle), []).append(fb)

    def feedback_of(self, handle):
        return list(self.feedback.get(self.goal_id(handle), []))

    @staticmethod
    def accepted(handle, timeout=10):
        """Waits until the node took the goal (or finished it); returns its status."""
        wait_until(lambda: handle.get_goal_status() not in (GoalStatus.PENDING,), timeout)
        return handle.get_goal_status()

    @staticmethod
    def finished(handle, timeout):
        done = wait_until(lambda: handle.get_comm_state() == actionlib.CommState.DONE, timeout)
        return handle.get_result() if done else None


class RobotSkills:
    """One robot's Execute server inside the test: every action takes its expected
    duration times `time_unit` seconds and succeeds; the goals it got are kept, so a
    test can say which robot's server ran what."""

    def __init__(self, name, time_unit):
        self.name = name
        self.time_unit = time_unit
        self.lock = threading.Lock()
        self.goals = []
        self.server = actionlib.SimpleActionServer(name, ExecuteAction, execute_cb=self.execute, auto_start=False)
        self.server.start()

    def execute(self, goal):
        with self.lock:
            self.goals.append(goal)
        end = time.monotonic() + goal.duration * self.time_unit
        while time.monotonic() < end:
            if self.server.is_preempt_requested() or rospy.is_shutdown():
                self.server.set_preempted(ExecuteResult(success=False, message="preempted"))
                return
            time.sleep(0.005)
        self.server.set_succeeded(ExecuteResult(success=True))

    def received(self):
        with self.lock:
            return list(self.goals)

    def texts(self):
        return [g.text for g in self.received()]
