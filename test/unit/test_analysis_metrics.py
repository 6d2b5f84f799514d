"""analysis.metrics on plain data: each rule behind a figure or a table number, checked exactly."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import pytest  # noqa: E402

from analysis import metrics  # noqa: E402
from analysis.report import fmt, md_table  # noqa: E402


def test_agents_sort_base_first_then_natural_order():
    assert metrics.sort_agents(['robot10', 'robot2', 'BASE', 'robot1', 'robot2']) == \
        ['BASE', 'robot1', 'robot2', 'robot10']


@pytest.mark.parametrize('topic,name', [('state', 'State'), ('statestamp', 'Statestamp'),
                                        ('TrustTable', 'Trust'), ('bid', 'Bidd'),
                                        ('taskstatus', 'Taskstatus'), ('task', 'Task'),
                                        ('/robot1/out/TrustTable', 'Trust'), ('out/bid', 'Bidd'),
                                        ('reward', 'reward')])
def test_topic_names_map_to_the_thesis_names(topic, name):
    assert metrics.message_type_name(topic) == name


def test_nearest_neighbour_uses_latest_pose_at_or_before_each_grid_time():
    odom = {'a': [(0.5, 0, 0, 0), (2.0, 3, 4, 0)],
            'b': [(1.0, 6, 8, 0), (3.0, 0, 0, 0)],
            'c': [(2.5, 0, 0, 10)]}
    got = metrics.nearest_neighbour(odom, dt=1.0)
    assert got == {'a': [(1.0, 10.0), (2.0, 5.0), (3.0, 5.0)],
                   'b': [(1.0, 10.0), (2.0, 5.0), (3.0, 5.0)],
                   'c': [(3.0, 10.0)]}
    # A finer grid: at 0.5 only 'a' has a pose, so nobody has a neighbour yet.
    half = metrics.nearest_neighbour(odom, dt=0.5)
    assert [t for t, _ in half['a']] == [1.0, 1.5, 2.0, 2.5, 3.0]
    assert half['c'] == [(2.5, math.sqrt(125)), (3.0, 10.0)]


def test_nearest_neighbour_needs_two_robots_and_a_positive_step():
    assert metrics.nearest_neighbour({'a': [(0.0, 0, 0, 0)]}) == {'a': []}
    with pytest.raises(ValueError):
        metrics.nearest_neighbour({'a': [(0.0, 0, 0, 0)]}, dt=0)


def test_distance_travelled_sums_3d_steps():
    assert metrics.distance_travelled({'a': [(0, 0, 0, 0), (1, 3, 4, 0), (2, 3, 4, 12)],
                                       'b': [(0, 1, 1, 1)]}) == {'a': 17.0, 'b': 0.0}


def test_trust_series_fills_absent_agents_with_zero_and_skips_self():
    tables = [(1.0, {'BASE': 0.5, 'r2': 0.25, 'r3': 0.25}),
              (3.0, {'BASE': 0.75, 'r2': 0.25, 'r1': 0.5})]
    assert metrics.trust_series(tables, 'r1') == {
        'BASE': [(1.0, 0.5), (3.0, 0.75)], 'r2': [(1.0, 0.25), (3.0, 0.25)],
        'r3': [(1.0, 0.25), (3.0, 0.0)]}


def _c(t, agent, task, winner, loser, wbid, lbid):
    return {'t': t, 'agent': agent, 'task': task, 'winner_owner': winner, 'loser_owner': loser,
            'winner_bid': wbid, 'loser_bid': lbid}


def test_conflicts_dedupe_and_wrong_winner_from_raw_bids():
    bids = [{'sender': 'r1', 'task': 5, 'bid': 2.0}, {'sender': 'r1', 'task': 5, 'bid': 3.0},
            {'sender': 'r2', 'task': 5, 'bid': 2.5}]
    conflicts = [_c(2.0, 'r1', 5, 'r2', 'r1', 2.5, 2.0),    # record says right winner ...
                 _c(2.5, 'r2', 5, 'r2', 'r1', 2.5, 2.0),    # ... same conflict, other agent
                 _c(3.0, 'r1', 7, 'r1', 'r3', 1.0, 1.25),   # no raw bids: record decides
                 _c(3.5, 'r2', 8, 'r1', 'r1', 1.0, 9.0)]    # same owner: no reassignment
    got = metrics.conflict_table(conflicts, bids)
    assert (got['count'], got['wrong_winners'], got['records'], got['same_owner_records']) == (2, 2, 4, 1)
    first, second = got['rows']
    # ... but r1's best raw bid (3.0) beat r2's (2.5): a wrong winner.
    assert first == {'task': 5, 'winner': 'r2', 'loser': 'r1', 'winner_bid': 2.5, 'loser_bid': 3.0,
                     'winner_bid_source': 'bid', 'loser_bid_source': 'bid', 'wrong': True,
                     'logged_at': ['r1', 'r2'], 'first_time': 2.0}
    assert (second['winner_bid_source'], second['loser_bid'], second['wrong']) == ('conflict', 1.25, True)


def test_equal_bids_are_not_a_wrong_winner():
    got = metrics.conflict_table([_c(1.0, 'a', 1, 'r1', 'r2', 2.0, 2.0)], [])
    assert (got['count'], got['wrong_winners']) == (1, 0)


def _link(src, dst, topic, om, ob, dm, db, xm=0, xb=0, lat=0.0, mx=0.0):
    return {'src': src, 'dst': dst, 'topic': topic, 'offered_msgs': om, 'offered_bytes': ob,
            'delivered_msgs': dm, 'delivered_bytes': db, 'dropped_msgs': xm, 'dropped_bytes': xb,
            'queue_length': 0, 'mean_latency': lat, 'max_latency': mx}


def test_packet_sizes_and_bps_per_type():
    links = [_link('a', 'b', 'TrustTable', 3, 90, 2, 60, 1, 30),
             _link('b', 'a', 'out/TrustTable', 2, 60, 2, 60),
             _link('a', 'b', 'bid', 2, 66, 0, 0, 2, 66)]
    got = metrics.packet_table(links, 4.0)
    assert list(got) == ['Trust', 'Bidd']
    t = got['Trust']
    assert (t['mean_bytes'], t['basis'], t['offered_bytes'], t['links'], t['senders']) == \
        (30.0, 'delivered', 150, 2, 2)
    assert (t['bps_offered'], t['bps_delivered'], t['bps_per_link'], t['bps_per_sender']) == \
        (300.0, 240.0, 150.0, 150.0)
    assert (got['Bidd']['mean_bytes'], got['Bidd']['basis'], got['Bidd']['dropped_msgs']) == (33.0, 'offered', 2)
    assert metrics.packet_table(links, 0)['Trust']['bps_offered'] is None


def test_link_table_weights_latency_by_delivered_messages():
    links = [_link('r1', 'BASE', 'state', 4, 332, 4, 332, lat=1.0, mx=1.5),
             _link('r1', 'BASE', 'TrustTable', 2, 60, 2, 60, lat=0.25, mx=0.25),
             _link('BASE', 'r1', 'TrustTable', 3, 90, 2, 60, 1, 30, lat=0.5, mx=0.75),
             _link('r1', 'r2', 'bid', 2, 66, 0, 0, 2, 66)]
    rows = metrics.link_table(links)
    assert [(r['src'], r['dst']) for r in rows] == [('BASE', 'r1'), ('r1', 'BASE'), ('r1', 'r2')]
    assert (rows[0]['dropped_msgs'], rows[0]['drop_rate'], rows[0]['mean_latency']) == (1, 1 / 3, 0.5)
    assert (rows[1]['offered_msgs'], rows[1]['mean_latency'], rows[1]['max_latency']) == (6, 4.5 / 6, 1.5)
    assert (rows[2]['mean_latency'], rows[2]['drop_rate']) == (None, 1.0)


def test_mission_table_counts_distinct_completions_per_owner():
    st = [{'t': 2.0, 'task': 5, 'status': 'assigned', 'owner': 'r2', 'sender': 'r1'},
          {'t': 3.0, 'task': 5, 'status': 'completed', 'owner': 'r2', 'sender': 'r2'},
          {'t': 3.5, 'task': 5, 'status': 'completed', 'owner': 'r2', 'sender': 'BASE'},
          {'t': 4.5, 'task': 7, 'status': 'completed', 'owner': '', 'sender': 'r1'},
          {'t': 4.0, 'task': 6, 'status': 'released', 'owner': 'r3', 'sender': 'r3'}]
    got = metrics.mission_table(st, ['r1', 'r2', 'r3'], {'r1': [(0, 0, 0, 0), (1, 0, 0, 2)]})
    assert got['mission_time'] == 4.5 and got['tasks_completed'] == 2 and got['decisions'] == 1
    assert got['tasks_per_robot'] == {'r1': 1, 'r2': 1, 'r3': 0}
    assert got['distance_travelled'] == {'r1': 2.0, 'r2': 0.0, 'r3': 0.0}
    assert metrics.mission_table([], ['r1'], {})['mission_time'] is None


def test_verdict_last_message_decides():
    assert metrics.verdict([]) == {'text': None, 'verified': None, 'time': None}
    v = metrics.verdict([(4.0, 'MISSION VERIFIED: 4/4'), (2.0, 'MISSION NOT VERIFIED: 1/4')])
    assert (v['verified'], v['time']) == (True, 4.0)
    assert metrics.verdict([(1.0, 'MISSION NOT VERIFIED: x')])['verified'] is False


def test_markdown_cells():
    assert fmt(None) == '—' and fmt(0.5) == '0.5' and fmt(2.0) == '2' and fmt(math.inf) == '∞'
    assert md_table(['a', 'b'], [[1, 'x|y']]) == '| a | b |\n|---|---|\n| 1 | x\\|y |'
