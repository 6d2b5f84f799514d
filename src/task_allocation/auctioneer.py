"""The auction process of one agent (thesis B.2.6) without ROS.

``Auctioneer`` combines an ``auction.AuctionBook`` (bids per round, winner rule, relay filter)
with the agent's ``tasking.Tasking`` (which tasks are on the market, fed with Task messages and
the accepted TaskStatus records of the agent's own authority check):

* ``on_bid(bid)``: every bid, local or received, goes into the book. A bid that passes the relay
  filter (it can still win, and is not a repeat) is queued for ``out/bid``.
* ``next_relay(round)``: the relay queue is drained at a bounded rate by the node's timer, so a
  burst of bids does not overflow the channel's link queues at once. Bids of rounds before
  ``round`` are stale and are dropped from the queue; the queue holds at most ``max_outbox``
  bids (the oldest goes first when it is full).
* ``decide(round)``: at the start of the auction phase, every task that is on this agent's market
  and got a bid in this round goes to its highest bid (``AuctionBook.winner``: ties go to the
  bidder whose name sorts first). Each winner becomes a suggestion for the authority check.
  Tasks that are assigned or completed as far as this agent knows are not decided again.
  Option ``award='one_per_bidder'`` (improved mode, not the thesis): a round gives each bidder at
  most one new task, the best remaining bid first (``auction.sequential_auction``), so bids that
  assumed the same route are not all won at once; the other tasks wait for the next round.
  Option ``award='self_claim'`` (improved mode, CBBA-like): an agent's auction claims at most one task
  per round, and only for its own robot: the task with the robot's highest bid among those where
  that bid is the best this agent knows. BASE, which does not bid, claims nothing. Claims of two
  robots on one task meet in the authority check, whose total order (arbitration: bid) keeps the
  better bid; the loser bids again next round.
  Option ``award='base_sequential'``: only BASE's auction decides, as one_per_bidder
  (a sequential single-item auction at one auctioneer); the robots' auctions only relay bids
  and check re-auctions. One decider: no two decisions compete unless a task was released.
* **Adaptive autonomy (option ``claim_contact`` > 0, improved mode, thesis 9.4).** With self_claim, a
  robot that has not heard every other robot (a trust packet) within the last ``claim_contact`` s
  is on its own: it finishes the tasks it has but claims no new ones (``decide(round, now)``
  returns nothing), because a claim nobody can hear is how two robots end up doing one task.
* **Seeding (option ``seed_plan`` > 0, improved-mode option 4, thesis 9.3).** BASE's auction, while
  it holds a state of every robot at most ``seed_plan`` s old (everyone in contact), allocates
  every task on its market at each auction phase by a central sequential insertion on the robots'
  known positions (routing.seed_allocation, min-max), on top of what each robot already has as
  BASE knows it; ``seed(now, bid_of)`` gives {task: (robot, bid)}, the bid being what that robot
  would bid for its route (``bid_of(length, now)``), so a robot's own later claim meets the seed
  in the authority check's total order on equal terms. Every auction (a robot's self_claim) decides a
  task only once it has been on its market for ``seed_wait`` s (0 = ``seed_plan``; a separate
  option because on a lossy channel a seed takes longer to arrive than BASE may go without news of
  a robot: with 120 s for both, BASE seeded a lost robot's released task to it again), so that BASE's seed, sent at
  once, normally arrives before the robot claims; a task no seed reached is then claimed as
  without the option (the auction corrects the plan). The wait counts from the task's first time
  on the market: a task released later (re-auction, recovery) is claimed without waiting again.
* ``reauction_query(bid)``: True when a received bid from another robot is for a task this
  agent owns and is higher than any bid already checked for that (round, task); the node then
  asks its CostToSell service and releases the task if ``auction.should_reauction`` says so
  (B.2.6). So one service call per better bid, not per copy of a relayed bid.
"""
from collections import deque

from task_allocation import routing
from task_allocation.auction import AuctionBook, sequential_auction
from task_allocation.status import apply_to_tasking
from task_allocation.messages import BoundedTasking


AWARDS = ('per_task', 'one_per_bidder', 'self_claim', 'base_sequential')


class Auctioneer:
    def __init__(self, self_id, max_outbox=50, max_tasks=4096, award='per_task', base='BASE',
                 claim_contact=0.0, peers=(), seed_plan=0.0, seed_wait=0.0):
        if award not in AWARDS:
            raise ValueError('award must be one of %s, got %r' % (', '.join(AWARDS), award))
        self.self_id = self_id
        self.award = award
        self.base = base
        self.claim_contact = float(claim_contact)
        self.peers = sorted(p for p in peers if p != self_id)
        self._heard = {}               # peer -> last time a trust packet of it arrived
        self.seed_plan = float(seed_plan)
        self.seed_wait = float(seed_wait) if seed_wait > 0.0 else self.seed_plan
        self._positions = {}           # robot -> (position, stamp of its newest state), seeding
        self._on_market = {}           # task -> time this agent first saw it on its market
        self.max_outbox = max_outbox
        self.book = AuctionBook()
        self.tasking = BoundedTasking(max_tasks)
        self._outbox = deque()
        self._queried = {}             # (round, task) -> highest bid value checked for re-auction

    def on_status(self, record):
        apply_to_tasking(self.tasking, record)

    def on_bid(self, bid):
        """Store a bid and queue it for relaying if it passes the filter. Returns True if queued.
        Raises ValueError(reason) for a bid that fails auction.check_bid."""
        if not self.book.receive(bid):
            return False
        if len(self._outbox) >= self.max_outbox:
            self._outbox.popleft()
        self._outbox.append(bid)
        return True

    def next_relay(self, round_number):
        """The next queued bid of round `round_number` or later, or None."""
        while self._outbox:
            bid = self._outbox.popleft()
            if bid.round >= round_number:
                return bid
        return None

    def heard(self, agent, now):
        """A trust packet of `agent` arrived at `now` (contact, for claim_contact)."""
        self._heard[agent] = max(float(now), self._heard.get(agent, float(now)))

    def robot_state(self, robot, position, stamp):
        """A state of `robot` (seeding at BASE): its position at `stamp`."""
        if robot in self.peers and (robot not in self._positions or stamp >= self._positions[robot][1]):
            self._positions[robot] = (tuple(position), float(stamp))

    def seed(self, now, bid_of):
        """BASE's pre-assignment {task: (robot, bid)} of every task on its market, or {} unless
        seed_plan is on, this is BASE and every robot's newest state is at most seed_plan s old."""
        if self.seed_plan <= 0.0 or self.self_id != self.base or not self.peers:
            return {}
        if any(r not in self._positions or now - self._positions[r][1] > self.seed_plan for r in self.peers):
            return {}
        market = self.tasking.market()
        if not market:
            return {}
        positions = {r: self._positions[r][0] for r in self.peers}
        assigned = {r: self.tasking.assigned_to(r) for r in self.peers}
        return {task: (robot, bid_of(length, now))
                for task, robot, length in routing.seed_allocation(positions, assigned, market)}

    def in_contact_with_all(self, now):
        return all(now - self._heard.get(p, -float('inf')) <= self.claim_contact for p in self.peers)

    def decide(self, round_number, now=None):
        """{task: winning Bid} for the tasks on this agent's market with bids in this round.
        Also forgets bids of rounds before the previous one (bounded memory)."""
        self.book.forget_before(round_number - 1)
        self._queried = {k: v for k, v in self._queried.items() if k[0] >= round_number - 1}
        out = {}
        for task in self.tasking.market():
            winner = self.book.winner(task, round_number)
            if winner is not None:
                out[task] = winner
        if self.seed_plan > 0.0 and now is not None:
            market = self.tasking.market()
            # The first time only: a task back on the market after a release (recovery of a
            # lost robot's tasks) gets no new seed, so it is not held again.
            for t in market:
                self._on_market.setdefault(t, now)
            out = {t: b for t, b in out.items() if now - self._on_market[t] >= self.seed_wait}
        if self.award == 'self_claim':
            if self.claim_contact > 0.0 and now is not None and not self.in_contact_with_all(now):
                return {}
            own = [(b.value, -task) for task, b in out.items() if b.bidder == self.self_id]
            if not own:
                return {}
            task = -max(own)[1]         # highest own bid; equal bids: the lower task id
            return {task: out[task]}
        if self.award == 'base_sequential' and self.self_id != self.base:
            return {}
        if self.award in ('one_per_bidder', 'base_sequential') and out:
            bids = {(b.bidder, task): b for task in out for b in self.book.bids(task, round_number)}
            chosen = sequential_auction({key: b.value for key, b in bids.items()})
            out = {task: bids[(bidder, task)] for task, bidder in sorted(chosen.items())}
        return out

    def reauction_query(self, bid):
        """True if `bid` (from another bidder) is for a task this agent owns and beats every bid
        checked for this (round, task) so far: the node should compare it with CostToSell."""
        if bid.bidder == self.self_id or self.tasking.is_completed(bid.task):
            return False
        if self.tasking.owner(bid.task) != self.self_id:
            return False
        key = (bid.round, bid.task)
        if key in self._queried and bid.value <= self._queried[key]:
            return False
        self._queried[key] = bid.value
        return True
