"""The authority node's core: TaskStatus records through arbitration.Arbiter (thesis 7.4, B.2.6)."""
from dataclasses import replace

import pytest

from task_allocation.arbitration import NOTHING, TOO_MANY_TASKS, Arbiter
from task_allocation.status import (ASSIGNED, BAD_AUTHORITY, BAD_OWNER, BAD_SENDER, BAD_STATUS, COMPLETED,
                                    RELEASE_NOT_BY_OWNER, RELEASED, StatusRecord, apply_to_tasking,
                                    check_status)
from task_allocation.tasking import Tasking

AGENTS = {'BASE', 'robot1', 'robot2', 'robot3'}


def decision(task, decider, owner, authority, bid, stamp):
    return StatusRecord(task, ASSIGNED, decider, owner, authority, bid, stamp)


def test_check_status():
    good = decision(5, 'robot1', 'robot2', 0.3, 1.0, 2.0)
    assert check_status(good, AGENTS) == (True, '')
    assert check_status(replace(good, status='bogus'), AGENTS) == (False, BAD_STATUS)
    assert check_status(replace(good, sender='robot9'), AGENTS) == (False, BAD_SENDER)
    assert check_status(replace(good, owner=''), AGENTS) == (False, BAD_OWNER)
    assert check_status(replace(good, authority=-0.1), AGENTS) == (False, BAD_AUTHORITY)
    assert check_status(replace(good, authority=1.5), AGENTS) == (True, '')
    assert check_status(replace(good, authority=float('nan')), AGENTS) == (False, BAD_AUTHORITY)
    assert not check_status(replace(good, task=-1), AGENTS)[0]
    assert not check_status(replace(good, stamp=float('inf')), AGENTS)[0]
    release = StatusRecord(5, RELEASED, 'robot1', 'robot2', 0.0, 0.0, 3.0)
    assert check_status(release, AGENTS) == (False, RELEASE_NOT_BY_OWNER)


def test_local_suggestion_and_received_decision_follow_the_authority_rule():
    arb = Arbiter('robot1')
    out = arb.suggest(5, 'robot1', 0.2, 1.5, 10.0)
    assert out.changes == (decision(5, 'robot1', 'robot1', 0.2, 1.5, 10.0),) and out.conflicts == ()
    # Lower authority from robot2: rejected.
    assert arb.receive(decision(5, 'robot2', 'robot2', 0.1, 3.0, 11.0)) == NOTHING
    # Higher authority (BASE) with another owner: accepted, conflict with both sides.
    out = arb.receive(decision(5, 'BASE', 'robot3', 0.4, 2.0, 12.0))
    assert out.changes[0].owner == 'robot3'
    (c,) = out.conflicts
    assert (c.winner_owner, c.winner_decider, c.winner_authority, c.winner_bid) == ('robot3', 'BASE', 0.4, 2.0)
    assert (c.loser_owner, c.loser_decider, c.loser_authority, c.loser_bid) == ('robot1', 'robot1', 0.2, 1.5)
    assert c.agent == 'robot1' and c.task == 5
    assert arb.owner(5) == 'robot3'


def test_copies_of_a_decision_are_not_news():
    """Without this, two agents would echo a decision to each other forever (self-refresh)."""
    arb = Arbiter('robot1')
    d = decision(5, 'robot2', 'robot2', 0.3, 1.0, 10.0)
    assert arb.receive(d).changes == (d,)
    assert arb.receive(d) == NOTHING                        # same copy again
    assert arb.receive(replace(d, stamp=9.0, owner='robot3')) == NOTHING   # older copy
    newer = replace(d, stamp=11.0, owner='robot3')          # the decider changed its mind
    assert arb.receive(newer).changes == (newer,)


def test_completion_is_final_and_every_completer_is_passed_on_once():
    arb = Arbiter('robot1')
    arb.suggest(5, 'robot1', 0.2, 1.5, 10.0)
    out = arb.complete(5, 20.0)
    assert out.changes == (StatusRecord(5, COMPLETED, 'robot1', 'robot1', 0.0, 0.0, 20.0),)
    assert arb.complete(5, 21.0) == NOTHING
    assert arb.receive(decision(5, 'BASE', 'robot2', 0.9, 9.0, 30.0)) == NOTHING
    other = StatusRecord(5, COMPLETED, 'robot2', 'robot2', 0.0, 0.0, 25.0)
    assert arb.receive(other).changes == (other,)
    assert arb.receive(other) == NOTHING
    assert arb.completers(5) == ['robot1', 'robot2']
    assert arb.record(5).owner == 'robot1'                  # the first completer


def test_release_only_by_the_owner_and_stale_decisions_stay_out():
    arb = Arbiter('robot1')
    arb.receive(decision(5, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    assert arb.release(5, 11.0) == NOTHING                  # robot1 does not own it
    # A release from robot3, which is not the owner here: ignored.
    assert arb.receive(StatusRecord(5, RELEASED, 'robot3', 'robot3', 0.0, 0.0, 12.0)) == NOTHING
    rel = StatusRecord(5, RELEASED, 'robot2', 'robot2', 0.0, 0.0, 12.0)
    assert arb.receive(rel).changes == (rel,)
    assert arb.owner(5) is None and arb.record(5) == rel
    # A late copy of the old decision does not bring it back; a new decision is accepted, even
    # from lower authority (it is the first decision of a new market round).
    assert arb.receive(decision(5, 'BASE', 'robot2', 0.4, 1.0, 10.0)) == NOTHING
    new = decision(5, 'robot3', 'robot3', 0.1, 2.0, 15.0)
    assert arb.receive(new).changes == (new,)
    assert arb.receive(rel) == NOTHING


def test_own_release():
    arb = Arbiter('robot1')
    arb.suggest(5, 'robot1', 0.2, 1.5, 10.0)
    out = arb.release(5, 11.0)
    assert out.changes == (StatusRecord(5, RELEASED, 'robot1', 'robot1', 0.0, 0.0, 11.0),)
    assert arb.owner(5) is None


def test_round_robin_rebroadcast():
    arb = Arbiter('robot1')
    assert arb.next_rebroadcast() is None
    arb.receive(decision(7, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    arb.suggest(3, 'robot1', 0.2, 1.0, 10.0)
    arb.complete(3, 12.0)
    arb.receive(decision(9, 'BASE', 'robot3', 0.4, 1.0, 10.0))
    sent = [arb.next_rebroadcast() for _ in range(4)]
    assert [(r.task, r.status) for r in sent] == [(3, COMPLETED), (7, ASSIGNED), (9, ASSIGNED), (3, COMPLETED)]
    # A task added in the middle of a cycle comes up in order.
    arb.receive(decision(8, 'BASE', 'robot3', 0.4, 1.0, 10.0))
    assert [arb.next_rebroadcast().task for _ in range(3)] == [7, 8, 9]


def test_table_size_is_bounded():
    arb = Arbiter('robot1', max_tasks=2)
    arb.receive(decision(1, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    arb.receive(decision(2, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    with pytest.raises(ValueError, match=TOO_MANY_TASKS):
        arb.receive(decision(3, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    assert arb.receive(decision(2, 'BASE', 'robot3', 0.5, 1.0, 11.0)).changes   # known id: fine


def test_apply_to_tasking():
    t = Tasking()
    t.on_task(0, 0, [5], 1.0, True, None, 0.0)
    t.on_task(5, 0, [], 2.0, False, (1.0, 0.0, 0.0), 0.0)
    assert list(t.market()) == [5]
    apply_to_tasking(t, decision(5, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    assert t.owner(5) == 'robot2' and list(t.market()) == []
    apply_to_tasking(t, StatusRecord(5, RELEASED, 'robot2', 'robot2', 0.0, 0.0, 11.0))
    assert list(t.market()) == [5]
    apply_to_tasking(t, StatusRecord(5, COMPLETED, 'robot3', 'robot3', 0.0, 0.0, 12.0))
    assert t.is_completed(5) and list(t.market()) == []


def test_a_release_is_re_sent_after_a_newer_decision():
    """robot3 missed robot2's release and still holds BASE's decision for robot2 (authority 0.4).
    The new decision (robot3 by robot1, authority 0.2) alone cannot replace it there; the release
    re-sent by robot1 clears it, and then the new decision gets in."""
    arb = Arbiter('robot1')
    arb.receive(decision(5, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    rel = StatusRecord(5, RELEASED, 'robot2', 'robot2', 0.0, 0.0, 12.0)
    arb.receive(rel)
    new = decision(5, 'robot1', 'robot3', 0.2, 2.0, 15.0)
    arb.receive(new)
    assert [arb.next_rebroadcast() for _ in range(3)] == [rel, new, rel]
    other = Arbiter('robot3')
    other.receive(decision(5, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    assert other.receive(new) == NOTHING
    assert other.receive(rel).changes == (rel,)
    assert other.receive(new).changes == (new,) and other.owner(5) == 'robot3'
    # Once the task is completed only its completion is re-sent.
    arb.receive(StatusRecord(5, COMPLETED, 'robot3', 'robot3', 0.0, 0.0, 30.0))
    assert {arb.next_rebroadcast().status for _ in range(3)} == {COMPLETED}


def test_recent_changes_are_re_sent_every_second_call():
    arb = Arbiter('robot1', recent_count=2)
    for task in (1, 2, 3, 4):
        arb.receive(decision(task, 'BASE', 'robot2', 0.4, 1.0, 10.0))
    done = StatusRecord(2, COMPLETED, 'robot2', 'robot2', 0.0, 0.0, 20.0)
    arb.receive(done)
    # Recent: the last two tasks that changed, 4 (decision) and 2 (completion), in id order.
    sent = [arb.next_rebroadcast() for _ in range(8)]
    assert [r.task for r in sent[0::2]] == [1, 2, 3, 4]          # the full cycle
    assert [r.task for r in sent[1::2]] == [2, 4, 2, 4]          # recent news
    assert sent[1] == done
