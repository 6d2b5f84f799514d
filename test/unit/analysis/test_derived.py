"""analysis.derived.holdings: tasks held by two robots at once, first complete allocation."""
from analysis.derived import holdings


def rec(t, agent, task, status, owner):
    return {'t': t, 'agent': agent, 'sender': agent, 'task': task, 'status': status, 'owner': owner,
            'stamp': t, 'authority': 0.0, 'bid': 0.0}


def test_two_robots_holding_one_task_and_the_first_complete_allocation():
    records = [rec(1.0, 'r1', 1, 'assigned', 'r1'), rec(2.0, 'r2', 1, 'assigned', 'r2'),
               rec(3.0, 'r2', 1, 'released', 'r2'), rec(4.0, 'r2', 2, 'assigned', 'r2'),
               rec(5.0, 'r1', 3, 'assigned', 'r2'),          # r1's table gives 3 to r2: r1 holds nothing
               rec(6.0, 'BASE', 3, 'assigned', 'BASE'), rec(7.0, 'r1', 3, 'completed', 'r2')]
    out = holdings(records, ['r1', 'r2'], simple=[1, 2, 3])
    assert out == {'held_by_two': [1], 'held_by_two_long': [], 'first_complete_allocation': 7.0}
    late = records + [rec(8.0, 'r1', 2, 'assigned', 'r1'), rec(20.0, 'r1', 2, 'completed', 'r1')]
    assert holdings(late, ['r1', 'r2'])['held_by_two_long'] == [2]


def test_never_complete():
    assert holdings([rec(1.0, 'r1', 1, 'assigned', 'r1')], ['r1'], simple=[1, 2]) == \
        {'held_by_two': [], 'held_by_two_long': [], 'first_complete_allocation': None}
