"""analysis end to end: a small bag written here with rosbag's Python API -> series, tables,
PNGs, report.md, metrics.json; cut-off bags; the analyse_bag command and its --summary.

Every number asserted below is computed by hand from the messages in ``write_run_bag``.
No ROS master is needed. The bag starts at T0 = 4 s of sim time (a recorder starts after the
clock); the reader gives sim time since the clock started, so an offset x in ``run_messages``
is read back as T0 + x.
"""
import json
import os
import shutil
import struct
import subprocess
import sys


import genpy
import pytest
import rosbag
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from std_msgs.msg import Float32, Int32, String

from adaptive_autonomy.msg import (Bid, ChannelStats, Conflict, IdVal, IdValArray,
                                   LinkStats, StateRelay, TaskStatus)
from analysis import pipeline
from analysis.bagreader import find_bags, read_run
from analysis.report import write_summary
from unit import REPO

T0 = 4.0
SCRIPT = os.path.join(REPO, 'analysis', 'analyse_bag')
SCENARIO = """channel: test2
agents: 3
robots: [robot1, robot2, robot3]
seed: 7
speed: 2.0
step: 0.05
channel_tick: 0.05
mission: /ws/config/missions/default.yaml
min_dist: 7
max_dist: 20
max_bps: 1000
max_loss: 0.5
max_queue: 20
"""


def _odom(x, y, z):
    m = Odometry()
    m.pose.pose.position = Point(x, y, z)
    return m


def _table(agent, values):
    return IdValArray(id=agent, data=[IdVal(id=k, value=v) for k, v in values.items()])


def _conflict(agent, task, winner, wbid, loser, lbid):
    return Conflict(agent=agent, task=task, winner_owner=winner, winner_decider='BASE',
                    winner_authority=0.5, winner_bid=wbid, loser_owner=loser,
                    loser_decider=loser, loser_authority=0.25, loser_bid=lbid)


def _status(sender, task, status, owner):
    return TaskStatus(sender=sender, id=task, status=status, owner=owner, authority=0.25, bid=1.0)


def _link(src, dst, topic, om, ob, dm, db, xm=0, xb=0, lat=0.0, mx=0.0, q=0, causes=None):
    """causes: (loss, range, queue) drops; by default all random loss."""
    loss, rng, queue = causes if causes is not None else (xm, 0, 0)
    return LinkStats(src=src, dst=dst, topic=topic, offered_msgs=om, offered_bytes=ob,
                     delivered_msgs=dm, delivered_bytes=db, dropped_msgs=xm, dropped_bytes=xb,
                     dropped_loss=loss, dropped_range=rng, dropped_queue=queue,
                     queue_length=q, mean_latency=lat, max_latency=mx, distance=10.0, bps=500.0)


def _state(agent, x, y, z):
    return StateRelay(sender='BASE', id=agent, battery=100, pos=Point(x, y, z), task=-1)


def run_messages():
    """(t relative to T0, topic, msg), in the order they are written."""
    early_stats = ChannelStats(links=[_link('BASE', 'robot1', 'TrustTable', 1, 30, 1, 30, lat=0.25, mx=0.25)])
    final_stats = ChannelStats(links=[
        _link('BASE', 'robot1', 'TrustTable', 3, 90, 2, 60, 1, 30, lat=0.5, mx=0.75),   # a dropped packet
        _link('robot1', 'BASE', 'TrustTable', 2, 60, 2, 60, lat=0.25, mx=0.25),
        _link('robot1', 'BASE', 'state', 4, 332, 4, 332, lat=1.0, mx=1.5, q=2),
        _link('robot1', 'BASE', 'statestamp', 1, 88, 1, 88, lat=0.5, mx=0.5),
        _link('robot1', 'robot2', 'bid', 2, 66, 0, 0, 2, 66, causes=(0, 1, 1)),         # all dropped
        _link('robot2', 'BASE', '/robot2/out/taskstatus', 1, 41, 1, 41, lat=2.0, mx=2.0)])
    return [
        (0.0, '/scenario', String(data=SCENARIO)),
        (0.5, '/robot1/odom', _odom(0, 0, 0)),
        (1.0, '/robot2/odom', _odom(6, 8, 0)),
        (1.0, '/BASE/MyPagerank', Float32(0.25)),
        (1.0, '/robot1/MyPagerank', Float32(0.25)),
        (1.0, '/robot1/TrustTable', _table('robot1', {'BASE': 0.5, 'robot2': 0.25, 'robot3': 0.25})),
        (1.0, '/robot1/out/TrustTable', _table('robot1', {'BASE': 0.125})),       # not the trust given
        (1.0, '/robot1/task_utility', Float32(0.5)),
        (1.0, '/robot1/battery', Int32(90)),
        (1.0, '/BASE/state', _state('BASE', 0, 0, -5)),                            # BASE's position
        (1.0, '/BASE/state', _state('robot1', 50, 50, 50)),                        # relayed: not BASE's
        (1.0, '/channel/stats', early_stats),
        (1.0, '/robot1/bid', Bid(sender='robot1', id=5, auction=1, bid=2.0)),
        (1.5, '/robot2/bid', Bid(sender='robot2', id=5, auction=1, bid=2.5)),
        (1.5, '/robot1/bid', Bid(sender='robot1', id=5, auction=2, bid=3.0)),
        (1.5, '/robot2/bid', Bid(sender='robot2', id=6, auction=2, bid=1.0)),
        (1.5, '/robot3/bid', Bid(sender='robot3', id=6, auction=2, bid=1.5)),
        (1.5, '/robot2/task_utility', Float32(0.25)),
        (1.75, '/robot1/task_utility', Float32(2.5)),                              # above the 1 1/m cap
        (2.0, '/robot1/odom', _odom(3, 4, 0)),
        (2.0, '/BASE/MyPagerank', Float32(0.375)),
        (2.0, '/robot1/MyPagerank', Float32(0.125)),
        (2.0, '/BASE/TrustTable', _table('BASE', {'robot1': 0.5, 'robot2': 0.5})),
        (2.0, '/robot1/task_utility', Float32(0.0)),
        (2.0, '/robot1/taskstatus', _status('robot1', 5, 'assigned', 'robot2')),
        (2.0, '/BASE/mission_status', String(data='MISSION NOT VERIFIED: 1/4 tasks')),
        # Task 5: robot2 overturns robot1 (2.5 over 2.0), logged at three agents: one event; at
        # 4.0 robot1 overturns it back with 3.0, but robot2's completion reached BASE first.
        (2.0, '/robot1/conflict', _conflict('robot1', 5, 'robot2', 2.5, 'robot1', 2.0)),
        (2.5, '/robot2/conflict', _conflict('robot2', 5, 'robot2', 2.5, 'robot1', 2.0)),
        (2.5, '/robot3/odom', _odom(0, 0, 10)),
        (2.5, '/robot1/taskstatus', _status('robot1', 9, 'completed', 'robot1')),
        (3.0, '/BASE/conflict', _conflict('BASE', 5, 'robot2', 2.5, 'robot1', 2.0)),
        (3.0, '/robot2/conflict', _conflict('robot2', 6, 'robot3', 1.5, 'robot2', 1.0)),
        (3.0, '/robot3/conflict', _conflict('robot3', 7, 'robot1', 4.0, 'robot3', 1.0)),  # no raw bids
        (3.0, '/robot1/conflict', _conflict('robot1', 8, 'robot1', 1.0, 'robot1', 9.0)),  # same owner
        (3.0, '/robot2/odom', _odom(0, 0, 0)),
        (3.0, '/robot1/TrustTable', _table('robot1', {'BASE': 0.75, 'robot2': 0.25, 'robot1': 0.5})),
        (3.0, '/BASE/state', _state('BASE', 0, 0, -5)),
        (3.0, '/BASE/in/taskstatus', _status('robot1', 9, 'completed', 'robot1')),    # done at 2.5
        (3.0, '/BASE/in/taskstatus', _status('robot1', 5, 'assigned', 'robot2')),     # not a completion
        (3.0, '/robot2/taskstatus', _status('robot2', 5, 'completed', 'robot2')),
        (3.5, '/robot1/odom', _odom(3, 4, 12)),
        (3.5, '/BASE/taskstatus', _status('BASE', 5, 'completed', 'robot2')),          # same completion
        (3.5, '/BASE/in/taskstatus', _status('robot2', 5, 'completed', 'robot2')),     # done at 3.0
        # robot3 does task 5 too (a duplicate); its report never reaches BASE. A completion by a
        # robot not in the run reaches BASE and is ignored, as the monitor does.
        (3.75, '/robot3/taskstatus', _status('robot3', 5, 'completed', 'robot3')),
        (3.75, '/BASE/in/taskstatus', _status('robot3', 5, 'completed', 'robot9')),
        (4.0, '/robot2/conflict', _conflict('robot2', 5, 'robot1', 3.0, 'robot2', 2.5)),  # flipped back
        (4.0, '/robot3/taskstatus', _status('robot3', 6, 'completed', 'robot3')),
        (4.0, '/channel/stats', final_stats),
        (4.25, '/BASE/in/taskstatus', _status('robot3', 6, 'completed', 'robot3')),    # done at 4.0
        (4.5, '/robot1/taskstatus', _status('robot1', 7, 'completed', 'robot1')),
        (4.625, '/BASE/in/taskstatus', _status('robot1', 7, 'completed', 'robot1')),   # the last one
        (4.75, '/BASE/mission_status', String(data='MISSION VERIFIED: 4 tasks, mission time 8.6 s')),
    ]


def write_run_bag(path, chunk_threshold=768 * 1024):
    with rosbag.Bag(path, 'w', chunk_threshold=chunk_threshold) as bag:
        for t, topic, msg in run_messages():
            bag.write(topic, msg, genpy.Time.from_sec(T0 + t))
    return path


def _index_pos(path):
    """The file header's index_pos (where the recorder wrote the index on closing)."""
    with open(path, 'rb') as f:
        head = f.read(4096 + 64)
    i = head.index(b'index_pos=') + len(b'index_pos=')
    return i, struct.unpack('<Q', head[i:i + 8])[0]


def make_active(src, dst):
    """What `rosbag record` leaves when killed: no index, header index_pos 0, last chunk cut.

    Written with one message per chunk, so cutting into the last chunk loses only the last
    message (the final 'MISSION VERIFIED').
    """
    field, index_pos = _index_pos(src)
    with open(src, 'rb') as f:
        data = bytearray(f.read(index_pos - 10))
    data[field:field + 8] = b'\0' * 8
    with open(dst, 'wb') as f:
        f.write(bytes(data))
    return dst


# ---------------------------------------------------------------------------- fixtures

@pytest.fixture(scope='module')
def bagdir(tmp_path_factory):
    d = tmp_path_factory.mktemp('bags')
    write_run_bag(str(d / 'run.bag'))
    write_run_bag(str(d / 'chunked.bag'), chunk_threshold=1)
    return d


@pytest.fixture(scope='module')
def analysed(bagdir, tmp_path_factory):
    out = tmp_path_factory.mktemp('out') / 'run'
    result = pipeline.analyse_bag(str(bagdir / 'run.bag'), str(out))
    return out, result


# ---------------------------------------------------------------------------- reading

def test_reader_collects_every_topic_as_plain_data(bagdir):
    run = read_run(str(bagdir / 'run.bag'))
    assert not run.reindexed and run.name == 'run'
    assert (run.start_time, run.duration, run.message_count) == (T0, 4.75, len(run_messages()))
    assert run.time_origin == 0.0           # sim time since the clock started, not the bag start
    assert run.agents == ['BASE', 'robot1', 'robot2', 'robot3']
    assert run.robots == ['robot1', 'robot2', 'robot3']
    assert run.scenario['channel'] == 'test2' and run.scenario['max_bps'] == 1000
    assert run.battery == {'robot1': [(T0 + 1.0, 90.0)]}
    assert run.trust['robot1'][0] == (T0 + 1.0, {'BASE': 0.5, 'robot2': 0.25, 'robot3': 0.25})
    assert len(run.bids) == 5
    assert {'t': T0 + 1.5, 'agent': 'robot1', 'sender': 'robot1', 'task': 5, 'auction': 2, 'bid': 3.0} in run.bids
    assert len(run.conflicts) == 7 and len(run.taskstatus) == 7
    # What reached BASE (the monitor's input), and BASE's own position (not the state it relays).
    assert [(s['t'], s['task'], s['status'], s['owner']) for s in run.base_in_taskstatus] == [
        (T0 + 3.0, 9, 'completed', 'robot1'), (T0 + 3.0, 5, 'assigned', 'robot2'),
        (T0 + 3.5, 5, 'completed', 'robot2'), (T0 + 3.75, 5, 'completed', 'robot9'),
        (T0 + 4.25, 6, 'completed', 'robot3'), (T0 + 4.625, 7, 'completed', 'robot1')]
    assert run.base_position == [(T0 + 1.0, 0.0, 0.0, -5.0), (T0 + 3.0, 0.0, 0.0, -5.0)]
    # Counters are cumulative: only the last /channel/stats per (src, dst, topic) is kept.
    assert run.channel_messages == 2 and run.channel_last_time == T0 + 4.0
    first = [ln for ln in run.channel_links if ln['src'] == 'BASE'][0]
    assert (first['offered_msgs'], first['dropped_msgs'], first['max_latency']) == (3, 1, 0.75)
    assert (first['dropped_loss'], first['dropped_range'], first['dropped_queue']) == (1, 0, 0)


def test_wall_clock_bag_is_timed_from_its_start(tmp_path):
    path = str(tmp_path / 'wall.bag')
    start = 1.7e9    # a bag recorded on wall-clock time, not sim time
    with rosbag.Bag(path, 'w') as bag:
        bag.write('/robot1/MyPagerank', Float32(0.5), genpy.Time.from_sec(start))
        bag.write('/robot1/MyPagerank', Float32(0.25), genpy.Time.from_sec(start + 2.0))
    run = read_run(path)
    assert run.time_origin == start and run.pagerank['robot1'] == [(0.0, 0.5), (2.0, 0.25)]
    m = pipeline.analyse_bag(path, str(tmp_path / 'out'))['metrics']
    assert 'since the bag start (the bag is not on sim time)' in (tmp_path / 'out' / 'report.md').read_text()
    assert m['time_origin'] == start


# ---------------------------------------------------------------------------- figures

def test_pagerank_series_and_figure(analysed):
    out, r = analysed
    expected = {'BASE': [(T0 + 1.0, 0.25), (T0 + 2.0, 0.375)], 'robot1': [(T0 + 1.0, 0.25), (T0 + 2.0, 0.125)]}
    assert r['series']['pagerank'] == expected
    plotted = r['plotted']['pagerank']
    for a, s in expected.items():
        assert plotted[a] == ([p[0] for p in s], [p[1] for p in s])
    assert r['metrics']['pagerank_final'] == {'BASE': 0.375, 'robot1': 0.125}
    # The centralised reference starts once BASE and robot1 (the agents that publish tables) have
    # both published, at T0 + 2, and is recomputed at robot1's next table; it sums to 1.
    central = r['series']['pagerank_centralised']
    assert sorted(central) == ['BASE', 'robot1', 'robot2', 'robot3']
    assert [t for t, _ in central['BASE']] == [T0 + 2.0, T0 + 3.0]
    for i in range(2):
        assert sum(central[a][i][1] for a in central) == pytest.approx(1.0)
    assert plotted['BASE centralised'] == ([T0 + 2.0, T0 + 3.0], [v for _, v in central['BASE']])
    ref = r['metrics']['pagerank_reference']
    assert (ref['damping'], ref['agents'], ref['floor']) == (0.85, 4, pytest.approx(0.0375))
    assert ref['sum_final'] == 0.5 and ref['centralised_final']['BASE'] == central['BASE'][-1][1]


def test_task_utility_capped_per_robot(analysed):
    out, r = analysed
    # robot1's 2.5 1/m at T0 + 1.75 is drawn at the 1 1/m cap.
    assert r['series']['task_utility'] == {'robot1': [(T0 + 1.0, 0.5), (T0 + 1.75, 1.0), (T0 + 2.0, 0.0)],
                                           'robot2': [(T0 + 1.5, 0.25)]}
    assert r['plotted']['task_utility'] == {'robot1': ([T0 + 1.0, T0 + 1.75, T0 + 2.0], [0.5, 1.0, 0.0]),
                                            'robot2': ([T0 + 1.5], [0.25])}
    assert r['metrics']['task_utility_cap'] == {'cap': 1.0, 'above': 1, 'max': 2.5, 'above_by': {'robot1': 1}}
    assert r['series']['task_utility_above'] == {'robot1': [(T0 + 1.75, 2.5)], 'robot2': []}


def test_nearest_neighbour_series_on_a_1s_grid(analysed):
    out, r = analysed
    # Grid T0 + 1, 2, 3 s (odometry spans T0 + 0.5-3.5 s). robot2's poses at exactly T0 + 1.0 and
    # 3.0 s count at those grid times; robot3 has no pose before T0 + 2.5 s. BASE sits at
    # (0, 0, -5): 5 m from robot1 at the origin, sqrt(50) from robot1 at (3, 4, 0) when robot2 is
    # at (6, 8, 0), then 5 m from robot2 back at the origin.
    expected = {'robot1': [(T0 + 1.0, 10.0), (T0 + 2.0, 5.0), (T0 + 3.0, 5.0)],
                'robot2': [(T0 + 1.0, 10.0), (T0 + 2.0, 5.0), (T0 + 3.0, 5.0)],
                'robot3': [(T0 + 3.0, 10.0)],
                'BASE': [(T0 + 1.0, 5.0), (T0 + 2.0, 50 ** 0.5), (T0 + 3.0, 5.0)]}
    assert r['series']['nearest_neighbour'] == pytest.approx(expected)
    assert r['plotted']['nearest_neighbour']['robot3'] == ([T0 + 3.0], [10.0])
    assert r['plotted']['nearest_neighbour']['robot1'] == ([T0 + 1.0, T0 + 2.0, T0 + 3.0], [10.0, 5.0, 5.0])
    assert r['plotted']['nearest_neighbour']['BASE'] == \
        ([T0 + 1.0, T0 + 2.0, T0 + 3.0], pytest.approx([5.0, 50 ** 0.5, 5.0]))


def test_trust_figure_per_agent_shows_outgoing_trust(analysed):
    out, r = analysed
    assert r['series']['trust'] == {
        'BASE': {'robot1': [(T0 + 2.0, 0.5)], 'robot2': [(T0 + 2.0, 0.5)]},
        'robot1': {'BASE': [(T0 + 1.0, 0.5), (T0 + 3.0, 0.75)], 'robot2': [(T0 + 1.0, 0.25), (T0 + 3.0, 0.25)],
                   'robot3': [(T0 + 1.0, 0.25), (T0 + 3.0, 0.0)]}}
    assert r['plotted']['trust']['robot1']['robot3'] == ([T0 + 1.0, T0 + 3.0], [0.25, 0.0])
    assert r['metrics']['figures']['trust'] == {'BASE': 'trust_BASE.png', 'robot1': 'trust_robot1.png'}


def test_pngs_written_and_embedded_in_the_report(analysed):
    out, r = analysed
    names = ['pagerank.png', 'task_utility.png', 'nearest_neighbour.png', 'trust_BASE.png',
             'trust_robot1.png']
    report = (out / 'report.md').read_text()
    for n in names:
        with open(out / n, 'rb') as f:
            assert f.read(8) == b'\x89PNG\r\n\x1a\n'
        assert os.path.getsize(out / n) > 5000
        assert '](%s)' % n in report
    assert not (out / 'trust_robot2.png').exists()   # robot2 published no TrustTable


# ---------------------------------------------------------------------------- tables

def test_conflicts_and_wrong_winners(analysed):
    out, r = analysed
    c = r['metrics']['conflicts']
    # Events: task 5 robot2 over robot1 (logged at three agents, one event), 6, 7, and task 5
    # robot1 over robot2 (flipped back). Task 5 ended with robot2 (BASE accepted its completion
    # at 3.5) whose bid 2.5 is below robot1's 3.0 in their latest event: one wrong winner. Tasks 6
    # and 7 never reached BASE completed: no final owner.
    assert (c['count'], c['wrong_winners'], c['records'], c['same_owner_records']) == (4, 1, 7, 1)
    assert (c['conflicted_tasks'], c['unfinished_conflicted_tasks']) == (3, 2)
    rows = {(x['task'], x['winner'], x['loser']): x for x in c['rows']}
    assert set(rows) == {(5, 'robot2', 'robot1'), (6, 'robot3', 'robot2'), (7, 'robot1', 'robot3'),
                         (5, 'robot1', 'robot2')}
    first = rows[(5, 'robot2', 'robot1')]
    assert (first['winner_bid'], first['loser_bid']) == (2.5, 2.0)
    assert first['logged_at'] == ['BASE', 'robot1', 'robot2'] and first['first_time'] == T0 + 2.0
    tasks = {t['task']: t for t in c['tasks']}
    assert tasks[5] == {'task': 5, 'final_owner': 'robot2', 'events': 2, 'wrong': True,
                        'beaten': [{'robot': 'robot1', 'final_bid': 2.5, 'robot_bid': 3.0}],
                        'ended_bid': None, 'wrong_final': True}     # no own decision recorded: 8.4's verdict
    assert c['wrong_winners_final'] == 1
    assert tasks[6]['final_owner'] is None and tasks[7]['wrong'] is None


def test_packet_sizes_and_channel_use(analysed):
    out, r = analysed
    p = r['metrics']['packets']
    # The counters run from the channel's start at sim time 0 to the last stats at T0 + 4 = 8 s.
    assert p['duration'] == T0 + 4.0 == 8.0 and p['stats_messages'] == 2
    t = p['types']
    assert list(t) == ['State', 'Statestamp', 'Trust', 'Bidd', 'Taskstatus']
    assert {k: v['mean_bytes'] for k, v in t.items()} == \
        {'State': 83.0, 'Statestamp': 88.0, 'Trust': 30.0, 'Bidd': 33.0, 'Taskstatus': 41.0}
    assert t['Bidd']['basis'] == 'offered' and t['Bidd']['dropped_msgs'] == 2
    # 8 bit * 150 offered Trust bytes / 8 s over 2 links: 75 bps per link.
    assert (t['Trust']['bps_offered'], t['Trust']['bps_delivered'], t['Trust']['bps_per_link']) == (150.0, 120.0, 75.0)
    assert t['State']['bps_offered'] == 332.0
    assert r['metrics']['trust_bps_per_agent'] == 75.0
    causes = r['metrics']['drop_causes']
    assert causes['types']['Trust'] == {'dropped_loss': 1, 'dropped_range': 0, 'dropped_queue': 0}
    assert causes['types']['Bidd'] == {'dropped_loss': 0, 'dropped_range': 1, 'dropped_queue': 1}
    assert causes['total'] == {'dropped_loss': 1, 'dropped_range': 1, 'dropped_queue': 1}


def test_links_delivered_dropped_latency(analysed):
    out, r = analysed
    links = {(x['src'], x['dst']): x for x in r['metrics']['links']}
    assert list(links) == [('BASE', 'robot1'), ('robot1', 'BASE'), ('robot1', 'robot2'), ('robot2', 'BASE')]
    b = links[('BASE', 'robot1')]
    assert (b['offered_msgs'], b['delivered_msgs'], b['dropped_msgs'], b['dropped_bytes']) == (3, 2, 1, 30)
    assert (b['mean_latency'], b['max_latency']) == (0.5, 0.75)
    r1 = links[('robot1', 'BASE')]
    assert (r1['delivered_msgs'], r1['mean_latency'], r1['max_latency'], r1['queue_length']) == (7, 5.0 / 7, 1.5, 2)
    lost = links[('robot1', 'robot2')]
    assert (lost['drop_rate'], lost['mean_latency'], lost['max_latency']) == (1.0, None, None)
    causes = {(a, b): c for a, b, c in r['metrics']['drop_causes']['links']}
    assert causes[('BASE', 'robot1')] == {'dropped_loss': 1, 'dropped_range': 0, 'dropped_queue': 0}
    assert causes[('robot1', 'robot2')] == {'dropped_loss': 0, 'dropped_range': 1, 'dropped_queue': 1}
    assert causes[('robot2', 'BASE')] == {'dropped_loss': 0, 'dropped_range': 0, 'dropped_queue': 0}


def test_mission_time_tasks_and_distance(analysed):
    out, r = analysed
    m = r['metrics']['mission']
    assert (m['mission_time'], m['tasks_completed'], m['decisions']) == (T0 + 4.5, 4, 1)
    assert m['tasks_per_robot'] == {'robot1': 2, 'robot2': 1, 'robot3': 2}
    assert m['task_ids_per_robot'] == {'robot1': [7, 9], 'robot2': [5], 'robot3': [5, 6]}
    assert m['distance_travelled'] == {'robot1': 17.0, 'robot2': 10.0, 'robot3': 0.0}


def test_completions_anywhere_and_at_base(analysed):
    out, r = analysed
    co = r['metrics']['completions']
    # First completion anywhere vs first arrival on /BASE/in/taskstatus, per task.
    assert [(t['task'], t['done_t'], t['done_by'], t['base_t'], t['base_by'], t['delay']) for t in co['tasks']] == [
        (5, T0 + 3.0, 'robot2', T0 + 3.5, 'robot2', 0.5), (6, T0 + 4.0, 'robot3', T0 + 4.25, 'robot3', 0.25),
        (7, T0 + 4.5, 'robot1', T0 + 4.625, 'robot1', 0.125), (9, T0 + 2.5, 'robot1', T0 + 3.0, 'robot1', 0.5)]
    assert co['last_done'] == {'task': 7, 'robot': 'robot1', 't': T0 + 4.5}
    assert co['last_at_base'] == {'task': 7, 'robot': 'robot1', 't': T0 + 4.625}
    assert (co['gap'], co['delay_mean'], co['delay_max']) == (0.125, 1.375 / 4, 0.5)
    # robot3 did task 5 as well (a duplicate) but only its task 6 reached BASE; robot9 is no robot.
    assert co['per_robot']['robot3'] == {'completed': 2, 'duplicates': 1, 'at_base': 1, 'task_ids': [5, 6],
                                         'duplicate_ids': [5]}
    assert {k: v['at_base'] for k, v in co['per_robot'].items()} == {'robot1': 2, 'robot2': 1, 'robot3': 1}
    assert (co['tasks_completed'], co['tasks_at_base'], co['completions_sum'], co['duplicated_tasks']) == (4, 4, 5, [5])
    assert r['metrics']['verdict_mission_time'] == 8.6


def test_report_and_metrics_json(analysed):
    out, r = analysed
    with open(out / 'metrics.json') as f:
        m = json.load(f)
    assert m == r['metrics'] and m['schema'] == 2
    recorded = {'present': True, 'channel': 'test2', 'agents': 3,
                'seed': 7, 'speed': 2.0, 'mission': '/ws/config/missions/default.yaml', 'min_dist': 7,
                'max_dist': 20, 'max_bps': 1000, 'step': 0.05, 'channel_tick': 0.05,
                'max_loss': 0.5, 'max_queue': 20}
    assert {k: m['config'][k] for k in recorded} == recorded
    # what this /scenario does not carry is null and named, never a default
    missing = ['runtime', 'mode', 'options', 'recovery', 'faults', 'codec', 'auth', 'layout', 'time_limit',
               'overrides']
    assert m['config']['not_recorded'] == missing and all(m['config'][k] is None for k in missing)
    assert m['thesis'] == {'test': 'test2', 'thesis_test': True, 'why_not': [],
                           'assumed': ['mode', 'recovery', 'overrides', 'codec', 'auth']}
    assert m['verdict'] == {'text': 'MISSION VERIFIED: 4 tasks, mission time 8.6 s', 'verified': True,
                            'time': T0 + 4.75}
    report = (out / 'report.md').read_text()
    for needle in [
            # title, summary with the thesis's Test 2 numbers beside ours
            '# Thesis Test 2: 3 AUVs + BASE, seed 7\n',
            'with 3 AUVs and BASE, seed 7, mission `default.yaml`: **MISSION VERIFIED: 4 tasks, mission time 8.6 s**.',
            'Not recorded in this bag, taken as the thesis\'s: mode faithful, recovery off, overrides off, '
            'codec ros, auth off.',
            '4 distinct tasks were completed (1 of them twice or more); the last task was done at 8.5 s sim '
            'and BASE learnt of the last completion at 8.62 s, 0.12 s later',
            '| conflicts | 4 | 9 |', '| wrong winners | 1 | 4 |',
            '| State size [B] | 83 | 83 |', '| Bid (thesis: Bidd) size [B] | 33 | 33 |',
            '| Trust per link [bit/s] (thesis: at 0.5 Hz) | 75 | 120 |',
            # one time base
            'sim time in seconds since the clock started', 'the bag covers 4-8.75 s',
            '**The recorder started 4 s after the clock**',
            # what ran, including the channel's loss and queue
            '| channel | test2: min dist 7 m, max dist 20 m, max 1000 bit/s, loss 0.5 at max dist, queue 20 |',
            '| seed | 7 |', '| clock | step 0.05 s, channel tick 0.05 s, speed factor 2 |',
            '| mission file | /ws/config/missions/default.yaml |', '| mode | _not recorded_ |',
            '| agents | 3 AUVs (robot1, robot2, robot3) + BASE |',
            '**MISSION VERIFIED: 4 tasks, mission time 8.6 s** (published at 8.75 s)',
            # the two events and the gap
            '| last first completion anywhere: the last task done | 7 | robot1 | 8.5 |',
            '| arrival at BASE of the last first completion: the monitor\'s mission time | 7 | robot1 | 8.62 |',
            'The monitor\'s verdict gives 8.6 s', '(here by 0.03 s)',
            '**Finding: BASE verified the mission 0.12 s after the last task was done.**',
            'per task: mean 0.34 s, max 0.5 s',
            # completions that reconcile
            'Tasks completed: **4** distinct tasks (4 of them reached BASE before the verdict). The per-robot '
            'column sums to 5: '
            '1 task (5) was completed by more than one robot',
            '| robot1 | 2 | 0 | 2 | 7, 9 | 17 |', '| robot3 | 2 | 1 | 1 | 5, 6 | 0 |',
            '| 7 | robot1 | 8.5 | robot1 | 8.62 | 0.12 |',
            # channel tables: causes, Bid label, bps note
            '| Trust | TrustTable | 30 | delivered | 5 | 4 | 1 | 1 | 0 | 0 |',
            '| Bid (thesis: Bidd) | bid | 33 | offered | 2 | 0 | 2 | 0 | 1 | 1 |',
            '| BASE | robot1 | 3 | 2 | 1 | 1 | 0 | 0 |', '| robot1 | robot2 | 2 | 0 | 2 | 0 | 1 | 1 |',
            'one link carries at most max_bps = 1000 bit/s',
            # figures' text
            '| BASE | 0.375 | ', '| sum | 0.5 | 1 |', '(1-d)/N = 0.0375 (N = 4 agents)',
            'capped at **1 1/m**: 1 sample was above it (robot1 1; largest 2.5 1/m)',
            'a lone contact shows as 1.0']:
        assert needle in report, needle


# ---------------------------------------------------------------------------- cut-off bags

def test_active_bag_is_reindexed_on_a_copy(bagdir, tmp_path):
    active = make_active(str(bagdir / 'chunked.bag'), str(tmp_path / 'cut.bag.active'))
    before = open(active, 'rb').read()
    with pytest.raises(rosbag.ROSBagUnindexedException, match='Unindexed bag'):
        rosbag.Bag(active, 'r')
    run = read_run(active)
    assert run.reindexed and run.name == 'cut'
    assert open(active, 'rb').read() == before and os.listdir(tmp_path) == ['cut.bag.active']
    # Everything but the last, half-written chunk is there.
    assert run.message_count == len(run_messages()) - 1
    assert run.pagerank['BASE'] == [(T0 + 1.0, 0.25), (T0 + 2.0, 0.375)]
    assert run.mission_status == [(T0 + 2.0, 'MISSION NOT VERIFIED: 1/4 tasks')]
    out = tmp_path / 'out'
    m = pipeline.analyse_bag(active, str(out))['metrics']
    assert m['reindexed'] and m['verdict']['verified'] is False
    assert (m['conflicts']['count'], m['conflicts']['wrong_winners']) == (4, 1)
    assert 'reindexed copy' in (out / 'report.md').read_text()


def test_bag_with_cut_off_index_is_read(bagdir, tmp_path):
    broken = str(tmp_path / 'broken.bag')
    shutil.copyfile(str(bagdir / 'run.bag'), broken)
    _, index_pos = _index_pos(broken)
    with open(broken, 'r+b') as f:
        f.truncate(index_pos + 20)          # recorder died while writing the index
    before = open(broken, 'rb').read()
    run = read_run(broken)
    assert run.reindexed and run.message_count == len(run_messages())
    assert run.trust['BASE'] == [(T0 + 2.0, {'robot1': 0.5, 'robot2': 0.5})]
    assert open(broken, 'rb').read() == before


def test_bag_without_scenario_or_verdict(tmp_path):
    path = str(tmp_path / 'bare.bag')
    with rosbag.Bag(path, 'w') as bag:
        bag.write('/robot1/MyPagerank', Float32(0.5), genpy.Time(10))
        bag.write('/robot1/odom', _odom(0, 0, 0), genpy.Time(11))
    r = pipeline.analyse_bag(path, str(tmp_path / 'out'))
    m = r['metrics']
    assert m['config']['present'] is False and m['verdict']['text'] is None
    assert m['figures']['nearest_neighbour'] is None and m['packets']['types'] == {}
    report = (tmp_path / 'out' / 'report.md').read_text()
    assert 'No /scenario message' in report and 'No /BASE/mission_status' in report


def test_empty_bag_gives_an_empty_report(tmp_path):
    path = str(tmp_path / 'empty.bag')
    rosbag.Bag(path, 'w').close()
    m = pipeline.analyse_bag(path, str(tmp_path / 'out'))['metrics']
    assert m['messages'] == 0 and m['conflicts']['count'] == 0 and m['mission']['mission_time'] is None
    assert m['figures'] == {'pagerank': None, 'task_utility': None, 'nearest_neighbour': None, 'trust': {}}
    assert (tmp_path / 'out' / 'report.md').is_file()


# ---------------------------------------------------------------------------- command line

def _env():
    env = dict(os.environ)
    env['PATH'] = '/usr/bin:' + env.get('PATH', '')
    env['MPLBACKEND'] = 'Agg'
    return env


def test_find_bags_skips_backups_and_finished_active(tmp_path):
    for n in ['a.bag', 'a.bag.active', 'b.bag.active', 'a.orig.bag', 'notes.txt']:
        (tmp_path / n).write_text('')
    assert [os.path.basename(p) for p in find_bags(str(tmp_path))] == ['a.bag', 'b.bag.active']


def test_cli_folder_of_bags_and_summary(bagdir, tmp_path):
    bags = tmp_path / 'bags'
    bags.mkdir()
    shutil.copyfile(str(bagdir / 'run.bag'), str(bags / 'test1.bag'))
    make_active(str(bagdir / 'chunked.bag'), str(bags / 'test2.bag.active'))
    results = tmp_path / 'results'
    p = subprocess.run([sys.executable, SCRIPT, '-q', str(bags), str(results)], env=_env(),
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    for t in ['test1', 'test2']:
        assert (results / t / 'report.md').is_file() and (results / t / 'pagerank.png').stat().st_size > 0
    assert json.loads((results / 'test2' / 'metrics.json').read_text())['reindexed'] is True
    assert sorted(os.listdir(bags)) == ['test1.bag', 'test2.bag.active']

    summary = results / 'summary.md'
    p = subprocess.run([sys.executable, SCRIPT, '--summary', str(results), str(summary)], env=_env(),
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    text = summary.read_text()
    assert '| test1 | 4 | 3 | 1 | 0 |' in text            # ours, thesis, ours, thesis
    assert '| test4 | — | 6 | — | 3 |' in text            # no results for test4
    assert '| Trust | 30 | 30 | — | — | 30 |' in text
    assert '| State | 83 | 83 | — | — | 83 |' in text
    assert '| Bid (thesis: Bidd) | 33 | 33 | — | — | 33 |' in text
    assert '| test1 | 75 | 120 |' in text
    # last task done, reached BASE, gap, tasks, done twice, per robot (test2 was cut before task 7)
    assert '| test1 | MISSION VERIFIED: 4 tasks, mission time 8.6 s | 8.5 | 8.62 | 0.12 | 4 | 1 | ' \
        'robot1 2, robot2 1, robot3 2 |' in text
    assert 'No metrics.json for: test3, test4' in text
    assert write_summary(str(results), str(tmp_path / 'again.md')) == text
    # `rosbag record -o test3` names its bag test3_<date>; the newest such run is used.
    for stamp, conflicts in (('2024-01-01-10-00-00', 5), ('2024-01-02-10-00-00', 2)):
        (results / ('test3_' + stamp)).mkdir()
        (results / ('test3_' + stamp) / 'metrics.json').write_text(
            json.dumps({'conflicts': {'count': conflicts, 'wrong_winners': 0}}))
    assert '| test3 | 2 | 1 | 0 | 1 |' in write_summary(str(results), str(summary))


def test_cli_help_and_bad_input(tmp_path):
    p = subprocess.run([sys.executable, SCRIPT, '--help'], env=_env(), capture_output=True, text=True)
    assert p.returncode == 0 and 'BAG_OR_FOLDER OUTDIR' in p.stdout and '--summary' in p.stdout
    p = subprocess.run([sys.executable, SCRIPT, str(tmp_path / 'missing.bag'), str(tmp_path / 'o')],
                       env=_env(), capture_output=True, text=True)
    assert p.returncode == 2 and 'no such bag' in p.stderr


def test_runs_through_a_catkin_devel_relay(tmp_path):
    """catkin's relay exec()s the source file with __file__ set to its path (via the workspace
    symlink); `import analysis` must still work from the relay's directory."""
    template = '/usr/share/catkin/cmake/templates/script.py.in'
    link = tmp_path / 'ws_src_link'
    os.symlink(REPO, str(link))
    source = str(link / 'analysis' / 'analyse_bag')
    text = open(template).read() if os.path.isfile(template) else (
        "#!@PYTHON_EXECUTABLE@\npython_script = '@PYTHON_SCRIPT@'\nwith open(python_script) as fh:\n"
        "    context = {'__builtins__': __builtins__, '__doc__': None, '__file__': python_script,\n"
        "               '__name__': __name__, '__package__': None}\n"
        "    exec(compile(fh.read(), python_script, 'exec'), context)\n")
    relays = [tmp_path / 'relay']
    relays[0].write_text(text.replace('@PYTHON_EXECUTABLE@', sys.executable).replace('@PYTHON_SCRIPT@', source))
    for ws in ('build/.ws/devel', 'build/devel'):   # the real one, once catkin has generated it
        real = os.path.join(REPO, ws, 'lib', 'adaptive_autonomy', 'analyse_bag')
        if os.path.isfile(real):
            relays.append(real)
    (tmp_path / 'results').mkdir()
    for i, relay in enumerate(relays):
        out = tmp_path / ('summary_%d.md' % i)
        p = subprocess.run([sys.executable, str(relay), '-q', '--summary', str(tmp_path / 'results'), str(out)],
                           env=_env(), capture_output=True, text=True, timeout=120, cwd=str(tmp_path))
        assert p.returncode == 0, p.stderr
        assert 'No metrics.json for: test1, test2, test3, test4' in out.read_text()
