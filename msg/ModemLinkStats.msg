# Counters of one directed link of the modem channel (swarm_main.channel.modem), since start.
string src
string dst
uint64 packets          # packets src transmitted (each reaches or misses dst)
uint64 packets_heard    # of them, packets dst received (not lost whole)
uint64 frames           # frames of those packets (the frames a packet's bytes fill)
uint64 frames_lost      # frames lost at dst (whole-packet losses and frame errors)
uint64 bytes_used       # bytes the packets carried (records and per-packet overhead)
uint64 bytes_capacity   # bytes they could have carried (frames x frame size of their rates)
# Records (messages) for dst dropped, by cause; a broadcast record counts once per link.
uint64 dropped_ttl          # expired in src's transmit queue (time to live)
uint64 dropped_collision    # its packet overlapped another at dst
uint64 dropped_half_duplex  # dst was transmitting while the packet arrived
uint64 dropped_range        # dst at or beyond the rate's all-frames-lost range, or position unknown
uint64 dropped_frame_error  # a frame it spans was lost (range between frame errors begin and all lost)
uint64 dropped_queue        # src's transmit queue was full, or it fits no packet
uint64 dropped_fault        # a fault: lost robot, blackout, extra loss
float32 distance
