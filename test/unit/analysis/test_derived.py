"""analysis.derived.holdings: tasks held by two robots at once, first complete allocation."""
import pytest

from analysis import derived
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


def test_modem_totals_sum_the_links_and_count_each_packet_once():
    from analysis import report
    assert derived.modem_totals(None) is None
    zero = dict.fromkeys(derived.MODEM_COUNTERS, 0.0)
    links = [dict(zero, src='BASE', dst='robot1', packets=3.0, bytes_used=100.0, bytes_capacity=400.0,
                  dropped_collision=1.0),
             dict(zero, src='BASE', dst='robot2', packets=3.0, bytes_used=100.0, bytes_capacity=400.0),
             dict(zero, src='robot1', dst='BASE', packets=2.0, bytes_used=50.0, bytes_capacity=200.0)]
    t = derived.modem_totals({'mac': 'tdma', 'rate': 'auto', 'links': links})
    assert t['packets_sent'] == 5 and t['packets'] == 8 and t['dropped_collision'] == 1
    assert t['used_share'] == pytest.approx(250.0 / 1000.0)
    text = ''.join(report.modem_lines({'modem': t}))
    assert 'MAC tdma, rate auto. 5 packets sent' in text and 'collision 1' in text
    assert report.modem_lines({'modem': None}) == []
