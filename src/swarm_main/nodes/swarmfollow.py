"""swarmfollow (thesis B.1.6, C.4.5), robots only: formation keeping while there is no task.

While the robot is not executing a task it keeps the preset distance ~follow_distance to every
other member of the swarm it knows a state of, with a potential field whose force grows with the
cube of the distance error (swarm_main.formation). The swarm includes BASE (~follow_base): the
thesis's "everyone" is every agent whose state arrives on `states`, and BASE is such an agent.
An idle robot therefore drifts back towards its peers and command central, which is also what
carries its completion reports home over a short-range channel.

Subscribes: odom (nav_msgs/Odometry), states (adaptive_autonomy/StateRelay, every known agent's
  latest state), executing (std_msgs/Bool, from execution)
Publishes:  destination (geometry_msgs/PointStamped, frame odom) at ~follow_rate while not
  executing
Parameters (config/mission.yaml): ~follow_distance (m, > 0), ~follow_gain (>= 0),
  ~follow_max_step (m, > 0), ~follow_range (m, .inf = every agent), ~follow_base (bool),
  ~follow_max_z (m: goals are kept at or below this depth), ~follow_rate (Hz sim); agent_name
"""
import math

from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool

from adaptive_autonomy.msg import StateRelay
from swarm_main.convert import point_stamped
from swarm_runtime.convert import point
from swarm_main.formation import formation_goal
from swarm_runtime.nodeutil import DropCounter, agent_set


class SwarmFollow(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        self.base, robots, _ = agent_set(ctx)
        self.members = set(robots) | ({self.base} if ctx.param('~follow_base', kind=bool) else set())
        self.members.discard(self.agent)
        self.d0 = ctx.param('~follow_distance', low=0.0, low_open=True)
        self.gain = ctx.param('~follow_gain', low=0.0)
        self.max_step = ctx.param('~follow_max_step', low=0.0, low_open=True)
        self.max_range = ctx.param('~follow_range', low=0.0, low_open=True, allow_inf=True)
        self.max_z = ctx.param('~follow_max_z')
        self.drops = DropCounter(ctx)
        self.position = None
        self.executing = False
        self.others = {}
        self.pub = ctx.publisher('destination', PointStamped, queue_size=1)
        ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1)
        ctx.subscribe('states', StateRelay, self.on_state, queue_size=20)
        ctx.subscribe('executing', Bool, self.on_executing, queue_size=1)
        ctx.timer(1.0 / ctx.param('~follow_rate', low=0.0, low_open=True), self.on_timer)

    def on_odom(self, msg):
        self.position = point(msg.pose.pose.position)

    def on_state(self, msg):
        if msg.id not in self.members:
            return
        p = point(msg.pos)
        if not all(math.isfinite(v) for v in p):
            return self.drops.drop('non-finite state position')
        self.others[msg.id] = p

    def on_executing(self, msg):
        self.executing = msg.data

    def on_timer(self, now):
        if self.executing or self.position is None or not self.others:
            return
        x, y, z = formation_goal(self.position, list(self.others.values()), self.d0, self.gain,
                                 self.max_step, self.max_range)
        self.pub.publish(point_stamped((x, y, min(z, self.max_z)), now))
