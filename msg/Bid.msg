# A bid on one simple task (B.2.1 bid). sender is the bidder, also when relayed.
string sender
uint32 id
time stamp
# The auction round (from /Biddingstate) the bid belongs to.
uint32 auction
# Plan utility with the task minus plan utility without it.
float32 bid
