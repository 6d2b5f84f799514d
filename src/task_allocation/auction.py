"""Auction (thesis B.2.6): collect bids, pick winners, relay only bids that matter, re-auction.

Bids are local (this agent's bidding process) or received (in/bid), and belong to an auction round
(from /Biddingstate). For one (round, task) the book keeps the newest bid of each bidder (by
stamp): a bidder that bids again in the same round replaces its own earlier bid.

Winner rule: the highest bid value wins; on equal values the bidder whose name sorts first
(Python string order, so "robot1" beats "robot2") wins. `rank_key` is this order.

Relay rule (B.2.6 "relays any bid that may have a chance of winning", to save bandwidth): a bid
is relayed when, with what this agent knows, it would be the winner, i.e. it ranks above the best
bid of every *other* bidder for that task and round. The bidder's own stored bid is left out of the
comparison so that a bidder that lowers its bid (its plan changed) still gets the update through
when it stays on top. Not relayed: a bid older than the one stored for that bidder, and a bid
whose value equals the last value relayed for the same (round, task, bidder), so repeats of one
bid go out once.

Re-auction (B.2.6): a task assigned to this agent goes back on the market when a received bid
exceeds this agent's CostToSell for it (`should_reauction`).

Greedy is not optimal: `sequential_auction` models rounds in which the single best remaining
bid wins and both the task and the bidder leave the market (one task per robot). It is a 1/2
approximation of the best assignment; see test_auction.py for a case where it agrees with
scipy.optimize.linear_sum_assignment and one where it does not.
"""
import math
from dataclasses import dataclass

from swarm_runtime import checks

# Reasons for dropping a received bid (fixed strings, see swarm_runtime.checks).
EMPTY_BIDDER = 'empty bidder'
BAD_TASK = checks.BAD_TASK
BAD_VALUE = checks.BAD_BID
BAD_ROUND = 'round not a uint32'
BAD_STAMP = checks.BAD_STAMP


@dataclass(frozen=True)
class Bid:
    """One bid: `bidder` offers `value` for `task` in auction `round`, made at `stamp` (seconds)."""
    task: int
    bidder: str
    value: float
    round: int
    stamp: float


def check_bid(bid):
    """(ok, reason) for a received Bid; reason is '' when ok."""
    if not checks.is_agent_id(bid.bidder):
        return False, EMPTY_BIDDER
    if not checks.is_task_id(bid.task):
        return False, BAD_TASK
    if not checks.is_uint32(bid.round):
        return False, BAD_ROUND
    if not checks.is_finite(bid.value):
        return False, BAD_VALUE
    if not checks.is_stamp(bid.stamp):
        return False, BAD_STAMP
    return True, ''


def rank_key(bid):
    """Sort key, best bid first: higher value, then lower bidder name."""
    return (-bid.value, bid.bidder)


class AuctionBook:
    """Bids per (round, task, bidder), the winners, and which bids were relayed."""

    def __init__(self):
        self._bids = {}        # (round, task) -> {bidder: Bid}
        self._relayed = {}     # (round, task, bidder) -> last relayed value

    def add(self, bid):
        """Store a bid unless one at least as new from that bidder is stored. Returns True if
        stored. Raises ValueError(reason) for a bid that fails `check_bid`."""
        ok, reason = check_bid(bid)
        if not ok:
            raise ValueError(reason)
        per_bidder = self._bids.setdefault((bid.round, bid.task), {})
        stored = per_bidder.get(bid.bidder)
        if stored is not None and stored.stamp >= bid.stamp:
            return False
        per_bidder[bid.bidder] = bid
        return True

    def bids(self, task, round_number):
        """The stored bids for a task in a round, best first."""
        return sorted(self._bids.get((round_number, task), {}).values(), key=rank_key)

    def winner(self, task, round_number):
        """The winning Bid for a task in a round, or None without bids."""
        bids = self._bids.get((round_number, task))
        return min(bids.values(), key=rank_key) if bids else None

    def assignments(self, round_number):
        """{task: winning Bid} for every task that got a bid in this round, ascending task ids.
        Each task is decided on its own, so one bidder may win several tasks."""
        tasks = sorted(task for (r, task) in self._bids if r == round_number)
        return {task: self.winner(task, round_number) for task in tasks}

    def should_relay(self, bid):
        """True if the bid would win against every other bidder known for its task and round and
        it is not a repeat of what was already relayed (see the module docstring). No side effect."""
        if not check_bid(bid)[0]:
            return False
        per_bidder = self._bids.get((bid.round, bid.task), {})
        stored = per_bidder.get(bid.bidder)
        if stored is not None and stored.stamp > bid.stamp:
            return False
        if self._relayed.get((bid.round, bid.task, bid.bidder)) == bid.value:
            return False
        rivals = [b for name, b in per_bidder.items() if name != bid.bidder]
        return not rivals or rank_key(bid) < rank_key(min(rivals, key=rank_key))

    def mark_relayed(self, bid):
        self._relayed[(bid.round, bid.task, bid.bidder)] = bid.value

    def receive(self, bid):
        """add + should_relay + mark_relayed, the auction node's path for every bid (local or
        received). Returns True if the bid is to be published on out/bid."""
        self.add(bid)
        relay = self.should_relay(bid)
        if relay:
            self.mark_relayed(bid)
        return relay

    def forget_before(self, round_number):
        """Drop bids and relay marks of rounds before `round_number` (bounded memory)."""
        self._bids = {k: v for k, v in self._bids.items() if k[0] >= round_number}
        self._relayed = {k: v for k, v in self._relayed.items() if k[0] >= round_number}


def should_reauction(own_task, received_bid_value, cost_to_sell):
    """True when the task is this agent's (`own_task`) and a received bid strictly exceeds its
    CostToSell: the swarm gains by giving the task to the bidder (B.2.6)."""
    return (bool(own_task) and math.isfinite(received_bid_value) and math.isfinite(cost_to_sell)
            and received_bid_value > cost_to_sell)


def sequential_auction(values):
    """Greedy one-task-per-robot assignment: {(bidder, task): value} -> {task: bidder}.

    Each step the best remaining bid wins (rank_key; equal bids from one bidder: lower task id)
    and its bidder and task leave the market.
    """
    remaining = sorted((Bid(task, bidder, value, 0, 0.0) for (bidder, task), value in values.items()),
                       key=lambda b: (rank_key(b), b.task))
    assigned, busy = {}, set()
    for bid in remaining:
        if bid.task not in assigned and bid.bidder not in busy:
            assigned[bid.task] = bid.bidder
            busy.add(bid.bidder)
    return assigned


class ChallengeTracker:
    """Bidding challenge (B.2.5): after authority took a task away from this robot, it makes
    exactly one challenge bid for it. `taken_away` arms one challenge, `should_challenge` answers
    True once per arming."""

    def __init__(self):
        self._armed = set()

    def taken_away(self, task):
        self._armed.add(task)

    def should_challenge(self, task):
        if task in self._armed:
            self._armed.discard(task)
            return True
        return False

    def pending(self):
        """Tasks with an unused challenge, ascending."""
        return sorted(self._armed)

    def forget(self, task):
        """Disarm (the task was completed, or came back to this robot)."""
        self._armed.discard(task)
