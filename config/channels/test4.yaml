# Thesis Test 4 (section 8): the steepest fall, 1 kbit/s at 0 m down to 0 at 100 m.
min_dist: 0.0
max_dist: 100.0
max_bps: 1000.0
max_loss: 0.5
