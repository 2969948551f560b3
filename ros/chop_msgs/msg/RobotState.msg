# One robot of the fleet, in the schedule service's reply.
string robot
# The Execute action server its actions go to ("/r1/execute"), and whether it is connected.
string server
bool connected
# The action it runs now (given out, not yet reported) and its id and request; empty,
# 0 and -1 when it runs none.
string running
uint64 running_action
int32 running_request
