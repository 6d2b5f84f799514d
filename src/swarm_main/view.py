"""What the live view shows, as plain data (no ROS): the state the visualizer node keeps from
recorded topics, and the markers it draws.

``ViewState`` is filled from what a bag holds (every input has an ``on_*`` method taking plain
values); ``markers(state)`` turns it into a list of plain marker dicts, which the visualizer
node converts to one ``visualization_msgs/MarkerArray`` (frame ``odom``, REP 105). A unit test
checks ``markers`` on a hand-built state.

A marker dict: ``ns``, ``id``, ``type`` (one of ``MARKER_TYPES``), ``position`` (x, y, z),
``scale`` (x, y, z), ``color`` (r, g, b, a in 0..1), ``points`` (list of (x, y, z), line
markers only) and ``text`` (TEXT markers only).

Task states, as far as any agent's authority check has told (the union of every agent's
``taskstatus``): ``waiting`` (in the mission, not yet released by BASE's taskfeed), ``market``
(released, or given back, and not assigned), ``assigned`` (drawn in the owner's colour),
``completed`` and ``completed_twice`` (completed by two or more different robots, thesis 8.4).
"""
import math

import yaml

MARKER_TYPES = ('SPHERE', 'CUBE', 'CYLINDER', 'TEXT', 'LINE_LIST', 'LINE_STRIP')

WAITING, MARKET, ASSIGNED, COMPLETED, COMPLETED_TWICE = (
    'waiting', 'market', 'assigned', 'completed', 'completed_twice')

# Robots' colours: none of them is a task state's colour (grey, yellow, green, red).
ROBOT_COLOURS = ((0.12, 0.47, 0.95, 1.0), (1.0, 0.5, 0.05, 1.0), (0.6, 0.25, 0.9, 1.0),
                 (0.0, 0.85, 0.85, 1.0), (0.95, 0.35, 0.7, 1.0), (0.55, 0.35, 0.15, 1.0),
                 (0.3, 0.3, 0.75, 1.0), (0.7, 0.7, 0.3, 1.0))
BASE_COLOUR = (0.9, 0.9, 0.9, 1.0)
TASK_COLOURS = {WAITING: (0.45, 0.45, 0.45, 0.6), MARKET: (1.0, 0.9, 0.0, 1.0),
                COMPLETED: (0.1, 0.85, 0.2, 1.0), COMPLETED_TWICE: (0.95, 0.1, 0.1, 1.0)}
RANGE_COLOURS = {'min_dist': (0.3, 0.9, 0.3, 0.8), 'max_dist': (0.9, 0.3, 0.3, 0.8)}
TEXT_COLOUR = (1.0, 1.0, 1.0, 1.0)
OUT_OF_RANGE = (0.5, 0.5, 0.5, 0.7)   # dashed
UNLIMITED = (0.2, 1.0, 1.0, 1.0)      # closer than min_dist: unlimited rate

VEHICLE_SIZE = 2.5     # m
TASK_SIZE = 2.0        # m
LINE_WIDTH = 0.15      # m
DASH = 1.0             # m: length of a dash (and of the gap after it) of an out-of-range link
CIRCLE_SEGMENTS = 72


def robot_colour(robots, robot):
    """The colour of ``robot`` (by its place in ``robots``); grey for an unknown one."""
    if robot not in robots:
        return OUT_OF_RANGE
    return ROBOT_COLOURS[robots.index(robot) % len(ROBOT_COLOURS)]


def rate_colour(bps, max_bps):
    """A link's colour by bit rate: red (almost nothing) to green (``max_bps``); cyan when
    unlimited (inf, closer than min_dist); None when nothing gets through (bps <= 0)."""
    if bps is None or bps <= 0.0:
        return None
    if math.isinf(bps) or max_bps is None or math.isinf(max_bps) or max_bps <= 0.0:
        return UNLIMITED
    f = min(1.0, bps / max_bps)
    return (1.0 - f, f, 0.0, 1.0)


def _xyz(value):
    """(x, y, z) floats, or None unless ``value`` is three finite numbers."""
    try:
        p = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        return None
    return p if len(p) == 3 and all(math.isfinite(v) for v in p) else None


def _limit(value):
    """A channel limit from /scenario: a float, inf for 'inf' / '.inf', None if unknown."""
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


class ViewState(object):
    """Everything the view draws; filled by the ``on_*`` methods (plain values in)."""

    def __init__(self, base='BASE'):
        self.base = base
        self.robots = []              # in /scenario order: the colour of each
        self.base_position = None
        self.min_dist = self.max_dist = self.max_bps = None
        self.positions = {}           # agent -> (x, y, z)
        self.battery = {}             # robot -> percent
        self.tasks = {}               # simple task id -> (x, y, z), from the mission topic
        self.released = set()         # ids BASE's taskfeed has sent
        self.decision = {}            # id -> (stamp, status, owner): the latest assigned/released
        self.completed_by = {}        # id -> set of robots
        self.plan = {}                # robot -> task id it works on (None: idle)
        self.links = {}               # (a, b), a < b -> bps (the latest /channel/stats)

    # -- inputs ---------------------------------------------------------------------------
    def on_scenario(self, text):
        """/scenario (the clock's YAML description). False if it is not usable."""
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError:
            return False
        if not isinstance(data, dict):
            return False
        robots = data.get('robots')
        if isinstance(robots, list):
            self.robots = [str(r) for r in robots]
        base = _xyz(data.get('base_position'))
        if base is not None:
            self.base_position = base
            self.positions[self.base] = base
        self.min_dist, self.max_dist = _limit(data.get('min_dist')), _limit(data.get('max_dist'))
        self.max_bps = _limit(data.get('max_bps'))
        return True

    def on_mission(self, text):
        """The latched mission tree (mission-file YAML): every simple task and its position.
        Returns the number of tasks taken (0 for a message that is no mission)."""
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError:
            return 0
        entries = data.get('tasks') if isinstance(data, dict) else None
        if not isinstance(entries, list):
            return 0
        tasks = {}
        for e in entries:
            if not isinstance(e, dict) or e.get('children') or not isinstance(e.get('id'), int):
                continue
            p = _xyz(e.get('position'))
            if p is not None:
                tasks[e['id']] = p
        if tasks:
            self.tasks = tasks
        return len(tasks)

    def on_released(self, task_id):
        self.released.add(task_id)

    def on_status(self, task_id, status, owner, stamp):
        """A TaskStatus record of any agent's authority check."""
        if status == 'completed':
            self.completed_by.setdefault(task_id, set()).add(owner)
        elif status in ('assigned', 'released'):
            last = self.decision.get(task_id)
            if last is None or stamp >= last[0]:
                self.decision[task_id] = (stamp, status, owner)

    def on_position(self, agent, xyz):
        p = _xyz(xyz)
        if p is not None:
            self.positions[agent] = p

    def on_battery(self, robot, percent):
        self.battery[robot] = percent

    def on_plan(self, robot, task_id):
        """The robot's current task (its ``plan`` topic); a negative id: none."""
        self.plan[robot] = task_id if task_id is not None and task_id >= 0 else None

    def on_links(self, links):
        """``links``: [(src, dst, bps)] of one /channel/stats message (any topic of a pair
        gives the pair's rate); replaces the previous set."""
        out = {}
        for src, dst, bps in links:
            if src != dst:
                out[tuple(sorted((src, dst)))] = bps
        self.links = out

    # -- derived --------------------------------------------------------------------------
    def task_state(self, task_id):
        """(state, owner or None) of a simple task (module docstring)."""
        done = self.completed_by.get(task_id, ())
        if len(done) >= 2:
            return COMPLETED_TWICE, None
        if done:
            return COMPLETED, next(iter(done))
        decision = self.decision.get(task_id)
        if decision is not None and decision[1] == 'assigned':
            return ASSIGNED, decision[2]
        if decision is not None or task_id in self.released:
            return MARKET, None
        return WAITING, None


def _marker(ns, mid, kind, position=(0.0, 0.0, 0.0), scale=(1.0, 1.0, 1.0), color=TEXT_COLOUR,
            points=(), text=''):
    return {'ns': ns, 'id': mid, 'type': kind, 'position': tuple(position), 'scale': tuple(scale),
            'color': tuple(color), 'points': [tuple(p) for p in points], 'text': text}


def _above(p, d):
    """Where a label goes: ``d`` m north of and above ``p`` (readable seen from above, too)."""
    return (p[0], p[1] + d, p[2] + d)


def dashes(a, b, dash=DASH):
    """LINE_LIST points of a dashed line from a to b: a dash, a gap of the same length, ..."""
    length = math.sqrt(sum((y - x) ** 2 for x, y in zip(a, b)))
    if length == 0.0:
        return []
    points = []
    n = max(1, int(length / (2 * dash)))
    for k in range(n):
        f0, f1 = 2 * k * dash / length, min(1.0, (2 * k + 1) * dash / length)
        points.append(tuple(x + f0 * (y - x) for x, y in zip(a, b)))
        points.append(tuple(x + f1 * (y - x) for x, y in zip(a, b)))
    return points


def circle(centre, radius, segments=CIRCLE_SEGMENTS):
    """LINE_STRIP points of a horizontal circle."""
    return [(centre[0] + radius * math.cos(2 * math.pi * k / segments),
             centre[1] + radius * math.sin(2 * math.pi * k / segments), centre[2])
            for k in range(segments + 1)]


def markers(state):
    """Every marker of the view for ``state`` (module docstring), in a fixed order: vehicles and
    their labels, BASE, tasks and their labels, goal lines, links, ranges."""
    out = []
    for i, robot in enumerate(state.robots):
        p = state.positions.get(robot)
        if p is None:
            continue
        colour = robot_colour(state.robots, robot)
        out.append(_marker('vehicles', i, 'SPHERE', p, (VEHICLE_SIZE,) * 3, colour))
        battery = state.battery.get(robot)
        label = robot if battery is None else '%s %d%%' % (robot, battery)
        out.append(_marker('vehicle_labels', i, 'TEXT', _above(p, 2.5), (1.0, 1.0, 1.8), TEXT_COLOUR, text=label))
    if state.base_position is not None:
        out.append(_marker('base', 0, 'CUBE', state.base_position, (2.0, 2.0, 1.0), BASE_COLOUR))
        out.append(_marker('base', 1, 'TEXT', _above(state.base_position, -2.5), (1.0, 1.0, 1.8), TEXT_COLOUR,
                           text=state.base))
    for task_id in sorted(state.tasks):
        p = state.tasks[task_id]
        kind, owner = state.task_state(task_id)
        colour = robot_colour(state.robots, owner) if kind == ASSIGNED else TASK_COLOURS[kind]
        out.append(_marker('tasks', task_id, 'CYLINDER', p, (TASK_SIZE, TASK_SIZE, 0.4), colour))
        out.append(_marker('task_labels', task_id, 'TEXT', _above(p, 2.0), (1.2, 1.2, 1.2), TEXT_COLOUR,
                           text=str(task_id)))
    for i, robot in enumerate(state.robots):
        task_id, p = state.plan.get(robot), state.positions.get(robot)
        goal = state.tasks.get(task_id) if task_id is not None else None
        if p is not None and goal is not None:
            out.append(_marker('goals', i, 'LINE_LIST', scale=(LINE_WIDTH, 0.0, 0.0),
                               color=robot_colour(state.robots, robot), points=[p, goal]))
    for k, ((a, b), bps) in enumerate(sorted(state.links.items())):
        pa, pb = state.positions.get(a), state.positions.get(b)
        if pa is None or pb is None:
            continue
        colour = rate_colour(bps, state.max_bps)
        if colour is None:
            out.append(_marker('links', k, 'LINE_LIST', scale=(LINE_WIDTH, 0.0, 0.0), color=OUT_OF_RANGE,
                               points=dashes(pa, pb)))
        else:
            out.append(_marker('links', k, 'LINE_LIST', scale=(LINE_WIDTH, 0.0, 0.0), color=colour,
                               points=[pa, pb]))
    if state.base_position is not None:
        for k, name in enumerate(('min_dist', 'max_dist')):
            r = getattr(state, name)
            if r is not None and math.isfinite(r) and r > 0.0:
                out.append(_marker('ranges', k, 'LINE_STRIP', scale=(LINE_WIDTH, 0.0, 0.0),
                                   color=RANGE_COLOURS[name], points=circle(state.base_position, r)))
    return out
