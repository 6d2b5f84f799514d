"""vehicle_simulator: kinematic stand-in for UWSim (thesis 7.1), one node for every robot.

Each robot moves straight toward its latest goal at up to ~max_speed (3-D, no physics, true
position without noise, as in the thesis).

Subscribes: /<robot>/goal (geometry_msgs/PoseStamped, frame odom)
Publishes:  /<robot>/odom (nav_msgs/Odometry, frame odom, child base_link, twist in base_link),
            /<robot>/battery (std_msgs/Int32, percent)
Parameters (config/simulator.yaml): ~max_speed (m/s), ~rate (Hz sim, odometry),
  ~battery_rate (Hz sim), ~battery_drain_per_metre, ~battery_drain_per_second (percent),
  ~start_positions (dict robot -> [x, y, z]; robots not listed start on a line along y,
  ~start_spacing m apart from ~start_origin), ~robots (list: simulate only these robots, as a
  vehicle's own master does, [robotK]; their start positions stay those of the whole roster;
  empty = every robot), /scenario/faults (fault file, swarm_main.world.faults:
  a lost robot stops where it is while it is lost; it keeps publishing its odometry, its own
  nodes do not know it is lost)
Energy model (config/energy.yaml ~energy_model, off = the thesis's percentage drain; swarm_main.world.energy):
  each robot's battery drains by P(v) = k v^3 + hotel and by the bytes it offers on the channel
  (subscribes /channel/stats, adaptive_autonomy/ChannelStats), on the modem channel
  (/globalsync/model modem) by every frame it transmits, full or not (subscribes
  /channel/modem_stats, adaptive_autonomy/ModemStats: frames x frame size); /<robot>/battery is its percent of
  ~capacity_wh. A robot whose charge reaches 0 stops for good; it is stranded if farther than
  ~home_radius from /base_position. Also publishes /<robot>/energy (std_msgs/Float32, Wh left),
  /scenario/energy (std_msgs/String, YAML: per robot Wh used, left, charged, bytes sent, depletion;
  the stranded robots) at ~energy_rate and at each depletion, and /scenario/depleted
  (std_msgs/String, latched: the depleted robots, comma-separated; globalsync silences them).
  Subscribes /<robot>/home (std_msgs/Bool, from bidding, energy_aware): a robot coming home
  recharges at ~recharge_power W within ~home_radius of BASE.
"""
import functools
import math
import struct

import yaml
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Float32, Int32, String

from adaptive_autonomy.msg import ChannelStats, ModemStats

from swarm_runtime.roster import check_known
from swarm_main.world import fault_file
from swarm_runtime.convert import stamp
from swarm_runtime.rosbytes import string
from swarm_main.world import energy
from swarm_main.world.kinematics import Vehicle, quaternion_from_yaw_pitch
from swarm_runtime.options import option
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


# nav_msgs/Odometry as genpy serialises odometry()'s message: header (seq 0: the publisher sets
# it, stamp, 'odom'), 'base_link', pose, a zero covariance, twist, a zero covariance. Building
# and serialising the message costs ~17 us, these bytes ~2 (the simulator's most frequent topic).
_ODOM_STAMP = struct.Struct('<4x2I')
_ODOM_FRAMES = string('odom') + string('base_link')
_ODOM_POSE = struct.Struct('<7d')
_ODOM_TWIST = struct.Struct('<6d')
_ZERO_COVARIANCE = bytes(36 * 8)


def odometry_bytes(v, seconds):
    """The bytes of ``odometry(v, seconds)`` with header.seq 0 (for publish_serialized)."""
    t = stamp(seconds)
    x, y, z = v.position
    q = quaternion_from_yaw_pitch(*v.heading())
    return b''.join((_ODOM_STAMP.pack(t.secs, t.nsecs), _ODOM_FRAMES,
                     _ODOM_POSE.pack(x, y, z, q[0], q[1], q[2], q[3]), _ZERO_COVARIANCE,
                     _ODOM_TWIST.pack(v.speed, 0.0, 0.0, 0.0, 0.0, 0.0), _ZERO_COVARIANCE))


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
        only = ctx.raw_param('~robots')
        if not isinstance(only, list):
            raise ParamError('parameter ~robots: invalid value %r (expected a list of robots)' % (only,))
        check_known('~robots', only, robots)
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
            if only and r not in only:
                continue
            start = starts.get(r, [origin[0], origin[1] + i * spacing, origin[2]])
            if len(start) != 3 or not all(math.isfinite(float(v)) for v in start):
                raise ParamError('parameter ~start_positions: invalid value %r for %s' % (start, r))
            self.vehicles[r] = Vehicle(start, speed, per_m, per_s)
            self.odom_pubs[r] = ctx.publisher('/%s/odom' % r, Odometry, queue_size=10)
            self.battery_pubs[r] = ctx.publisher('/%s/battery' % r, Int32, queue_size=1)
            ctx.subscribe('/%s/goal' % r, PoseStamped, functools.partial(self.on_goal, r), queue_size=1,
                          required=goals_published)
        # the energy keys are checked with the model off too: a bad value fails at start-up either way
        robots = [r for r in robots if r in self.vehicles]
        fleet = self.energy_fleet(ctx, robots)
        self.fleet = self.wire_energy(ctx, robots, fleet) if option(ctx, 'energy_model', kind=bool) else None
        self.last = None
        ctx.timer(1.0 / ctx.param('~rate', low=0.0, low_open=True), self.on_step)
        ctx.timer(1.0 / ctx.param('~battery_rate', low=0.0, low_open=True), self.on_battery)

    @staticmethod
    def energy_fleet(ctx, robots):
        model = energy.model_from_params(ctx, option)
        starts = energy.start_charges(energy.raw_option(ctx, 'start_charge'), robots, model.capacity)
        fleet = energy.Fleet(model, starts, ctx.raw_param('/base_position'), option(ctx, 'home_radius', low=0.0),
                             option(ctx, 'recharge_power', low=0.0))
        fleet.rate = option(ctx, 'energy_rate', low=0.0, low_open=True)
        return fleet

    def wire_energy(self, ctx, robots, fleet):
        self.energy_pubs = {r: ctx.publisher('/%s/energy' % r, Float32, queue_size=1) for r in robots}
        self.summary_pub = ctx.publisher('/scenario/energy', String, queue_size=5)
        self.depleted_pub = ctx.publisher('/scenario/depleted', String, queue_size=1, latch=True)
        if ctx.raw_param('/globalsync/model', 'linear') == 'modem':
            ctx.subscribe('/channel/modem_stats', ModemStats, self.on_modem_stats, queue_size=10, required=False)
        else:
            ctx.subscribe('/channel/stats', ChannelStats, self.on_stats, queue_size=10, required=False)
        for r in robots:
            ctx.subscribe('/%s/home' % r, Bool, functools.partial(self.on_home, r), queue_size=1, required=False)
        ctx.timer(1.0 / fleet.rate, self.on_energy)
        return fleet

    def on_stats(self, msg):
        self.fleet.sent((ln.src, ln.dst, ln.topic, ln.offered_bytes) for ln in msg.links)

    def on_modem_stats(self, msg):
        # a modem spends its transmit energy on every frame it sends, however full: the packets'
        # capacity (frames x frame size), counted on each link from the sender
        self.fleet.sent((ln.src, ln.dst, 'frames', ln.bytes_capacity) for ln in msg.links)

    def on_home(self, robot, msg):
        (self.fleet.homing.add if msg.data else self.fleet.homing.discard)(robot)

    def on_energy(self, now):
        for r, b in self.fleet.batteries.items():
            self.energy_pubs[r].publish(Float32(data=b.energy / energy.WH))
        self.summary_pub.publish(String(data=yaml.safe_dump(self.fleet.summary(now), default_flow_style=True)))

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
            if self.fleet is not None and self.fleet.is_depleted(r):
                v.velocity = (0.0, 0.0, 0.0)
            elif not (self.faults and self.faults.is_lost(r, now)):
                moved = v.step(dt)
                if self.fleet is not None:
                    self.drain(r, v, dt, moved, now)
            elif self.fleet is not None:
                self.drain(r, v, dt, 0.0, now)   # a lost robot still draws its hotel load
            self.odom_pubs[r].publish_serialized(odometry_bytes(v, now))

    def drain(self, robot, vehicle, dt, moved, now):
        if not self.fleet.step(robot, dt, moved / dt if dt > 0 else 0.0, vehicle.position, now):
            return
        vehicle.velocity = (0.0, 0.0, 0.0)
        e = self.fleet.depleted[robot]
        self.ctx.loginfo('vehicle_simulator: sim %.1f s: %s ran out of energy %.1f m from BASE%s', now, robot,
                         e['distance_home'], ' (stranded)' if e['stranded'] else '')
        self.depleted_pub.publish(String(data=','.join(sorted(self.fleet.depleted))))
        self.summary_pub.publish(String(data=yaml.safe_dump(self.fleet.summary(now), default_flow_style=True)))

    def on_battery(self, _now):
        for r, v in self.vehicles.items():
            level = v.battery if self.fleet is None else self.fleet.batteries[r].percent
            self.battery_pubs[r].publish(Int32(data=int(round(level))))
