"""odometer (an example node for docs/extending.md, not part of the thesis), robots only: the
distance this robot has travelled so far.

The core (``Odometer``) is plain Python with positions passed in; the node class talks to ROS only
through its NodeContext, as every node of the package does.

Subscribes: odom (nav_msgs/Odometry, the vehicle simulator's)
Publishes:  odometer (std_msgs/Float32: metres travelled since sim 0) at ~rate
Parameters (example_odometer.yaml; a real node's file would be config/odometer.yaml): ~rate (Hz
  sim, > 0), ~min_step (m, >= 0: steps shorter than this are not added, so a robot holding
  station does not creep up); agent_name
"""
import math

from std_msgs.msg import Float32
from nav_msgs.msg import Odometry

from swarm_runtime.convert import point


class Odometer(object):
    """Distance along a sequence of positions, ignoring steps shorter than ``min_step``."""

    def __init__(self, min_step=0.0):
        if not min_step >= 0.0:
            raise ValueError('min_step must be >= 0, got %r' % (min_step,))
        self.min_step = float(min_step)
        self.distance = 0.0
        self._last = None

    def add(self, position):
        """A new position (x, y, z); returns the distance so far."""
        position = tuple(float(v) for v in position)
        if self._last is None:
            self._last = position
        else:
            step = math.dist(self._last, position)
            if step >= self.min_step:
                self.distance += step
                self._last = position
        return self.distance


class OdometerNode(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        self.core = Odometer(ctx.param('~min_step', low=0.0))
        self.pub = ctx.publisher('odometer', Float32, queue_size=1)
        ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1)
        ctx.timer(1.0 / ctx.param('~rate', low=0.0, low_open=True), self.on_timer)

    def on_odom(self, msg):
        # odom comes from this robot's own simulator, not over the channel: no validation needed
        self.core.add(point(msg.pose.pose.position))

    def on_timer(self, _now):
        self.pub.publish(Float32(data=self.core.distance))
