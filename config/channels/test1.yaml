# Thesis Test 1 (section 8): unlimited bandwidth at any distance.
min_dist: .inf
max_dist: .inf
max_bps: .inf
max_loss: 0.0
