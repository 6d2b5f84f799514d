# Counters for one directed link and one relayed topic, since start.
string src
string dst
string topic
uint64 offered_msgs
uint64 offered_bytes
uint64 delivered_msgs
uint64 delivered_bytes
uint64 dropped_msgs
uint64 dropped_bytes
# dropped_msgs split by cause; they sum to dropped_msgs.
uint64 dropped_loss     # the random loss draw failed (min_dist..max_dist)
uint64 dropped_range    # bit rate 0 when it would start: beyond max_dist or position unknown
uint64 dropped_queue    # offered to a full queue (max_queue, drop-tail)
uint32 queue_length
float32 mean_latency
float32 max_latency
# Link state when published.
float32 distance
float32 bps
