# Thesis Test 3 (section 8): as Test 2 with twice the bandwidth.
min_dist: 7.0
max_dist: 20.0
max_bps: 2000.0
max_loss: 0.5
