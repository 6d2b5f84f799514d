# clock defaults. Each process that follows /clock pays for every tick (about 3.5% of a core at
# 100 Hz, measured), so the clock ticks at a modest wall rate and a faster speed factor makes each
# sim step longer instead: 20 Hz wall at speed 5 is a 0.25 s sim step.
tick_hz: 20.0
wait_timeout: 240.0   # wall s to wait for every node before starting anyway
progress_period: 10.0  # wall s between progress lines in the log (sim time, real-time factor, tasks)
