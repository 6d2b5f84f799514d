# A fault of the simulated world starts or ends (swarm_main.world.faults), on /scenario/faults.
time stamp        # sim time of the start or end
string kind       # lose, blackout, loss, ... (swarm_main.world.faults.KINDS)
string subject    # robot2, robot1<->BASE, BASE, all, "0.5 on all"
bool starting     # true: it starts; false: it ends
uint32 index      # the entry's number in the fault file, from 1
