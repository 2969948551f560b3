#!/usr/bin/python3
"""Sends one request to chop_ros and prints its feedback and result.

    ros/chop_ros/scripts/request.py "(emergency_fall person2)" [--robot NAME] [--cancel-after SECONDS]

--robot pins the request to that robot (a problem with several robots); without it the
executive gives it to the robot that would finish it soonest.

Exits 0 when the request is done, 1 when it is impossible, failed or cancelled, 2 when
the node rejected it (chop's positioned message is printed), 3 when no node answers.
"""
import argparse
import sys

import actionlib
import rospy
from chop_msgs.msg import RequestAction, RequestGoal


def main():
    parser = argparse.ArgumentParser(description="Send one request to chop_ros")
    parser.add_argument("task", help='the task, e.g. "(open_tv tv)"')
    parser.add_argument("--server", default="request", help="the node's request action (default: request)")
    parser.add_argument("--robot", default="", help="only this robot may serve it (several robots)")
    parser.add_argument("--cancel-after", type=float, help="cancel the request after this many seconds")
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node("chop_request", anonymous=True)
    client = actionlib.SimpleActionClient(args.server, RequestAction)
    if not client.wait_for_server(rospy.Duration(10)):
        print("no chop_ros request server at %s" % rospy.resolve_name(args.server), file=sys.stderr)
        return 3

    def feedback(fb):
        where = "now" if fb.queue_position == 0 else ("next %d" % fb.queue_position if fb.queue_position > 0 else "unplanned")
        robot = " on " + fb.robot if fb.robot else ""
        print("request %d %s [%s]%s %s %s" % (fb.request, fb.status, fb.category, robot, where, fb.action))

    client.send_goal(RequestGoal(task=args.task, robot=args.robot), feedback_cb=feedback)
    finished = client.wait_for_result(rospy.Duration(args.cancel_after) if args.cancel_after else rospy.Duration(0))
    if not finished:
        client.cancel_goal()
        client.wait_for_result(rospy.Duration(10))
    result = client.get_result()
    if result is None:
        print("no result", file=sys.stderr)
        return 3
    print("%s %s" % (result.outcome, result.reason) if result.reason else result.outcome)
    if result.robots:
        print("served by " + ", ".join(result.robots))
    return {"done": 0, "rejected": 2}.get(result.outcome, 1)


if __name__ == "__main__":
    sys.exit(main())
