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
uint32 queue_length
float32 mean_latency
float32 max_latency
# Link state when published.
float32 distance
float32 bps
