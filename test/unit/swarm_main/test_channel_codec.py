"""swarm_main.channel.codec (the compact wire format) and swarm_main.channel.auth (authenticated frames):
round trips within the stated resolution, sizes within issue 14's budgets, clean rejects of any
bytes, and the receiver's drop reasons (bad tag, unknown sender, replay)."""
import genpy
import pytest
from geometry_msgs.msg import Point
from hypothesis import HealthCheck, given, settings, strategies as st

from adaptive_autonomy.msg import Bid, Consensus, IdStamp, IdStampArray, IdVal, IdValArray, StateRelay, Task, TaskStatus
from swarm_main.channel import auth
from swarm_main.channel.codec import AUTH_SCALE, TRUST_SCALE, TYPES, Codec, Rejected, ros_bytes
from swarm_main.channel.wire import Wire

ROSTER = ['BASE', 'robot1', 'robot2', 'robot3']
CLASSES = {'state': StateRelay, 'statestamp': IdStampArray, 'TrustTable': IdValArray, 'bid': Bid,
           'taskstatus': TaskStatus, 'task': Task}
T = genpy.Time.from_sec
# derandomize: the same examples in every run (CI must not depend on the draw); the size check
# is a warning about the generator, not about the codec
SETTINGS = settings(max_examples=60, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

names = st.sampled_from(ROSTER)
times = st.floats(0.0, 160000.0)
coords = st.floats(-80000.0, 80000.0)
points = st.builds(Point, coords, coords, coords)
f32 = st.floats(-1e4, 1e4, width=32)


def states():
    return st.builds(lambda s, i, t, b, p, d, k: StateRelay(sender=s, id=i, stamp=T(t), battery=b, pos=p,
                                                         destination=d, task=k),
                     names, names, times, st.integers(-128, 127), points, points, st.integers(-1, 32767))


def stamps():
    return st.builds(lambda s, t, d: IdStampArray(sender=s, stamp=T(t), data=[IdStamp(id=a, stamp=T(x)) for a, x in d]),
                     names, times, st.lists(st.tuples(names, times), max_size=8))


def trust():
    return st.builds(lambda s, d: IdValArray(id=s, data=[IdVal(id=a, value=v) for a, v in d]),
                     names, st.lists(st.tuples(names, st.floats(0.0, 1.0, width=32)), max_size=8))


def bids():
    return st.builds(lambda s, i, t, r, b: Bid(sender=s, id=i, stamp=T(t), auction=r, bid=b),
                     names, st.integers(0, 65535), times, st.integers(0, 65535), f32)


def statuses():
    return st.builds(lambda s, i, t, k, o, a, b: TaskStatus(sender=s, id=i, stamp=T(t), status=k, owner=o,
                                                          authority=a, bid=b),
                     names, st.integers(0, 65535), times, st.sampled_from(['assigned', 'completed', 'released']),
                     names, st.floats(0.0, 1.75, width=32), f32)


def tasks():
    return st.builds(lambda s, i, t, p, c, m, w, pos: Task(sender=s, id=i, stamp=T(t), parent=p, children=c,
                                                         metatask=m, weight=w, position=pos),
                     names, st.integers(0, 65535), times, st.integers(0, 65535),
                     st.lists(st.integers(0, 65535), max_size=10), st.booleans(),
                     st.floats(0.0, 100.0, width=32), points)


def consensus(tasks, winners, done, agents):
    ids = sorted(tasks)
    return Consensus(sender='robot1', stamp=T(tasks[ids[0]] if ids else 1.0), tasks=ids,
                     bids=[tasks[t] for t in ids], winners=[winners[n % len(winners)] for n in range(len(ids))],
                     done=[t for n, t in enumerate(ids) if n in done], agents=sorted(agents),
                     times=[T(agents[a]) for a in sorted(agents)])


def consensuses():
    return st.builds(consensus, st.dictionaries(st.integers(0, 65535), st.floats(0.0, 1e4, width=32), max_size=30),
                     st.lists(st.sampled_from(ROSTER[1:]), min_size=1, max_size=4), st.sets(st.integers(0, 29)),
                     st.dictionaries(names, times, max_size=4))


STRATEGY = {'state': states, 'statestamp': stamps, 'TrustTable': trust, 'bid': bids, 'taskstatus': statuses,
            'task': tasks, 'consensus': consensuses}
SENDER_FIELD = {'state': 'sender', 'statestamp': 'sender', 'TrustTable': 'id', 'task': 'sender',
                'consensus': 'sender'}


def close_time(a, b):
    return abs(a.to_sec() - b.to_sec()) <= 0.005 + 1e-9


def close_point(a, b):
    return all(abs(x - y) <= 0.005 + 1e-6 for x, y in zip((a.x, a.y, a.z), (b.x, b.y, b.z)))


def close_half(a, b):
    return abs(a - b) <= max(abs(b) * 2 ** -11, 3e-8) + 1e-12


def assert_within_resolution(topic, m, d):
    """decode(encode(m)) == m within the resolution the codec's docstring states."""
    if topic == 'state':
        assert (d.id, d.battery, d.task) == (m.id, m.battery, m.task)
        assert close_time(d.stamp, m.stamp) and close_point(d.pos, m.pos) and close_point(d.destination, m.destination)
    elif topic == 'statestamp':
        assert close_time(d.stamp, m.stamp) and [e.id for e in d.data] == [e.id for e in m.data]
        assert all(close_time(x.stamp, y.stamp) for x, y in zip(d.data, m.data))
    elif topic == 'TrustTable':
        assert [e.id for e in d.data] == [e.id for e in m.data]
        assert all(abs(x.value - y.value) <= 0.5 / TRUST_SCALE + 1e-9 for x, y in zip(d.data, m.data))
    elif topic == 'bid':
        assert (d.sender, d.id, d.auction) == (m.sender, m.id, m.auction)
        assert close_half(d.bid, m.bid)
    elif topic == 'taskstatus':
        assert (d.sender, d.id, d.status, d.owner) == (m.sender, m.id, m.status, m.owner)
        assert close_time(d.stamp, m.stamp) and close_half(d.bid, m.bid)
        assert abs(d.authority - m.authority) <= 0.5 / AUTH_SCALE + 1e-9
    elif topic == 'task':
        assert (d.id, d.parent, list(d.children), d.metatask, d.weight) == \
            (m.id, m.parent, list(m.children), m.metatask, m.weight)
        assert close_time(d.stamp, m.stamp) and close_point(d.position, m.position)
    elif topic == 'consensus':
        assert (list(d.tasks), list(d.bids), list(d.winners), list(d.done), list(d.agents)) == \
            (list(m.tasks), list(m.bids), list(m.winners), list(m.done), list(m.agents))
        assert close_time(d.stamp, m.stamp) and all(close_time(a, b) for a, b in zip(d.times, m.times))


@pytest.mark.parametrize('topic', TYPES)
def test_round_trip_is_within_the_stated_resolution(topic):
    codec = Codec(ROSTER)

    @SETTINGS
    @given(STRATEGY[topic](), st.floats(0.0, 600.0))
    def check(m, delay):
        transmitter = getattr(m, SENDER_FIELD[topic]) if topic in SENDER_FIELD else 'robot1'
        now = (m.stamp.to_sec() if hasattr(m, 'stamp') else 0.0) + delay
        got_topic, got_sender, d = codec.decode(codec.encode(topic, m, transmitter), now)
        assert (got_topic, got_sender) == (topic, transmitter)
        if topic in SENDER_FIELD:
            assert getattr(d, SENDER_FIELD[topic]) == transmitter
        if topic == 'bid':   # recent bids (< 650 s old) get their stamp back
            assert close_time(d.stamp, m.stamp)
        assert_within_resolution(topic, m, d)
    check()


@SETTINGS
@given(st.binary(max_size=80), st.floats(0.0, 1e5))
def test_random_bytes_never_crash_the_decoder(data, now):
    codec = Codec(ROSTER)
    try:
        codec.decode(data, now)
    except Rejected as err:
        assert err.reason
    wire = Wire(ROSTER, CLASSES, 'compact', True, auth.derive_keys(0, ROSTER))
    for topic in TYPES:
        try:
            wire.receive('BASE', topic, data, now)
        except Rejected as err:
            assert err.reason
    ros = Wire(ROSTER, CLASSES, 'ros', True, auth.derive_keys(0, ROSTER))
    try:
        ros.receive('BASE', 'state', data, now)
    except Rejected as err:
        assert err.reason


def example(topic):
    return {
        'state': StateRelay(sender='robot1', id='robot2', stamp=T(12.34), battery=88, pos=Point(1.23, -5.67, -3),
                            destination=Point(10, 20, -1), task=21),
        'statestamp': IdStampArray(sender='robot1', stamp=T(100), data=[IdStamp(id=a, stamp=T(99.5)) for a in ROSTER]),
        'TrustTable': IdValArray(id='robot1', data=[IdVal(id=a, value=0.1) for a in ROSTER if a != 'robot1']),
        'bid': Bid(sender='robot2', id=21, stamp=T(1234.56), auction=7, bid=0.123),
        'taskstatus': TaskStatus(sender='robot2', id=21, stamp=T(1234.56), status='assigned', owner='robot3',
                                 authority=0.27, bid=-12.3),
        'task': Task(sender='robot1', id=21, stamp=T(5), parent=2, children=[], metatask=False, weight=0.5,
                     position=Point(3, 4, -5)),
    }[topic]


@pytest.mark.parametrize('topic,budget', [('state', 40), ('statestamp', 44), ('TrustTable', 15), ('bid', 16),
                                          ('taskstatus', 20)])
def test_frames_with_tag_and_sequence_number_fit_the_budgets(topic, budget):
    wire = Wire(ROSTER, CLASSES, 'compact', True, auth.derive_keys(0, ROSTER))
    frame, n = wire.send(topic, example(topic), 'robot1', 0)
    assert n == len(frame) <= budget
    assert n < len(ros_bytes(example(topic)))


def test_consensus_size_is_7_bytes_per_task_and_4_per_agent():
    codec = Codec(ROSTER)
    for n_tasks, n_done in ((0, 0), (24, 0), (24, 5)):
        m = Consensus(sender='robot1', stamp=T(10), tasks=list(range(n_tasks)), bids=[0.5] * n_tasks,
                      winners=['robot2'] * n_tasks, done=list(range(n_done)), agents=ROSTER, times=[T(9)] * 4)
        assert len(codec.encode('consensus', m, 'robot1')) == 7 + 7 * n_tasks + n_done + 4 * 4
        # ROS: 34 + 18 per task (6-letter winner) + 4 per completed + 8 + (12 + name length) per agent
        assert len(ros_bytes(m)) == 34 + 18 * n_tasks + 4 * n_done + 8 + sum(12 + len(a) for a in ROSTER)


def test_ros_without_auth_changes_nothing():
    wire = Wire(ROSTER, CLASSES, 'ros', False)
    m = example('state')
    assert wire.send('state', m, 'robot1', 81) == (m, 81)
    assert wire.receive('BASE', 'state', m, 0.0) is m


def test_unknown_name_and_bad_values_are_not_encodable():
    codec = Codec(ROSTER)
    m = example('state')
    m.id = 'robot9'
    with pytest.raises(Rejected, match="agent name not in the roster: 'robot9'"):
        codec.encode('state', m, 'robot1')
    s = example('taskstatus')
    s.authority = float('nan')
    with pytest.raises(Rejected, match='value not encodable: authority nan'):
        codec.encode('taskstatus', s, 'robot1')
    s.authority, s.status = 0.3, 'bogus'
    with pytest.raises(Rejected, match="value not encodable: status 'bogus'"):
        codec.encode('taskstatus', s, 'robot1')


def test_saturated_values_are_counted():
    codec = Codec(ROSTER)
    s = example('taskstatus')
    s.authority = 5.0
    _, _, d = codec.decode(codec.encode('taskstatus', s, 'robot1'), 1300.0)
    assert codec.saturated == 1 and d.authority == pytest.approx(65535 / AUTH_SCALE)


# -- authentication -----------------------------------------------------------------------------

def wires():
    keys = auth.derive_keys(3, ROSTER)
    return Wire(ROSTER, CLASSES, 'compact', True, keys), keys


def test_authentic_frames_pass_once_and_replays_are_dropped():
    wire, _ = wires()
    frames = [wire.send('taskstatus', example('taskstatus'), 'robot2', 0)[0] for _ in range(auth.WINDOW + 5)]
    wire.receive('BASE', 'taskstatus', frames[0], 1300.0)
    wire.receive('BASE', 'taskstatus', frames[2], 1300.0)   # frame 1 overtaken: a gap is fine
    wire.receive('BASE', 'taskstatus', frames[1], 1300.0)   # ... and it may still come, once
    for old in (frames[0], frames[1], frames[2]):
        with pytest.raises(Rejected, match='^%s$' % auth.REPLAY) as err:
            wire.receive('BASE', 'taskstatus', old, 1300.0)
        assert err.value.reason == auth.REPLAY
    wire.receive('BASE', 'taskstatus', frames[-1], 1300.0)
    with pytest.raises(Rejected, match='^%s$' % auth.REPLAY) as err:   # never seen, but older than the window
        wire.receive('BASE', 'taskstatus', frames[3], 1300.0)
    assert err.value.reason == auth.REPLAY
    wire.receive('robot1', 'taskstatus', frames[1], 1300.0)  # each receiver keeps its own counters
    with pytest.raises(Rejected, match='^%s: own frame$' % auth.REPLAY) as err:   # its own frame played back
        wire.receive('robot2', 'taskstatus', frames[4], 1300.0)
    assert err.value.reason == auth.REPLAY


def test_a_replay_after_the_16_bit_counter_wraps_still_fails():
    """The tag covers the full counter, so the same 16 bits 65536 frames later do not pass."""
    wire, _ = wires()
    old = wire.send('bid', example('bid'), 'robot2', 0)[0]
    wire.receive('BASE', 'bid', old, 1300.0)
    for i in range(1, 65537):
        fresh = wire.send('bid', example('bid'), 'robot2', 0)[0]
        if i % 20000 == 0 or i == 65536:   # the receiver hears some of them (gaps < 32768)
            wire.receive('BASE', 'bid', fresh, 1300.0)
    assert old[1:3] == fresh[1:3]   # the same 16 bits on the air
    with pytest.raises(Rejected, match='^%s$' % auth.BAD_TAG) as err:
        wire.receive('BASE', 'bid', old, 1300.0)
    assert err.value.reason == auth.BAD_TAG   # read as counter 65537, whose tag it is not


def test_forged_altered_and_unknown_frames_are_dropped_with_their_reason():
    wire, _ = wires()
    frame = bytearray(wire.send('taskstatus', example('taskstatus'), 'robot2', 0)[0])
    altered = bytearray(frame)
    altered[8] ^= 1
    with pytest.raises(Rejected, match='^%s$' % auth.BAD_TAG) as err:
        wire.receive('BASE', 'taskstatus', bytes(altered), 1300.0)
    assert err.value.reason == auth.BAD_TAG
    for turn, reason in ((0, auth.BAD_TAG), (1, auth.UNKNOWN_SENDER)):
        forged = wire.forge('taskstatus', example('taskstatus'), 'robot2', turn)
        with pytest.raises(Rejected, match='^%s$' % reason) as err:
            wire.receive('BASE', 'taskstatus', forged, 1300.0)
        assert err.value.reason == reason
    wire.receive('BASE', 'taskstatus', bytes(frame), 1300.0)   # the genuine one still passes


def test_ros_body_must_name_the_authenticated_transmitter():
    keys = auth.derive_keys(0, ROSTER)
    wire = Wire(ROSTER, CLASSES, 'ros', True, keys)
    m = example('state')              # sender robot1
    frame, n = wire.send('state', m, 'robot2', 81)   # robot2 transmits a state saying sender robot1
    assert n == len(ros_bytes(m)) + 1 + auth.OVERHEAD
    with pytest.raises(Rejected, match="^sender_mismatch: sender 'robot1' from robot2$") as err:
        wire.receive('BASE', 'state', frame, 20.0)
    assert err.value.reason == 'sender_mismatch'
    relayed = example('taskstatus')   # a relay may carry another originator's decision
    frame, _ = wire.send('taskstatus', relayed, 'robot1', 52)
    assert wire.receive('BASE', 'taskstatus', frame, 1300.0).sender == 'robot2'


def test_keys_file_round_trip_and_errors(tmp_path):
    keys = auth.derive_keys(7, ROSTER)
    path = str(tmp_path / 'keys.yaml')
    auth.write_keys(path, keys)
    assert auth.load_keys(path, ROSTER) == keys
    with pytest.raises(ValueError, match='robot4'):
        auth.load_keys(path, ROSTER + ['robot4'])
    assert auth.derive_keys(7, ROSTER) != auth.derive_keys(8, ROSTER)
