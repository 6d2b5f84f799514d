"""analysis.derived.saturation and seedmetrics.saturation/bands on hand-made /channel/stats:
offered bit rate against the link's rate, queue occupancy, delivered share per type, PageRank floor."""
import math

import pytest

from analysis import derived, seedmetrics
from analysis.bagreader import RunData

INF = math.inf


def rec(topic, offered, nbytes, delivered, queued, bps, src='A', dst='B'):
    return (src, dst, topic, offered, nbytes, delivered, queued, bps)


def flood(bps=800.0, queues=(0, 10, 20, 20, 0)):
    """A->B 'state': 200 B offered per second (1600 bit/s), the queue as given, 1 s apart."""
    return [(float(t), [rec('state', 2 * t, 200 * t, t, q, bps)]) for t, q in enumerate(queues)]


def test_offered_bit_rate_against_the_links_rate():
    s = derived.saturation(flood(), max_queue=20)
    ln = s['links'][0]
    assert (ln['src'], ln['dst']) == ('A', 'B')
    assert ln['offered_bps'] == pytest.approx(1600.0)       # 4 x 200 B x 8 / 4 s
    assert ln['band_rate_bps'] == pytest.approx(800.0)
    assert ln['band_load'] == pytest.approx(2.0) and s['band_load'] == pytest.approx(2.0)
    assert ln['band_overloaded_share'] == 1.0 and ln['time_band'] == 4.0
    assert s['offered_bps_mean'] == pytest.approx(1600.0) and s['samples'] == 5


def test_time_inside_min_dist_and_without_a_link_is_apart_from_the_band():
    pts = flood()
    rates = [INF, INF, 400.0, 0.0, 0.0]       # the rate at each interval's start decides it
    pts = [(t, [r[:7] + (rates[i],) for r in recs]) for i, (t, recs) in enumerate(pts)]
    ln = derived.saturation(pts, max_queue=20)['links'][0]
    assert (ln['time_unlimited'], ln['time_band'], ln['time_no_link']) == (2.0, 1.0, 1.0)
    assert ln['band_load'] == pytest.approx(1600.0 / 400.0)   # only the band interval
    assert ln['band_rate_bps'] == pytest.approx(400.0)


def test_queue_occupancy_held_between_stats_messages():
    s = derived.saturation(flood(), max_queue=20)
    ln = s['links'][0]
    assert ln['queue_mean'] == pytest.approx((0 + 10 + 20 + 20) / 4.0)
    assert ln['queue_max'] == 20
    assert ln['queue_full_share'] == pytest.approx(0.5)        # 20 from 2 s to 4 s
    assert s['queue_fill'] == pytest.approx(12.5 / 20)
    assert s['queue_series'] == [[0.0, pytest.approx(12.5)]]    # one 30 s bin
    assert derived.saturation(flood(), max_queue=20, bin_s=2.0)['queue_series'] == [[0.0, 5.0], [2.0, 20.0]]


def test_full_means_the_link_for_a_shared_queue_and_a_topic_for_per_topic():
    # two topics with 10 each: a shared queue of 20 is full, per-topic queues of 20 are not
    pts = [(float(t), [rec('state', t, 100 * t, t, 10, 800.0), rec('bid', t, 100 * t, t, 10, 800.0)])
           for t in range(3)]
    for disc in ('drop_newest', 'drop_oldest'):
        assert derived.saturation(pts, 20, disc)['queue_full_share'] == 1.0
    assert derived.saturation(pts, 20, 'per_topic')['queue_full_share'] == 0.0
    assert derived.saturation(pts, 10, 'per_topic')['queue_full_share'] == 1.0
    unbounded = derived.saturation(pts, 0, 'unbounded')
    assert unbounded['queue_full_share'] is None and unbounded['queue_fill'] is None
    assert unbounded['queue_mean'] == 20.0


def test_delivered_share_per_message_type_from_the_last_counters():
    last = [rec('state', 10, 1000, 4, 0, 800.0), rec('TrustTable', 8, 800, 2, 0, 800.0),
            rec('TrustTable', 2, 200, 2, 0, 800.0, src='B', dst='A'), rec('bid', 0, 0, 0, 0, 800.0)]
    first = [r[:3] + (0, 0, 0, 0, 800.0) for r in last]
    s = derived.saturation([(0.0, first), (1.0, last)], max_queue=20)
    assert s['delivered_share'] == {'State': 0.4, 'Trust': 0.4}    # nothing offered: no share
    assert [(ln['src'], ln['dst']) for ln in s['links']] == [('A', 'B'), ('B', 'A')]


def test_a_stats_message_without_a_link_keeps_its_last_values():
    pts = [(0.0, [rec('state', 0, 0, 0, 5, 800.0)]), (1.0, [rec('state', 1, 100, 1, 5, 800.0)]),
           (2.0, []), (3.0, [rec('state', 3, 300, 3, 5, 800.0)])]
    ln = derived.saturation(pts, max_queue=20)['links'][0]
    assert ln['queue_mean'] == 5.0 and ln['offered_bps'] == pytest.approx(800.0)
    assert derived.saturation(pts[:1]) is None


@pytest.mark.parametrize('overrides, max_queue, expected', [
    (None, 20, 'drop_newest'), ('/globalsync/queue_discipline=drop_oldest', 20, 'drop_oldest'),
    ('/x/y=1,/globalsync/queue_discipline=per_topic', 20, 'per_topic'), ('/globalsync/max_queue=0', 0, 'unbounded'),
    (None, None, 'drop_newest')])
def test_queue_discipline_of_a_run(overrides, max_queue, expected):
    assert derived.queue_discipline(overrides, max_queue) == expected


def test_seed_saturation_carries_the_pagerank_floor_share():
    run = RunData(name='x', source='x')
    run.agents = ['BASE', 'robot1']
    run.scenario = {'max_queue': 20, 'overrides': '/globalsync/queue_discipline=per_topic', 'damping': 0.5}
    run.channel_samples = flood()
    floor = (1 - 0.5) / 2
    run.pagerank = {'BASE': [(0.0, 0.6), (10.0, 0.6)], 'robot1': [(0.0, floor), (5.0, 0.4), (10.0, 0.4)]}
    s = seedmetrics.saturation(run, run.pagerank, 0.5)
    assert s['discipline'] == 'per_topic' and s['max_queue'] == 20
    assert s['pagerank_floor'] == floor
    assert s['pagerank_floor_share_by_agent'] == {'BASE': 0.0, 'robot1': 0.5}
    assert s['pagerank_floor_share'] == 0.25


def test_bands_split_pair_time_and_conflicts_by_the_deciders_distance():
    run = RunData(name='x', source='x')
    run.scenario = {'min_dist': 7.0, 'max_dist': 20.0, 'base_position': [0.0, 0.0, 0.0]}
    run.robots = ['robot1', 'robot2']
    run.odom = {'robot1': [(0.0, 5.0, 0.0, 0.0), (1.0, 5.0, 0.0, 0.0)],     # 5 m from BASE
                'robot2': [(0.0, 15.0, 0.0, 0.0), (1.0, 30.0, 0.0, 0.0)]}   # 15 then 30 m
    run.conflicts = [{'t': 1.0, 'agent': 'robot1', 'task': 3, 'winner_owner': 'robot1', 'winner_decider': 'robot1',
                      'winner_bid': 1.0, 'winner_stamp': 0.5, 'loser_owner': 'robot2', 'loser_decider': 'robot2',
                      'loser_bid': 2.0, 'loser_stamp': 0.2}]
    b = seedmetrics.bands(run, dt=1.0)
    # t=0: r1-r2 10 m band, r1-BASE 5 m inside, r2-BASE 15 m band; t=1: 25 beyond, 5 inside, 30 beyond
    assert b['pair_time'] == {'inside': 2.0, 'band': 2.0, 'beyond': 2.0}
    assert b['pair_share']['inside'] == pytest.approx(1 / 3)
    assert b['conflicts'] == {'inside': 0, 'band': 1, 'beyond': 0, 'unknown': 0}   # 10 m at 0.5 s
    assert seedmetrics.bands(RunData(name='x', source='x')) is None
