"""Auction book, winner rule, relay filter, re-auction and challenge (task_allocation.auction)."""
import itertools
import random

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from task_allocation.auction import (BAD_VALUE, EMPTY_BIDDER, AuctionBook, Bid, ChallengeTracker,
                                     check_bid, sequential_auction, should_reauction)
from task_allocation.planning import bid_value


def bid(task, bidder, value, round_number=1, stamp=0.0):
    return Bid(task, bidder, value, round_number, stamp)


# ---------------------------------------------------------------------------- winner rule

def test_highest_bid_wins_and_tie_goes_to_lower_name():
    book = AuctionBook()
    book.add(bid(5, 'robot2', 3.0))
    book.add(bid(5, 'robot3', 1.0))
    assert book.winner(5, 1).bidder == 'robot2'
    book.add(bid(5, 'robot1', 3.0))
    assert book.winner(5, 1).bidder == 'robot1'          # equal value: 'robot1' < 'robot2'
    assert [b.bidder for b in book.bids(5, 1)] == ['robot1', 'robot2', 'robot3']
    assert book.winner(6, 1) is None and book.winner(5, 2) is None


def test_winner_against_brute_force():
    rng = random.Random(11)
    names = ['BASE', 'robot1', 'robot2', 'robot3', 'robot10']
    for _ in range(200):
        book = AuctionBook()
        placed = {}
        for name in rng.sample(names, rng.randint(1, len(names))):
            value = float(rng.choice([0.5, 1.0, 1.0, 2.0]))           # many ties on purpose
            book.add(bid(1, name, value))
            placed[name] = value
        # Brute force: a bid wins if no other bid beats it (higher value, or equal value and a
        # lower name).
        winners = [n for n in placed
                   if not any(placed[m] > placed[n] or (placed[m] == placed[n] and m < n)
                              for m in placed if m != n)]
        assert len(winners) == 1
        assert book.winner(1, 1).bidder == winners[0]


def test_newer_bid_from_same_bidder_replaces_older():
    book = AuctionBook()
    assert book.add(bid(5, 'robot1', 3.0, stamp=1.0))
    assert book.add(bid(5, 'robot1', 1.0, stamp=2.0))          # its plan changed: lower bid
    assert not book.add(bid(5, 'robot1', 9.0, stamp=1.5))      # late copy of an older bid
    book.add(bid(5, 'robot2', 2.0, stamp=1.0))
    assert book.winner(5, 1).bidder == 'robot2'


def test_rounds_are_separate_and_assignments():
    book = AuctionBook()
    book.add(bid(5, 'robot1', 3.0, round_number=1))
    book.add(bid(5, 'robot2', 4.0, round_number=2))
    book.add(bid(7, 'robot2', 1.0, round_number=2))
    book.add(bid(6, 'robot1', 2.0, round_number=2))
    assert {t: b.bidder for t, b in book.assignments(1).items()} == {5: 'robot1'}
    assignments = book.assignments(2)
    assert list(assignments) == [5, 6, 7]
    assert {t: b.bidder for t, b in assignments.items()} == {5: 'robot2', 6: 'robot1', 7: 'robot2'}
    book.forget_before(2)
    assert book.assignments(1) == {}
    assert len(book.assignments(2)) == 3


def test_bad_bids_rejected():
    assert check_bid(bid(5, '', 1.0)) == (False, EMPTY_BIDDER)
    assert check_bid(bid(5, 'robot1', float('nan'))) == (False, BAD_VALUE)
    assert check_bid(bid(5, 'robot1', 1.0)) == (True, '')
    book = AuctionBook()
    with pytest.raises(ValueError, match=BAD_VALUE):
        book.add(bid(5, 'robot1', float('inf')))
    assert book.winner(5, 1) is None
    assert not book.should_relay(bid(5, 'robot1', float('inf')))


# ---------------------------------------------------------------------------- relay filter

def test_relay_only_bids_that_can_win():
    book = AuctionBook()
    assert book.receive(bid(5, 'robot2', 2.0))              # first bid: the best so far
    assert not book.receive(bid(5, 'robot3', 1.0))          # below robot2
    assert not book.receive(bid(5, 'robot3', 2.0, stamp=1)) # equal, but 'robot3' > 'robot2' loses the tie
    assert book.receive(bid(5, 'robot1', 2.0))              # equal and 'robot1' wins the tie
    assert book.receive(bid(5, 'robot3', 2.5, stamp=2))     # beats everyone
    assert book.winner(5, 1).bidder == 'robot3'


def test_same_bid_not_relayed_twice():
    book = AuctionBook()
    assert book.receive(bid(5, 'robot1', 2.0, stamp=1.0))
    assert not book.receive(bid(5, 'robot1', 2.0, stamp=1.0))   # exact repeat
    assert not book.receive(bid(5, 'robot1', 2.0, stamp=3.0))   # re-sent, same value
    assert book.receive(bid(5, 'robot1', 2.0, round_number=2))  # a new round is a new bid


def test_bidder_lowering_its_own_bid_is_relayed_while_it_still_wins():
    book = AuctionBook()
    assert book.receive(bid(5, 'robot1', 5.0, stamp=1.0))
    book.receive(bid(5, 'robot2', 3.0, stamp=1.0))
    # robot1 lowers to 4: still above robot2's 3, so others must hear the new value.
    assert book.receive(bid(5, 'robot1', 4.0, stamp=2.0))
    # robot1 lowers to 2: below robot2 now; not worth bandwidth.
    assert not book.receive(bid(5, 'robot1', 2.0, stamp=3.0))
    assert book.winner(5, 1).bidder == 'robot2'


def test_stale_bid_not_relayed():
    book = AuctionBook()
    book.receive(bid(5, 'robot1', 1.0, stamp=5.0))
    assert not book.should_relay(bid(5, 'robot1', 3.0, stamp=4.0))


def test_should_relay_has_no_side_effect():
    book = AuctionBook()
    b = bid(5, 'robot1', 1.0)
    book.add(b)
    assert book.should_relay(b) and book.should_relay(b)
    book.mark_relayed(b)
    assert not book.should_relay(b)


# ---------------------------------------------------------------------------- re-auction

def test_reauction_when_bid_exceeds_cost_to_sell():
    assert should_reauction(True, 2.0, 1.5)
    assert not should_reauction(True, 1.5, 1.5)       # equal: keep it
    assert not should_reauction(True, 1.0, 1.5)
    assert not should_reauction(False, 9.0, 1.5)      # not this agent's task
    assert not should_reauction(True, float('nan'), 1.5)


# ---------------------------------------------------------------------------- greedy vs optimal

def optimal(values, bidders, tasks):
    matrix = np.array([[values.get((b, t), -1e9) for t in tasks] for b in bidders])
    rows, cols = linear_sum_assignment(matrix, maximize=True)
    return {tasks[c]: bidders[r] for r, c in zip(rows, cols)}, matrix[rows, cols].sum()


def total(values, assignment):
    return sum(values[(b, t)] for t, b in assignment.items())


def test_sequential_auction_agrees_with_optimum_for_spread_robots():
    # Three robots each near a different task of one value-2 meta-task: every robot's bid
    # (empty plan: value / distance) is highest for its own task, so greedy is optimal.
    robots = {'robot1': (0, 0, -5), 'robot2': (20, 0, -5), 'robot3': (0, 20, -5)}
    tasks = {10: ((2, 1, -5), 2.0), 11: ((21, 3, -5), 2.0), 12: ((1, 18, -5), 2.0)}
    values = {(r, t): bid_value(p, {}, (t, tasks[t])) for r, p in robots.items() for t in tasks}
    greedy = sequential_auction(values)
    best, best_total = optimal(values, sorted(robots), sorted(tasks))
    assert greedy == best == {10: 'robot1', 11: 'robot2', 12: 'robot3'}
    assert total(values, greedy) == pytest.approx(best_total)


def test_sequential_auction_can_be_suboptimal():
    # Greedy takes the single best bid first: robot1-task1 (10), leaving robot2-task2 (1): 11.
    # The optimum swaps: robot1-task2 (9) + robot2-task1 (9) = 18.
    values = {('robot1', 1): 10.0, ('robot1', 2): 9.0, ('robot2', 1): 9.0, ('robot2', 2): 1.0}
    greedy = sequential_auction(values)
    assert greedy == {1: 'robot1', 2: 'robot2'}
    best, best_total = optimal(values, ['robot1', 'robot2'], [1, 2])
    assert best == {1: 'robot2', 2: 'robot1'} and best_total == 18.0
    assert total(values, greedy) == 11.0


def test_sequential_auction_is_a_half_approximation():
    rng = random.Random(5)
    for _ in range(100):
        bidders = ['robot%d' % i for i in range(rng.randint(1, 4))]
        tasks = list(range(rng.randint(1, 5)))
        values = {(b, t): rng.uniform(0.1, 5) for b, t in itertools.product(bidders, tasks)}
        greedy = sequential_auction(values)
        assert len(greedy) == min(len(bidders), len(tasks))
        assert len(set(greedy.values())) == len(greedy)            # one task per robot
        _, best_total = optimal(values, bidders, tasks)
        assert best_total / 2 - 1e-9 <= total(values, greedy) <= best_total + 1e-9


def test_sequential_auction_tie_rules():
    # All bids equal: robot1 beats robot2 (name) and takes task 1 over task 2 (lower id);
    # robot2 bid only on task 1, so it gets nothing.
    values = {('robot2', 1): 1.0, ('robot1', 1): 1.0, ('robot1', 2): 1.0}
    assert sequential_auction(values) == {1: 'robot1'}


# ---------------------------------------------------------------------------- challenge (B.2.5)

def test_challenge_once_per_take_away():
    tracker = ChallengeTracker()
    assert not tracker.should_challenge(5)
    tracker.taken_away(5)
    tracker.taken_away(7)
    assert tracker.pending() == [5, 7]
    assert tracker.should_challenge(5)
    assert not tracker.should_challenge(5)
    tracker.taken_away(5)                     # taken away again later: one more challenge
    assert tracker.should_challenge(5)
    tracker.forget(7)
    assert not tracker.should_challenge(7)
    assert tracker.pending() == []
