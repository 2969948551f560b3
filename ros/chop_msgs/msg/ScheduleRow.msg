# One request of the schedule; start/finish are a forecast when `projected`.
uint32 request
string task
string category
int32 rank
# waiting, running, done, impossible, cancelled
string state
float64 arrival
float64 start
float64 finish
float64 response
bool projected
string reason
uint32 actions
uint32 failures
uint32 preemptions
# With several robots: the robot it is given to while unfinished, and those that
# worked on it.
string robot
string[] robots
