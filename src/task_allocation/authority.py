"""Decision arbitration, the authority check (thesis 7.4, C.4.2).

Every agent keeps a decision table: task -> Decision(owner, decider, authority, bid, stamp). The
local auction and other agents send suggestions ("task T goes to owner O", decided by D, whose
authority (PageRank) was A, on winning bid B). The rule, as in 7.4:

* a suggestion for a task without a decision is accepted;
* otherwise it replaces the decision only if its authority is strictly greater than the
  authority of the decision it replaces.

Equal authority: the thesis's rule is strict ("a higher authority"), so by default
(``equal_authority='keep'``) the standing decision stays. Ties are exact and not rare:
authorities are float32 PageRanks, and agents whose trust tables are alike (e.g. out of contact
in Test 4, at the PageRank floor) get the same value. Then the tables can split for ever:
measured in Test 4 seed 2, BASE decided task 205 for robot3 and robot3 decided it for robot1,
both at 135 s with authority 0.0476190; each kept its own, robot1 took BASE's, so robot1
believed robot3 owned the task and robot3 believed robot1 did, and the mission was never
verified (also with a 3000 s limit). Options (not the thesis): ``'bid'`` gives a tie to the
higher bid, then to the decider whose name sorts first (``BASE`` before ``robot1``);
``'decider'`` to the name alone. Either way every table settles on the same decision whatever
the order of arrival.

One refinement, on by default (`allow_self_refresh`): a decider may refresh its own decision,
whatever its current authority, provided the suggestion is not older than the decision. Why: the
auction decides again every round, and a re-auctioned task (B.2.6) changes owner by the same
decider. Without the refinement a decider whose PageRank fell since could not correct its own
decision, and that stale decision would keep an authority the decider no longer has. With it, a
refreshed decision carries the decider's current authority. The stamp condition keeps a late copy
of an old suggestion from undoing a newer one.

Conflicts (8.4): a suggestion from another decider that overturns a decision with a different
owner produces a Conflict record: both owners, both deciders, both authorities, both bids, both
decisions' stamps (so that copies of one overturn logged at several agents can be told apart from
a later overturn of the same pair), and the agent whose table changed (this one). A self-refresh is not a conflict (no authority decided it),
and neither is a change of decider that keeps the owner (the agents agree).

Completion is final: after `complete(task, by)` no suggestion changes the task's decision.

Option ``rule='bid'`` (not the thesis; improved mode, config/mission.yaml ``arbitration: bid``): every
table applies the same total order to competing decisions, ``order_key``: the higher bid first,
then the higher authority (only where bids are equal), then the owner, the decider and the stamp
(lower first), so two distinct decisions never tie. A suggestion replaces the standing decision
only if it ranks above it, self-refresh included (a refresh that may rank lower would make a
table's content depend on arrival order). So each table holds the best decision it has seen since
the task's last release, and copies converge on the best bidder wherever they meet. A Conflict's
winner_bid is then never below its loser_bid.

Suggestions are untrusted: `check_suggestion` gives (ok, reason) with fixed reasons, and
`propose` raises ValueError(reason) for one that fails it.
"""
from dataclasses import dataclass

from swarm_runtime import checks

EMPTY_OWNER = 'empty owner'
EMPTY_DECIDER = 'empty decider'
BAD_AUTHORITY = checks.BAD_AUTHORITY
BAD_BID = checks.BAD_BID
BAD_STAMP = checks.BAD_STAMP


@dataclass(frozen=True)
class Decision:
    owner: str
    decider: str
    authority: float
    bid: float
    stamp: float


@dataclass(frozen=True)
class Conflict:
    """An overturned decision; the fields of Conflict.msg."""
    stamp: float
    agent: str
    task: int
    winner_owner: str
    winner_decider: str
    winner_authority: float
    winner_bid: float
    loser_owner: str
    loser_decider: str
    loser_authority: float
    loser_bid: float
    winner_stamp: float
    loser_stamp: float


RULES = ('authority', 'bid')
EQUAL_AUTHORITY = ('bid', 'decider', 'keep')


def order_key(decision):
    """Total order of rule 'bid': the smaller key is the better decision (see the docstring)."""
    return (-decision.bid, -decision.authority, decision.owner, decision.decider, decision.stamp)


def check_suggestion(owner, decider, authority, bid, stamp):
    """(ok, reason) for a suggestion's fields; reason is '' when ok."""
    if not checks.is_agent_id(owner):
        return False, EMPTY_OWNER
    if not checks.is_agent_id(decider):
        return False, EMPTY_DECIDER
    if not checks.is_finite(authority) or authority < 0:
        return False, BAD_AUTHORITY
    if not checks.is_finite(bid):
        return False, BAD_BID
    if not checks.is_stamp(stamp):
        return False, BAD_STAMP
    return True, ''


class DecisionTable:
    """The decision table of agent `self_id`; see the module docstring for the rules.

    Attributes: decisions (task -> Decision), completed (task -> completing agent),
    conflicts (list of Conflict, in order).
    """

    def __init__(self, self_id, allow_self_refresh=True, rule='authority', equal_authority='keep'):
        if rule not in RULES:
            raise ValueError('rule must be one of %s, got %r' % (', '.join(RULES), rule))
        if equal_authority not in EQUAL_AUTHORITY:
            raise ValueError('equal_authority must be one of %s, got %r'
                             % (', '.join(EQUAL_AUTHORITY), equal_authority))
        self.equal_authority = equal_authority
        self.self_id = self_id
        self.allow_self_refresh = allow_self_refresh
        self.rule = rule
        self.decisions = {}
        self.completed = {}
        self.conflicts = []

    def propose(self, task, owner, decider, authority, bid, now):
        """Offer a suggestion made at time `now` (its stamp) -> (accepted, Conflict or None)."""
        ok, reason = check_suggestion(owner, decider, authority, bid, now)
        if not ok:
            raise ValueError(reason)
        if task in self.completed:
            return False, None
        new = Decision(owner, decider, float(authority), float(bid), float(now))
        old = self.decisions.get(task)
        if old is None:
            self.decisions[task] = new
            return True, None
        if self.rule == 'bid':
            self_refresh = decider == old.decider
            if not order_key(new) < order_key(old):
                return False, None
        else:
            self_refresh = self.allow_self_refresh and decider == old.decider
            if self_refresh:
                if now < old.stamp:
                    return False, None
            elif not self._outranks(new, old):
                return False, None
        self.decisions[task] = new
        if self_refresh or owner == old.owner:
            return True, None
        conflict = Conflict(float(now), self.self_id, task, owner, decider, new.authority, new.bid,
                            old.owner, old.decider, old.authority, old.bid, new.stamp, old.stamp)
        self.conflicts.append(conflict)
        return True, conflict

    def _outranks(self, new, old):
        """Rule 'authority': does `new` (another decider's) replace `old`?"""
        if new.authority != old.authority:
            return new.authority > old.authority
        if self.equal_authority == 'bid' and new.bid != old.bid:
            return new.bid > old.bid
        return self.equal_authority != 'keep' and new.decider < old.decider

    def complete(self, task, by):
        """Mark a task completed by agent `by`; its decision is frozen from now on."""
        self.completed.setdefault(task, by)

    def decision(self, task):
        """The current Decision, or None."""
        return self.decisions.get(task)

    def owner(self, task):
        decision = self.decisions.get(task)
        return decision.owner if decision else None

    def tasks_of(self, owner):
        """Uncompleted tasks decided for `owner`, ascending."""
        return sorted(t for t, d in self.decisions.items() if d.owner == owner and t not in self.completed)
