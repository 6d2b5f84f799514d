"""analysis.metrics on plain data: each rule behind a figure or a table number, checked exactly."""
import math

import pytest

from analysis import metrics
from analysis.report import fmt, md_table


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
    with pytest.raises(ValueError, match='dt must be a positive number of seconds, got 0'):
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


def _c(t, agent, task, winner, loser, wbid, lbid, wstamp=None, lstamp=None, wdec=None, ldec=None):
    """A conflict record as bagreader makes it: winner overturned loser at `agent`."""
    return {'t': t, 'agent': agent, 'task': task,
            'winner_owner': winner, 'winner_decider': wdec or winner, 'winner_bid': wbid,
            'winner_stamp': wstamp,
            'loser_owner': loser, 'loser_decider': ldec or loser, 'loser_bid': lbid,
            'loser_stamp': lstamp}


def _done(t, task, robot, agent='BASE'):
    return {'t': t, 'agent': agent, 'task': task, 'status': 'completed', 'owner': robot,
            'sender': robot, 'stamp': t}


def test_bids_compared_are_the_bids_of_the_two_decisions_not_the_best_bid_of_the_run():
    # r2 (bid 0.2) overturned r1 (bid 0.5) and completed it; the old rule used each robot's best
    # raw bid of the whole run (r2 once bid 0.9) and called this right. The decisions' bids say
    # the winner was worse: a wrong winner.
    conflicts = [_c(10.0, 'r3', 5, 'r2', 'r1', 0.2, 0.5, wstamp=9.0, lstamp=4.0)]
    got = metrics.conflict_table(conflicts, [_done(30.0, 5, 'r2')])
    assert (got['count'], got['wrong_winners']) == (1, 1)
    assert got['tasks'] == [{'task': 5, 'final_owner': 'r2', 'events': 1, 'wrong': True,
                             'beaten': [{'robot': 'r1', 'final_bid': 0.2, 'robot_bid': 0.5}],
                             'ended_bid': None, 'wrong_final': True}]


def _held(t, task, robot, bid, decider, stamp):
    return {'t': t, 'agent': robot, 'task': task, 'status': 'assigned', 'owner': robot,
            'sender': decider, 'stamp': stamp, 'bid': bid}


def test_the_final_decision_count_uses_the_decision_the_final_owner_ended_with():
    # A pattern of improved-mode Test 4 runs: r1's claim (-316) overturned r3's own weaker claim
    # (-350); BASE's seed for r3 (-136), late, then replaced r2's claim (-300) and r3 completed
    # the task holding the seed. 8.4's pair rule compares r3's -350 with r1's -316 (a
    # wrong winner); the task ended with r3 on -136, better than every other robot's bid.
    conflicts = [_c(98.8, 'r3', 303, 'r1', 'r3', -316.0, -350.0, wstamp=84.0, lstamp=89.0),
                 _c(105.9, 'r1', 303, 'r2', 'r1', -300.0, -316.0, wstamp=89.0, lstamp=84.0),
                 _c(111.0, 'r3', 303, 'r3', 'r2', -136.0, -300.0, wstamp=14.0, lstamp=89.0, wdec='BASE')]
    statuses = [_held(89.0, 303, 'r3', -350.0, 'r3', 89.0), _held(111.0, 303, 'r3', -136.0, 'BASE', 14.0),
                _done(150.0, 303, 'r3', agent='r3'), _done(160.0, 303, 'r3')]
    got = metrics.conflict_table(conflicts, statuses)
    assert (got['wrong_winners'], got['wrong_winners_final']) == (1, 0)
    assert got['tasks'][0]['ended_bid'] == -136.0
    # Had r3 completed while still holding its own claim, both counts call it wrong.
    got = metrics.conflict_table(conflicts, statuses[:1] + statuses[2:])
    assert (got['wrong_winners'], got['wrong_winners_final']) == (1, 1)
    # A decision accepted after the completion report does not count.
    late = statuses[:1] + [_done(100.0, 303, 'r3', agent='r3')] + [statuses[1], statuses[3]]
    assert metrics.conflict_table(conflicts, late)['wrong_winners_final'] == 1


def test_a_flip_flop_that_ends_with_the_better_bidder_is_no_wrong_winner():
    # r2 -> r1 (r1 overturns with a worse bid) -> r2 (overturned back): ends with r2, the better.
    conflicts = [_c(10.0, 'r3', 5, 'r1', 'r2', 0.3, 0.6, wstamp=9.0, lstamp=4.0),
                 _c(20.0, 'r3', 5, 'r2', 'r1', 0.6, 0.3, wstamp=19.0, lstamp=9.0)]
    got = metrics.conflict_table(conflicts, [_done(30.0, 5, 'r2')])
    assert (got['count'], got['wrong_winners'], got['conflicted_tasks']) == (2, 0, 1)
    # The same events ending with r1 (it completed first) are one wrong winner, not two.
    got = metrics.conflict_table(conflicts, [_done(30.0, 5, 'r1'), _done(31.0, 5, 'r2')])
    assert (got['count'], got['wrong_winners']) == (2, 1)


def test_a_completer_that_lost_the_overturn_still_beat_the_winner():
    # r1 (0.9) overturned r2 (0.4), but r2 was out of contact and completed first: the task
    # ended with the inferior bidder.
    conflicts = [_c(10.0, 'BASE', 7, 'r1', 'r2', 0.9, 0.4, wstamp=9.0, lstamp=3.0)]
    assert metrics.conflict_table(conflicts, [_done(12.0, 7, 'r2')])['wrong_winners'] == 1
    assert metrics.conflict_table(conflicts, [_done(12.0, 7, 'r1')])['wrong_winners'] == 0


def test_one_overturn_logged_at_several_agents_counts_once_a_later_round_again():
    a = dict(wstamp=9.0, lstamp=4.0)
    b = dict(wstamp=29.0, lstamp=24.0)   # the same pair, decided again in a later round
    conflicts = [_c(10.0, 'r1', 5, 'r2', 'r1', 0.6, 0.5, **a),
                 _c(10.5, 'r3', 5, 'r2', 'r1', 0.6, 0.5, **a),
                 _c(11.0, 'BASE', 5, 'r2', 'r1', 0.6, 0.5, **a),
                 _c(30.0, 'r1', 5, 'r2', 'r1', 0.6, 0.5, **b),
                 _c(31.0, 'r3', 8, 'r1', 'r1', 1.0, 9.0)]   # same owner: no reassignment
    got = metrics.conflict_table(conflicts, [_done(40.0, 5, 'r2')])
    assert (got['count'], got['records'], got['same_owner_records']) == (2, 5, 1)
    first = got['rows'][0]
    assert (first['logged_at'], first['first_time'], first['winner_stamp'], first['loser_stamp']) == (
        ['BASE', 'r1', 'r3'], 10.0, 9.0, 4.0)
    # The decider is part of a decision: another decider's overturn of the same owners is another event.
    other = _c(12.0, 'r3', 5, 'r2', 'r1', 0.6, 0.5, wdec='BASE', **a)
    assert metrics.conflict_table(conflicts + [other], [])['count'] == 3


def test_unfinished_conflicted_task_has_no_final_owner_and_is_counted_apart():
    conflicts = [_c(10.0, 'r1', 5, 'r2', 'r1', 0.1, 0.5, wstamp=9.0, lstamp=4.0)]
    # A completion only robot-side (never reached BASE) does not make a final owner.
    got = metrics.conflict_table(conflicts, [_done(20.0, 5, 'r2', agent='r2')])
    assert (got['wrong_winners'], got['unfinished_conflicted_tasks']) == (0, 1)
    assert got['tasks'][0]['final_owner'] is None and got['tasks'][0]['wrong'] is None


def test_equal_bids_are_not_a_wrong_winner():
    got = metrics.conflict_table([_c(1.0, 'a', 1, 'r1', 'r2', 2.0, 2.0)], [_done(2.0, 1, 'r1')])
    assert (got['count'], got['wrong_winners']) == (1, 0)


def test_final_owner_is_the_first_completion_base_accepted():
    statuses = [_done(5.0, 1, 'r2', agent='r2'), _done(7.0, 1, 'r3'), _done(6.0, 1, 'r1'),
                _done(9.0, 2, 'r3')]
    assert metrics.final_owners(statuses) == {1: 'r1', 2: 'r3'}


def test_decisions_are_counted_once_however_many_agents_accepted_them():
    dec = {'status': 'assigned', 'owner': 'r1', 'sender': 'BASE', 'task': 3, 'stamp': 4.0}
    statuses = [dict(dec, t=4.0, agent='BASE'), dict(dec, t=4.5, agent='r1'), dict(dec, t=4.7, agent='r2'),
                dict(dec, t=25.0, agent='BASE', stamp=24.0)]
    assert metrics.mission_table(statuses, ['r1'], {})['decisions'] == 2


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


def _relay(t, agent, d, sender, stamp, id_=None):
    return {'t': t, 'agent': agent, 'dir': d, 'sender': sender, 'id': id_ or sender, 'stamp': stamp}


def test_state_delivery_by_band():
    # r2 moves to 15 m at t = 10; a state sent at exactly 10 still sees the old pose (5 m).
    odom = {'r1': [(0.0, 0, 0, 0)], 'r2': [(0.0, 5, 0, 0), (10.0, 15, 0, 0)]}
    relays = [
        _relay(1.0, 'r1', 'out', 'r1', 1.0),     # r1-r2 5 m inside; r1-BASE 0 m inside
        _relay(1.05, 'r2', 'in', 'r1', 1.0),
        _relay(1.0, 'BASE', 'in', 'r1', 1.0),
        _relay(10.0, 'r1', 'out', 'r1', 10.0),   # pose before 10: 5 m, inside; r2 got it
        _relay(10.0, 'r2', 'in', 'r1', 10.0),
        _relay(10.0, 'BASE', 'in', 'r1', 10.0),
        _relay(11.0, 'r1', 'out', 'r1', 11.0),   # r1-r2 15 m in the band: lost; BASE gets it
        _relay(11.1, 'BASE', 'in', 'r1', 11.0),
        _relay(12.0, 'r2', 'out', 'r2', 12.0),   # r2-r1 15 m: arrives 2 s late; r2-BASE 15 m: lost
        _relay(14.0, 'r1', 'in', 'r2', 12.0),
        _relay(0.5, 'r2', 'in', 'r1', 11.0),     # a receipt before the send matches nothing
        _relay(14.5, 'r1', 'out', 'r1', 14.5),   # in the last second of the recording: left out
    ]
    got = metrics.state_delivery_by_band(relays, odom, ['BASE', 'r1', 'r2'], 7.0, 20.0,
                                         fixed={'BASE': (0, 0, 0)})
    assert got['inside'] == {'offered': 5, 'delivered': 5, 'lost': 0, 'lost_share': 0.0,
                             'latency_median': pytest.approx(0.0), 'latency_p95': pytest.approx(0.1),
                             'latency_max': pytest.approx(0.1)}
    assert (got['band']['offered'], got['band']['delivered'], got['band']['lost']) == (3, 1, 2)
    assert got['band']['latency_max'] == pytest.approx(2.0)
    assert got['beyond']['offered'] == 0 and got['beyond']['lost_share'] is None


# ---------------------------------------------------------------------------- analysis.derived
# (completions at BASE, drops by cause, PageRank reference, utility cap, report text helpers)

from analysis import derived
from analysis import report


def _s(t, task, status, owner, sender=None):
    return {'t': t, 'task': task, 'status': status, 'owner': owner, 'sender': sender or owner}


def test_completions_anywhere_vs_at_base_duplicates_and_gap():
    anywhere = [_s(2.0, 5, 'completed', 'r2'), _s(2.5, 5, 'completed', 'r2', 'BASE'),   # one completion, two copies
                _s(3.0, 5, 'completed', 'r3'),                                         # r3 did task 5 too
                _s(4.0, 6, 'completed', 'r3'), _s(1.0, 6, 'assigned', 'r1'),
                _s(6.0, 7, 'completed', '', 'r1')]                                      # owner empty: sender
    at_base = [_s(4.0, 5, 'completed', 'r2'), _s(4.5, 5, 'completed', 'r2'),
               _s(5.0, 6, 'completed', 'r3'), _s(5.5, 7, 'completed', 'r9'),           # unknown robot: dropped
               _s(9.0, 7, 'completed', 'r1'), _s(3.0, 6, 'assigned', 'r3')]
    got = derived.completions(anywhere, at_base, ['r1', 'r2', 'r3'])
    exact = {'done_bound': False, 'base_bound': False}
    assert got['tasks'] == [
        dict(exact, task=5, done_t=2.0, done_by='r2', base_t=4.0, base_by='r2', delay=2.0),
        dict(exact, task=6, done_t=4.0, done_by='r3', base_t=5.0, base_by='r3', delay=1.0),
        dict(exact, task=7, done_t=6.0, done_by='r1', base_t=9.0, base_by='r1', delay=3.0)]
    assert (got['tasks_completed'], got['tasks_at_base']) == (3, 3)
    assert got['last_done'] == {'task': 7, 'robot': 'r1', 't': 6.0}
    assert got['last_at_base'] == {'task': 7, 'robot': 'r1', 't': 9.0}
    assert (got['gap'], got['delay_mean'], got['delay_max']) == (3.0, 2.0, 3.0)
    # r3 completed 5 and 6; 5 was also r2's. Only r3's completion of 6 reached BASE.
    assert got['per_robot'] == {
        'r1': {'completed': 1, 'duplicates': 0, 'at_base': 1, 'task_ids': [7], 'duplicate_ids': []},
        'r2': {'completed': 1, 'duplicates': 1, 'at_base': 1, 'task_ids': [5], 'duplicate_ids': [5]},
        'r3': {'completed': 2, 'duplicates': 1, 'at_base': 1, 'task_ids': [5, 6], 'duplicate_ids': [5]}}
    assert (got['completions_sum'], got['duplicated_tasks']) == (4, [5])


def test_completions_that_never_reached_base_and_none_at_all():
    got = derived.completions([_s(1.0, 3, 'completed', 'r1')], [], ['r1', 'r2'])
    assert got['tasks'] == [{'task': 3, 'done_t': 1.0, 'done_by': 'r1', 'base_t': None, 'base_by': None,
                             'delay': None, 'done_bound': False, 'base_bound': False}]
    assert (got['last_at_base'], got['gap'], got['delay_mean'], got['tasks_at_base']) == (None, None, None, 0)
    assert got['per_robot']['r2'] == {'completed': 0, 'duplicates': 0, 'at_base': 0, 'task_ids': [],
                                      'duplicate_ids': []}
    empty = derived.completions([], [], [])
    assert (empty['last_done'], empty['tasks_completed'], empty['completions_sum']) == (None, 0, 0)


def test_mission_time_read_from_the_verdict():
    assert derived.verdict_mission_time('MISSION VERIFIED: 24 tasks, mission time 697.0 s') == 697.0
    assert derived.verdict_mission_time('MISSION NOT VERIFIED: 3 of 4 tasks after 600.0 s') is None
    assert derived.verdict_mission_time(None) is None


def _ln(src, dst, topic, dropped, loss, rng, queue):
    return {'src': src, 'dst': dst, 'topic': topic, 'dropped_msgs': dropped,
            'dropped_loss': loss, 'dropped_range': rng, 'dropped_queue': queue}


def test_drops_by_cause_per_link_and_type():
    links = [_ln('a', 'b', 'TrustTable', 3, 1, 2, 0), _ln('a', 'b', 'bid', 4, 0, 1, 3),
             _ln('b', 'a', 'out/TrustTable', 1, 1, 0, 0)]
    got = derived.drop_causes(links)
    assert got['links'] == {('a', 'b'): {'dropped_loss': 1, 'dropped_range': 3, 'dropped_queue': 3},
                            ('b', 'a'): {'dropped_loss': 1, 'dropped_range': 0, 'dropped_queue': 0}}
    assert got['types'] == {'Trust': {'dropped_loss': 2, 'dropped_range': 2, 'dropped_queue': 0},
                            'Bidd': {'dropped_loss': 0, 'dropped_range': 1, 'dropped_queue': 3}}
    assert got['total'] == {'dropped_loss': 2, 'dropped_range': 3, 'dropped_queue': 3}


def test_drop_causes_unknown_in_old_bags_or_when_they_do_not_add_up():
    old = _ln('a', 'b', 'state', 2, None, None, None)            # LinkStats before the fields
    unfilled = _ln('b', 'a', 'state', 2, 0, 0, 0)                  # fields there, never filled
    good = _ln('a', 'b', 'bid', 1, 0, 0, 1)
    got = derived.drop_causes([old, unfilled, good])
    assert got['links'] == {('a', 'b'): None, ('b', 'a'): None}    # a link is unknown if any topic is
    assert got['types'] == {'State': None, 'Bidd': {'dropped_loss': 0, 'dropped_range': 0, 'dropped_queue': 1}}
    assert got['total'] is None and derived.drop_causes([])['total'] is None


def test_fault_and_rejected_frame_drops_join_the_causes_only_when_present():
    ln = _ln('a', 'b', 'state', 5, 1, 0, 0)
    ln.update(dropped_fault=2, dropped_bad_tag=1, dropped_replay=1)
    got = derived.drop_causes([ln])
    assert got['total'] == {'dropped_loss': 1, 'dropped_range': 0, 'dropped_queue': 0,
                            'dropped_fault': 2, 'dropped_bad_tag': 1, 'dropped_replay': 1}
    ln['dropped_replay'] = 0     # no longer adds up to dropped_msgs: unknown
    assert derived.drop_causes([ln])['total'] is None


def test_centralised_pagerank_from_the_latest_table_of_every_agent():
    d = 0.85
    # Until c has published a table there is no reference. Then a <-> b trust each other and c
    # trusts nobody (dangling: spreads its rank over all three): PR(c) = (1-d)/N + d PR(c)/N,
    # so PR(c) = (1-d)/(3-d), and a, b share the rest.
    trust = {'a': [(1.0, {'b': 1.0})], 'b': [(1.0, {'a': 1.0}), (3.0, {'a': 0.5, 'c': 0.5})],
             'c': [(2.0, {})]}
    got = derived.centralised_pagerank(trust, d)
    assert [t for t, _ in got['a']] == [2.0, 3.0]
    pc = (1 - d) / (3 - d)
    assert got['c'][0] == (2.0, pytest.approx(pc))
    assert got['a'][0][1] == pytest.approx((1 - pc) / 2) and got['b'][0][1] == pytest.approx((1 - pc) / 2)
    for i in range(2):
        assert sum(got[x][i][1] for x in 'abc') == pytest.approx(1.0)
    # At 3 s b gives half to c: c gains, and c is no longer at the bare dangling value.
    assert got['c'][1][1] > pc
    assert derived.pagerank_floor(4, 0.85) == pytest.approx(0.0375)
    assert derived.pagerank_floor(0) is None


def test_task_utility_capped_and_counted():
    clipped, stats = derived.cap_series({'r1': [(0.0, 0.5), (1.0, 2.8), (2.0, 1.0)], 'r2': [(0.5, 0.25)]}, 1.0)
    assert clipped == {'r1': [(0.0, 0.5), (1.0, 1.0), (2.0, 1.0)], 'r2': [(0.5, 0.25)]}
    assert stats == {'cap': 1.0, 'above': 1, 'max': 2.8, 'above_by': {'r1': 1}}   # 1.0 itself is not above
    assert derived.cap_series({}, 1.0)[1] == {'cap': 1.0, 'above': 0, 'max': None, 'above_by': {}}


def test_base_distance_to_its_nearest_robot():
    odom = {'r1': [(0.0, 3.0, 4.0, 0.0), (2.0, 6.0, 8.0, 0.0)], 'r2': [(1.0, 0.0, 0.0, 12.0)]}
    base = [(0.0, 0.0, 0.0, 0.0)]
    assert derived.base_nearest(odom, base, 1.0) == [(0.0, 5.0), (1.0, 5.0), (2.0, 10.0)]
    assert derived.base_nearest(odom, [], 1.0) == [] and derived.base_nearest({}, base) == []


def test_report_title_and_thesis_test_names():
    m = {'bag': 'run', 'robots': ['robot1', 'robot2'],
         'config': {'present': True, 'channel': 'test2', 'agents': 3, 'seed': 0,
                    'mission': '/ws/config/missions/default.yaml', 'mode': 'faithful', 'options': None,
                    'recovery': False, 'faults': '', 'overrides': '', 'codec': 'ros', 'auth': False}}
    assert report.title(m) == 'Thesis Test 2: 3 AUVs + BASE, seed 0'
    m['config'].update(channel='/x/config/channels/test4.yaml')
    assert report.title(m) == 'Thesis Test 4: 3 AUVs + BASE, seed 0'
    m['config'].update(agents=['BASE', 'robot1', 'robot2'])   # 2 AUVs: not the thesis's Test 4
    assert report.title(m) == ('Run `run`: channel /x/config/channels/test4.yaml, 2 AUVs + BASE, '
                               'mode faithful, seed 0 (not a thesis test)')
    m['config']['channel'] = 'mine.yaml'
    assert report.thesis_test(m['config']) is None
    assert report.title({'bag': 'b', 'config': {'present': False}}).startswith('Run `b` (no /scenario')


def test_completions_before_a_late_recorder_are_bounds():
    # The bag starts at 10 s: the records in its first second may be old news (re-broadcasts).
    anywhere = [_s(10.5, 1, 'completed', 'r1'), _s(20.0, 2, 'completed', 'r1')]
    at_base = [_s(10.5, 1, 'completed', 'r1'), _s(25.0, 2, 'completed', 'r1')]
    got = derived.completions(anywhere, at_base, ['r1'], not_before=11.0)
    assert [(t['task'], t['done_bound'], t['base_bound'], t['delay']) for t in got['tasks']] == \
        [(1, True, True, 0.0), (2, False, False, 5.0)]
    assert (got['delay_mean'], got['delay_max']) == (5.0, 5.0)     # task 1's 0 s is no delay
    m = {'robots': ['r1'], 'start_time': 10.0, 'time_origin': 0.0,
         'mission': {'distance_travelled': {'r1': 1.0}}, 'completions': got}
    text = '\n'.join(report.completion_lines(m))
    assert '| 1 | r1 | ≤ 10.5 | r1 | ≤ 10.5 | — |' in text and '| 2 | r1 | 20 | r1 | 25 | 5 |' in text
    only_done = dict(got['tasks'][0], base_bound=False, base_t=12.0, delay=1.5)
    assert report.delay_cell(only_done) == '≥ 1.5'


def test_a_receipt_counts_for_the_latest_offer_of_a_state_relayed_twice():
    # r1 relays r3's state at t=1 while r2 is 15 m away (lost) and again at t=3 when r2 is at 5 m
    # (delivered at once): the band offer is the lost one, not the inside one.
    odom = {'r1': [(0.0, 0, 0, 0)], 'r2': [(0.0, 15, 0, 0), (2.0, 5, 0, 0)]}
    relays = [_relay(1.0, 'r1', 'out', 'r1', 0.5, id_='r3'),
              _relay(3.0, 'r1', 'out', 'r1', 0.5, id_='r3'),
              _relay(3.05, 'r2', 'in', 'r1', 0.5, id_='r3'),
              _relay(9.0, 'r2', 'out', 'r2', 9.0)]      # marks the end of the recording
    got = metrics.state_delivery_by_band(relays, odom, ['r1', 'r2'], 7.0, 20.0)
    assert (got['inside']['offered'], got['inside']['lost']) == (1, 0)
    assert got['inside']['latency_max'] == pytest.approx(0.05)
    assert (got['band']['offered'], got['band']['lost']) == (1, 1)
