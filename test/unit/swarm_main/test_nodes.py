"""swarm_main's node classes through FakeContext: what each publishes, when, from what."""
import math

import pytest
import yaml
from geometry_msgs.msg import Point, PointStamped, PoseStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Int32, String

from adaptive_autonomy.msg import IdStamp, IdStampArray, StateRelay
from swarm_main.channel.model import SOUND_SPEED
from swarm_runtime.convert import stamp
from swarm_runtime.params import ParamError
from swarm_main.nodes.clock import progress_line
from unit.nodectx import make


def odom(x, y, z):
    msg = Odometry()
    msg.pose.pose.position = Point(x, y, z)
    return msg


def state(agent, t, pos=(1.0, 2.0, -5.0), sender=None):
    return StateRelay(sender=sender or agent, id=agent, stamp=stamp(t), battery=90, pos=Point(*pos),
                      destination=Point(), task=-1)


# -- globalsync -----------------------------------------------------------------------------

CHANNEL = {'min_dist': 20.0, 'max_dist': 30.0, 'max_bps': 1000.0, 'max_loss': 0.0, 'tick': 0.02,
           'fixed_positions': {'BASE': [0, 0, 0], 'robot1': [0, 0, -5], 'robot2': [25, 0, -5]}}


def test_globalsync_relays_after_airtime_and_propagation():
    ctx, node = make('globalsync', private=CHANNEL, robots=2)
    ctx.advance(1.0)
    msg = state('robot1', 1.0)
    ctx.deliver('/robot1/out/state', msg)
    nbytes = node.channel.stats[('robot1', 'robot2', 'state')].offered_bytes
    expected = 1.0 + nbytes * 8 / node.channel.model.bps(25.0) + 25.0 / SOUND_SPEED
    ctx.advance(2.0)
    arrivals = [t for t, topic, _ in ctx.publications if topic == '/robot2/in/state']
    assert len(arrivals) == 1 and expected <= arrivals[0] <= expected + 0.02 + 1e-9
    assert ctx.published('/robot2/in/state')[0].id == 'robot1'
    assert ctx.published('/robot1/in/state') == []      # never to the sender
    stats = ctx.published('/channel/stats')[-1]
    assert stats.malformed == 0 and any(l.delivered_msgs == 1 and l.dst == 'robot2' for l in stats.links)


def test_globalsync_counts_and_drops_malformed_messages():
    ctx, node = make('globalsync', private=CHANNEL, robots=2)
    ctx.deliver_bytes('/robot1/out/state', b'\x01\x02', 'adaptive_autonomy/StateRelay')
    ctx.deliver_bytes('/robot1/out/state', b'', 'std_msgs/String')
    ctx.advance(1.5)
    assert node.malformed == 2 and ctx.published('/channel/stats')[-1].malformed == 2
    assert not ctx.published('/robot2/in/state')


def test_globalsync_requires_only_publishers_the_scenario_runs():
    ctx, _ = make('globalsync', robots=2)
    required = {t for t, subs in ctx.subscriptions.items() if any(s[3] for s in subs)}
    assert '/robot1/out/state' in required and '/BASE/out/task' in required
    assert '/robot1/out/task' not in required                  # only BASE's taskfeed sends tasks
    ctx, _ = make('globalsync', params={'/scenario/nodes': {'robot': [], 'base': [], 'global': ['globalsync']}},
                  private=CHANNEL, robots=2)
    assert not any(s[3] for subs in ctx.subscriptions.values() for s in subs)   # channel_delay.test


# -- vehicle_simulator ----------------------------------------------------------------------

def test_vehicle_simulator_drives_to_the_goal_at_max_speed():
    ctx, node = make('vehicle_simulator', private={'start_positions': {'robot1': [0.0, 0.0, -5.0]}}, robots=2)
    goal = PoseStamped()
    goal.pose.position = Point(3.0, 0.0, -5.0)
    ctx.deliver('/robot1/goal', goal)
    ctx.advance(2.0)
    x = ctx.published('/robot1/odom')[-1].pose.pose.position.x
    assert x == pytest.approx(0.5 * (2.0 - 0.2))     # 0.5 m/s from the first 5 Hz step on
    ctx.advance(10.0)
    last = ctx.published('/robot1/odom')[-1]
    assert last.pose.pose.position.x == pytest.approx(3.0) and last.header.frame_id == 'odom'
    assert ctx.published('/robot2/odom')[-1].pose.pose.position.y == pytest.approx(3.0)   # start line
    assert node.vehicles['robot1'].battery < node.vehicles['robot2'].battery < 100   # drains per m and per s
    assert ctx.published('/robot1/battery')[-1].data == round(node.vehicles['robot1'].battery)


def test_odometry_bytes_are_the_odometry_message_as_genpy_serialises_it():
    import io
    import random
    from swarm_main.nodes.vehicle_simulator import odometry, odometry_bytes
    from swarm_main.world.kinematics import Vehicle
    rng = random.Random(3)
    for _ in range(300):
        v = Vehicle((rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4), rng.uniform(-500, 0)), rng.uniform(0.1, 3.0))
        v.set_goal((rng.uniform(-1e4, 1e4), rng.uniform(-1e4, 1e4), rng.uniform(-500, 0)))
        v.step(rng.uniform(0.0, 2.0))
        seconds = rng.choice([0.0, 7.5, rng.uniform(0, 1e5), 1e9 + 0.1])
        out = io.BytesIO()
        odometry(v, seconds).serialize(out)
        assert odometry_bytes(v, seconds) == out.getvalue()


def test_vehicle_simulator_on_a_vehicles_own_master_simulates_only_its_robot():
    ctx, node = make('vehicle_simulator', private={'robots': ['robot2']}, robots=3)
    ctx.advance(1.0)
    assert sorted(node.vehicles) == ['robot2'] and not ctx.published('/robot1/odom')
    assert not ctx.published('/robot3/odom')
    assert ctx.published('/robot2/odom')[-1].pose.pose.position.y == pytest.approx(3.0)   # its place in the roster
    with pytest.raises(ParamError, match=r"^parameter ~robots: unknown agent name 'robot9'"):
        make('vehicle_simulator', private={'robots': ['robot9']}, robots=3)


def test_vehicle_simulator_drops_a_non_finite_goal():
    ctx, node = make('vehicle_simulator', robots=1)
    goal = PoseStamped()
    goal.pose.position = Point(float('nan'), 0.0, 0.0)
    ctx.deliver('/robot1/goal', goal)
    ctx.advance(1.0)
    assert node.vehicles['robot1'].goal is None or all(math.isfinite(v) for v in node.vehicles['robot1'].goal)
    assert any(level == 'warn' for level, _ in ctx.logs)


# -- clock ------------------------------------------------------------------------------------

def test_clock_describes_the_scenario_and_formats_progress():
    ctx, clock = make('clock', params={'/scenario/channel': 'test1', '/globalsync/tick': 0.05})
    (msg,) = ctx.published('/scenario')
    text = msg.data
    info = yaml.safe_load(text)
    assert info['channel'] == 'test1' and info['robots'] == ['robot1', 'robot2', 'robot3']
    assert info['step'] == 0.05 and info['channel_tick'] == 0.05
    assert '/robot1/bidding' in clock.wait_for and '/BASE/monitor' in clock.wait_for
    ctx.deliver('/scenario/mission_progress', type(ctx.published('/scenario')[0])(data='2/4 tasks done at BASE'))
    assert clock.progress_line(12.0, 4.98) == 'sim 12.0 s, real-time factor 4.98, 2/4 tasks done at BASE'
    assert progress_line(3.0, None) == 'sim 3.0 s'


def test_clock_ends_a_run_at_duration_verified_only_on_a_verified_verdict():
    ctx, clock = make('clock')
    assert clock.end_status() == 1                       # no verdict yet: not verified
    ctx.deliver('/BASE/mission_status', String(data='MISSION VERIFIED: 4 tasks, mission time 8.6 s'))
    assert clock.end_status() == 0
    ctx.deliver('/BASE/mission_status', String(data='MISSION NOT VERIFIED: 1 of 4 tasks'))
    assert clock.end_status() == 1


def test_clock_warns_when_its_step_is_coarser_than_the_channel_tick():
    ctx, _ = make('clock', params={'/globalsync/tick': 0.05}, private={'step': 0.25})
    assert any(level == 'warn' and 'coarser' in text for level, text in ctx.logs)


# -- movetogoal, localstatemessage, statemessagemanagement, swarmfollow ----------------------

def test_movetogoal_turns_a_destination_into_a_goal():
    ctx, node = make('movetogoal')
    ctx.set_time(4.0)
    ctx.deliver('destination', PointStamped(point=Point(1.0, 2.0, -3.0)))
    goal = ctx.published('goal')[0]
    assert (goal.pose.position.x, goal.pose.position.z, goal.pose.orientation.w) == (1.0, -3.0, 1.0)
    assert goal.header.stamp.to_sec() == 4.0 and goal.header.frame_id == 'odom'
    ctx.deliver('destination', PointStamped(point=Point(float('inf'), 0.0, 0.0)))
    assert len(ctx.published('goal')) == 1 and node.drops.total == 1


def test_localstatemessage_publishes_once_odometry_is_known():
    ctx, _ = make('localstatemessage')
    ctx.advance(2.0)
    assert ctx.published('state') == []
    ctx.deliver('odom', odom(1.0, 2.0, -5.0))
    ctx.deliver('plan', Int32(data=7))
    ctx.deliver('battery', Int32(data=300))
    ctx.advance(1.0)
    msg = ctx.published('state')[-1]
    assert (msg.id, msg.task, msg.battery, msg.pos.y, msg.stamp.to_sec()) == ('robot1', 7, 127, 2.0, 3.0)


def test_localstatemessage_of_base_uses_the_base_position():
    ctx, _ = make('localstatemessage', agent='BASE')
    assert not any(s[3] for subs in ctx.subscriptions.values() for s in subs)   # no vehicle
    ctx.advance(1.0)
    assert ctx.published('state')[-1].id == 'BASE'


def test_statemessagemanagement_rewards_relays_and_drops():
    ctx, node = make('statemessagemanagement')
    ctx.deliver('state', state('robot1', 0.5))
    ctx.set_time(1.0)
    ctx.deliver('in/state', state('robot2', 1.0))
    reward = ctx.published('reward')
    assert len(reward) == 1 and reward[0].id == 'robot2' and reward[0].value > 0
    ctx.deliver('in/state', state('robot9', 1.0))                       # unknown agent
    ctx.deliver('in/statestamp', IdStampArray(sender='robot2', stamp=stamp(1.0),
                                              data=[IdStamp(id='robot9', stamp=stamp(1.0))]))
    assert node.drops.total == 2
    ctx.advance(2.0)
    stamps = ctx.published('out/statestamp')[-1]
    assert [e.id for e in stamps.data] == ['robot1', 'robot2'] and stamps.sender == 'robot1'
    assert {m.id for m in ctx.published('states')} == {'robot1', 'robot2'}
    assert ctx.published('out/state')


def test_statemessagemanagement_sends_only_changed_states_in_a_large_swarm():
    # states_all_up_to 3 with 3 robots + BASE (4 agents): the large-swarm form (issue 10).
    ctx, _ = make('statemessagemanagement', private={'states_all_up_to': 3})
    ctx.deliver('state', state('robot1', 0.5))
    ctx.set_time(1.0)
    ctx.deliver('in/state', state('robot2', 1.0))
    ctx.advance(1.0)
    assert sorted(m.id for m in ctx.published('states')) == ['robot1', 'robot2']
    ctx.deliver('in/state', state('robot2', 2.0))
    ctx.advance(1.0)
    later = ctx.published('states')[2:]
    assert [(m.id, m.stamp.to_sec()) for m in later] == [('robot2', 2.0)]
    # The thesis's swarm size keeps the full form: every known state every period.
    ctx, _ = make('statemessagemanagement')
    ctx.deliver('state', state('robot1', 0.5))
    ctx.advance(1.0)
    ctx.advance(1.0)
    assert [m.id for m in ctx.published('states')] == ['robot1', 'robot1']


def test_swarmfollow_moves_only_while_idle():
    ctx, _ = make('swarmfollow')
    ctx.deliver('odom', odom(0.0, 0.0, -5.0))
    ctx.deliver('states', state('robot2', 0.0, pos=(20.0, 0.0, -5.0)))
    ctx.advance(1.0)
    goal = ctx.published('destination')[-1].point
    assert 0.0 < goal.x <= 5.0 and goal.z <= -1.0                  # towards robot2, a bounded step
    ctx.deliver('executing', Bool(data=True))
    ctx.advance(3.0)
    assert len(ctx.published('destination')) == 1


def test_the_scenario_description_records_auv_speed_only_when_given():
    import yaml
    from swarm_main.nodes.clock import scenario_description

    def getter(params):
        return lambda name, default=None: params.get(name, default)
    plain = yaml.safe_load(scenario_description(getter({}), ['robot1']))
    assert 'auv_speed' not in plain       # a run at the config files' speed: /scenario as before
    given = yaml.safe_load(scenario_description(getter({'/scenario/auv_speed': 1.5}), ['robot1']))
    assert given['auv_speed'] == 1.5 and dict(given, auv_speed=None) == dict(plain, auv_speed=None)


def test_vehicle_simulator_charges_modem_frames_not_offered_bytes_on_the_modem_channel():
    from adaptive_autonomy.msg import ModemLinkStats, ModemStats
    ctx, node = make('vehicle_simulator', private={'energy_model': True}, params={'/globalsync/model': 'modem'},
                     robots=1)
    assert '/channel/modem_stats' in ctx.subscriptions and '/channel/stats' not in ctx.subscriptions
    # one packet of robot1 (rate 1: 3 x 64 B, 40 B of it used) seen on its link to BASE
    ctx.deliver('/channel/modem_stats', ModemStats(links=[ModemLinkStats(src='robot1', dst='BASE', packets=1, frames=1,
                                                                         bytes_used=40, bytes_capacity=192)]))
    ctx.advance(1.0)
    assert node.fleet.charged_bytes['robot1'] == 192
    linear, _ = make('vehicle_simulator', private={'energy_model': True}, robots=1)
    assert '/channel/stats' in linear.subscriptions and '/channel/modem_stats' not in linear.subscriptions
