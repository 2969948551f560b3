# One line of the executive's log, as `chop run` prints it.
uint64 seq
# Executive time (the node's clock in its time unit since start).
float64 time
# arrive, replan, preempt, start, finish, fail, change, done, impossible, cancel, note
string kind
# The request concerned, or -1.
int32 request
string text
# With several robots: the robot concerned, if any.
string robot
