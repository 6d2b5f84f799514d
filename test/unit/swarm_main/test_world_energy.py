"""The energy model (swarm_main.world.energy): power, battery, budget, fleet; hand-computed."""
import math

import pytest

from swarm_main.world.energy import WH, Battery, Budget, Fleet, PowerModel, route_length, start_charges
from swarm_runtime.params import ParamError


def model(**kw):
    args = dict(capacity_wh=1000.0, drag_coefficient=6.0, hotel_power=23.0, modem_j_per_byte=0.008)
    args.update(kw)
    return PowerModel(**args)


def test_power_is_cubic_drag_plus_hotel():
    m = model()
    assert m.power(0.0) == 23.0
    assert m.power(1.5) == pytest.approx(6.0 * 3.375 + 23.0)
    # doubling the speed: eight times the propulsion power
    assert m.power(1.0) - 23.0 == pytest.approx((m.power(2.0) - 23.0) / 8.0)


def test_energy_per_metre_has_a_best_speed():
    """J/m = k v^2 + hotel / v is least at v* = (hotel / 2k)^(1/3) (d/dv = 0)."""
    m = model()
    best = (23.0 / 12.0) ** (1.0 / 3.0)
    assert m.per_metre(best) < m.per_metre(best * 0.9)
    assert m.per_metre(best) < m.per_metre(best * 1.1)
    assert m.travel(100.0, 0.5) == pytest.approx(100.0 * (6.0 * 0.125 + 23.0) / 0.5)


def test_modem_charge_is_per_byte():
    # 1000 bit/J: a 32 B frame costs 0.256 J
    assert model().step(0.0, 0.0, 32) == pytest.approx(0.256)


def test_battery_drains_to_zero_not_below_and_recharges_to_capacity():
    b = Battery(model(capacity_wh=0.01), 0.01 * WH)      # 36 J
    assert b.drain(1.0, 0.0) == pytest.approx(23.0)
    assert not b.depleted
    assert b.drain(1.0, 0.0) == pytest.approx(13.0)
    assert b.depleted and b.energy == 0.0 and b.used == pytest.approx(36.0)
    assert b.charge(10.0, 100.0) == pytest.approx(36.0)
    assert b.percent == pytest.approx(100.0)


def test_budget_margin_feasibility_and_bias():
    m = model()
    exact = Budget(m, 0.5, reserve_wh=0.0)
    left = m.travel(100.0, 0.5)
    assert exact.feasible(100.0, left) and exact.margin(100.0, left) == pytest.approx(0.0)
    assert not exact.feasible(100.1, left)
    assert exact.must_go_home(100.0, left) and not exact.must_go_home(99.0, left)
    low = Budget(m, 0.5, reserve_wh=0.0, estimate_error=0.8)       # predicts 20 % too little
    assert low.feasible(120.0, left)
    reserve = Budget(m, 0.5, reserve_wh=1.0)
    assert reserve.margin(0.0, 2 * WH) == pytest.approx(0.5)
    assert reserve.margin(10.0, 0.0) < 0


def test_start_charges_number_mapping_and_errors():
    assert start_charges(50.0, ['robot1', 'robot2'], 100.0) == {'robot1': 50.0, 'robot2': 50.0}
    assert start_charges({'robot2': 10.0}, ['robot1', 'robot2'], 100.0) == {'robot1': 100.0, 'robot2': 10.0}
    with pytest.raises(ParamError, match='unknown robot robot9'):
        start_charges({'robot9': 1.0}, ['robot1'], 100.0)
    with pytest.raises(ParamError, match='start_charge: invalid value 0'):
        start_charges(0, ['robot1'], 100.0)
    with pytest.raises(ParamError, match='hotel_power'):
        model(hotel_power=-1.0)


def test_route_length_ends_at_base():
    assert route_length((0, 0, 0), [(3, 4, 0)], (0, 0, 0)) == pytest.approx(10.0)
    assert route_length((1, 0, 0), [], (0, 0, 0)) == pytest.approx(1.0)


def test_fleet_strands_far_robots_not_those_at_home():
    m = model(capacity_wh=0.01, drag_coefficient=0.0)                 # 36 J, 23 W at any speed
    f = Fleet(m, {'robot1': 36.0, 'robot2': 36.0}, (0, 0, 0), home_radius=10.0)
    assert not f.step('robot1', 1.0, 0.5, (50, 0, 0), 1.0)
    assert f.step('robot1', 1.0, 0.5, (50, 0, 0), 2.0)              # 46 J asked, 36 J had
    assert f.step('robot2', 2.0, 0.0, (3, 4, 0), 2.0)
    assert f.depleted['robot1'] == {'time': 2.0, 'distance_home': 50.0, 'stranded': True}
    assert f.depleted['robot2']['stranded'] is False
    assert f.stranded() == ['robot1']
    s = f.summary(2.0)
    assert s['stranded'] == ['robot1'] and s['robots']['robot2']['left_wh'] == 0.0
    assert not f.step('robot1', 1.0, 0.0, (50, 0, 0), 3.0)          # depleted: no second event


def test_fleet_charges_broadcast_bytes_once():
    """One broadcast is offered to every receiver: the most offered to one receiver counts."""
    m = model(hotel_power=0.0, drag_coefficient=0.0, modem_j_per_byte=1.0)
    f = Fleet(m, {'robot1': 1000.0}, (0, 0, 0), home_radius=10.0)
    f.sent([('robot1', 'BASE', 'state', 100), ('robot1', 'robot2', 'state', 90), ('BASE', 'robot1', 'state', 500)])
    f.step('robot1', 1.0, 0.0, (0, 0, 0), 1.0)
    assert f.batteries['robot1'].used == pytest.approx(100.0)
    f.sent([('robot1', 'BASE', 'state', 130)])
    f.step('robot1', 1.0, 0.0, (0, 0, 0), 2.0)
    assert f.batteries['robot1'].used == pytest.approx(130.0)


def test_fleet_recharges_a_homing_robot_at_base_only():
    m = model(capacity_wh=1.0)
    f = Fleet(m, {'robot1': 100.0}, (0, 0, 0), home_radius=10.0, recharge_power=50.0)
    f.homing.add('robot1')
    f.step('robot1', 2.0, 0.0, (5, 0, 0), 1.0)
    assert f.batteries['robot1'].energy == pytest.approx(200.0)
    f.step('robot1', 1.0, 0.0, (50, 0, 0), 2.0)                      # not home yet: drains
    assert f.batteries['robot1'].energy == pytest.approx(177.0)
    assert math.isclose(f.summary(2.0)['robots']['robot1']['charged_wh'], 100.0 / WH, rel_tol=1e-3)
