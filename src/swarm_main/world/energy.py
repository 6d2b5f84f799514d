"""Energy model of a vehicle (option ``energy_model``; off = the thesis's percentage drain). No ROS.

Which vehicle the figures stand for (config/energy.yaml; every figure is an assumption stated there):
a REMUS-100-class AUV, a 1 kWh battery, cruising at 1.5 m/s. Power drawn at speed v is

    P(v) = drag_coefficient * v^3 + hotel_power          (W; drag ~ v^2, so propulsion ~ v^3)

and the modem's transmit energy is ``modem_j_per_byte`` for each byte a vehicle sends
(about 1000 bit/J for 5 kbit/s acoustic modems: 8 / 1000 J per byte, config/energy.yaml).
Energy is kept in J; ``capacity_wh`` and ``start_charge`` are read in Wh and percent.

``Battery`` is the true charge of one vehicle (the vehicle simulator drains it). ``Budget`` is a
robot's own prediction of what a route costs, with a multiplicative ``estimate_error`` (1.0 =
exact model, 1.2 = predicts 20 % more than it will use, 0.8 = 20 % less): the energy-aware bid
filter and the coming-home rule use it.
"""
import math

from swarm_runtime.options import OVERLAY, mode
from swarm_runtime.params import ParamError, check

WH = 3600.0     # J per Wh


class PowerModel(object):
    """Power and energy of one vehicle class: P(v) = k v^3 + hotel (W), modem J per byte."""

    def __init__(self, capacity_wh, drag_coefficient, hotel_power, modem_j_per_byte=0.0):
        self.capacity = check('capacity_wh', capacity_wh, float, low=0.0, low_open=True) * WH
        self.k = check('drag_coefficient', drag_coefficient, float, low=0.0)
        self.hotel = check('hotel_power', hotel_power, float, low=0.0)
        self.modem_j_per_byte = check('modem_j_per_byte', modem_j_per_byte, float, low=0.0)

    def power(self, speed):
        """W drawn moving at ``speed`` m/s (hotel load alone at rest)."""
        return self.k * speed ** 3 + self.hotel

    def per_metre(self, speed):
        """J per metre travelled at ``speed`` (> 0) m/s, hotel load included."""
        return self.power(speed) / speed

    def travel(self, distance, speed):
        """J to travel ``distance`` m at ``speed`` m/s."""
        return self.per_metre(speed) * distance

    def step(self, dt, speed, sent_bytes=0):
        """J used in ``dt`` s at ``speed`` m/s, sending ``sent_bytes``."""
        return self.power(speed) * dt + self.modem_j_per_byte * sent_bytes


class Battery(object):
    """The true charge of one vehicle, in J, from ``start`` J down to 0 (never below)."""

    def __init__(self, model, start):
        self.model = model
        self.energy = min(float(start), model.capacity)
        self.used = 0.0
        self.charged = 0.0

    @property
    def depleted(self):
        return self.energy <= 0.0

    @property
    def percent(self):
        return 100.0 * self.energy / self.model.capacity

    def drain(self, dt, speed, sent_bytes=0):
        """Use the energy of ``dt`` s at ``speed``; returns the J actually taken."""
        take = min(self.energy, self.model.step(dt, speed, sent_bytes))
        self.energy -= take
        self.used += take
        return take

    def charge(self, dt, watts):
        """Recharge at ``watts`` W for ``dt`` s, up to capacity; returns the J added."""
        add = max(0.0, min(self.model.capacity - self.energy, watts * dt))
        self.energy += add
        self.charged += add
        return add


class Budget(object):
    """A robot's own prediction of route energy (see the module docstring)."""

    def __init__(self, model, speed, reserve_wh, estimate_error=1.0):
        self.model = model
        self.speed = check('bid_speed', speed, float, low=0.0, low_open=True)
        self.reserve = check('energy_reserve', reserve_wh, float, low=0.0) * WH
        self.error = check('energy_estimate_error', estimate_error, float, low=0.0, low_open=True)

    def predict(self, distance):
        """J this robot expects ``distance`` m of travel to cost (hotel load included)."""
        return self.error * self.model.travel(distance, self.speed)

    def margin(self, distance, left):
        """Share of ``left`` J expected to remain after ``distance`` m plus the reserve; < 0 = infeasible."""
        if left <= 0.0:
            return -1.0
        return (left - self.predict(distance) - self.reserve) / left

    def feasible(self, distance, left):
        """True if ``distance`` m (a route that ends at BASE) leaves at least the reserve of ``left`` J."""
        return self.margin(distance, left) >= 0.0

    def must_go_home(self, home_distance, left):
        """True once what is left is no more than the way home plus the reserve."""
        return left - self.predict(home_distance) - self.reserve <= 0.0


def route_length(position, stops, end):
    """Length of the polyline position -> stops... -> end (points are 3-tuples)."""
    total, here = 0.0, position
    for p in list(stops) + [end]:
        total += math.dist(here, p)
        here = p
    return total


def start_charges(value, robots, capacity_j):
    """{robot: start J} from ``start_charge``: a percent of capacity (0 < x <= 100) for every robot,
    or a mapping robot -> percent (robots not listed start full). ParamError on a bad value."""
    if isinstance(value, dict):
        unknown = sorted(set(value) - set(robots))
        if unknown:
            raise ParamError('parameter ~start_charge: unknown robot %s (known: %s)'
                             % (unknown[0], ', '.join(robots)))
        per = {r: value.get(r, 100.0) for r in robots}
    else:
        per = {r: value for r in robots}
    out = {}
    for r, v in per.items():
        pct = check('start_charge', v, float, low=0.0, high=100.0, low_open=True)
        out[r] = capacity_j * pct / 100.0
    return out


def model_from_params(ctx, option):
    """The PowerModel of config/energy.yaml for a node context; ``option`` reads one option
    (swarm_runtime.options.option, so mode files may override the figures)."""
    return PowerModel(option(ctx, 'capacity_wh', low=0.0, low_open=True), option(ctx, 'drag_coefficient', low=0.0),
                      option(ctx, 'hotel_power', low=0.0), option(ctx, 'modem_j_per_byte', low=0.0))


def raw_option(ctx, name):
    """An option's unchecked value (a number or a mapping, e.g. ``start_charge``): the node's own
    ``~name``, overridden by the mode file's (swarm_runtime.options.option, unchecked)."""
    mode(ctx)
    if ctx.has_param(OVERLAY + name):
        return ctx.raw_param(OVERLAY + name)
    return ctx.raw_param('~' + name)


class Fleet(object):
    """The true batteries of every robot, as the vehicle simulator keeps them (times passed in).

    ``step(robot, dt, speed, position, now)`` drains one robot; the first time its charge reaches 0
    it is depleted there: ``stranded`` if farther than ``home_radius`` from ``base``.
    ``sent(links)`` charges the modem: ``links`` are (src, dst, topic, offered_bytes) counters
    since the start (globalsync's /channel/stats); one broadcast is offered to every receiver, so
    a robot's bytes sent on a topic are the most offered to any one receiver.
    """

    def __init__(self, model, starts, base, home_radius, recharge_power=0.0):
        self.model = model
        self.batteries = {r: Battery(model, j) for r, j in starts.items()}
        self.base = tuple(float(v) for v in base)
        self.home_radius = check('home_radius', home_radius, float, low=0.0)
        self.recharge_power = check('recharge_power', recharge_power, float, low=0.0)
        self.depleted = {}          # robot -> {'time', 'distance_home', 'stranded'}
        self.offered = {}           # (src, dst, topic) -> offered bytes so far
        self.charged_bytes = {r: 0 for r in starts}
        self.homing = set()         # robots that said they are coming home

    def is_depleted(self, robot):
        return robot in self.depleted

    def distance_home(self, position):
        return math.dist(position, self.base)

    def sent(self, links):
        for src, dst, topic, nbytes in links:
            if src in self.batteries:
                self.offered[(src, dst, topic)] = max(int(nbytes), self.offered.get((src, dst, topic), 0))

    def _bytes_due(self, robot):
        per_topic = {}
        for (src, _dst, topic), n in self.offered.items():
            if src == robot:
                per_topic[topic] = max(n, per_topic.get(topic, 0))
        total = sum(per_topic.values())
        due = total - self.charged_bytes[robot]
        self.charged_bytes[robot] = total
        return due

    def step(self, robot, dt, speed, position, now):
        """Drain (or, home and recharging, charge) ``robot`` over ``dt``; True if it just ran out."""
        if robot in self.depleted or dt <= 0.0:
            return False
        b = self.batteries[robot]
        if robot in self.homing and self.recharge_power > 0.0 and self.distance_home(position) <= self.home_radius:
            b.charge(dt, self.recharge_power)
            return False
        b.drain(dt, speed, self._bytes_due(robot))
        if not b.depleted:
            return False
        d = self.distance_home(position)
        self.depleted[robot] = {'time': round(float(now), 3), 'distance_home': round(d, 2),
                                'stranded': d > self.home_radius}
        return True

    def stranded(self):
        return sorted(r for r, e in self.depleted.items() if e['stranded'])

    def summary(self, now):
        """A plain mapping for /scenario/energy (YAML): per robot J used, left, charged, depletion."""
        robots = {}
        for r in sorted(self.batteries):
            b = self.batteries[r]
            robots[r] = {'used_wh': round(b.used / WH, 4), 'left_wh': round(b.energy / WH, 4),
                         'charged_wh': round(b.charged / WH, 4), 'bytes_sent': self.charged_bytes[r],
                         'depleted': self.depleted.get(r)}
        return {'time': round(float(now), 3), 'capacity_wh': self.model.capacity / WH,
                'home_radius': self.home_radius, 'stranded': self.stranded(), 'robots': robots}
