"""Tasking (thesis B.2.3): the task tree as this agent knows it, the market, and the bidding clock.

The library runs inside both the bidding and the auction process.

Known tree. Task messages arrive over the lossy channel, repeated and in any order. A task is
*known* once one of its messages arrived; for the same id the message with the newest stamp wins
(a re-sent root with more children after `add_branch` replaces the old one, an old copy arriving
late does not undo it). Structure comes from each message's `parent` field; the root is the task
whose message carries its own id as parent (`mission.message_parent`). A task's effective value
(Definition 1) is defined only once every ancestor up to the root is known.

Market (7.5). A simple task is on the market when it is known, its effective value is defined, it
is not completed and not assigned. Assignment and completion come from TaskStatus messages and
are passed in with `mark_assigned`, `mark_completed` and `release`. They may arrive before the task
itself, so they are kept for ids not known yet.

Untrusted input. `check_task_message` returns (ok, reason) with a fixed reason string (the
convention of pagerank_trust.validation, so a node counts drops without echoing received text);
`Tasking.on_task` raises ValueError(reason) for a message that fails it.

Bidding clock (B.2.4). The thesis's Biddingstate process publishes a global phase on
/Biddingstate as a string such as "bidding 12" or "auction 12" (phase, auction round). The thesis
calls it a convenience for simulation: one global clock that every agent hears at once, which a
real deployment over an acoustic channel would have to replace (for example with synchronised
local clocks running the same schedule). `BiddingClock` is that schedule, ROS-free: a round is a
bidding phase of `bid_period` seconds followed by an auction phase of `auction_period` seconds.
"""
from swarm_runtime import checks
from swarm_runtime.params import check
from task_allocation.mission import Task, chain_value

# Reasons for dropping a Task message (fixed strings; see the module docstring).
BAD_ID = checks.BAD_TASK
BAD_PARENT = 'parent not a uint32'
BAD_CHILDREN = 'children not a list of uint32 ids'
BAD_WEIGHT = 'weight not finite and > 0'
SIMPLE_WITH_CHILDREN = 'simple task with children'
BAD_POSITION = 'position not 3 finite numbers'
BAD_STAMP = checks.BAD_STAMP

BIDDING = 'bidding'
AUCTION = 'auction'
PHASES = (BIDDING, AUCTION)


def check_task_message(task_id, parent, children, weight, metatask, position, stamp):
    """(ok, reason) for the fields of a received Task message; reason is '' when ok.

    A meta-task's position is not looked at (Task.msg carries one, unused).
    """
    if not checks.is_task_id(task_id):
        return False, BAD_ID
    if not checks.is_task_id(parent):
        return False, BAD_PARENT
    if not isinstance(children, (list, tuple)) or not all(checks.is_task_id(c) for c in children):
        return False, BAD_CHILDREN
    if not checks.is_finite(weight) or weight <= 0:
        return False, BAD_WEIGHT
    if not metatask:
        if children:
            return False, SIMPLE_WITH_CHILDREN
        if (not isinstance(position, (list, tuple)) or len(position) != 3
                or not all(checks.is_finite(v) for v in position)):
            return False, BAD_POSITION
    if not checks.is_stamp(stamp):
        return False, BAD_STAMP
    return True, ''


class Tasking:
    """The known task tree plus assignment and completion state; see the module docstring."""

    def __init__(self):
        self._tasks = {}        # id -> Task (root has parent None)
        self._stamps = {}       # id -> stamp of the stored message
        self._owner = {}        # id -> owner, for assigned tasks
        self._completed = set()

    # -- the tree

    def on_task(self, task_id, parent, children, weight, metatask, position, stamp):
        """Take in one Task message. Returns True when what is known about the task changed.

        `parent == task_id` marks the root. An older or equally old copy of a known task is
        ignored. Raises ValueError(reason) for a message that fails `check_task_message`.
        """
        ok, reason = check_task_message(task_id, parent, children, weight, metatask, position, stamp)
        if not ok:
            raise ValueError(reason)
        if task_id in self._stamps and stamp <= self._stamps[task_id]:
            return False
        task = Task(task_id, None if parent == task_id else parent, tuple(children), float(weight),
                    bool(metatask), None if metatask else tuple(float(v) for v in position))
        changed = self._tasks.get(task_id) != task
        self._tasks[task_id] = task
        self._stamps[task_id] = stamp
        return changed

    def add_branch(self, tasks, stamp):
        """Take in mission.Task records directly, e.g. the root and the new tasks returned by
        `TaskTree.add_branch` (7.6) on the agent where the operator added them. Other agents learn
        the same branch through `on_task`. Returns the ids that are now on the market."""
        before = set(self.market())
        for task in tasks:
            self.on_task(task.id, task.id if task.parent is None else task.parent, list(task.children),
                         task.weight, task.metatask, task.position, stamp)
        return sorted(set(self.market()) - before)

    def is_known(self, task_id):
        return task_id in self._tasks

    def task(self, task_id):
        """The known Task record, or None."""
        return self._tasks.get(task_id)

    def effective_value(self, task_id):
        """Definition 1, or None while the task or an ancestor is unknown."""
        return chain_value(self._tasks, task_id)

    # -- assignment state (from TaskStatus)

    def mark_assigned(self, task_id, owner):
        self._owner[task_id] = owner

    def release(self, task_id):
        """Put a task back on the market (no effect on a completed task: completion is final)."""
        self._owner.pop(task_id, None)

    def mark_completed(self, task_id):
        self._completed.add(task_id)

    def owner(self, task_id):
        """The assigned owner, or None."""
        return self._owner.get(task_id)

    def is_completed(self, task_id):
        return task_id in self._completed

    # -- views used by planning and bidding: {id: (position, effective value)}, ids ascending

    def market(self):
        """Simple tasks open for bids: known, value defined, not completed, not assigned."""
        return self.planning_view(t for t in self._tasks if t not in self._owner)

    def assigned_to(self, owner):
        """This owner's uncompleted tasks whose value is defined: the allocated set for planning."""
        return self.planning_view(t for t, o in self._owner.items() if o == owner)

    def planning_view(self, task_ids):
        """{id: (position, effective value)} for those ids that are known simple tasks with a
        defined value and not completed, in ascending id order."""
        view = {}
        for task_id in sorted(set(task_ids)):
            task = self._tasks.get(task_id)
            if task is None or task.metatask or task_id in self._completed:
                continue
            value = self.effective_value(task_id)
            if value is not None:
                view[task_id] = (task.position, value)
        return view


# ---------------------------------------------------------------------------- bidding clock

def parse_bidding_state(text):
    """'bidding 12' / 'auction 12' -> (phase, round). Raises ValueError for anything else."""
    parts = text.split() if isinstance(text, str) else []
    if len(parts) != 2 or parts[0] not in PHASES or not parts[1].isdigit():
        raise ValueError('bidding state must be "bidding <round>" or "auction <round>", got %r' % (text,))
    return parts[0], int(parts[1])


def format_bidding_state(phase, round_number):
    """(phase, round) -> the /Biddingstate string."""
    if phase not in PHASES or not checks.is_uint32(round_number):
        raise ValueError('bad bidding state %r %r' % (phase, round_number))
    return '%s %d' % (phase, round_number)


class BiddingClock:
    """Round r lasts from start + r*(bid_period + auction_period): bidding first, then auction.

    Rounds count from 0. A time before `start` counts as the start (round 0, bidding).
    """

    def __init__(self, bid_period, auction_period, start=0.0):
        self.bid_period = check('bid_period', bid_period, float, low=0.0, low_open=True)
        self.auction_period = check('auction_period', auction_period, float, low=0.0, low_open=True)
        self.start = check('start', start, float)

    @property
    def round_period(self):
        return self.bid_period + self.auction_period

    def state(self, now):
        """(phase, round) at time `now` (seconds)."""
        elapsed = max(0.0, now - self.start)
        round_number = int(elapsed // self.round_period)
        into_round = elapsed - round_number * self.round_period
        return (BIDDING if into_round < self.bid_period else AUCTION), round_number

    def next_change(self, now):
        """The time of the next phase change after `now`."""
        phase, round_number = self.state(now)
        round_start = self.start + round_number * self.round_period
        return round_start + (self.bid_period if phase == BIDDING else self.round_period)
