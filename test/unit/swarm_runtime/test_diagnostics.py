"""Every node's /diagnostics status (swarm_runtime.diagnostics): levels, drops per reason, contact,
globalsync's links, and the batch runner's determinism with it."""
import rosbag

from swarm_runtime import diagnostics
from swarm_runtime.diagnostics import ERROR, OK, WARN, level_of
from swarm_runtime.fake_runtime import config
from unit.nodectx import make

DIAG = {'/scenario/diagnostics/' + k: v for k, v in config('diagnostics.yaml').items()}


def test_levels():
    # listens, never heard, not yet timed out: OK; drops grew: WARN
    assert level_of(0, 0, True, None, 0.0, 4.9, 5.0)[0] == OK
    assert level_of(3, 1, True, 4.0, 0.0, 6.0, 5.0) == (WARN, '2 messages dropped since the last report (3 in all)')
    # silent for the contact timeout: ERROR, whatever the drops
    assert level_of(3, 1, True, None, 0.0, 5.0, 5.0)[0] == ERROR
    assert level_of(0, 0, True, 10.0, 0.0, 15.0, 5.0) == (ERROR, 'heard from no agent for 5.0 s')
    assert level_of(0, 0, True, 10.0, 0.0, 14.9, 5.0)[0] == OK
    # a node that hears no agent (the simulator) is never ERROR for it
    assert level_of(0, 0, False, None, 0.0, 1000.0, 5.0)[0] == OK


def diag_node(node, agent='robot1', params=None):
    """(ctx, node) with diagnostics attached as the runtimes do it."""
    from unit.nodectx import LAUNCH_CONFIG, GLOBAL_NODES, scenario_params
    from swarm_runtime.fake_runtime import FakeContext
    from swarm_runtime.node_table import node_class
    ns = '' if node in GLOBAL_NODES else agent
    ctx = FakeContext(node, ns, scenario_params(3))
    if ns:
        ctx.set_params({'/%s/agent_name' % agent: agent})
    for f in LAUNCH_CONFIG[node]:
        ctx.set_params(config(f))
    ctx.set_params(dict(DIAG, **(params or {})), private=False)
    diagnostics.attach(ctx)
    instance = node_class(node)(ctx)
    assert diagnostics.start(ctx, instance)
    return ctx, instance


def statuses(ctx):
    out = []
    for array in ctx.published('/diagnostics'):
        assert len(array.status) == 1
        out.append(array.status[0])
    return out


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_trust_ok_warn_error():
    from adaptive_autonomy.msg import IdVal, IdValArray
    ctx, _ = diag_node('trust')
    period = DIAG['/scenario/diagnostics/period']
    timeout = DIAG['/scenario/diagnostics/contact_timeout']
    table = IdValArray(id='robot2', data=[IdVal(id='robot1', value=0.5)])
    # every period: a valid trust table from robot2 -> OK, heard 0.5 s before the report
    for _ in range(3):
        ctx.advance(period - 0.5)
        ctx.deliver('in/TrustTable', table)
        ctx.advance(0.5)
    s = statuses(ctx)
    assert [x.level for x in s] == [OK, OK, OK]
    assert s[-1].name == '/robot1/trust' and s[-1].hardware_id == 'robot1'
    assert values(s[-1])['heard'] == '0.5' and values(s[-1])['dropped'] == '0'
    # bad rewards are dropped and counted per reason -> WARN once, then OK again
    ctx.deliver('reward', IdVal(id='nobody', value=1.0))
    ctx.deliver('reward', IdVal(id='nobody', value=1.0))
    ctx.advance(period - 0.5)
    ctx.deliver('in/TrustTable', table)
    ctx.advance(0.5)
    s = statuses(ctx)
    assert s[-1].level == WARN and values(s[-1])['dropped: bad reward'] == '2'
    ctx.advance(period - 0.5)
    ctx.deliver('in/TrustTable', table)
    ctx.advance(0.5)
    assert statuses(ctx)[-1].level == OK and values(statuses(ctx)[-1])['dropped'] == '2'
    # a message it drops is no contact: from now on only bad tables arrive
    bad = IdValArray()
    bad.id = 'stranger'
    for _ in range(int(timeout / 1.0) + 1):
        ctx.deliver('in/TrustTable', bad)
        ctx.advance(1.0)
    s = statuses(ctx)
    assert s[-1].level == ERROR and s[-1].message.startswith('heard from no agent for')
    bad_tables = [int(v) for k, v in values(s[-1]).items() if k.startswith('dropped: TrustTable: ')]
    assert len(bad_tables) == 1 and int(values(s[-1])['dropped']) == 2 + bad_tables[0] >= 2 + int(timeout)


def test_never_heard_is_an_error_after_the_timeout_only():
    ctx, _ = diag_node('statemessagemanagement')
    timeout = DIAG['/scenario/diagnostics/contact_timeout']
    ctx.advance(timeout * 3)
    levels = [(round(a.header.stamp.to_sec(), 6), a.status[0].level) for a in ctx.published('/diagnostics')]
    assert levels and all(lvl == (ERROR if t >= timeout else OK) for t, lvl in levels)
    assert values(statuses(ctx)[-1])['heard'] == 'never'


def test_a_node_that_hears_no_agent_is_ok():
    ctx, _ = diag_node('vehicle_simulator')
    ctx.advance(60.0)
    s = statuses(ctx)
    assert s and all(x.level == OK for x in s) and 'heard' not in values(s[-1])
    assert s[-1].hardware_id == 'swarm' and s[-1].name == '/vehicle_simulator'


def test_globalsync_reports_links_and_malformed():
    from adaptive_autonomy.msg import StateRelay
    from std_msgs.msg import String
    ctx, node = diag_node('globalsync', params={'/globalsync/fixed_positions': {
        'robot1': [0.0, 0.0, 0.0], 'robot2': [5.0, 0.0, 0.0], 'robot3': [100.0, 0.0, 0.0]}})
    ctx.deliver('/robot1/out/state', StateRelay(id='robot1'))
    ctx.deliver('/robot1/out/state', String(data='not a state'))      # wrong type: malformed
    ctx.advance(DIAG['/scenario/diagnostics/period'])
    s = statuses(ctx)[-1]
    v = values(s)
    assert s.level == WARN and v['dropped: malformed'] == '1'
    assert 'robot1->robot2 bps' in v and 'robot1->robot2 backlog' in v
    # test1 (nodectx's channel): unlimited everywhere
    assert v['robot1->robot2 bps'] == 'inf'


def test_globalsync_in_a_large_swarm_reports_the_links_in_sum():
    from adaptive_autonomy.msg import StateRelay
    ctx, node = diag_node('globalsync', params={'/globalsync/stats_all_links_up_to': 2})   # 4 agents > 2
    ctx.deliver('/robot1/out/state', StateRelay(id='robot1'))
    ctx.advance(DIAG['/scenario/diagnostics/period'])
    v = values(statuses(ctx)[-1])
    assert not any('->' in key for key in v)
    assert (v['links'], v['links with a backlog'], v['backlog'], v['largest backlog'], v['largest backlog link']) \
        == ('3', '0', '0', '0', '-')
    node.channel.stats[('robot1', 'robot2', 'state')].queued = 4    # as a full link would have it
    ctx.advance(DIAG['/scenario/diagnostics/period'])
    v = values(statuses(ctx)[-1])
    assert (v['links with a backlog'], v['backlog'], v['largest backlog link']) == ('1', '4', 'robot1->robot2')


def test_no_diagnostics_without_the_parameters():
    ctx, node = make('trust')
    diagnostics.attach(ctx)
    assert not diagnostics.start(ctx, node)
    ctx.advance(30.0)
    assert ctx.published('/diagnostics') == []


def batch_diagnostics(tmp_path, name):
    from swarm_runtime.batch.cli import scenario_values
    from swarm_runtime.batch.runner import BatchRun
    bag = str(tmp_path / name)
    args = scenario_values(['channel:=test2', 'agents:=2', 'duration:=21'])
    assert BatchRun(args, bag=bag, screen=open('/dev/null', 'w')).run() == 1   # stopped at duration, unverified
    with rosbag.Bag(bag) as b:
        return [(t.to_sec(), m.status[0].name, m.status[0].level, [(kv.key, kv.value) for kv in m.status[0].values])
                for _, m, t in b.read_messages(topics=['/diagnostics'])]


def test_batch_runs_publish_one_status_per_node_deterministically(tmp_path):
    first = batch_diagnostics(tmp_path, 'a.bag')
    assert first == batch_diagnostics(tmp_path, 'b.bag')
    names = {n for _, n, _, _ in first}
    assert '/globalsync' in names and '/robot1/trust' in names and '/BASE/monitor' in names
    assert '/clock' in names
    period = DIAG['/scenario/diagnostics/period']
    times = sorted({t for t, _, _, _ in first})
    assert times == [period * k for k in range(1, len(times) + 1)]
    per_time = {}
    for t, n, _, _ in first:
        per_time.setdefault(t, []).append(n)
    assert all(sorted(v) == sorted(names) for v in per_time.values())


def test_report_bytes_are_the_diagnostic_array_genpy_serialises():
    import io
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from swarm_runtime.convert import stamp
    report = {'level': WARN, 'name': '/robot1/trust', 'message': '2 messages dropped since the last report (5 in all)',
              'hardware_id': 'robot1', 'values': [('dropped', '5'), ('dropped: unknown sender', '5'),
                                                  ('heard', '0.25'), ('BASE->robot1 bps', '31.4 ü')]}
    status = DiagnosticStatus(level=report['level'], name=report['name'], message=report['message'],
                              hardware_id=report['hardware_id'],
                              values=[KeyValue(key=k, value=v) for k, v in report['values']])
    out = DiagnosticArray(status=[status])
    out.header.stamp = stamp(1234.5)
    buff = io.BytesIO()
    out.serialize(buff)
    assert diagnostics.report_bytes(report, 1234, 500000000) == buff.getvalue()
