# Thesis Test 2 (section 8): 1 kbit/s up to 7 m, falling linearly to 0 at 20 m.
min_dist: 7.0
max_dist: 20.0
max_bps: 1000.0
max_loss: 0.5
