# A field-grade acoustic modem channel (swarm_main.channel.modem, docs/modem.md): WHOI Micro-Modem
# rates under TDMA, not the thesis's linear channel (7.1). Figures and their sources:
# /work/shared/references/field-anchors.md, summarised in docs/modem.md.
model: modem
codec: compact       # ROS serialisation does not fit 32 B frames: codec ros is refused with a modem
modem:
  # Sonar equation for the ranges: SNR(r) = SL - (15 log10 r + alpha r) - (NL + 10 log10 B).
  # Assumptions (not measured here): SL 185 dB re 1 uPa @ 1 m (a typical 25 kHz modem transducer);
  # NL 50 dB re 1 uPa^2/Hz (Wenz curves at 25 kHz, moderate sea state; Urick, Principles of
  # Underwater Sound); B 5 kHz and centre 25 kHz (Micro-Modem band; Freitag et al. 2005);
  # alpha = Thorp's absorption at 25 kHz = 6.10 dB/km. Then SNR(1 km) = 46.9 dB and the ranges
  # below (range_for(snr) solves SNR(r) = snr): frame errors begin / all frames lost at
  #   rate 0: 7802 / 8090 m   rate 1: 7516 / 7796 m   rate 3: 6660 / 7074 m   rate 5: 5818 / 6224 m
  sonar: {source_level: 185.0, noise_level: 50.0, bandwidth: 5000.0, frequency_khz: 25.0, spreading: 15.0}
  # frames x frame_bytes and packet_time: pyacomms Rates, Goby3 mm_driver.cpp (PACKET_FRAME_COUNT,
  # PACKET_SIZE), ros_acomms mac_utils.py. acquisition: probe + pause before the packet, 0.3 s
  # (rate 6: whole signal 3.25 s for a 2.95 s packet, WHOI Micro-Modem page), assumed for all rates.
  # SNR cliffs (snr_begin: frame errors begin below, snr_lost: all frames lost): ros_acomms
  # sim_packet_performance_node.py for rates 1, 3 (2.5 % at 0 dB taken as the start), 5; rate 0
  # (FH-FSK, not in that model) is assumed 2 dB below rate 1.
  rates:
    - {rate: 0, frames: 1, frame_bytes: 32, packet_time: 3.2, acquisition: 0.3, snr_begin: -8.0, snr_lost: -10.0}     # 80 bit/s
    - {rate: 1, frames: 3, frame_bytes: 64, packet_time: 3.072, acquisition: 0.3, snr_begin: -6.01, snr_lost: -7.96} # 500 bit/s
    - {rate: 3, frames: 2, frame_bytes: 256, packet_time: 3.072, acquisition: 0.3, snr_begin: 0.0, snr_lost: -2.92} # 1333 bit/s
    - {rate: 5, frames: 8, frame_bytes: 256, packet_time: 3.0, acquisition: 0.3, snr_begin: 6.02, snr_lost: 3.10}  # 5461 bit/s burst
  rate: auto         # a rate number, or auto: the highest rate whose clean range covers the farthest agent heard last cycle
  mac: tdma          # tdma | aloha
  tdma:              # ros_acomms tdma_node defaults: 30 s slots, 5 s guard
    slot: 30.0
    guard: 5.0
    order: []        # empty = roster order [BASE, robot1, ..]; else every agent once
  aloha:
    mean_interval: 30.0   # s between a node's random transmit chances (mac: aloha)
  queue: 500         # records waiting in an agent's transmit queue (0 = unbounded): about what one
                     # slot carries at rate 5 (7 packets x 2048 B / 26 B states = 551)
  # One transmit queue per agent: lower priority first; order newest | oldest within a priority;
  # ttl (s, >= 0, .inf = never): a record not sent by then is dropped (cause ttl). A cycle is
  # 4 slots = 120 s with 3 robots and BASE.
  topics:
    taskstatus: {priority: 0, ttl: 240.0, order: oldest}    # decisions first, in order
    bid: {priority: 0, ttl: 120.0, order: oldest}
    task: {priority: 0, ttl: 120.0, order: oldest}          # BASE's task release (taskfeed repeats it)
    state: {priority: 1, ttl: 120.0, order: newest}         # own state, newest first
    consensus: {priority: 1, ttl: 120.0, order: newest}     # CBBA (allocation: cbba)
    statestamp: {priority: 2, ttl: 120.0, order: newest}
    TrustTable: {priority: 2, ttl: 120.0, order: newest}
    state_relayed: {priority: 3, ttl: 120.0, order: newest} # states of other agents, last
    default: {priority: 3, ttl: 120.0, order: oldest}
