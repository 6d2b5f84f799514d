"""Decision arbitration by authority (task_allocation.authority, thesis 7.4)."""
import pytest

from task_allocation.authority import (BAD_AUTHORITY, EMPTY_OWNER, Conflict, Decision,
                                       DecisionTable, check_suggestion)


def test_first_suggestion_is_accepted():
    table = DecisionTable('robot1')
    assert table.propose(5, 'robot2', 'robot2', 0.2, 1.5, 10.0) == (True, None)
    assert table.decision(5) == Decision('robot2', 'robot2', 0.2, 1.5, 10.0)
    assert table.owner(5) == 'robot2' and table.owner(6) is None


def test_only_strictly_higher_authority_overrides():
    table = DecisionTable('robot1')
    table.propose(5, 'robot2', 'robot2', 0.30, 1.5, 10.0)
    # Lower and equal authority from another decider: rejected, table unchanged.
    assert table.propose(5, 'robot3', 'robot3', 0.20, 9.0, 11.0) == (False, None)
    assert table.propose(5, 'robot3', 'robot3', 0.30, 9.0, 12.0) == (False, None)
    assert table.owner(5) == 'robot2'
    # Higher: accepted, and the overturned decision is a conflict with both sides.
    accepted, conflict = table.propose(5, 'robot3', 'BASE', 0.31, 2.0, 13.0)
    assert accepted
    assert conflict == Conflict(stamp=13.0, agent='robot1', task=5,
                                winner_owner='robot3', winner_decider='BASE',
                                winner_authority=0.31, winner_bid=2.0,
                                loser_owner='robot2', loser_decider='robot2',
                                loser_authority=0.30, loser_bid=1.5,
                                winner_stamp=13.0, loser_stamp=10.0)
    assert table.conflicts == [conflict]
    assert table.decision(5).authority == 0.31


def test_same_owner_higher_authority_is_no_conflict():
    table = DecisionTable('robot1')
    table.propose(5, 'robot2', 'robot2', 0.2, 1.5, 10.0)
    assert table.propose(5, 'robot2', 'robot3', 0.4, 1.5, 11.0) == (True, None)
    assert table.decision(5).decider == 'robot3'
    assert table.conflicts == []


def test_decider_may_refresh_its_own_decision():
    table = DecisionTable('robot1')
    table.propose(5, 'robot2', 'robot1', 0.4, 1.5, 10.0)
    # robot1's PageRank fell to 0.25; it re-auctioned the task to robot3 (same decider).
    assert table.propose(5, 'robot3', 'robot1', 0.25, 2.0, 20.0) == (True, None)
    assert table.decision(5) == Decision('robot3', 'robot1', 0.25, 2.0, 20.0)
    assert table.conflicts == []
    # The refreshed decision carries the lower authority, so 0.3 from robot2 now overrides it.
    accepted, conflict = table.propose(5, 'robot2', 'robot2', 0.3, 1.8, 21.0)
    assert accepted and conflict.loser_authority == 0.25
    # A late copy of the decider's own older suggestion does not undo the newer one.
    table.propose(6, 'robot2', 'robot1', 0.4, 1.0, 30.0)
    assert table.propose(6, 'robot3', 'robot1', 0.4, 1.0, 29.0) == (False, None)
    assert table.owner(6) == 'robot2'


def test_self_refresh_can_be_switched_off():
    table = DecisionTable('robot1', allow_self_refresh=False)
    table.propose(5, 'robot2', 'robot1', 0.4, 1.5, 10.0)
    assert table.propose(5, 'robot3', 'robot1', 0.25, 2.0, 20.0) == (False, None)
    # Strictly higher own authority still wins, and then it is a conflict like any override.
    accepted, conflict = table.propose(5, 'robot3', 'robot1', 0.5, 2.0, 21.0)
    assert accepted and conflict.loser_owner == 'robot2' and conflict.winner_decider == 'robot1'


def test_completed_task_decision_is_frozen():
    table = DecisionTable('robot1')
    table.propose(5, 'robot2', 'robot2', 0.2, 1.5, 10.0)
    table.complete(5, 'robot2')
    assert table.propose(5, 'robot3', 'BASE', 0.9, 3.0, 11.0) == (False, None)
    assert table.propose(6, 'robot3', 'BASE', 0.9, 3.0, 11.0)[0]
    table.complete(7, 'robot3')                  # completed before any decision arrived
    assert table.propose(7, 'robot3', 'robot3', 0.1, 1.0, 12.0) == (False, None)
    assert table.decision(7) is None
    assert table.completed == {5: 'robot2', 7: 'robot3'}
    assert table.tasks_of('robot3') == [6]


def test_scenario_counts_conflicts():
    # Three robots with PageRank robot1 0.30, robot2 0.25, robot3 0.20; BASE 0.25.
    # robot3's table receives, in this order:
    #   t=1 robot3 decides task 1 -> robot3 (own auction)        accepted, first
    #   t=2 robot2 decides task 1 -> robot2                      0.25 > 0.20: conflict #1
    #   t=3 BASE decides task 1 -> robot3                        0.25 = 0.25: rejected
    #   t=4 robot1 decides task 1 -> robot3                      0.30 > 0.25: conflict #2
    #   t=5 robot2 decides task 2 -> robot1                      accepted, first
    #   t=6 robot1 decides task 2 -> robot1                      same owner: no conflict
    # The thesis's strict rule (the default, equal_authority='keep'); the tie-break options are below.
    pr = {'robot1': 0.30, 'robot2': 0.25, 'robot3': 0.20, 'BASE': 0.25}
    table = DecisionTable('robot3')
    steps = [(1, 'robot3', 'robot3'), (1, 'robot2', 'robot2'), (1, 'robot3', 'BASE'),
             (1, 'robot3', 'robot1'), (2, 'robot1', 'robot2'), (2, 'robot1', 'robot1')]
    results = [table.propose(task, owner, decider, pr[decider], 1.0, t)[0]
               for t, (task, owner, decider) in enumerate(steps, start=1)]
    assert results == [True, True, False, True, True, True]
    assert [(c.task, c.winner_owner, c.loser_owner, c.winner_decider, c.loser_decider)
            for c in table.conflicts] == [(1, 'robot2', 'robot3', 'robot2', 'robot3'),
                                          (1, 'robot3', 'robot2', 'robot1', 'robot2')]
    assert all(c.agent == 'robot3' for c in table.conflicts)
    assert table.decision(1) == Decision('robot3', 'robot1', 0.30, 1.0, 4.0)


def test_bad_suggestions_rejected():
    assert check_suggestion('', 'robot1', 0.1, 1.0, 0.0) == (False, EMPTY_OWNER)
    assert check_suggestion('robot1', 'robot1', float('nan'), 1.0, 0.0) == (False, BAD_AUTHORITY)
    assert check_suggestion('robot1', 'robot1', -0.1, 1.0, 0.0) == (False, BAD_AUTHORITY)
    table = DecisionTable('robot1')
    with pytest.raises(ValueError, match=BAD_AUTHORITY):
        table.propose(5, 'robot2', 'robot2', float('inf'), 1.0, 0.0)
    assert table.decision(5) is None


def test_equal_authority_goes_to_the_decider_whose_name_sorts_first():
    table = DecisionTable('robot1', equal_authority='decider')
    table.propose(5, 'robot1', 'robot3', 0.25, 1.0, 10.0)
    accepted, conflict = table.propose(5, 'robot3', 'BASE', 0.25, 0.9, 10.0)
    assert accepted and conflict.winner_decider == 'BASE' and conflict.loser_decider == 'robot3'
    # The other way round the standing decision stays: the order, not arrival, decides.
    assert table.propose(5, 'robot1', 'robot3', 0.25, 1.0, 11.0) == (False, None)
    assert table.owner(5) == 'robot3'
    # A strictly higher authority still wins whatever the names.
    assert table.propose(5, 'robot1', 'robot3', 0.26, 1.0, 12.0)[0]


def test_equal_authority_tables_agree_whatever_the_arrival_order():
    # Test 4 seed 2, task 205 at 135 s (authority.py's docstring): BASE -> robot3, robot3 -> robot1,
    # robot1 -> robot1, BASE and robot3 at the same float32 authority. With 'keep' the tables split
    # (robot1 and robot3 each believe the other owns the task); with the tie-break they agree.
    import itertools
    a = 0.0476190485060215
    offers = [('robot3', 'BASE', a), ('robot1', 'robot3', a), ('robot1', 'robot1', 0.0375)]

    def final(order, agent, rule):
        table = DecisionTable(agent, equal_authority=rule)
        for owner, decider, authority in order:
            table.propose(205, owner, decider, authority, 0.014, 135.0)
        return table.owner(205)
    agents = ('BASE', 'robot1', 'robot2', 'robot3')
    tied = {final(order, agent, 'decider') for order in itertools.permutations(offers) for agent in agents}
    assert tied == {'robot3'}
    # 'bid': the same bid here (0.014), so the names decide as above.
    assert {final(order, agent, 'bid') for order in itertools.permutations(offers) for agent in agents} == {'robot3'}
    kept = {final(order, agent, 'keep') for order in itertools.permutations(offers) for agent in agents}
    assert kept == {'robot3', 'robot1'}


def test_equal_authority_bid_gives_the_tie_to_the_higher_bid_then_the_name():
    table = DecisionTable('robot1', equal_authority='bid')
    table.propose(5, 'robot3', 'BASE', 0.25, 0.9, 10.0)
    accepted, conflict = table.propose(5, 'robot1', 'robot3', 0.25, 1.0, 10.0)
    assert accepted and conflict.winner_bid == 1.0 and conflict.loser_bid == 0.9
    assert table.propose(5, 'robot3', 'BASE', 0.25, 0.9, 11.0) == (False, None)
    # Equal bids too: the name that sorts first.
    assert table.propose(5, 'robot2', 'robot2', 0.25, 1.0, 12.0)[0]
    assert table.propose(5, 'robot3', 'robot3', 0.25, 1.0, 13.0) == (False, None)
    assert table.owner(5) == 'robot2'


def test_equal_authority_rule_is_checked():
    with pytest.raises(ValueError, match='equal_authority'):
        DecisionTable('robot1', equal_authority='first')
