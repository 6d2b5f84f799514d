"""Swarm-follow formation keeping (thesis B.1.6, C.4.5): with no task, a robot keeps a preset
distance d0 to every other robot using a potential field with a cubic force function.

Each neighbour at distance d pulls (d > d0) or pushes (d < d0) the robot along the unit vector
towards it, with magnitude gain * |d - d0|^3; the signed force is gain * (d - d0)^3 * unit. The
cube makes small deviations cheap (robots do not jitter around d0) and large ones dominant.
Neighbours farther than `max_range` (if given) are ignored, and so is a neighbour at the robot's
own position (no direction to push along). The goal is the robot's position plus the summed force
clamped to length `max_step` (direction kept), so one goal update never moves the robot far.
"""
import math

from swarm_runtime.params import check


def formation_force(own_pos, neighbour_positions, d0, gain, max_range=None):
    """Summed cubic potential-field force on the robot at `own_pos` (x, y, z), as a tuple.
    ValueError for a position without three coordinates."""
    ox, oy, oz = _xyz(own_pos)
    fx = fy = fz = 0.0
    for neighbour in neighbour_positions:
        x, y, z = _xyz(neighbour)
        dx, dy, dz = x - ox, y - oy, z - oz
        distance = _norm(dx, dy, dz)
        if distance == 0.0 or (max_range is not None and distance > max_range):
            continue
        pull = gain * (distance - d0) ** 3
        fx += pull * (dx / distance)
        fy += pull * (dy / distance)
        fz += pull * (dz / distance)
    return (fx, fy, fz)


def _xyz(position):
    if len(position) != 3:
        raise ValueError('formation: position %r has not the 3 coordinates (x, y, z)' % (position,))
    return float(position[0]), float(position[1]), float(position[2])


def _norm(x, y, z):
    # what numpy.linalg.norm gives for a 3-vector, bit for bit (test_formation checks it), at a
    # tenth of the cost of small numpy arrays (every robot, every tick, every neighbour)
    return math.sqrt(x * x + y * y + z * z)


def formation_goal(own_pos, neighbour_positions, d0, gain, max_step, max_range=None):
    """Goal position (tuple): own position + the formation force clamped to length max_step."""
    d0 = check('d0', d0, float, low=0.0, low_open=True)
    gain = check('gain', gain, float, low=0.0)
    max_step = check('max_step', max_step, float, low=0.0, low_open=True)
    if max_range is not None:
        max_range = check('max_range', max_range, float, low=0.0, low_open=True, allow_inf=True)
    force = formation_force(own_pos, neighbour_positions, d0, gain, max_range)
    length = _norm(*force)
    if length > max_step:
        scale = max_step / length
        force = [c * scale for c in force]
    return tuple(p + c for p, c in zip(_xyz(own_pos), force))
