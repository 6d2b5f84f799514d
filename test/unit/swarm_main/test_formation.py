"""Swarm-follow potential field with a cubic force (swarm_main.formation, thesis B.1.6)."""
import math

import pytest

from swarm_main.formation import formation_force, formation_goal
from swarm_runtime.params import ParamError

D0 = 5.0


def test_equilibrium_at_d0_gives_zero_force():
    for neighbour in [(5, 0, 0), (0, -5, 0), (3, 4, 0), (0, 0, 5)]:
        assert formation_force((0, 0, 0), [neighbour], D0, gain=2.0) == pytest.approx((0, 0, 0))
        assert formation_goal((0, 0, 0), [neighbour], D0, 2.0, max_step=1.0) == pytest.approx((0, 0, 0))


def test_cubic_magnitude_and_sign():
    # Neighbour 7 m away on +x: d - d0 = 2, force = 0.1 * 2^3 = 0.8 towards it (+x).
    assert formation_force((0, 0, 0), [(7, 0, 0)], D0, 0.1) == pytest.approx((0.8, 0, 0))
    # Neighbour 3 m away on +x: d - d0 = -2, force = 0.1 * (-8) = -0.8: pushed away (-x).
    assert formation_force((0, 0, 0), [(3, 0, 0)], D0, 0.1) == pytest.approx((-0.8, 0, 0))
    # Off-axis: neighbour at (6, 8) is 10 m away: 0.01 * 125 = 1.25 along (0.6, 0.8).
    assert formation_force((0, 0, 0), [(6, 8, 0)], D0, 0.01) == pytest.approx((0.75, 1.0, 0))


def test_symmetric_neighbours_cancel():
    # Two neighbours 8 m away on opposite sides: equal and opposite pulls.
    assert formation_force((1, 1, -5), [(9, 1, -5), (-7, 1, -5)], D0, 1.0) == pytest.approx((0, 0, 0))
    # Equilateral triangle of side d0: every robot is at rest.
    h = D0 * math.sqrt(3) / 2
    robots = [(0, 0, 0), (D0, 0, 0), (D0 / 2, h, 0)]
    for i, me in enumerate(robots):
        others = robots[:i] + robots[i + 1:]
        assert formation_force(me, others, D0, 1.0) == pytest.approx((0, 0, 0), abs=1e-9)


def test_pair_forces_are_opposite():
    a, b = (0, 0, 0), (2, 1, 0)
    fa = formation_force(a, [b], D0, 1.0)
    fb = formation_force(b, [a], D0, 1.0)
    assert fa == pytest.approx(tuple(-f for f in fb))


def test_max_range_ignores_far_neighbours():
    near, far = (7, 0, 0), (0, 50, 0)
    assert formation_force((0, 0, 0), [near, far], D0, 0.1, max_range=20.0) == pytest.approx((0.8, 0, 0))
    assert formation_force((0, 0, 0), [near, far], D0, 0.1)[1] > 0


def test_goal_is_clamped_to_max_step_keeping_direction():
    # Force (0.75, 1.0, 0) has length 1.25; clamped to 0.5 -> (0.3, 0.4, 0).
    goal = formation_goal((1, 1, -5), [(7, 9, -5)], D0, 0.01, max_step=0.5)
    assert goal == pytest.approx((1.3, 1.4, -5))
    # Below the clamp the force is used as is.
    goal = formation_goal((1, 1, -5), [(7, 9, -5)], D0, 0.01, max_step=2.0)
    assert goal == pytest.approx((1.75, 2.0, -5))


def test_no_neighbours_or_coincident_neighbour_stays_put():
    assert formation_goal((1, 2, 3), [], D0, 1.0, 1.0) == (1.0, 2.0, 3.0)
    assert formation_goal((1, 2, 3), [(1, 2, 3)], D0, 1.0, 1.0) == (1.0, 2.0, 3.0)


def test_bad_parameters():
    with pytest.raises(ParamError, match='d0'):
        formation_goal((0, 0, 0), [], 0.0, 1.0, 1.0)
    with pytest.raises(ParamError, match='max_step'):
        formation_goal((0, 0, 0), [], 1.0, 1.0, 0.0)
    with pytest.raises(ParamError, match='gain'):
        formation_goal((0, 0, 0), [], 1.0, -1.0, 1.0)


def numpy_goal(own_pos, neighbour_positions, d0, gain, max_step, max_range=None):
    """The reference: the field computed with numpy vectors, as the package did before."""
    import numpy as np
    own = np.asarray(own_pos, dtype=float)
    force = np.zeros_like(own)
    for neighbour in neighbour_positions:
        offset = np.asarray(neighbour, dtype=float) - own
        distance = float(np.linalg.norm(offset))
        if distance == 0.0 or (max_range is not None and distance > max_range):
            continue
        force += gain * (distance - d0) ** 3 * (offset / distance)
    length = float(np.linalg.norm(force))
    if length > max_step:
        force *= max_step / length
    return tuple(float(v) for v in own + force)


def test_the_same_goal_as_numpy_to_the_last_bit():
    # Runs are compared bit for bit across versions: the float arithmetic must not change.
    import random
    rng = random.Random(7)
    for _ in range(3000):
        scale = 10 ** rng.uniform(-2, 3)
        own = tuple(rng.uniform(-scale, scale) for _ in range(3))
        others = [tuple(rng.uniform(-scale, scale) for _ in range(3)) for _ in range(rng.randint(0, 12))]
        d0, gain, step = rng.uniform(0.5, 30), rng.uniform(0, 0.2), rng.uniform(0.1, 5)
        max_range = rng.choice([None, rng.uniform(1, 2 * scale)])
        assert formation_goal(own, others, d0, gain, step, max_range) == numpy_goal(own, others, d0, gain, step,
                                                                                   max_range)


def test_a_neighbour_with_other_coordinates_is_an_error():
    with pytest.raises(ValueError, match='has not the 3 coordinates'):
        formation_force((0, 0, 0), [(1, 2)], D0, 1.0)
