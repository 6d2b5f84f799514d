"""Every node executable of the package -> its node class, as 'module:ClassName'.

Both runtimes build nodes from here: ``swarm_main.ros_runtime.main(name)`` (the ``nodes/<name>``
shims, one process per node) and the batch runner (every node in one process). A node class
takes one ``swarm_main.runtime.NodeContext``. ``clock`` is special: its class only checks the
clock's parameters and publishes the scenario description; the live runtime runs its wall-time
loop (``ros_runtime.run_clock``), the batch runner its own discrete-event clock.
"""
import importlib

NODES = {
    'globalsync': 'swarm_main.nodes.globalsync:GlobalSync',
    'vehicle_simulator': 'swarm_main.nodes.vehicle_simulator:VehicleSimulator',
    'clock': 'swarm_main.nodes.clock:Clock',
    'movetogoal': 'swarm_main.nodes.movetogoal:MoveToGoal',
    'localstatemessage': 'swarm_main.nodes.localstatemessage:LocalStateMessage',
    'statemessagemanagement': 'swarm_main.nodes.statemessagemanagement:StateMessageManagement',
    'swarmfollow': 'swarm_main.nodes.swarmfollow:SwarmFollow',
    'biddingstate': 'swarm_main.nodes.biddingstate:BiddingState',
    'trust': 'pagerank_trust.nodes.trust:Trust',
    'trusttimespagerank': 'pagerank_trust.nodes.trusttimespagerank:TrustTimesPagerank',
    'mypagerank': 'pagerank_trust.nodes.mypagerank:MyPagerank',
    'taskfeed': 'task_allocation.nodes.taskfeed:TaskFeed',
    'bidding': 'task_allocation.nodes.bidding:Bidding',
    'auction': 'task_allocation.nodes.auction:Auction',
    'authority': 'task_allocation.nodes.authority:Authority',
    'execution': 'task_allocation.nodes.execution:Execution',
    'monitor': 'task_allocation.nodes.monitor:Monitor',
    'visualizer': 'swarm_main.nodes.visualizer:Visualizer',   # only with view:=true (issue 15)
}


def node_class(name):
    """The class of node executable ``name`` (KeyError for an unknown name)."""
    module, cls = NODES[name].split(':')
    return getattr(importlib.import_module(module), cls)
