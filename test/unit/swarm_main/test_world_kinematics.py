"""Vehicle kinematics and clock schedule (swarm_main.world.kinematics, swarm_main.world.clock_schedule)."""
import math

import pytest

from swarm_main.world.kinematics import Vehicle, quaternion_from_yaw_pitch
from swarm_runtime.params import ParamError
from swarm_main.world.clock_schedule import ClockSchedule, coarse_step_warning


def test_reaches_goal_in_distance_over_speed():
    v = Vehicle((0, 0, 0), max_speed=2.0)
    v.set_goal((6, 8, 0))           # 10 m away -> 5 s
    t = 0.0
    while v.position != (6.0, 8.0, 0.0):
        v.step(0.1)
        t += 0.1
        assert t < 100
    assert t == pytest.approx(5.0, abs=0.1 + 1e-9)
    assert v.distance_travelled == pytest.approx(10.0)


def test_moves_in_3d_at_max_speed_and_stops_on_goal():
    v = Vehicle((1, 1, -1), max_speed=1.5)
    v.set_goal((1, 1, -11))
    v.step(2.0)
    assert v.position == pytest.approx((1, 1, -4))
    assert v.speed == pytest.approx(1.5)
    assert v.velocity == pytest.approx((0, 0, -1.5))
    v.step(100.0)
    assert v.position == pytest.approx((1, 1, -11))
    v.step(1.0)
    assert v.speed == 0.0


def test_battery_drains_with_distance_and_time():
    v = Vehicle((0, 0, 0), 1.0, drain_per_metre=0.5, drain_per_second=0.1)
    v.set_goal((3, 0, 0))
    v.step(4.0)                     # 3 m moved, 4 s
    assert v.battery == pytest.approx(100 - 1.5 - 0.4)
    v.set_goal(None)
    v.step(10.0)
    assert v.battery == pytest.approx(100 - 1.5 - 1.4)


def test_bad_speed_named():
    with pytest.raises(ParamError, match='max_speed'):
        Vehicle((0, 0, 0), 0.0)


def test_quaternion_faces_heading():
    x, y, z, w = quaternion_from_yaw_pitch(math.pi / 2, 0.0)
    assert (x, y) == pytest.approx((0, 0)) and z == pytest.approx(math.sqrt(0.5))
    v = Vehicle((0, 0, 0), 1.0)
    v.set_goal((0, 5, 0))
    v.step(1.0)
    assert v.heading() == pytest.approx((math.pi / 2, 0.0))


def test_clock_schedule_steps_evenly():
    c = ClockSchedule(speed=10.0, step=0.05)
    assert c.sim_step == pytest.approx(0.05)
    assert c.tick_hz == pytest.approx(200.0)
    assert [c.tick() for _ in range(3)] == pytest.approx([0.05, 0.10, 0.15])
    # the 4th tick is due 4 steps of sim time = 0.2 s sim = 0.02 s wall at speed 10
    assert c.next_wall_due(100.0) == pytest.approx(100.0 + 0.02)
    with pytest.raises(ParamError, match='speed'):
        ClockSchedule(0, 0.05)
    with pytest.raises(ParamError, match='step'):
        ClockSchedule(5, 0)


def test_coarse_step_warning_only_above_the_channel_tick():
    assert coarse_step_warning(0.05, 0.05) is None
    assert coarse_step_warning(0.04, 0.05) is None
    assert coarse_step_warning(0.25, 0.05) is not None and '0.250' in coarse_step_warning(0.25, 0.05)
    assert coarse_step_warning(0.25, None) is None
