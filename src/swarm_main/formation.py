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


def _norm(v):
    # sqrt of the squares summed left to right: what numpy.linalg.norm gives for a short vector,
    # bit for bit (test_formation checks it), at a tenth of the cost of small numpy arrays
    total = 0.0
    for c in v:
        total += c * c
    return math.sqrt(total)


def formation_force(own_pos, neighbour_positions, d0, gain, max_range=None):
    """Summed cubic potential-field force on the robot at `own_pos`, as a tuple."""
    own = [float(c) for c in own_pos]
    if len(own) == 3 and all(len(n) == 3 for n in neighbour_positions):
        return _force_3d(own, neighbour_positions, d0, gain, max_range)
    force = [0.0] * len(own)
    for neighbour in neighbour_positions:
        if len(neighbour) != len(own):
            raise ValueError('formation_force: neighbour %r has not the %d coordinates of %r'
                             % (neighbour, len(own), own_pos))
        offset = [float(n) - o for n, o in zip(neighbour, own)]
        distance = _norm(offset)
        if distance == 0.0 or (max_range is not None and distance > max_range):
            continue
        pull = gain * (distance - d0) ** 3
        for i, c in enumerate(offset):
            force[i] += pull * (c / distance)
    return tuple(force)


def _force_3d(own, neighbour_positions, d0, gain, max_range):
    # formation_force's arithmetic, unrolled for three coordinates (every robot, every tick,
    # every neighbour: the same operations in the same order, so the same bits)
    ox, oy, oz = own
    fx = fy = fz = 0.0
    for x, y, z in neighbour_positions:
        dx, dy, dz = float(x) - ox, float(y) - oy, float(z) - oz
        distance = math.sqrt(dx * dx + dy * dy + dz * dz)
        if distance == 0.0 or (max_range is not None and distance > max_range):
            continue
        pull = gain * (distance - d0) ** 3
        fx += pull * (dx / distance)
        fy += pull * (dy / distance)
        fz += pull * (dz / distance)
    return (fx, fy, fz)


def formation_goal(own_pos, neighbour_positions, d0, gain, max_step, max_range=None):
    """Goal position (tuple): own position + the formation force clamped to length max_step."""
    d0 = check('d0', d0, float, low=0.0, low_open=True)
    gain = check('gain', gain, float, low=0.0)
    max_step = check('max_step', max_step, float, low=0.0, low_open=True)
    if max_range is not None:
        max_range = check('max_range', max_range, float, low=0.0, low_open=True, allow_inf=True)
    force = formation_force(own_pos, neighbour_positions, d0, gain, max_range)
    length = _norm(force)
    if length > max_step:
        scale = max_step / length
        force = [c * scale for c in force]
    return tuple(float(p) + c for p, c in zip(own_pos, force))
