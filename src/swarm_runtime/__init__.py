"""swarm_runtime: the node model every node class is written against, and the runtimes and programs
that run them. It is two layers of the package's map; nothing here imports a module of its own
layer or above at package import time (this file imports nothing).

The layer map, bottom up. A module imports only modules of its own layer or the layers below
(``test/unit/swarm_runtime/test_layers.py`` fails on an upward import):

0. **swarm_runtime base**: ``contract`` (``NodeContext``, the one interface between a node class and
   its middleware), ``params`` (start-up parameter checks, ``ParamError``), ``checks`` (the shared
   checks of untrusted values: finite number, uint32, id, stamp; ``Rejected``), ``options`` (the
   faithful and improved modes), ``launch_args`` (the scenario's launch arguments), ``roster``
   (agent names), ``nodeutil`` (drop counters and scenario look-ups for node classes), ``convert``
   (time stamps and points, the helpers every package's conversions share), ``rosbytes`` (pieces
   of the ROS serialisation for the nodes that write their messages' bytes directly).
1. **pagerank_trust**: trust rewards, trust tables, PageRank, battery trust; their node classes.
2. **swarm_main**: state synchronisation, swarm-follow, the acoustic channel and wire format
   (``swarm_main.channel``), the simulated world (``swarm_main.world``), the view; their node classes.
3. **task_allocation**: the mission tree, planning, bids, auction, authority, arbitration, execution,
   the monitor, receivers' bounds; their node classes.
4. **swarm_runtime top**: ``node_table`` (the one table of nodes), ``diagnostics``, the runtimes
   (``ros_runtime``: rospy, one process per node or per agent with ``agent_process``; ``batch``: every
   node in one process on exact sim time; ``fake_runtime``: unit tests), the command-line programs
   (``programs``), and **analysis** (bags to figures, tables and reports).
"""
# The map as data for the layer test: (layer, module prefixes). A module belongs to the layer of
# its longest matching prefix.
LAYERS = (
    (0, ('swarm_runtime.contract', 'swarm_runtime.params', 'swarm_runtime.checks', 'swarm_runtime.options',
         'swarm_runtime.launch_args', 'swarm_runtime.roster', 'swarm_runtime.nodeutil', 'swarm_runtime.convert',
         'swarm_runtime.rosbytes')),
    (1, ('pagerank_trust',)),
    (2, ('swarm_main',)),
    (3, ('task_allocation',)),
    (4, ('swarm_runtime', 'analysis')),
)
