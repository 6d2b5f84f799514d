"""vehicle_simulator: kinematic stand-in for UWSim (thesis 7.1), one node for every robot.

Each robot moves straight toward its latest goal at up to ~max_speed (3-D, no physics, true
position without noise, as in the thesis).

Subscribes: /<robot>/goal (geometry_msgs/PoseStamped, frame odom)
Publishes:  /<robot>/odom (nav_msgs/Odometry, frame odom, child base_link, twist in base_link),
            /<robot>/battery (std_msgs/Int32, percent)
Parameters (config/simulator.yaml): ~max_speed (m/s), ~rate (Hz sim, odometry),
  ~battery_rate (Hz sim), ~battery_drain_per_metre, ~battery_drain_per_second (percent),
  ~start_positions (dict robot -> [x, y, z]; robots not listed start on a line along y,
  ~start_spacing m apart from ~start_origin), /scenario/faults (fault file, swarm_main.world.faults:
  a lost robot stops where it is while it is lost; it keeps publishing its odometry, its own
  nodes do not know it is lost)
"""
import functools
import math

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Int32

from swarm_runtime.roster import check_known
from swarm_main.world import fault_file
from swarm_runtime.convert import stamp
from swarm_main.world.kinematics import Vehicle, quaternion_from_yaw_pitch
from swarm_runtime.nodeutil import agent_set, scenario_nodes
from swarm_runtime.params import ParamError
from swarm_runtime.contract import EMPTY_MAPPING


def odometry(v, seconds):
    """A kinematics.Vehicle -> nav_msgs/Odometry stamped ``seconds``."""
    msg = Odometry()
    msg.header.stamp = stamp(seconds)
    msg.header.frame_id = 'odom'
    msg.child_frame_id = 'base_link'
    p = msg.pose.pose.position
    p.x, p.y, p.z = v.position
    q = msg.pose.pose.orientation
    q.x, q.y, q.z, q.w = quaternion_from_yaw_pitch(*v.heading())
    msg.twist.twist.linear.x = v.speed   # body frame: the vehicle moves along its x axis
    return msg


class VehicleSimulator(object):
    def __init__(self, ctx):
        self.ctx = ctx
        base, robots, _ = agent_set(ctx)
        self.faults = fault_file.from_params(ctx, [base] + robots)
        # rosparam load skips an empty mapping, so the yaml's {} arrives as no parameter at all.
        starts = ctx.raw_param('~start_positions', EMPTY_MAPPING)
        if not isinstance(starts, dict):
            raise ParamError('parameter ~start_positions: invalid value %r (expected a mapping)' % (starts,))
        check_known('~start_positions', starts, robots)
        origin = ctx.raw_param('~start_origin')
        if not isinstance(origin, list) or len(origin) != 3:
            raise ParamError('parameter ~start_origin: invalid value %r (expected [x, y, z])' % (origin,))
        spacing = ctx.param('~start_spacing', low=0.0)
        speed = ctx.param('~max_speed', low=0.0, low_open=True)
        per_m = ctx.param('~battery_drain_per_metre', low=0.0)
        per_s = ctx.param('~battery_drain_per_second', low=0.0)
        goals_published = 'movetogoal' in scenario_nodes(ctx)['robot']
        self.vehicles, self.odom_pubs, self.battery_pubs = {}, {}, {}
        for i, r in enumerate(robots):
            start = starts.get(r, [origin[0], origin[1] + i * spacing, origin[2]])
            if len(start) != 3 or not all(math.isfinite(float(v)) for v in start):
                raise ParamError('parameter ~start_positions: invalid value %r for %s' % (start, r))
            self.vehicles[r] = Vehicle(start, speed, per_m, per_s)
            self.odom_pubs[r] = ctx.publisher('/%s/odom' % r, Odometry, queue_size=10)
            self.battery_pubs[r] = ctx.publisher('/%s/battery' % r, Int32, queue_size=1)
            ctx.subscribe('/%s/goal' % r, PoseStamped, functools.partial(self.on_goal, r), queue_size=1,
                          required=goals_published)
        self.last = None
        ctx.timer(1.0 / ctx.param('~rate', low=0.0, low_open=True), self.on_step)
        ctx.timer(1.0 / ctx.param('~battery_rate', low=0.0, low_open=True), self.on_battery)

    def on_goal(self, robot, msg):
        p = msg.pose.position
        if all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            self.vehicles[robot].set_goal((p.x, p.y, p.z))
        else:
            self.ctx.logwarn_throttle(5.0, 'vehicle_simulator: dropped non-finite goal for %s' % robot)

    def on_step(self, now):
        dt = 0.0 if self.last is None else now - self.last
        self.last = now
        for r, v in self.vehicles.items():
            if not (self.faults and self.faults.is_lost(r, now)):
                v.step(dt)
            self.odom_pubs[r].publish(odometry(v, now))

    def on_battery(self, _now):
        for r, v in self.vehicles.items():
            self.battery_pubs[r].publish(Int32(data=int(round(v.battery))))
