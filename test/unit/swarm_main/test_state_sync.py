"""State synchronisation: state table, timestamp lists, relay rule, rewards (7.2, B.1.5)."""
import math

import pytest

from pagerank_trust.reward import reward
from swarm_runtime.params import ParamError
from swarm_main.state_sync import State, StateTable, validate_state

K = 0.75


def state(agent, stamp, sender=None, battery=90, task=-1):
    return State(agent, stamp, battery, (1.0, 2.0, 3.0), (0.0, 0.0, 0.0), task,
                 agent if sender is None else sender)


def table(threshold=1.0, **kw):
    t = StateTable('r1', threshold, K, **kw)
    t.update_local(state('r1', 100.0))
    return t


# -- State ------------------------------------------------------------------------------------

def test_state_normalises_coordinates_and_checks_length():
    s = State('r1', 1, 50, [1, 2, 3], (4, 5, 6), 2, 'r1')
    assert s.pos == (1.0, 2.0, 3.0) and s.stamp == 1.0
    with pytest.raises(ValueError, match=r'State.pos must have 3 coordinates, got \(1.0, 2.0\)'):
        State('r1', 1.0, 50, (1.0, 2.0), (0.0, 0.0, 0.0), -1, 'r1')


# -- local state and outputs ------------------------------------------------------------------

def test_local_state_goes_out_when_no_neighbour_lists():
    t = table()
    out = t.next_outgoing(100.0)
    assert out == state('r1', 100.0)
    assert out.sender == 'r1'


def test_nothing_to_send_before_local_state():
    assert StateTable('r1', 1.0, K).next_outgoing(0.0) is None


def test_update_local_rejects_other_id():
    with pytest.raises(ValueError, match="update_local: state id 'r2' is not self_id 'r1'"):
        StateTable('r1', 1.0, K).update_local(state('r2', 0.0))


def test_update_local_stamps_sender_as_self():
    t = StateTable('r1', 1.0, K)
    t.update_local(state('r1', 5.0, sender=''))
    assert t.state('r1').sender == 'r1'


def test_stamps_and_states_include_self_sorted():
    t = table()
    t.receive(state('r3', 95.0), 100.0)
    t.receive(state('r2', 99.0), 100.0)
    assert t.stamps() == {'r1': 100.0, 'r2': 99.0, 'r3': 95.0}
    assert [s.id for s in t.states()] == ['r1', 'r2', 'r3']


def test_states_max_age_and_age():
    t = table()
    t.receive(state('r2', 90.0), 100.0)
    assert t.age('r2', 100.0) == 10.0
    assert t.age('nobody', 100.0) == math.inf
    assert [s.id for s in t.states(100.0, max_age=10.0)] == ['r1', 'r2']  # inclusive
    assert [s.id for s in t.states(100.0, max_age=9.9)] == ['r1']
    with pytest.raises(ValueError, match='states: max_age needs now'):
        t.states(max_age=5.0)


# -- receiving states and rewards -------------------------------------------------------------

def test_reward_first_knowledge_uses_infinite_dt_old():
    t = table()
    # dt_now = 1 s -> 0.5, dt_old = inf -> 1: 0.25 - 0.375 + 0.75
    assert t.receive(state('r2', 99.0), 100.0) == ('r2', pytest.approx(0.625))


def test_reward_goes_to_sender_of_relayed_state():
    t = table()
    t.receive(state('r3', 90.0), 95.0)
    # r2 relays r3's state stamped 93: dt_now = 7, dt_old = 3.
    sender, value = t.receive(state('r3', 93.0, sender='r2'), 100.0)
    assert sender == 'r2'
    assert value == pytest.approx(0.25 * 0.75 - 0.75 * 7 / 8 + 0.75)


def test_reward_cases_in_thesis_order():
    t = table()
    t.receive(state('r3', 0.0), 0.0)
    t.receive(state('r4', 0.0), 0.0)
    fresh_new = t.receive(state('r2', 1000.0), 1000.0)[1]         # unknown before, fresh
    fresh_dup = t.receive(state('r2', 1000.0), 1000.0)[1]         # same stamp again, fresh
    old_new = t.receive(state('r3', 500.0), 1e9)[1]              # 500 s newer, very old
    old_dup = t.receive(state('r4', 0.0), 1e9)[1]                # nothing new, very old
    assert fresh_new == pytest.approx(1.0)
    assert fresh_dup == pytest.approx(K)
    assert old_new == pytest.approx(1 - K, abs=1e-3)
    assert old_dup == pytest.approx(0.0, abs=1e-6)


def test_older_state_does_not_overwrite_newer_but_is_rewarded_as_not_useful():
    t = table()
    t.receive(state('r2', 99.0, battery=50), 100.0)
    sender, value = t.receive(state('r2', 95.0, sender='r3', battery=10), 100.0)
    assert t.state('r2').battery == 50 and t.state('r2').stamp == 99.0
    assert (sender, value) == ('r3', pytest.approx(reward(5.0, 0.0, K)))


def test_newer_state_replaces_older():
    t = table()
    t.receive(state('r2', 90.0, battery=50), 100.0)
    t.receive(state('r2', 95.0, battery=40, sender='r3'), 100.0)
    assert t.state('r2').battery == 40


def test_states_about_self_and_own_echo_ignored():
    t = table()
    assert t.receive(state('r1', 200.0, sender='r2'), 200.0) is None
    assert t.state('r1').stamp == 100.0
    assert t.receive(state('r2', 200.0, sender='r1'), 200.0) is None
    assert t.state('r2') is None


# -- relay rule -------------------------------------------------------------------------------

def test_relay_only_beyond_threshold():
    t = table(threshold=5.0)
    t.receive(state('r3', 98.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 93.0})  # exactly 5 s behind
    assert t.next_outgoing(100.0).id == 'r1'
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 92.9})
    out = t.next_outgoing(100.0)
    assert out.id == 'r3' and out.stamp == 98.0 and out.sender == 'r1'


def test_relay_largest_age_difference_first_then_local():
    t = table(threshold=1.0)
    for agent, stamp in (('r3', 99.0), ('r4', 99.0), ('r5', 99.0)):
        t.receive(state(agent, stamp), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 90.0, 'r4': 97.0, 'r5': 80.0})
    order = [t.next_outgoing(100.0).id for _ in range(4)]
    assert order == ['r5', 'r3', 'r4', 'r1']


def test_missing_entry_counts_as_largest_difference():
    t = table()
    t.receive(state('r3', 99.0), 100.0)
    t.receive(state('r4', 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 10.0})
    assert [t.next_outgoing(100.0).id for _ in range(3)] == ['r4', 'r3', 'r1']


def test_tie_break_by_agent_id():
    t = table()
    for agent in ('r5', 'r3', 'r4'):
        t.receive(state(agent, 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 90.0, 'r4': 90.0, 'r5': 90.0})
    assert [t.next_outgoing(100.0).id for _ in range(3)] == ['r3', 'r4', 'r5']


def test_relay_over_all_neighbours_and_broadcast_serves_all():
    t = table()
    t.receive(state('r4', 99.0), 100.0)
    t.receive(state('r5', 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r4': 95.0, 'r5': 80.0})
    t.receive_stamps('r3', {'r1': 100.0, 'r3': 100.0, 'r4': 50.0, 'r5': 90.0})
    # r4 is 49 s behind at r3, the largest gap; the broadcast relay also brings r2 up to date.
    assert [t.next_outgoing(100.0).id for _ in range(3)] == ['r4', 'r5', 'r1']


def test_relay_repeated_after_neighbour_reports_again():
    t = table()
    t.receive(state('r3', 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 90.0})
    assert t.next_outgoing(100.0).id == 'r3'
    assert t.next_outgoing(100.0).id == 'r1'
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 90.0})  # it did not get it
    assert t.next_outgoing(101.0).id == 'r3'


def test_own_state_relayed_when_neighbour_is_behind_on_us():
    t = table()
    t.receive(state('r3', 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 50.0, 'r2': 100.0, 'r3': 90.0})
    assert [t.next_outgoing(100.0).id for _ in range(2)] == ['r1', 'r3']


def test_neighbours_own_entry_never_relayed_to_it():
    t = table()
    t.receive(state('r2', 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0})   # lists no r2, but r2 knows its own state
    assert t.next_outgoing(100.0).id == 'r1'


def test_state_from_neighbour_is_not_relayed_back_to_it():
    t = table()
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0, 'r3': 50.0})
    t.receive(state('r3', 99.0, sender='r2'), 100.0)
    assert t.next_outgoing(100.0).id == 'r1'


def test_own_stamp_list_echo_ignored():
    t = table()
    t.receive_stamps('r1', {})
    assert t.next_outgoing(100.0).id == 'r1'


def test_stamps_timeout_forgets_departed_neighbour():
    t = table(stamps_timeout=10.0)
    t.receive(state('r3', 99.0), 100.0)
    t.receive_stamps('r2', {'r1': 100.0, 'r2': 100.0}, now=100.0)
    t.receive_stamps('r4', {'r1': 100.0, 'r4': 100.0}, now=100.0)
    assert t.next_outgoing(110.0).id == 'r3'            # at the timeout: still relayed
    assert t.next_outgoing(110.1).id == 'r1'            # both lists forgotten
    with pytest.raises(ValueError, match='receive_stamps: now is required when stamps_timeout is set'):
        t.receive_stamps('r2', {})                      # now required with a timeout


@pytest.mark.parametrize('args,name', [(('r1', -1.0, K), 'relay_threshold'),
                                       (('r1', 1.0, 0.5), 'K')])
def test_bad_parameters_named(args, name):
    with pytest.raises(ParamError, match=name):
        StateTable(*args)


# -- validation of received states ------------------------------------------------------------

@pytest.mark.parametrize('bad,reason', [
    (State('', 1.0, 1, (0, 0, 0), (0, 0, 0), -1, 'r2'), 'empty id'),
    (State('r2', 1.0, 1, (0, 0, 0), (0, 0, 0), -1, ''), 'empty sender'),
    (State('rX', 1.0, 1, (0, 0, 0), (0, 0, 0), -1, 'r2'), 'unknown id'),
    (State('r2', 1.0, 1, (0, 0, 0), (0, 0, 0), -1, 'rX'), 'unknown sender'),
    (State('r2', math.nan, 1, (0, 0, 0), (0, 0, 0), -1, 'r2'), 'bad stamp'),
    (State('r2', -1.0, 1, (0, 0, 0), (0, 0, 0), -1, 'r2'), 'bad stamp'),
    (State('r2', 1e6, 1, (0, 0, 0), (0, 0, 0), -1, 'r2'), 'stamp in the future'),
    (State('r2', 1.0, 1, (0, math.inf, 0), (0, 0, 0), -1, 'r2'), 'non-finite position'),
    (State('r2', 1.0, 1, (0, 0, 0), (0, 0, math.nan), -1, 'r2'), 'non-finite position'),
])
def test_validate_state_rejects(bad, reason):
    assert validate_state(bad, known_agents={'r1', 'r2', 'r3'}, now=100.0) == (False, reason)


def test_validate_state_accepts_good():
    assert validate_state(state('r2', 99.0), known_agents={'r1', 'r2'}, now=100.0) == (True, '')
