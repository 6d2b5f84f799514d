# A decision or report about one task (B.2.1 taskstatus).
# status: "assigned" (a decision), "completed", or "released".
string sender
uint32 id
time stamp
string status
string owner
# Authority (PageRank) of the sender when it decided, and the winning bid it decided on.
float32 authority
float32 bid
