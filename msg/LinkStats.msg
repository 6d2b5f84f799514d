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
uint64 dropped_fault    # a fault (swarm_main.world.faults): lost robot, blackout, or a fault's extra loss
# Wire format: frames the receiver rejected on arrival (swarm_main.channel.wire; 0 with codec ros, auth false)
uint64 dropped_bad_tag          # authentication tag wrong: forged, altered, or no key
uint64 dropped_unknown_sender   # sender index outside the roster
uint64 dropped_replay           # sequence number not above the last accepted one
uint64 dropped_sender_mismatch  # the message's own sender field is not the authenticated transmitter
uint64 dropped_undecodable      # the frame does not decode
uint32 queue_length
float32 mean_latency
float32 max_latency
# Link state when published.
float32 distance
float32 bps
