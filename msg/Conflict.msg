# An overturned decision, logged by the authority check (7.4, 8.4).
# stamp: when the replacing decision was made (= winner_stamp, kept for older readers).
time stamp
# The agent whose table changed.
string agent
uint32 task
# The decision that replaced the old one.
string winner_owner
string winner_decider
float32 winner_authority
float32 winner_bid
time winner_stamp
# The decision that was overturned.
string loser_owner
string loser_decider
float32 loser_authority
float32 loser_bid
time loser_stamp
