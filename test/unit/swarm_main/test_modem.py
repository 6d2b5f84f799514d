"""The modem channel (swarm_main.channel.modem): rate table, transmitter, MAC, medium, facade,
and config/channels/micromodem.yaml's checks."""
import copy
import math
import os

import pytest
import yaml

from swarm_main.channel import modem as mm
from swarm_main.channel.model import SOUND_SPEED
from swarm_runtime.params import ParamError
from unit.nodectx import make

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..'))
ROSTER = ['BASE', 'robot1', 'robot2', 'robot3']


def micromodem():
    with open(os.path.join(ROOT, 'config', 'channels', 'micromodem.yaml')) as f:
        return yaml.safe_load(f)


def modem_cfg(**changes):
    cfg = copy.deepcopy(micromodem()['modem'])
    for key, value in changes.items():
        node = cfg
        parts = key.split('__')
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        node[parts[-1]] = value
    return cfg


def small_table(**extra):
    """Two rates with ranges given (no sonar): rate 0 robust and small, rate 5 large and short."""
    return [dict(rate=0, frames=1, frame_bytes=32, packet_time=3.2, acquisition=0.3, range_begin=1000.0,
                 range_lost=2000.0, **extra),
            dict(rate=5, frames=8, frame_bytes=256, packet_time=3.0, acquisition=0.3, range_begin=100.0,
                 range_lost=200.0)]


def config(rate=0, mac='tdma', slot=30.0, guard=5.0, order=None, queue=0, topics=None, rates=None, **kw):
    cfg = {'rates': rates or small_table(), 'rate': rate, 'mac': mac, 'queue': queue,
           'tdma': {'slot': slot, 'guard': guard, 'order': order or []},
           'aloha': {'mean_interval': kw.get('mean_interval', 5.0)},
           'topics': topics or {'default': {'priority': 1, 'ttl': math.inf, 'order': 'oldest'}}}
    return mm.ModemConfig(cfg, kw.get('roster', ROSTER[:3]), seed=kw.get('seed', 0))


def positions(table):
    def distance(a, b):
        pa, pb = table[a], table[b]
        return math.sqrt(sum((x - y) ** 2 for x, y in zip(pa, pb)))
    return distance


LINE = positions({'BASE': (0, 0, 0), 'robot1': (15, 0, 0), 'robot2': (30, 0, 0), 'robot3': (45, 0, 0)})


def channel(cfg, distance=LINE, agents=ROSTER[:3], **kw):
    ch = mm.ModemChannel(agents, cfg, distance, **kw)
    ch.keep_packets = True
    return ch


def run(ch, until, step=0.01):
    out, t = [], 0.0
    while t <= until + 1e-9:
        out += ch.advance(t)
        t += step
    return out


# -- rate table ------------------------------------------------------------------------------------

def test_micromodem_rates_have_the_published_capacities_and_packet_times():
    table = mm.ModemConfig(micromodem()['modem'], ROSTER).table
    got = {n: (r.frames, r.frame_bytes, r.capacity, r.packet_time) for n, r in table.rates.items()}
    # pyacomms Rates / Goby3 mm_driver.cpp: frames {1,3,3,2,2,8} x {32,64,64,256,256,256} B
    assert got == {0: (1, 32, 32, 3.2), 1: (3, 64, 192, 3.072), 3: (2, 256, 512, 3.072), 5: (8, 256, 2048, 3.0)}
    assert table[0].bps == pytest.approx(80.0)
    assert table[1].bps == pytest.approx(500.0)
    assert table[3].bps == pytest.approx(1333.33, abs=0.01)
    assert table[5].duration == pytest.approx(3.3)


def test_thorp_absorption_and_the_sonar_ranges_solve_the_sonar_equation():
    # Thorp at 1 kHz and 10 kHz: 0.069 and 1.19 dB/km (Urick's table of the formula)
    assert mm.thorp_db_per_km(1.0) == pytest.approx(0.0690, abs=5e-4)
    assert mm.thorp_db_per_km(10.0) == pytest.approx(1.192, abs=5e-3)
    s = mm.Sonar(185.0, 50.0, 5000.0, 25.0, 15.0)
    for snr in (-8.0, 0.0, 6.02):
        r = s.range_for(snr)
        # the oracle: the equation written out by hand
        value = 185.0 - 15.0 * math.log10(r) - mm.thorp_db_per_km(25.0) * r / 1000.0 - 50.0 - 10.0 * math.log10(5000.0)
        assert value == pytest.approx(snr, abs=1e-6)
    table = mm.ModemConfig(micromodem()['modem'], ROSTER).table
    assert [round(table[n].range_begin) for n in (0, 1, 3, 5)] == [7802, 7516, 6660, 5818]
    assert all(table[n].range_lost > table[n].range_begin for n in (0, 1, 3, 5))


def test_frame_loss_is_linear_between_the_two_ranges():
    r = config().table[0]
    assert r.frame_loss(999.0) == 0.0
    assert r.frame_loss(1500.0) == pytest.approx(0.5)
    assert r.frame_loss(2000.0) == 1.0


# -- transmitter: packing, capacity, TTL, rate choice ---------------------------------------------

def test_packet_times_and_capacity_follow_the_rate_table():
    cfg = config(rate=5, order=['robot1', 'BASE', 'robot2'])
    ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'])
    for k in range(100):   # 100 records of 30 B = 3000 B: more than one packet of 2048 B
        ch.send('robot1', 'state', 'r%d' % k, 30, now=0.0)
    run(ch, 10.0)
    sizes = [sum(r.cost for r in p.records) for p in ch.packets]
    assert sizes == [68 * 30, 32 * 30]       # whole records only, never over 2048 B
    p = ch.packets[0]
    assert p.end - p.start == pytest.approx(3.3)
    assert ch.packets[1].start == pytest.approx(p.end)    # back to back inside the slot
    assert p.frames_used == 8 and ch.packets[1].frames_used == 4   # 960 B span 4 frames of 256 B


def test_no_packet_exceeds_its_capacity_and_a_record_may_span_frames_of_one_packet():
    cfg = config(rate=5)
    tx = mm.Transmitter('BASE', cfg.policies, cfg.table, 5, cfg.mac, 0)
    for n in (200, 300, 700, 900, 100):
        tx.offer('task', b'x', n, 0.0)
    p = tx.build(0.0)
    assert sum(r.cost for r in p.records) <= p.capacity == 2048
    assert [r.cost for r in p.records] == [200, 300, 700, 100]   # 900 does not fit: it waits
    assert p.spans == [(0, 0), (0, 1), (1, 4), (4, 5)]             # byte 500..1199 spans frames 1-4
    assert [r.cost for r in tx.queue] == [900]


def test_a_record_over_every_packet_is_dropped_as_queue():
    cfg = config(rate=0)
    ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'])
    ch.send('BASE', 'task', 'big', 40, now=0.0)       # rate 0 carries 32 B
    assert ch.stats[('BASE', 'robot1', 'task')].dropped_queue == 1
    assert ch.tx['BASE'].queue == []


def test_ttl_expiry_drops_a_record_that_waits_too_long_and_counts_it_per_link():
    topics = {'default': {'priority': 1, 'ttl': math.inf, 'order': 'oldest'},
              'state': {'priority': 1, 'ttl': 10.0, 'order': 'newest'}}
    cfg = config(rate=0, topics=topics)    # BASE's slot 0-30 s, robot1's 30-60 s
    ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'])
    ch.send('robot1', 'state', 'old', 20, now=1.0)    # waits for 30 s: expires at 11 s
    ch.send('robot1', 'task', 'keep', 20, now=1.0)    # no TTL: goes at 30 s
    ch.send('robot1', 'state', 'fresh', 20, now=25.0)
    got = run(ch, 45.0)
    assert ch.stats[('robot1', 'BASE', 'state')].dropped_ttl == 1
    assert ch.stats[('robot1', 'robot2', 'state')].dropped_ttl == 1
    assert sorted(d.payload for d in got if d.dst == 'BASE') == ['fresh', 'keep']


def test_priorities_and_newest_first():
    topics = {'default': {'priority': 3, 'ttl': math.inf, 'order': 'oldest'},
              'taskstatus': {'priority': 0, 'ttl': math.inf, 'order': 'oldest'},
              'state': {'priority': 1, 'ttl': math.inf, 'order': 'newest'},
              'state_relayed': {'priority': 2, 'ttl': math.inf, 'order': 'newest'}}
    cfg = config(rate=5, topics=topics)
    tx = mm.Transmitter('BASE', cfg.policies, cfg.table, 5, cfg.mac, 0)
    tx.offer('state', 'relay', 10, 0.0, key='state_relayed')
    tx.offer('state', 'own1', 10, 1.0)
    tx.offer('TrustTable', 'trust', 10, 1.5)
    tx.offer('state', 'own2', 10, 2.0)
    tx.offer('taskstatus', 'decision', 10, 3.0)
    p = tx.build(3.0)
    assert [r.payload for r in p.records] == ['decision', 'own2', 'own1', 'relay', 'trust']


def test_a_full_queue_drops_what_would_be_served_last():
    topics = {'default': {'priority': 1, 'ttl': math.inf, 'order': 'oldest'},
              'bid': {'priority': 0, 'ttl': math.inf, 'order': 'oldest'}}
    cfg = config(rate=0, queue=2, topics=topics)
    ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'])
    ch.send('robot1', 'state', 's1', 20, now=0.0)
    ch.send('robot1', 'state', 's2', 20, now=0.1)
    ch.send('robot1', 'bid', 'b', 20, now=0.2)        # evicts s2 (last in service order)
    ch.send('robot1', 'state', 's3', 20, now=0.3)     # would be last itself: dropped
    assert sorted(r.payload for r in ch.tx['robot1'].queue) == ['b', 's1']
    assert ch.stats[('robot1', 'BASE', 'state')].dropped_queue == 2
    assert ch.stats[('robot1', 'BASE', 'state')].queued == 1


def test_auto_rate_is_the_highest_rate_covering_the_farthest_agent_heard_last_cycle():
    cfg = config(rate='auto')
    tx = mm.Transmitter('BASE', cfg.policies, cfg.table, 'auto', cfg.mac, 0)
    assert tx.choose_rate(0.0).number == 0            # nothing heard: the most robust rate
    tx.heard = {'robot1': (100.0, 50.0)}
    assert tx.choose_rate(101.0).number == 5           # 50 m < rate 5's clean 100 m
    tx.heard['robot2'] = (95.0, 150.0)
    assert tx.choose_rate(101.0).number == 0           # 150 m: only rate 0 is clean
    assert cfg.mac.cycle == 90.0
    assert tx.choose_rate(185.5).number == 5           # robot2 not heard in the last cycle (90 s)
    assert tx.choose_rate(190.5).number == 0           # nobody heard in the last cycle


def test_auto_rate_in_the_channel_follows_what_was_heard():
    cfg = config(rate='auto', slot=10.0, guard=1.0)
    at = positions({'BASE': (0, 0, 0), 'robot1': (15, 0, 0), 'robot2': (150, 0, 0)})
    ch = channel(cfg, at)
    for t in (0.0, 30.0):
        for a in ('BASE', 'robot1', 'robot2'):
            ch.send(a, 'state', a, 20, now=t)
    run(ch, 60.0)
    # BASE first hears nobody: rate 0; robot1 heard BASE at 15 m: rate 5 (clean to 100 m);
    # robot2 heard BASE at 150 m: rate 0; then everyone has heard someone at 135-150 m
    assert [(p.src, p.rate.number) for p in ch.packets] == [
        ('BASE', 0), ('robot1', 5), ('robot2', 0), ('BASE', 0), ('robot1', 0), ('robot2', 0)]


# -- MAC ----------------------------------------------------------------------------------------------

def test_under_tdma_no_packet_starts_outside_its_slot_or_ends_in_the_guard():
    cfg = config(rate=0, slot=10.0, guard=3.2, order=['robot2', 'BASE', 'robot1'])
    ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'])
    t = 0.0
    while t < 300.0:
        for a in ('BASE', 'robot1', 'robot2'):
            ch.send(a, 'state', (a, t), 20, now=t)
        ch.advance(t)
        t += 0.7
    assert len(ch.packets) == 30      # one 3.5 s packet fits before each slot's 3.2 s guard, not two
    order = ['robot2', 'BASE', 'robot1']
    for p in ch.packets:
        k = order.index(p.src)
        slot_start = math.floor(p.start / 30.0) * 30.0 + 10.0 * k
        assert slot_start - 1e-9 <= p.start < slot_start + 10.0
        assert p.end <= slot_start + 10.0 - 3.2 + 1e-9
    assert sum(s.dropped_collision for s in ch.stats.values()) == 0


def test_aloha_is_seeded_and_collides():
    def packets(seed):
        cfg = config(rate=0, mac='aloha', mean_interval=4.0, seed=seed)
        ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'], seed=seed)
        t = 0.0
        while t < 400.0:
            for a in ('BASE', 'robot1', 'robot2'):
                ch.send(a, 'state', a, 20, now=t)
            ch.advance(t)
            t += 1.0
        return [(p.src, p.start) for p in ch.packets], sum(s.dropped_collision for s in ch.stats.values())
    a, col = packets(1)
    assert packets(1) == (a, col)
    assert packets(2)[0] != a
    assert col > 0


# -- medium -------------------------------------------------------------------------------------------

def test_propagation_delay_is_distance_over_1500_m_per_s():
    cfg = config(rate=0)
    far = positions({'BASE': (0, 0, 0), 'robot1': (900, 0, 0), 'robot2': (0, 300, 0)})
    ch = channel(cfg, far, agents=['BASE', 'robot1', 'robot2'])
    ch.send('BASE', 'state', 'x', 20, now=0.0)
    got = {d.dst: d.arrival for d in run(ch, 5.0)}
    assert got['robot1'] == pytest.approx(3.5 + 900.0 / SOUND_SPEED)
    assert got['robot2'] == pytest.approx(3.5 + 300.0 / SOUND_SPEED)


def test_a_node_that_transmits_receives_nothing():
    p1 = mm.Packet('a', 0.0, config().table[0], [], [], 0, 32, 0)
    p2 = mm.Packet('b', 1.0, config().table[0], [], [], 0, 32, 0)
    med = mm.Medium(['a', 'b', 'c'], positions({'a': (0, 0, 0), 'b': (10, 0, 0), 'c': (0, 1200, 0)}))
    med.transmit(p1)
    med.transmit(p2)
    got = {(r.packet.src, r.dst): cause for r, cause, _ in med.resolve(10.0)}
    assert got[('a', 'b')] == 'half_duplex' and got[('b', 'a')] == 'half_duplex'
    # c is 1200 m from both: frames at rate 0 start failing at 1000 m, and a and b overlap there
    assert got[('a', 'c')] == 'collision' and got[('b', 'c')] == 'collision'


def test_a_collision_loses_both_packets_at_that_receiver_only():
    # a and b are 3000 m apart (out of each other's range, so neither is half duplex with the
    # other's packet): their packets overlap at c (between them), not at d (beside a).
    pos = {'a': (0, 0, 0), 'b': (3000, 0, 0), 'c': (1500, 0, 0), 'd': (0, 10, 0)}
    rates = [dict(rate=0, frames=1, frame_bytes=32, packet_time=3.2, acquisition=0.3, range_begin=1600.0,
                  range_lost=1700.0)]
    cfg = config(rate=0, rates=rates, mac='aloha', roster=['a', 'b', 'c', 'd'])
    med = mm.Medium(['a', 'b', 'c', 'd'], positions(pos))
    med.transmit(mm.Packet('a', 0.0, cfg.table[0], [], [], 0, 32, 0))
    med.transmit(mm.Packet('b', 1.0, cfg.table[0], [], [], 0, 32, 0))
    got = {(r.packet.src, r.dst): cause for r, cause, _ in med.resolve(100.0)}
    assert got[('a', 'c')] == 'collision' and got[('b', 'c')] == 'collision'
    assert got[('a', 'd')] == ''          # b is 3000 m from d: beyond its range, no interference
    assert got[('b', 'd')] == 'range'


def test_frame_errors_by_range_lose_the_records_in_the_lost_frames():
    rates = [dict(rate=1, frames=3, frame_bytes=64, packet_time=3.072, acquisition=0.3, range_begin=100.0,
                  range_lost=200.0)]
    cfg = config(rate=1, rates=rates)
    at = positions({'BASE': (0, 0, 0), 'robot1': (150, 0, 0), 'robot2': (10, 0, 0)})
    ch = channel(cfg, at, agents=['BASE', 'robot1', 'robot2'])
    for k in range(300):
        for j in range(6):               # 6 records x 30 B = 180 B: 3 frames
            ch.send('BASE', 'state', (k, j), 30, now=90.0 * k)
        run_until = 90.0 * k + 10.0
        t = 90.0 * k
        while t <= run_until:
            ch.advance(t)
            t += 0.5
    s = ch.stats[('BASE', 'robot1', 'state')]
    near = ch.stats[('BASE', 'robot2', 'state')]
    assert near.dropped_frame_error == 0 and near.delivered_msgs == 1800
    # at 150 m a frame is lost with probability 0.5; the 6 records span frames 0,0,0-1,1,1-2,2
    share = s.dropped_frame_error / 1800.0
    expected = (2 * 0.5 + 2 * 0.75 + 2 * 0.5) / 6.0
    assert share == pytest.approx(expected, abs=0.05)
    assert ch.links[('BASE', 'robot1')].frames_lost > 0


def test_faults_block_packets():
    cfg = config(rate=0)
    ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'], blocked=lambda s, d, t: d == 'robot2')
    ch.send('BASE', 'state', 'x', 20, now=0.0)
    got = run(ch, 5.0)
    assert [d.dst for d in got] == ['robot1']
    assert ch.stats[('BASE', 'robot2', 'state')].dropped_fault == 1


def test_the_same_seed_gives_the_same_run():
    def once():
        cfg = config(rate='auto', mac='aloha', mean_interval=3.0, seed=4)
        ch = channel(cfg, agents=['BASE', 'robot1', 'robot2'], seed=4)
        out, t = [], 0.0
        while t < 200.0:
            ch.send('robot1', 'state', t, 25, now=t)
            ch.send('BASE', 'task', t, 25, now=t)
            out += [(d.src, d.dst, d.payload, d.arrival) for d in ch.advance(t)]
            t += 0.5
        return out
    assert once() == once()


# -- channel file checks ------------------------------------------------------------------------

@pytest.mark.parametrize('changes,match', [
    ({'tdma': {'slot': 8.0, 'guard': 5.0, 'order': []}},
     r'^parameter ~modem/tdma/slot: invalid value 8.0 \(must be > packet 3.500 s \+ guard 5.0 s\)$'),
    ({'tdma': {'slot': 30.0, 'guard': 5.0, 'order': ['BASE', 'robot1', 'robot2']}},
     r'^parameter ~modem/tdma/order: invalid value .* \(misses robot3\)$'),
    ({'tdma': {'slot': 30.0, 'guard': 5.0, 'order': ['BASE', 'robot1', 'robot1', 'robot2', 'robot3']}},
     r'^parameter ~modem/tdma/order: invalid value .* \(repeats robot1\)$'),
    ({'rate': 2}, r'^parameter ~modem/rate: unknown rate 2 \(the rate table has 0, 1, 3, 5, or auto\)$'),
    ({'topics__state__ttl': -1.0}, r'^parameter ~modem/topics/state/ttl: invalid value -1.0 \(a time to live must be >= 0\)$'),
    ({'mac': 'csma'}, r'^parameter ~modem/mac: invalid value'),
])
def test_bad_channel_files_are_refused_with_one_line(changes, match):
    with pytest.raises(ParamError, match=match) as err:
        mm.ModemConfig(modem_cfg(**changes), ROSTER)
    assert '\n' not in str(err.value)


# -- globalsync ---------------------------------------------------------------------------------

def modem_params():
    return dict(micromodem())


def test_globalsync_runs_the_modem_and_publishes_modem_stats():
    from adaptive_autonomy.msg import StateRelay
    from geometry_msgs.msg import Point
    from swarm_runtime.convert import stamp
    ctx, node = make('globalsync', robots=3, private=dict(modem_params(), fixed_positions={
        'robot1': [5.0, 0.0, 0.0], 'robot2': [0.0, 5.0, 0.0], 'robot3': [5.0, 5.0, 0.0]}))
    assert isinstance(node.channel, mm.ModemChannel)
    node.channel.keep_packets = True
    ctx.advance(1.0)
    ctx.deliver('/BASE/out/state', StateRelay(sender='BASE', id='BASE', stamp=stamp(1.0), battery=90,
                                              pos=Point(), destination=Point(), task=-1))
    ctx.deliver('/BASE/out/state', StateRelay(sender='BASE', id='robot1', stamp=stamp(1.0), battery=90,
                                              pos=Point(), destination=Point(), task=-1))
    ctx.advance(10.0)
    got = [m for _, topic, m in ctx.publications if topic == '/robot1/in/state']
    assert [m.id for m in got] == ['BASE', 'robot1']    # own state before the relayed one
    assert [len(r.records) for r in node.channel.packets] == [1, 1]   # rate 0: one 26 B state each
    stats = [m for _, topic, m in ctx.publications if topic == '/channel/modem_stats']
    assert stats and stats[-1].mac == 'tdma'
    link = [ln for ln in stats[-1].links if (ln.src, ln.dst) == ('BASE', 'robot1')][0]
    assert link.packets == 2 and link.packets_heard == 2 and link.bytes_capacity == 64


def test_globalsync_refuses_codec_ros_with_a_modem():
    with pytest.raises(ParamError, match=r"^parameter ~codec: invalid value 'ros' with model modem"):
        make('globalsync', robots=3, private=dict(modem_params(), codec='ros'))


def test_globalsync_refuses_a_bad_modem_file():
    p = modem_params()
    p['modem'] = modem_cfg(rate=7)
    with pytest.raises(ParamError, match=r'^parameter ~modem/rate: unknown rate 7'):
        make('globalsync', robots=3, private=p)


def test_the_default_model_is_linear():
    from swarm_main.channel.model import Channel
    _, node = make('globalsync', robots=3)
    assert type(node.channel) is Channel and not node.modem


def test_view_and_diagnostics_work_on_a_modem_channel_without_min_dist():
    from swarm_main.view import ViewState, markers
    ctx, node = make('globalsync', robots=3, private=dict(modem_params(), fixed_positions={
        'robot1': [5.0, 0.0, 0.0], 'robot2': [0.0, 5.0, 0.0], 'robot3': [5.0, 5.0, 0.0]}))
    d = node.diagnostics(0.0)
    assert d['values'] == {}   # nothing offered yet
    ctx.advance(1.0)
    from adaptive_autonomy.msg import TaskStatus
    ctx.deliver('/BASE/out/taskstatus', TaskStatus(sender='BASE', id=10, status='assigned', owner='robot1'))
    ctx.advance(5.0)
    d = node.diagnostics(5.0)
    # the rate BASE's packets to robot1 get at 5 m: rate 5's burst rate (auto)
    assert d['values']['BASE->robot1 bps'] == pytest.approx(2048 * 8 / 3.0)
    state = ViewState('BASE')
    assert state.on_scenario(yaml.safe_dump({'robots': ['robot1', 'robot2', 'robot3'],
                                             'base_position': [0.0, 0.0, 0.0]}))   # no min_dist/max_dist
    state.on_position('robot1', (5.0, 0.0, 0.0))
    stats = [m for _, topic, m in ctx.publications if topic == '/channel/stats'][-1]
    state.on_links([(ln.src, ln.dst, ln.bps) for ln in stats.links])
    assert not [mk for mk in markers(state) if mk['ns'] == 'ranges']


def test_saturated_aloha_hears_what_the_pure_aloha_formula_predicts():
    # Three saturated nodes, packets of T = 3.5 s, chances every 40 s on average. A node skips
    # the chances that fall in its own packet, so it starts packets at the rate 1 / (T + 40).
    # A packet is heard at a receiver if neither the third node (collision) nor the receiver
    # (half duplex) starts a packet within T either side: exp(-2 x 2 x rate x T) (pure ALOHA,
    # Abramson's vulnerable period of two packet times) = 0.725. Seeds 1-5 give 0.69-0.76 over
    # 15000 s; without half duplex or without collisions it would be 0.85.
    cfg = config(rate=0, mac='aloha', mean_interval=40.0, queue=5, seed=3)
    ch = channel(cfg, seed=3)
    t = 0.0
    while t < 15000.0:
        for a in ('BASE', 'robot1', 'robot2'):
            ch.send(a, 'state', a, 20, now=t)
        ch.advance(t)
        t += 1.0
    links = ch.links.values()
    heard = sum(ln.packets_heard for ln in links) / float(sum(ln.packets for ln in links))
    rate = 1.0 / (3.5 + 40.0)
    assert sum(ln.packets for ln in links) > 1800
    assert heard == pytest.approx(math.exp(-4.0 * rate * 3.5), abs=0.05)


def test_an_intruder_outside_the_tdma_order_gets_random_access_and_collides():
    cfg = config(rate=0)
    pos = {'BASE': (0, 0, 0), 'robot1': (15, 0, 0), 'robot2': (30, 0, 0), 'intruder': (5, 5, 0)}
    ch = channel(cfg, positions(pos), agents=ROSTER[:3] + ['intruder'])
    assert ch.tx['intruder'].mac.kind == 'aloha' and ch.tx['intruder'].mac.mean_interval == 30.0
    t = 0.0
    while t < 900.0:
        for a in ('BASE', 'robot1', 'robot2', 'intruder'):
            ch.send(a, 'state', a, 20, now=t)
        ch.advance(t)
        t += 1.0
    assert any(p.src == 'intruder' for p in ch.packets)
    assert sum(s.dropped_collision for s in ch.stats.values()) > 0
