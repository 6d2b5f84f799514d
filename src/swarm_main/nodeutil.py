"""Small ROS helpers shared by the thin node wrappers in nodes/."""
import sys

import rospy

from swarm_main.params import ParamError


def param(name, default=None, **kw):
    """Read and check a private (~) parameter; see swarm_main.params.check for keywords."""
    from swarm_main import params
    if default is None:
        return params.get(rospy.get_param, '~' + name, **kw)
    return params.get(rospy.get_param, '~' + name, default, **kw)


def run_node(name, build):
    """Init node `name`, call `build()` (which reads params and wires topics), then spin.

    A ParamError stops the node with its one-line message and exit status 2, so that a launch
    with `required="true"` ends loudly instead of running with a bad value.
    """
    rospy.init_node(name)
    try:
        build()
    except ParamError as err:
        rospy.logfatal("%s: %s", rospy.get_name(), err)
        sys.stderr.write("%s: %s\n" % (rospy.get_name(), err))
        sys.exit(2)
    # Tells the clock this node is wired up, so sim time starts only when everyone listens.
    rospy.set_param('/scenario/ready' + rospy.get_name(), True)
    rospy.spin()


class DropCounter(object):
    """Counts dropped untrusted messages per reason and warns, throttled, naming the reason."""

    def __init__(self):
        self.counts = {}

    def drop(self, reason):
        self.counts[reason] = self.counts.get(reason, 0) + 1
        rospy.logwarn_throttle(5.0, "%s: dropped bad message (%s); %d dropped so far"
                               % (rospy.get_name(), reason, sum(self.counts.values())))

    @property
    def total(self):
        return sum(self.counts.values())
