# One agent's state, possibly relayed by another agent (B.1.1 staterelay).
# sender: the agent that put this message on the channel; id: whose state it is.
string sender
string id
time stamp
int8 battery
geometry_msgs/Point pos
geometry_msgs/Point destination
# The task the agent is working on, -1 for none (7.2: "what task is being worked on").
int32 task
