"""Greedy plan, plan utility, bids and CostToSell (task_allocation.planning, thesis 7.6.1)."""
import itertools
import math
import random

import pytest

from task_allocation.planning import bid_value, cost_to_sell, greedy_plan, plan_utility

ORIGIN = (0.0, 0.0, 0.0)

# Three tasks, hand-computed below.  {id: (position, effective value)}
A, B, C = 1, 2, 3
THREE = {A: ((0, 3, 0), 6.0), B: ((4, 3, 0), 12.0), C: ((0, -2, 0), 1.0)}


def test_greedy_plan_hand_computed():
    # Step 1 from (0,0,0):  A: 6/3 = 2.0   B: 12/5 = 2.4   C: 1/2 = 0.5   -> B (travelled 5)
    # Step 2 from B (4,3):  A: 6/(5+4) = 0.6667
    #                       C: 1/(5+sqrt(16+25)) = 1/(5+6.4031) = 0.08770      -> A (travelled 9)
    # Step 3 from A (0,3):  C: 1/(9+5) = 0.071429
    # Plan utility = 2.4 + 0.6667 + 0.071429 = 3.138095
    order, utility, per_task = greedy_plan(ORIGIN, THREE)
    assert order == [B, A, C]
    assert per_task[B] == pytest.approx(2.4)
    assert per_task[A] == pytest.approx(6 / 9)
    assert per_task[C] == pytest.approx(1 / 14)
    assert utility == pytest.approx(2.4 + 6 / 9 + 1 / 14)
    assert plan_utility(ORIGIN, THREE) == utility


def test_empty_plan():
    assert greedy_plan(ORIGIN, {}) == ([], 0.0, {})


def test_tie_goes_to_lower_id():
    # 7 and 3 are both 1 m away with value 1: utility 1.0 each -> 3 first.
    # Then 7: travelled 1 + distance (-1,0,0)->(1,0,0) = 2, total 3 -> 1/3.
    tasks = {7: ((1, 0, 0), 1.0), 3: ((-1, 0, 0), 1.0)}
    order, utility, per_task = greedy_plan(ORIGIN, tasks)
    assert order == [3, 7]
    assert per_task == pytest.approx({3: 1.0, 7: 1 / 3})
    assert utility == pytest.approx(4 / 3)


def test_total_travel_distance_runs_through_earlier_tasks():
    # Collinear tasks at 2 m and 6 m, value 4 and 6: 4/2 = 2.0 beats 6/6 = 1.0.
    # The second task's total distance is 2 + 4 = 6 (not 4): 6/6 = 1.0.
    tasks = {1: ((6, 0, 0), 6.0), 2: ((2, 0, 0), 4.0)}
    order, utility, per_task = greedy_plan(ORIGIN, tasks)
    assert order == [2, 1]
    assert per_task[1] == pytest.approx(1.0)


def test_zero_distance_uses_min_distance_floor():
    here = (1.0, 2.0, -5.0)
    # Task 5 at the robot: distance 0 -> floored to 0.1: 2 / 0.1 = 20.
    # Task 6 also there: travelled 0 + 0 -> floored: 1 / 0.1 = 10.
    # Task 4 at 2 m: 4 / 2 = 2.0, last: (0 + 2) -> 4 / 2 = 2.0.
    tasks = {5: (here, 2.0), 6: (here, 1.0), 4: ((1.0, 4.0, -5.0), 4.0)}
    order, utility, per_task = greedy_plan(here, tasks)
    assert order == [5, 6, 4]
    assert per_task == pytest.approx({5: 20.0, 6: 10.0, 4: 2.0})
    assert utility == pytest.approx(32.0)
    # With min_distance 0.5: task 5 gives 2/0.5 = 4; then 6 (1/0.5 = 2.0) ties with 4 (4/2 = 2.0)
    # and the lower id 4 goes first; 6 is then 2 m back: 1/(2+2) = 0.25.
    order, utility, per_task = greedy_plan(here, tasks, min_distance=0.5)
    assert order == [5, 4, 6]
    assert per_task == pytest.approx({5: 4.0, 4: 2.0, 6: 0.25})
    assert all(math.isfinite(u) for u in per_task.values())


def test_floor_does_not_add_distance():
    # Task 1 at 0.05 m (floored to 0.1: 1/0.1 = 10); task 2 1 m further on: total travel is
    # 0.05 + 1 = 1.05, not 0.1 + 1: 1/1.05.
    tasks = {1: ((0.05, 0, 0), 1.0), 2: ((1.05, 0, 0), 1.0)}
    _, _, per_task = greedy_plan(ORIGIN, tasks)
    assert per_task[1] == pytest.approx(10.0)
    assert per_task[2] == pytest.approx(1 / 1.05)


def test_min_distance_must_be_positive():
    with pytest.raises(ValueError, match='min_distance must be > 0, got 0.0'):
        greedy_plan(ORIGIN, THREE, min_distance=0.0)


def test_bid_hand_computed():
    # Allocated {A}: U = 6/3 = 2.0.
    # With B: B first (2.4), then A 6/(5+4) -> U = 2.4 + 0.6667 = 3.0667. Bid = 1.0667.
    allocated = {A: THREE[A]}
    assert bid_value(ORIGIN, allocated, (B, THREE[B])) == pytest.approx(2.4 + 6 / 9 - 2.0)


def test_cost_to_sell_hand_computed():
    # U(all three) = 3.138095 (see above).  Without A: B (2.4), then C 1/(5+6.4031) -> 2.48770.
    # CostToSell(A) = 3.138095 - 2.48770 = 0.650397.
    without_a = 2.4 + 1 / (5 + math.sqrt(41))
    assert cost_to_sell(ORIGIN, THREE, A) == pytest.approx(2.4 + 6 / 9 + 1 / 14 - without_a)
    assert cost_to_sell(ORIGIN, THREE, 99) == 0.0          # not in the plan: nothing to lose


def test_bid_can_be_negative():
    # Three tasks at (10,0,0) value 10 (utility 1 each, all at one spot): U = 3.
    # Add task 9 at (0,-5,0) value 5.1: 5.1/5 = 1.02 > 1 so it goes first, and the rest now
    # travel 5 + sqrt(100+25) = 16.1803 -> 10/16.1803 = 0.618034 each.
    # U = 1.02 + 3 * 0.618034 = 2.874102 < 3: bid = -0.125898.
    allocated = {i: ((10, 0, 0), 10.0) for i in (1, 2, 3)}
    bid = bid_value(ORIGIN, allocated, (9, ((0, -5, 0), 5.1)))
    assert bid == pytest.approx(1.02 + 3 * 10 / (5 + math.sqrt(125)) - 3.0)
    assert bid < 0


def random_tasks(rng, n):
    return {i: ((rng.uniform(-30, 30), rng.uniform(-30, 30), -5.0), rng.choice([1.0, 1.5, 2.0]))
            for i in rng.sample(range(100), n)}


def test_bid_equals_cost_to_sell_of_the_same_plan():
    # Selling what you would have bid for: bid(A - t, t) == CostToSell(A, t), for any set.
    rng = random.Random(7)
    for _ in range(50):
        here = (rng.uniform(-10, 10), rng.uniform(-10, 10), -5.0)
        allocated = random_tasks(rng, rng.randint(1, 6))
        task_id = rng.choice(sorted(allocated))
        without = {t: d for t, d in allocated.items() if t != task_id}
        assert bid_value(here, without, (task_id, allocated[task_id])) == \
            pytest.approx(cost_to_sell(here, allocated, task_id), abs=1e-12)
        # A bid for a task already allocated is its CostToSell too.
        assert bid_value(here, allocated, (task_id, allocated[task_id])) == \
            pytest.approx(cost_to_sell(here, allocated, task_id), abs=1e-12)


def test_greedy_matches_definition_brute_force():
    # Independent check of steps 2-4: recompute every step's candidates from scratch.
    rng = random.Random(3)
    for _ in range(30):
        tasks = random_tasks(rng, rng.randint(1, 6))
        order, utility, per_task = greedy_plan(ORIGIN, tasks)
        here, travelled, left, total = ORIGIN, 0.0, set(tasks), 0.0
        for chosen in order:
            def util(t):
                return tasks[t][1] / max(travelled + math.dist(here, tasks[t][0]), 0.1)
            best = max(util(t) for t in left)
            assert util(chosen) == best
            assert chosen == min(t for t in left if util(t) == best)
            total += best
            travelled += math.dist(here, tasks[chosen][0])
            here = tasks[chosen][0]
            left.remove(chosen)
        assert not left and utility == pytest.approx(total)


def test_greedy_is_not_the_best_order():
    # Greedy is a heuristic. Robot at 0 on a line; A at +1 (value 1.1), B at -1 (1.0), C at -10 (9.5).
    # Step 1: A 1.1/1 = 1.1, B 1.0/1 = 1.0, C 9.5/10 = 0.95                -> A (travelled 1)
    # Step 2: B 1.0/(1+2) = 0.3333, C 9.5/(1+11) = 0.7917                  -> C (travelled 12)
    # Step 3: B 1.0/(12+9) = 0.0476.  Greedy U = 1.1 + 0.7917 + 0.0476 = 1.9393.
    # Order A, B, C (B lies on the way to C): 1.1 + 1/3 + 9.5/12 = 2.2250.
    tasks = {1: ((1, 0, 0), 1.1), 2: ((-1, 0, 0), 1.0), 3: ((-10, 0, 0), 9.5)}

    def order_utility(order):
        here, travelled, total = ORIGIN, 0.0, 0.0
        for t in order:
            travelled += math.dist(here, tasks[t][0])
            here = tasks[t][0]
            total += tasks[t][1] / travelled
        return total
    order, utility, _ = greedy_plan(ORIGIN, tasks)
    assert order == [1, 3, 2]
    assert utility == pytest.approx(1.1 + 9.5 / 12 + 1 / 21)
    best = max(itertools.permutations(tasks), key=order_utility)
    assert best == (1, 2, 3)
    assert order_utility(best) == pytest.approx(1.1 + 1 / 3 + 9.5 / 12)
