# Defaults of the example trust source (docs/examples/example_proximity_trust.py).
proximity_weight: 0.5    # reward of an agent right next to this one, per period (0 = off)
proximity_radius: 15.0   # m: agents farther away get nothing
proximity_period: 2.0    # s sim: rewards published (the trust table's period at trust_rate 0.5 Hz)
