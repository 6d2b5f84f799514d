"""The batch runner: every node of a scenario in one process on a discrete-event clock,
no master, deterministic, writing the same bag a live run records.

* ``core``: the scheduler, topics and services, ``BatchContext`` (a runtime.NodeContext)
* ``paramtree``: the scenario's parameter tree, as the launch files build it
* ``recorder``: the rosbag writer
* ``runner``: ``BatchRun``, one scenario to its exit status
* ``cli``: ``rosrun adaptive_autonomy batch ...``, several seeds in worker processes
"""
