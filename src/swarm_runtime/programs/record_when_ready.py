"""record_when_ready: `rosbag record ARGS`, started once every node of the scenario is ready.

usage: record_when_ready [rosbag record arguments ...]     (launch/scenario.launch starts it)

Why: `rosbag record -a` looks for topics once when it starts and then on a ROS-time timer. On a
simulated clock, frozen until every node is ready, that timer never fires before sim time starts,
so a recorder started with the nodes missed every topic created after it and the first 7-90 s of
sim time were absent from the bags. Started after the nodes (the clock sets
/scenario/nodes_ready), its first look finds every topic, and the clock starts sim time only
once it subscribes to all of them (swarm_runtime.ros_runtime.wait_for_nodes).

Runs in place of rosbag's `record` node (same name, same arguments, same SIGINT handling: the
process becomes the recorder). Waits on wall time, like the clock: sim time is not running yet.
"""
import os
import sys
import time

import rosgraph
import roslib.packages


def nodes_ready(master):
    try:
        return bool(master.hasParam('/scenario/nodes_ready') and master.getParam('/scenario/nodes_ready'))
    except (OSError, rosgraph.MasterException):
        return False


def main(argv=None):
    """Wait for /scenario/nodes_ready, then become `rosbag record ARGV` (does not return then);
    3 if rosbag record is not found, 0 after --help."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] in (['-h'], ['--help']):
        sys.stdout.write(__doc__)
        return 0
    master = rosgraph.Master('/record_when_ready')
    while not nodes_ready(master):
        time.sleep(0.2)
    record = roslib.packages.find_node('rosbag', 'record')
    if not record:
        sys.stderr.write('record_when_ready: rosbag record not found\n')
        return 3
    os.execv(record[0], [record[0]] + argv)
