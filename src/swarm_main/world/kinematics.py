"""Kinematic vehicle model that replaces UWSim (thesis 7.1: physics off, true position).

The vehicle moves straight toward its goal in 3-D at up to ``max_speed`` and stops on it. The
battery is a percentage that drains with distance travelled and with time. No ROS in here.
"""
import math

from swarm_runtime.params import check


class Vehicle(object):
    def __init__(self, position, max_speed, drain_per_metre=0.0, drain_per_second=0.0,
                 battery=100.0):
        self.position = tuple(float(v) for v in position)
        self.max_speed = check('max_speed', max_speed, float, low=0.0, low_open=True)
        self.drain_per_metre = check('battery_drain_per_metre', drain_per_metre, float, low=0.0)
        self.drain_per_second = check('battery_drain_per_second', drain_per_second, float, low=0.0)
        self.battery = float(battery)
        self.goal = None
        self.velocity = (0.0, 0.0, 0.0)
        self.distance_travelled = 0.0

    def set_goal(self, goal):
        self.goal = None if goal is None else tuple(float(v) for v in goal)

    def step(self, dt):
        """Advance `dt` seconds; returns the distance moved."""
        if dt <= 0:
            return 0.0
        moved = 0.0
        if self.goal is not None:
            delta = [g - p for g, p in zip(self.goal, self.position)]
            dist = math.sqrt(sum(d * d for d in delta))
            moved = min(dist, self.max_speed * dt)
            if dist > 0:
                self.position = tuple(p + d * moved / dist for p, d in zip(self.position, delta))
                self.velocity = tuple(d * moved / dist / dt for d in delta)
            else:
                self.velocity = (0.0, 0.0, 0.0)
        else:
            self.velocity = (0.0, 0.0, 0.0)
        self.distance_travelled += moved
        self.battery = max(0.0, self.battery - moved * self.drain_per_metre
                           - dt * self.drain_per_second)
        return moved

    @property
    def speed(self):
        return math.sqrt(sum(v * v for v in self.velocity))

    def heading(self):
        """(yaw, pitch) of the velocity; (0, 0) at rest. REP 103: x forward, z up."""
        vx, vy, vz = self.velocity
        if vx == vy == vz == 0.0:
            return 0.0, 0.0
        return math.atan2(vy, vx), math.atan2(-vz, math.hypot(vx, vy))


def quaternion_from_yaw_pitch(yaw, pitch):
    """(x, y, z, w) for intrinsic Z(yaw) then Y(pitch), roll 0."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    return (-sy * sp, cy * sp, sy * cp, cy * cp)
