"""The batch runner's discrete-event runtime (swarm_runtime.batch), driven with toy node classes:
exact timer times, delivery order, name resolution, latching, services, shutdown and the exit
statuses of run_scenario, the bag's record times."""
import io

import rosbag
from std_msgs.msg import Float32, Int32, String

from adaptive_autonomy.srv import Cost
from swarm_runtime.batch.cli import scenario_values
from swarm_runtime.batch.core import Scheduler
from swarm_runtime.batch.runner import BatchRun
from swarm_main.nodes.clock import Clock
from swarm_runtime.contract import ServiceUnavailable

ARGS = scenario_values(['channel:=test1', 'agents:=1', 'duration:=10'])


def run(classes, nodes, bag=None, **args):
    r = BatchRun(dict(ARGS, **{k: str(v) for k, v in args.items()}), bag=bag, nodes=nodes,
                 classes=classes, screen=open('/dev/null', 'w'))
    status = r.run()
    return r, status


def test_scheduler_runs_in_time_then_insertion_order():
    s, seen = Scheduler(), []
    s.at(2.0, seen.append, 'c')
    s.at(1.0, seen.append, 'a')
    s.at(1.0, seen.append, 'b')
    s.run()
    assert seen == ['a', 'b', 'c'] and s.now == 2.0


def test_timers_fire_at_exact_multiples_of_their_period_from_creation():
    fired = []

    class Ticker(object):
        def __init__(self, ctx):
            ctx.timer(0.1, fired.append)
            ctx.timer(3.0, lambda now: ctx.timer(0.7, lambda t: fired.append(('late', t)), oneshot=True),
                      oneshot=True)
    run({'tick': Ticker}, [('', 'tick')], duration=10)
    ticks = [t for t in fired if not isinstance(t, tuple)]
    assert len(ticks) == 100
    assert ticks == [k * 0.1 for k in range(1, 101)]     # not a sum of 0.1s: no drift
    assert ('late', 3.0 + 0.7) in fired and len([t for t in fired if isinstance(t, tuple)]) == 1


def test_publish_is_delivered_after_the_publishers_callback_at_the_same_sim_time():
    log = []

    class Talker(object):
        def __init__(self, ctx):
            self.pub = ctx.publisher('chatter', Int32)
            ctx.timer(1.0, self.on_timer, oneshot=True)

        def on_timer(self, now):
            self.pub.publish(Int32(data=1))
            self.pub.publish(Int32(data=2))
            log.append(('published', now))

    class Listener(object):
        def __init__(self, ctx):
            self.ctx = ctx
            ctx.subscribe('/robot1/chatter', Int32, self.on_msg)

        def on_msg(self, msg):
            log.append((msg.data, self.ctx.now()))
    run({'talker': Talker, 'listener': Listener}, [('robot1', 'talker'), ('robot1', 'listener')])
    assert log == [('published', 1.0), (1, 1.0), (2, 1.0)]


def test_events_of_the_current_instant_run_after_those_already_scheduled_for_it():
    s, seen = Scheduler(), []

    def first():
        seen.append('first')
        s.at(s.now, seen.append, 'scheduled at 1.0 during 1.0')
        s.at(0.5, seen.append, 'in the past: now')
    s.at(1.0, first)
    s.at(1.0, seen.append, 'second')
    s.at(2.0, seen.append, 'later')
    s.run(until=1.5)
    assert seen == ['first', 'second', 'scheduled at 1.0 during 1.0', 'in the past: now'] and s.pending() == 1
    s.run()
    assert seen[-1] == 'later' and s.now == 2.0


def test_equal_messages_are_deserialised_once_and_shared_with_the_cache(monkeypatch):
    from swarm_runtime.batch.core import Bus
    monkeypatch.setattr(Bus, 'RECEIVED_CACHE', 64)
    heard = []

    class Pub(object):
        def __init__(self, ctx):
            pub = ctx.publisher('/n', Int32)
            ctx.timer(1.0, lambda now: pub.publish(Int32(data=7)))

    class Sub(object):
        def __init__(self, ctx):
            ctx.subscribe('/n', Int32, heard.append)
            ctx.subscribe('/n', Int32, heard.append)
    run({'p': Pub, 's': Sub}, [('', 'p'), ('', 's')], duration=3)
    assert len(heard) == 6 and all(m is heard[0] and m.data == 7 for m in heard)


def _mutating_listener(when):
    kept = []

    class Talker(object):
        def __init__(self, ctx):
            pub = ctx.publisher('/n', Int32)
            ctx.timer(1.0, lambda now: pub.publish(Int32(data=7)))

    class Listener(object):
        def __init__(self, ctx):
            ctx.subscribe('/n', Int32, self.on_msg)
            ctx.timer(1.5, self.on_timer, oneshot=True)

        def on_msg(self, msg):
            if when == 'in the callback':
                msg.data += 1
            kept.append(msg)

        def on_timer(self, now):
            if when == 'later':
                kept[0].data += 1    # found when the same message is received again
    return {'talker': Talker, 'listener': Listener}


def test_a_node_that_modifies_a_received_message_fails_the_checked_run(capsys, monkeypatch):
    from swarm_runtime.batch.core import Bus
    monkeypatch.setattr(Bus, 'RECEIVED_CACHE', 64)   # a kept message is found when received again
    for when, who in (('in the callback', '/robot1/listener'), ('later', 'a node')):
        r = BatchRun(dict(ARGS, duration='5'), nodes=[('robot1', 'talker'), ('robot1', 'listener')],
                     classes=_mutating_listener(when), screen=open('/dev/null', 'w'), check_received=True)
        assert r.run() == 3
        assert ('MutatedMessage: %s modified a message it received on /n' % who) in capsys.readouterr().err
        assert run(_mutating_listener(when), [('robot1', 'talker'), ('robot1', 'listener')], duration=5)[1] == 1


def test_names_resolve_as_in_ros():
    got = {}

    class Node(object):
        def __init__(self, ctx):
            for name in ('~x', 'x', '/x'):
                ctx.publisher(name, Int32)
            got['pubs'] = list(ctx.publications)
            got['agent'] = ctx.raw_param('agent_name')
            got['private'] = ctx.param('~state_rate')
            got['global'] = ctx.raw_param('/robot_count')
            got['missing'] = ctx.has_param('~nothing')
    run({'localstatemessage': Node}, [('robot1', 'localstatemessage')])
    assert got['pubs'] == ['/robot1/localstatemessage/x', '/robot1/x', '/x']
    assert got == dict(got, agent='robot1', private=1.0, missing=False)
    assert got['global'] == 1


def test_a_latched_message_reaches_a_subscriber_that_comes_later():
    heard = []

    class Latcher(object):
        def __init__(self, ctx):
            ctx.publisher('/state', String, latch=True).publish(String(data='on'))

    class Late(object):
        def __init__(self, ctx):
            ctx.timer(5.0, lambda now: ctx.subscribe('/state', String, lambda m: heard.append((m.data, ctx.now()))),
                      oneshot=True)

    class Early(object):
        def __init__(self, ctx):
            ctx.subscribe('/state', String, lambda m: heard.append(('early', ctx.now())))
    run({'a': Latcher, 'b': Late, 'c': Early}, [('', 'a'), ('', 'b'), ('', 'c')])
    # Early was built after the publish but before the delivery event: it hears it once.
    assert heard == [('early', 0.0), ('on', 5.0)]


def test_subscribers_get_the_message_as_the_wire_gives_it():
    heard = []

    class Pub(object):
        def __init__(self, ctx):
            ctx.publisher('/f', Float32).publish(Float32(data=0.1))

    class Sub(object):
        def __init__(self, ctx):
            ctx.subscribe('/f', Float32, lambda m: heard.append(m.data))
            ctx.subscribe_raw('/f', Float32, lambda m, n, _data: heard.append(n))
            ctx.subscribe_raw('/f', Int32, lambda m, err, _data: heard.append((m, err)))
    run({'p': Pub, 's': Sub}, [('', 'p'), ('', 's')])
    assert heard[0] != 0.1 and abs(heard[0] - 0.1) < 1e-7     # float32 on the wire
    assert heard[1] == 4
    assert heard[2] == (None, 'type std_msgs/Float32, expected std_msgs/Int32')


def test_forwarded_bytes_reach_subscribers_and_the_bag_as_a_publish_of_them(tmp_path):
    heard = []
    data = bytes([4, 0, 0, 0]) + b'abcd'      # String(data='abcd') as ROS serialises it

    class Fwd(object):
        def __init__(self, ctx):
            ctx.publisher('/s', String).publish_serialized(data)

    class Sub(object):
        def __init__(self, ctx):
            ctx.subscribe('/s', String, lambda m: heard.append(m.data))
            ctx.subscribe_raw('/s', String, lambda m, n, raw: heard.append((n, raw)))
            ctx.subscribe_raw('/s', Int32, lambda m, err, raw: heard.append((m, err, raw)))
    bag = str(tmp_path / 'f.bag')
    run({'f': Fwd, 's': Sub}, [('', 'f'), ('', 's')], bag=bag)
    assert heard == ['abcd', (8, data), (None, 'type std_msgs/String, expected std_msgs/Int32', None)]
    with rosbag.Bag(bag) as b:
        assert [m.data for _t, m, _s in b.read_messages(topics=['/s'])] == ['abcd']


def test_a_header_message_given_as_bytes_gets_the_publishers_seq_as_publish_gives_it(tmp_path):
    from geometry_msgs.msg import PointStamped
    heard = []

    def point_bytes(x):
        out = io.BytesIO()
        msg = PointStamped()
        msg.header.frame_id = 'odom'
        msg.point.x = x
        msg.serialize(out)      # seq 0
        return out.getvalue()

    class Pub(object):
        def __init__(self, ctx):
            pub = ctx.publisher('/p', PointStamped)
            pub.publish_serialized(point_bytes(1.0))
            msg = PointStamped()
            msg.header.frame_id = 'odom'
            msg.point.x = 2.0
            pub.publish(msg)
            pub.publish_serialized(point_bytes(3.0))

    class Sub(object):
        def __init__(self, ctx):
            ctx.subscribe('/p', PointStamped, lambda m: heard.append((m.header.seq, m.header.frame_id, m.point.x)))
    bag = str(tmp_path / 'p.bag')
    run({'p': Pub, 's': Sub}, [('', 's'), ('', 'p')], bag=bag)
    assert heard == [(1, 'odom', 1.0), (2, 'odom', 2.0), (3, 'odom', 3.0)]
    with rosbag.Bag(bag) as b:
        assert [m.header.seq for _t, m, _s in b.read_messages(topics=['/p'])] == [1, 2, 3]


def test_services_are_direct_calls_and_a_missing_server_is_unavailable_at_once():
    got = []

    class Server(object):
        def __init__(self, ctx):
            ctx.service('CostToSell', Cost, lambda req: Cost._response_class(cost=req.id * 0.5))

    class Client(object):
        def __init__(self, ctx):
            here = ctx.service_proxy('/robot1/CostToSell', Cost, 2.0)
            nowhere = ctx.service_proxy('/robot2/CostToSell', Cost, 2.0)

            def on_timer(now):
                got.append(here(7).cost)
                try:
                    nowhere(7)
                except ServiceUnavailable:
                    got.append('unavailable')
            ctx.timer(1.0, on_timer, oneshot=True)
    run({'bidding': Server, 'auction': Client}, [('robot1', 'bidding'), ('BASE', 'auction')])
    assert got == [3.5, 'unavailable']


def test_the_monitors_shutdown_ends_the_run_with_its_status_and_hooks_run():
    events = []

    def make(code):
        class Monitor(object):
            def __init__(self, ctx):
                ctx.timer(2.5, lambda now: ctx.shutdown(code, 'verdict'), oneshot=True)
                ctx.on_shutdown(lambda: events.append(('monitor hook', ctx.now())))

        class Other(object):
            def __init__(self, ctx):
                ctx.timer(1.0, lambda now: events.append(now))
                ctx.on_shutdown(lambda: events.append('other hook'))
        return {'monitor': Monitor, 'other': Other}
    r, status = run(make(1), [('BASE', 'monitor'), ('', 'other')], duration=0)
    assert status == 1
    assert events == [1.0, 2.0, ('monitor hook', 2.5), 'other hook']
    _, status = run(make(0), [('BASE', 'monitor'), ('', 'other')], duration=0)
    assert status == 0
    _, status = run(make(5), [('BASE', 'monitor'), ('', 'other')], duration=0)
    assert status == 3


def test_duration_ends_the_run_unverified_unless_the_verdict_reached_the_clock():
    seen = []

    class Ticker(object):
        def __init__(self, ctx):
            ctx.timer(1.0, seen.append)
    _, status = run({'t': Ticker}, [('', 't')], duration=4)
    assert status == 1 and seen == [1.0, 2.0, 3.0, 4.0]    # no clock class follows a verdict

    def verdict(text):
        class Monitor(object):   # publishes its verdict without ending the run (~exit_on_verdict false)
            def __init__(self, ctx):
                pub = ctx.publisher('mission_status', String, latch=True, queue_size=1)
                ctx.timer(2.0, lambda now: pub.publish(String(data=text)), oneshot=True)
        return {'clock': Clock, 'monitor': Monitor}
    nodes = [('', 'clock'), ('BASE', 'monitor')]
    assert run(verdict('MISSION VERIFIED: 4 tasks'), nodes, duration=4)[1] == 0
    assert run(verdict('MISSION NOT VERIFIED: 1 of 4 tasks'), nodes, duration=4)[1] == 1


def test_a_bad_parameter_is_status_2_and_one_line(capsys):
    class Bad(object):
        def __init__(self, ctx):
            ctx.param('~state_rate', high=0.5)
    _, status = run({'localstatemessage': Bad}, [('robot1', 'localstatemessage')])
    assert status == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ['/robot1/localstatemessage: parameter ~state_rate: invalid value 1.0 (must be <= 0.5)']


def test_a_node_that_raises_in_a_callback_is_status_3_naming_it(capsys):
    class Crash(object):
        def __init__(self, ctx):
            ctx.timer(1.5, lambda now: 1 / 0, oneshot=True)
    _, status = run({'crash': Crash}, [('robot1', 'crash')])
    assert status == 3
    assert 'batch: node /robot1/crash raised at sim 1.500 s' in capsys.readouterr().err


def test_the_bag_records_every_publish_at_its_sim_time(tmp_path):
    class Talker(object):
        def __init__(self, ctx):
            pub = ctx.publisher('n', Int32)
            ctx.timer(0.25, lambda now: pub.publish(Int32(data=int(now * 4))))
            ctx.timer(1.0, lambda now: ctx.loginfo('at %.1f', now), oneshot=True)
    bag = str(tmp_path / 'x.bag')
    run({'talker': Talker}, [('robot1', 'talker')], bag=bag, duration=2)
    with rosbag.Bag(bag) as b:
        msgs = [(t, m, ts.to_sec()) for t, m, ts in b.read_messages()]
    n = [(m.data, ts) for t, m, ts in msgs if t == '/robot1/n']
    assert n == [(k, k * 0.25) for k in range(1, 9)]
    logs = [(m.name, m.msg, m.level, ts) for t, m, ts in msgs if t == '/rosout']
    assert logs == [('/robot1/talker', 'at 1.0', 2, 1.0), ('/clock', 'clock: reached duration 2.0 s sim', 2, 2.0)]
    assert [t for t, _, _ in msgs].count('/rosout_agg') == 2
    assert any(t == '/scenario/progress' for t, _, _ in msgs)
    progress = [m.data for t, m, _ in msgs if t == '/scenario/progress']
    assert all('real-time' not in p for p in progress)     # no wall value in the bag


def test_a_private_parameter_no_node_reads_is_a_warning_naming_it():
    import io

    def make(shared):
        class Node(object):
            SHARED_CONFIG = shared

            def __init__(self, ctx):
                ctx.param('~state_rate')
        return Node
    for shared, expect in (((), True), (('state_sync.yaml',), False)):
        screen = io.StringIO()
        BatchRun(ARGS, nodes=[('robot1', 'localstatemessage')], classes={'localstatemessage': make(shared)},
                 screen=screen, verbose=True).run()
        text = screen.getvalue()
        assert ('/robot1/localstatemessage: parameter ~send_rate is set but no node reads it' in text) is expect
        assert '~state_rate is set' not in text
