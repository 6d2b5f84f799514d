"""Issue 14 in globalsync and swarm_main.adversary: the compact codec and authentication on the
channel (frame bytes charged and counted, decoded messages delivered), the intruder's frames
rejected by cause with auth on and accepted with it off, the selfish strategies, the receiver
authority option, and the fault-file checks of the two new kinds."""
import pytest
import yaml
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import Bid, IdVal, IdValArray, StateRelay, Task, TaskStatus
from nodectx import make
from swarm_main import adversary, faults
from swarm_main.convert import stamp
from swarm_main.params import ParamError
from swarm_main.wire import Wire

AGENTS = ['BASE', 'robot1', 'robot2']
CHANNEL = {'min_dist': 20.0, 'max_dist': 30.0, 'max_bps': 1000.0, 'max_loss': 0.0, 'tick': 0.02,
           'fixed_positions': {'BASE': [0, 0, 0], 'robot1': [0, 0, -5], 'robot2': [25, 0, -5]}}


def state(agent, t, sender=None):
    return StateRelay(sender=sender or agent, id=agent, stamp=stamp(t), battery=90, pos=Point(1, 2, -5),
                      destination=Point(), task=-1)


def status(sender, task, t, authority=0.3, kind='assigned', owner=None):
    return TaskStatus(sender=sender, id=task, stamp=stamp(t), status=kind, owner=owner or sender,
                      authority=authority, bid=0.5)


def globalsync(tmp_path, codec='compact', auth=True, fault_entries=None, extra=None):
    params = {}
    if fault_entries is not None:
        path = tmp_path / 'faults.yaml'
        path.write_text(yaml.safe_dump({'faults': fault_entries}))
        params['/scenario/faults'] = str(path)
    private = dict(CHANNEL, codec=codec, auth=auth, output=str(tmp_path / 'run.bag'), **(extra or {}))
    return make('globalsync', private=private, params=params, robots=2)


def test_compact_authenticated_frames_are_charged_and_delivered_decoded(tmp_path):
    ctx, node = globalsync(tmp_path)
    ctx.advance(1.0)
    ctx.deliver('/robot1/out/state', state('robot1', 1.0))
    ctx.advance(2.0)
    got = ctx.published('/robot2/in/state')
    assert len(got) == 1 and got[0].id == 'robot1' and got[0].sender == 'robot1'
    s = node.channel.stats[('robot1', 'robot2', 'state')]
    assert s.delivered_bytes == 32 and s.offered_bytes == 32    # State frame with seq and tag
    link = [ln for ln in ctx.published('/channel/stats')[-1].links if ln.dst == 'robot2'][0]
    assert link.delivered_bytes == 32
    assert (tmp_path / 'keys.yaml').exists()                    # derived keys, next to the bag
    assert any('written to' in text for _, text in ctx.logs)


def test_unencodable_message_is_counted_as_malformed(tmp_path):
    ctx, node = globalsync(tmp_path)
    ctx.deliver('/robot1/out/state', state('robot9', 1.0, sender='robot1'))
    ctx.advance(1.5)
    assert node.malformed == 1 and not ctx.published('/robot2/in/state')


def test_bad_codec_is_one_param_error(tmp_path):
    with pytest.raises(ParamError, match='~codec'):
        globalsync(tmp_path, codec='zip')


INTRUDER = [{'intruder': [0.0, 0.0, -1.0], 'from': 1.0, 'period': 1.0, 'replay_delay': 2.0}]


def run_intruder(tmp_path, auth):
    ctx, node = globalsync(tmp_path, auth=auth, fault_entries=INTRUDER)
    task = Task(sender='BASE', id=10, stamp=stamp(0.5), parent=1, children=[], metatask=False, weight=1.0,
                position=Point(1, 1, -1))
    ctx.advance(0.5)
    ctx.deliver('/BASE/out/task', task)
    for k in range(1, 12):
        ctx.advance(float(k))
        ctx.deliver('/robot1/out/taskstatus', status('robot1', 10, float(k), 0.3))
    ctx.advance(15.0)
    return ctx, node


def test_intruder_gets_nothing_accepted_with_auth(tmp_path):
    ctx, node = run_intruder(tmp_path, auth=True)
    summary = node.adv.summary()
    assert summary['intruder_sent']['forged'] > 10 and summary['intruder_sent']['replay'] > 0
    assert summary['intruder_accepted'] == {'forged': 0, 'replay': 0}
    base = ctx.published('/BASE/in/taskstatus')
    assert base and all(m.authority != 1.0 and m.status == 'assigned' for m in base)
    causes = {c: sum(getattr(s, 'dropped_' + c) for (src, _, _), s in node.channel.stats.items() if src == 'intruder')
              for c in ('bad_tag', 'unknown_sender', 'replay')}
    assert all(v > 0 for v in causes.values()), causes
    assert yaml.safe_load(ctx.published('/channel/adversary')[-1].data)['intruder_accepted']['forged'] == 0


def test_intruder_forgeries_pass_without_auth(tmp_path):
    ctx, node = run_intruder(tmp_path, auth=False)
    assert node.adv.summary()['intruder_accepted']['forged'] > 0
    forged = [m for m in ctx.published('/BASE/in/taskstatus') if m.authority == 1.0]
    assert any(m.status == 'completed' for m in forged)


def test_selfish_strategies_rewrite_only_their_own_frames():
    sched = faults.parse_faults({'faults': [
        {'selfish': 'robot1', 'strategy': 'claim', 'from': 0},
        {'selfish': 'robot2', 'strategy': 'inflate', 'from': 0, 'factor': 2},
    ]}, AGENTS)
    adv = adversary.Adversaries(sched, Wire(AGENTS, {}), AGENTS)
    assert adv.outgoing('robot1', 'taskstatus', status('robot1', 3, 1.0), 1.0).authority == 1.0
    relayed = status('robot2', 3, 1.0)
    assert adv.outgoing('robot1', 'taskstatus', relayed, 1.0) is relayed        # not its decision
    bid = Bid(sender='robot2', id=3, stamp=stamp(1.0), auction=1, bid=0.25)
    assert adv.outgoing('robot2', 'bid', bid, 1.0).bid == pytest.approx(0.5)
    neg = Bid(sender='robot2', id=3, stamp=stamp(1.0), auction=1, bid=-40.0)
    assert adv.outgoing('robot2', 'bid', neg, 1.0).bid == pytest.approx(-20.0)


def test_reciprocity_moves_trust_to_the_colluder_and_keeps_the_sum():
    sched = faults.parse_faults({'faults': [
        {'selfish': 'robot1', 'strategy': 'reciprocity', 'colluder': 'robot2', 'from': 0, 'factor': 0.5}]}, AGENTS)
    adv = adversary.Adversaries(sched, Wire(AGENTS, {}), AGENTS)
    table = IdValArray(id='robot1', data=[IdVal(id='BASE', value=0.2), IdVal(id='robot2', value=0.1)])
    out = {e.id: e.value for e in adv.outgoing('robot1', 'TrustTable', table, 5.0).data}
    assert out['robot2'] == pytest.approx(0.2) and out['BASE'] == pytest.approx(0.1)
    assert sum(out.values()) == pytest.approx(0.3)


def test_withhold_drops_relays_of_agents_that_give_little_trust():
    sched = faults.parse_faults({'faults': [{'selfish': 'robot1', 'strategy': 'withhold', 'from': 0}]}, AGENTS)
    adv = adversary.Adversaries(sched, Wire(AGENTS, {}), AGENTS)
    adv.observe('robot1', 'TrustTable', IdValArray(id='robot2', data=[IdVal(id='robot1', value=0.05),
                                                                      IdVal(id='BASE', value=0.3)]))
    adv.observe('robot1', 'TrustTable', IdValArray(id='BASE', data=[IdVal(id='robot1', value=0.3),
                                                                    IdVal(id='robot2', value=0.1)]))
    assert adv.outgoing('robot1', 'state', state('robot2', 1.0, sender='robot1'), 1.0) is None
    kept = state('BASE', 1.0, sender='robot1')
    assert adv.outgoing('robot1', 'state', kept, 1.0) is kept
    own = state('robot1', 1.0)
    assert adv.outgoing('robot1', 'state', own, 1.0) is own
    assert adv.withheld == 1


def test_receiver_authority_replaces_a_claimed_authority(tmp_path):
    ctx, node = globalsync(tmp_path, codec='ros', auth=False, extra={'authority': 'receiver'})
    ctx.deliver('/robot2/pageranks', IdValArray(id='robot2', data=[IdVal(id='robot1', value=0.2)]))
    ctx.advance(1.0)
    ctx.deliver('/robot1/out/taskstatus', status('robot1', 3, 1.0, authority=1.0))
    ctx.advance(3.0)
    got = ctx.published('/robot2/in/taskstatus')
    assert len(got) == 1 and got[0].authority == pytest.approx(0.2)
    assert ctx.published('/BASE/in/taskstatus')[0].authority == 0.0     # BASE has no view of robot1 yet


@pytest.mark.parametrize('entry,text', [
    ({'intruder': [0, 0], 'from': 0}, 'position'),
    ({'intruder': [0, 0, 0], 'from': 0, 'period': 0}, 'period'),
    ({'selfish': 'robot7', 'strategy': 'claim', 'from': 0}, 'robot7'),
    ({'selfish': 'robot1', 'strategy': 'bribe', 'from': 0}, 'strategy'),
    ({'selfish': 'robot1', 'strategy': 'reciprocity', 'from': 0}, 'colluder'),
])
def test_bad_adversary_entries_name_themselves(entry, text):
    with pytest.raises(ParamError, match=text):
        faults.parse_faults({'faults': [entry]}, AGENTS)
