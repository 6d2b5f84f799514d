"""Owner liveness (task_allocation.liveness), the release of a lost owner's tasks
(arbitration.Arbiter orphan_release) and the authority node with recovery on."""
from adaptive_autonomy.msg import IdVal, IdValArray, TaskStatus
from swarm_runtime.convert import stamp
from task_allocation.arbitration import Arbiter
from task_allocation.liveness import OwnerLiveness
from task_allocation.status import ASSIGNED, RELEASED, RELEASE_NOT_BY_OWNER, StatusRecord, check_status
from unit.nodectx import make
from unit.swarm_main.test_nodes import state

KNOWN = {'BASE', 'robot1', 'robot2', 'robot3'}

def watch(**kw):
    args = dict(timeout=30.0, contact_window=10.0, settle=10.0, start=0.0)
    args.update(kw)
    return OwnerLiveness('BASE', **args)

def run(live, states, until, step=1.0):
    """Feed (time, agent, stamp) states and call update once a second; -> {t: lost owners}."""
    out, t, pending = {}, 0.0, sorted(states)
    while t <= until + 1e-9:
        while pending and pending[0][0] <= t:
            _, agent, st = pending.pop(0)
            live.heard(agent, st, t)
        live.update(t)
        out[t] = live.lost_owners(['robot1', 'robot2'], t)
        t += step
    return out

def test_an_owner_silent_longer_than_the_timeout_is_lost_while_others_are_heard():
    # robot1 speaks every second for ever; robot2's last state is stamped 40 (heard at 41).
    states = [(t, 'robot1', t) for t in range(0, 101)] + [(t + 1, 'robot2', t) for t in range(0, 41)]
    lost = run(watch(), states, 100)
    # contact since 0, settled at 10; robot2 silent when now - 40 > 30: first at 71.
    assert lost[70] == [] and lost[71] == ['robot2'] and lost[100] == ['robot2']
    assert all(lost[t] == [] for t in range(0, 71))

def test_an_agent_never_heard_is_timed_from_the_start():
    lost = run(watch(start=5.0), [(t, 'robot1', t) for t in range(0, 60)], 40)
    assert lost[35] == [] and lost[36] == ['robot2']

def test_no_release_while_this_agent_hears_nobody_own_blackout():
    # Nothing heard from 50 to 200 (the agent's own modem is quiet): every owner silent, no release.
    states = [(t, a, t) for t in range(0, 51) for a in ('robot1', 'robot2')]
    states += [(t, a, t) for t in range(200, 260) for a in ('robot1', 'robot2')]
    lost = run(watch(), states, 259)
    assert all(v == [] for v in lost.values())

def test_after_a_blackout_the_settle_time_keeps_late_owners():
    # Every link dark 50-150; robot1 heard again from 150, robot2 only from 155 (stamp 155).
    states = [(t, a, t) for t in range(0, 51) for a in ('robot1', 'robot2')]
    states += [(t, 'robot1', t) for t in range(150, 200)] + [(t, 'robot2', t) for t in range(155, 200)]
    lost = run(watch(), states, 199)
    assert all(v == [] for v in lost.values())
    # Without the settle time robot2 would have been released at 150.
    lost = run(watch(settle=0.0), states, 199)
    assert lost[150] == ['robot2'] and lost[155] == []

def test_a_state_from_the_future_counts_as_now():
    live = watch()
    live.heard('robot2', 1e9, 10.0)
    assert live.age('robot2', 10.0) == 0.0 and live.age('robot2', 50.0) == 40.0

def decision(task, owner, decider, authority, t):
    return StatusRecord(task, ASSIGNED, decider, owner, authority, 1.0, t)

def test_release_of_a_lost_owners_tasks_passes_the_authority_check():
    a = Arbiter('robot1', orphan_release=True)
    a.receive(decision(1, 'robot2', 'robot1', 0.2, 10.0))     # robot1 decided it
    a.receive(decision(2, 'robot2', 'BASE', 0.5, 10.0))       # BASE decided it, higher authority
    a.receive(decision(3, 'robot2', 'robot2', 0.9, 10.0))     # the lost robot decided it itself
    a.receive(decision(4, 'robot3', 'robot1', 0.2, 10.0))     # someone else's task
    out = a.release_lost('robot2', 0.3, 50.0)
    assert [(r.task, r.status, r.sender, r.owner) for r in out.changes] == [
        (1, RELEASED, 'robot1', 'robot2'), (3, RELEASED, 'robot1', 'robot2')]
    assert a.owner(2) == 'robot2' and a.owner(1) is None and a.owner(4) == 'robot3'
    # BASE's own release of task 2 passes at robot1 (BASE decided it)
    a.receive(StatusRecord(2, RELEASED, 'BASE', 'robot2', 0.5, 0.0, 51.0))
    assert a.owner(2) is None
    # an older decision arriving later is stale; a new one after the release is accepted
    assert a.receive(decision(1, 'robot2', 'BASE', 0.9, 40.0)).changes == ()
    assert a.receive(decision(1, 'robot3', 'robot1', 0.2, 60.0)).changes
    assert a.owner(1) == 'robot3'

def test_without_recovery_a_release_by_another_agent_is_refused():
    rec = StatusRecord(1, RELEASED, 'BASE', 'robot2', 0.5, 0.0, 51.0)
    assert check_status(rec, KNOWN) == (False, RELEASE_NOT_BY_OWNER)
    assert check_status(rec, KNOWN, orphan_release=True) == (True, '')
    a = Arbiter('robot1')
    a.receive(decision(1, 'robot2', 'BASE', 0.5, 10.0))
    assert a.release_lost('robot2', 0.9, 50.0).changes == () and a.receive(rec).changes == ()
    assert a.owner(1) == 'robot2'

def test_a_release_older_than_the_decision_or_from_a_lower_authority_is_refused():
    a = Arbiter('robot3', orphan_release=True)
    a.receive(decision(1, 'robot2', 'BASE', 0.5, 10.0))
    assert a.receive(StatusRecord(1, RELEASED, 'robot1', 'robot2', 0.9, 0.0, 5.0)).changes == ()
    assert a.receive(StatusRecord(1, RELEASED, 'robot1', 'robot2', 0.4, 0.0, 50.0)).changes == ()
    assert a.receive(StatusRecord(1, RELEASED, 'robot1', 'robot2', 0.6, 0.0, 50.0)).changes
    assert a.owner(1) is None

def test_a_decision_by_a_silent_decider_does_not_block_the_release():
    # Two robots lost: robot2 (0.5) decided task 1 for robot3; BASE (0.3) may release it only
    # because its liveness finds the decider silent too (Test 4, task 200, seeds 3 and 14).
    silent = {'robot2', 'robot3'}
    blocked = Arbiter('BASE', orphan_release=True)
    blocked.receive(decision(1, 'robot3', 'robot2', 0.5, 10.0))
    assert blocked.receive(StatusRecord(1, RELEASED, 'BASE', 'robot3', 0.3, 0.0, 200.0)).changes == ()
    a = Arbiter('BASE', orphan_release=True, decider_silent=lambda agent: agent in silent)
    a.receive(decision(1, 'robot3', 'robot2', 0.5, 10.0))
    assert a.receive(StatusRecord(1, RELEASED, 'BASE', 'robot3', 0.3, 0.0, 200.0)).changes
    assert a.owner(1) is None
    # A live decider's decision still needs the higher authority.
    silent.discard('robot2')
    b = Arbiter('BASE', orphan_release=True, decider_silent=lambda agent: agent in silent)
    b.receive(decision(2, 'robot3', 'robot2', 0.5, 10.0))
    assert b.receive(StatusRecord(2, RELEASED, 'BASE', 'robot3', 0.3, 0.0, 200.0)).changes == ()


def test_authority_node_releases_a_task_decided_by_another_silent_robot():
    ctx, node = make('authority', agent='BASE', params=RECOVERY,
                     private={'owner_timeout': 30.0, 'contact_window': 10.0, 'contact_settle': 10.0})
    ctx.deliver('pageranks', IdValArray(data=[IdVal(id='BASE', value=0.1)]))
    ctx.deliver('in/taskstatus', TaskStatus(id=7, status=ASSIGNED, sender='robot2', owner='robot3',
                                            authority=0.3, bid=1.0, stamp=stamp(0.0)))
    for t in range(0, 60):
        ctx.deliver('states', state('robot1', float(t)))
        if t <= 10:
            ctx.deliver('states', state('robot2', float(t)))
            ctx.deliver('states', state('robot3', float(t)))
        ctx.advance(1.0)
    assert (7, RELEASED, 'BASE', 'robot3') in statuses(ctx) and node.core.owner(7) is None


# -- the authority node with recovery on

RECOVERY = {'/scenario/recovery': True}

def statuses(ctx, topic='out/taskstatus'):
    return [(m.id, m.status, m.sender, m.owner) for m in ctx.published(topic)]

def test_authority_node_releases_a_silent_owners_tasks_after_the_timeout():
    ctx, node = make('authority', agent='BASE', params=RECOVERY,
                     private={'owner_timeout': 30.0, 'contact_window': 10.0, 'contact_settle': 10.0})
    ctx.deliver('pageranks', IdValArray(data=[IdVal(id='BASE', value=0.4)]))
    ctx.deliver('in/taskstatus', TaskStatus(id=7, status=ASSIGNED, sender='robot1', owner='robot2',
                                            authority=0.3, bid=1.0, stamp=stamp(0.0)))
    for t in range(0, 60):
        ctx.deliver('states', state('robot1', float(t)))
        if t <= 10:
            ctx.deliver('states', state('robot2', float(t)))
        ctx.advance(1.0)
    released = [s for s in statuses(ctx) if s[1] == RELEASED]
    assert released[:1] == [(7, RELEASED, 'BASE', 'robot2')]
    # robot2's last stamp 10, timeout 30: released at the first check after 40 s
    first = [t for t, topic, m in ctx.publications if topic.endswith('out/taskstatus') and m.status == RELEASED][0]
    assert 40.0 < first <= 41.0 + 1e-9

def test_authority_node_with_recovery_off_never_releases_and_drops_orphan_releases():
    ctx, node = make('authority', agent='BASE')
    assert 'states' not in [t.split('/')[-1] for t in ctx.subscriptions]
    ctx.deliver('in/taskstatus', TaskStatus(id=7, status=ASSIGNED, sender='robot1', owner='robot2',
                                            authority=0.3, bid=1.0, stamp=stamp(0.0)))
    ctx.deliver('in/taskstatus', TaskStatus(id=7, status=RELEASED, sender='robot1', owner='robot2',
                                            authority=0.3, bid=0.0, stamp=stamp(5.0)))
    ctx.advance(100.0)
    assert not [s for s in statuses(ctx) if s[1] == RELEASED] and node.core.owner(7) == 'robot2'

def test_authority_node_in_its_own_blackout_releases_nothing():
    ctx, node = make('authority', agent='BASE', params=RECOVERY)
    ctx.deliver('pageranks', IdValArray(data=[IdVal(id='BASE', value=0.9)]))
    ctx.deliver('in/taskstatus', TaskStatus(id=7, status=ASSIGNED, sender='BASE', owner='robot2',
                                            authority=0.9, bid=1.0, stamp=stamp(0.0)))
    for t in range(0, 20):                       # every state until 20, then silence for 200 s
        ctx.deliver('states', state('robot1', float(t)))
        ctx.deliver('states', state('robot2', float(t)))
        ctx.advance(1.0)
    ctx.advance(200.0)
    assert not [s for s in statuses(ctx) if s[1] == RELEASED] and node.core.owner(7) == 'robot2'
