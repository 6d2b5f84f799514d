# Every node the scenario launches, by agent kind; the clock starts sim time once all of them
# report ready. test/rostest/launch_up checks that this list matches what actually runs.
robot: [localstatemessage, statemessagemanagement, trust, trusttimespagerank, mypagerank, movetogoal,
        bidding, auction, authority, execution, swarmfollow]
base: [localstatemessage, statemessagemanagement, trust, trusttimespagerank, mypagerank,
       taskfeed, auction, authority, monitor]
global: [globalsync, vehicle_simulator, biddingstate]
