"""The matrix-backed relay choice (issue 10) makes exactly the choices of the pairwise loop.

``LoopTable`` is StateTable's list keeping and relay choice as they were before (a loop over every
neighbour and every known agent per call, swarm_main.state_sync at 29d92cd). Random sequences of
local updates, received states, received timestamp lists (replacing, growing and shrinking, with
and without the stamps timeout) and sends drive both tables; every call must return the same, and
the lists each believes its neighbours hold must agree.
"""
import dataclasses
import math

from hypothesis import HealthCheck, given, settings, strategies as st

from swarm_main.state_sync import State, StateTable


class LoopTable(object):
    """The reference: only what the relay choice depends on (rewards are not compared here)."""

    def __init__(self, self_id, relay_threshold, stamps_timeout=None):
        self.self_id, self.relay_threshold, self.stamps_timeout = self_id, relay_threshold, stamps_timeout
        self._states, self._neighbour_stamps, self._stamps_received = {}, {}, {}

    def update_local(self, state):
        self._states[self.self_id] = dataclasses.replace(state, sender=self.self_id)

    def receive(self, state, now):
        if state.id == self.self_id or state.sender == self.self_id:
            return None
        known = self._states.get(state.id)
        if known is None or state.stamp > known.stamp:
            self._states[state.id] = state
        their = self._neighbour_stamps.get(state.sender)
        if their is not None and their.get(state.id, -math.inf) < state.stamp:
            their[state.id] = state.stamp
        return state.sender

    def receive_stamps(self, sender, stamps, now=None):
        if sender == self.self_id:
            return
        self._neighbour_stamps[sender] = {agent: float(stamp) for agent, stamp in stamps.items()}
        self._stamps_received[sender] = None if now is None else float(now)

    def stamps(self):
        return {agent: state.stamp for agent, state in self._states.items()}

    def next_outgoing(self, now):
        self._forget_old_lists(now)
        best_x, best_diff = None, None
        for neighbour, their in self._neighbour_stamps.items():
            for x, ours in self._states.items():
                diff = self._stamp_gap(neighbour, their, x, ours)
                if diff is None:
                    continue
                if best_x is None or diff > best_diff or (diff == best_diff and x < best_x):
                    best_x, best_diff = x, diff
        if best_x is None:
            return self._states.get(self.self_id)
        ours = self._states[best_x]
        for neighbour, their in self._neighbour_stamps.items():
            if self._stamp_gap(neighbour, their, best_x, ours) is not None:
                their[best_x] = ours.stamp
        return dataclasses.replace(ours, sender=self.self_id)

    def _stamp_gap(self, neighbour, their, x, ours):
        if x == neighbour:
            return None
        theirs = their.get(x)
        diff = math.inf if theirs is None else ours.stamp - theirs
        return diff if diff > self.relay_threshold else None

    def _forget_old_lists(self, now):
        if self.stamps_timeout is None:
            return
        for neighbour, received in list(self._stamps_received.items()):
            if received is not None and float(now) - received > self.stamps_timeout:
                del self._neighbour_stamps[neighbour]
                del self._stamps_received[neighbour]


AGENTS = ['BASE', 'r1', 'r10', 'r2', 'r3', 'r4', 'r5', 'r6']   # r1 is self; r10 < r2 as strings
# Whole and half seconds make equal gaps (ties) common; other floats make them rare.
stamp = st.one_of(st.integers(0, 30).map(float), st.sampled_from([0.5, 2.5, 7.5]), st.floats(0.0, 40.0))
agent = st.sampled_from(AGENTS)
operation = st.one_of(
    st.tuples(st.just('local'), stamp),
    st.tuples(st.just('state'), agent, agent, stamp),                  # id, sender, stamp
    st.tuples(st.just('stamps'), agent, st.dictionaries(agent, stamp, max_size=8)),
    st.tuples(st.just('send'),),
    st.tuples(st.just('wait'), st.floats(0.0, 4.0)))


def make_state(agent_id, stamp_value, sender):
    return State(agent_id, stamp_value, 80, (1.0, 2.0, 3.0), (0.0, 0.0, 0.0), -1, sender)


def neighbour_lists(old, new):
    out_old = {n: {x: v for x, v in their.items() if x != n} for n, their in old._neighbour_stamps.items()}
    out_new = {n: new.neighbour_stamps(n) for n in old._neighbour_stamps}
    return out_old, out_new


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from([0.0, 1.0, 2.0, 2.5]), st.one_of(st.none(), st.sampled_from([3.0, 5.0])),
       st.lists(operation, max_size=120))
def test_matrix_relay_choice_equals_the_pairwise_loop(threshold, timeout, ops):
    new = StateTable('r1', threshold, 0.75, stamps_timeout=timeout)
    old = LoopTable('r1', threshold, stamps_timeout=timeout)
    now = 0.0
    for op in ops:
        if op[0] == 'local':
            s = make_state('r1', op[1], 'r1')
            new.update_local(s)
            old.update_local(s)
        elif op[0] == 'state':
            s = make_state(op[1], op[3], op[2])
            got = new.receive(s, now)
            assert (got and got[0]) == old.receive(s, now) or (got is None and old.receive(s, now) is None)
        elif op[0] == 'stamps':
            new.receive_stamps(op[1], op[2], now)
            old.receive_stamps(op[1], op[2], now)
        elif op[0] == 'send':
            assert new.next_outgoing(now) == old.next_outgoing(now)
        else:
            now += op[1]
        assert new.stamps() == old.stamps()
    a, b = neighbour_lists(old, new)
    assert a == b
    assert set(new._row) == set(old._neighbour_stamps)
    # Drain: keep sending until both have nothing left to relay.
    for _ in range(len(AGENTS) + 2):
        assert new.next_outgoing(now) == old.next_outgoing(now)


def test_many_agents_relay_largest_gap_then_smallest_id():
    # A 101-agent table: the choice over a full matrix, and every neighbour served by one relay.
    names = ['BASE'] + ['robot%d' % i for i in range(1, 101)]
    new, old = StateTable('robot1', 2.0, 0.75), LoopTable('robot1', 2.0)
    for t in (new, old):
        t.update_local(make_state('robot1', 100.0, 'robot1'))
        for i, a in enumerate(names):
            if a != 'robot1':
                t.receive(make_state(a, 50.0 + i % 7, a), 100.0)
        for i, n in enumerate(names[2:]):
            t.receive_stamps(n, {a: 40.0 + (i * j) % 11 for j, a in enumerate(names)}, 100.0)
    sent = []
    for _ in range(110):
        a, b = new.next_outgoing(100.0), old.next_outgoing(100.0)
        assert a == b
        sent.append(a.id)
    assert len(set(sent)) > 50 and sent[-1] == 'robot1'   # relays first, then our own state


def test_a_neighbour_is_never_sent_its_own_state():
    # r2 lists no stamp for itself and is our only neighbour: it is the authority on its own
    # state, so we send ours, not r2's (the matrix keeps r2's own entry out of the choice).
    for t in (StateTable('r1', 1.0, 0.75), LoopTable('r1', 1.0)):
        t.update_local(make_state('r1', 10.0, 'r1'))
        t.receive(make_state('r2', 5.0, 'r2'), 10.0)
        t.receive_stamps('r2', {'r1': 10.0}, 10.0)
        assert t.next_outgoing(10.0).id == 'r1'
        t.receive_stamps('r3', {'r1': 10.0, 'r2': 1.0}, 10.0)   # r3 is behind on r2: relay it
        assert t.next_outgoing(10.0).id == 'r2'
        assert t.next_outgoing(10.0).id == 'r1'


def test_changed_states_gives_each_new_state_once():
    t = StateTable('r1', 1.0, 0.75)
    t.update_local(make_state('r1', 10.0, 'r1'))
    t.receive(make_state('r2', 5.0, 'r2'), 10.0)
    assert [s.id for s in t.changed_states()] == ['r1', 'r2']
    assert t.changed_states() == []
    t.receive(make_state('r2', 4.0, 'r3'), 11.0)      # older: not stored, nothing new
    t.receive(make_state('r3', 6.0, 'r3'), 11.0)
    t.update_local(make_state('r1', 11.0, 'r1'))
    assert [(s.id, s.stamp) for s in t.changed_states()] == [('r1', 11.0), ('r3', 6.0)]
    assert [s.id for s in t.states()] == ['r1', 'r2', 'r3']   # states() is unchanged: all of them
