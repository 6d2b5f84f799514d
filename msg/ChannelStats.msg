# Channel statistics from globalsync, one entry per (link, topic) seen so far.
time stamp
LinkStats[] links
# Messages on out/ topics that could not be routed or decoded.
uint64 malformed
