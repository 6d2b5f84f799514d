# clock defaults. The clock steps sim time by `step` and ticks speed/step times per wall second
# (100 Hz at speed 5). The step is fixed rather than the wall rate because a coarse step
# quantises every delay: the channel ticks every 0.05 s and one Test 2 packet takes 0.64 s of
# airtime. Measured with 3 AUVs on 2 cores: speed 5 at a 0.05 s step holds 5.00x. Each process
# that follows /clock pays for every tick, so many processes at a high speed may fall behind;
# then the achieved real-time factor drops, sim time stays evenly stepped.
speed: 1.0            # sim-time speed factor (the launch sets it)
step: 0.05            # sim s per tick; keep it <= the channel tick (config/channel.yaml)
duration: 0.0         # sim s after which the clock ends the scenario; 0 = never (the launch sets it)
wait_timeout: 240.0   # wall s to wait for every node before starting anyway
progress_period: 10.0  # wall s between progress lines in the log (sim time, real-time factor, tasks)
wait_for_registered: []  # nodes that need only be registered with the master (the launch adds /record with a bag)
