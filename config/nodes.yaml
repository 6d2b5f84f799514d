# Generated from swarm_runtime.node_table (python3 -m swarm_runtime.node_table --write): edit
# the table, not this file. Loaded at /scenario/nodes: the nodes the clock waits for (every
# node but the clock and the optional ones), by agent kind; sim time starts once all are ready.
robot: [localstatemessage, statemessagemanagement, trust, trusttimespagerank, mypagerank,
        movetogoal, bidding, auction, authority, execution, swarmfollow]
base: [localstatemessage, statemessagemanagement, trust, trusttimespagerank, mypagerank, taskfeed,
       auction, authority, monitor]
global: [globalsync, vehicle_simulator, biddingstate]
