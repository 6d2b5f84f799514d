# Defaults of the example odometer node (docs/examples/example_odometer.py).
rate: 1.0        # Hz sim: odometer published
min_step: 0.01   # m: shorter steps are not added (a robot holding station does not creep up)
