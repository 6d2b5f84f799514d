"""The simulated world: vehicle kinematics, the clock's step schedule, faults and adversaries, and
the fault-file parser over both (``fault_file``)."""
