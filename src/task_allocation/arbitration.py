"""The authority check of one agent as a message-in, messages-out object (thesis 7.4, B.2.6).

``Arbiter`` wraps ``authority.DecisionTable`` (the override rule and the conflict records) and
adds what the authority node needs around it:

* **One path for every input.** A suggestion of the local auction, a completion of the local
  execution, and a ``TaskStatus`` received from another agent are all ``status.StatusRecord``s
  and go through ``receive``. The decider of a decision is the record's ``sender`` and its
  authority the record's ``authority`` (the decider's PageRank when it decided), so a decision
  compares the same way in every table it reaches, however many hops it took.
* **Duplicates are not news.** A copy of a decision the table already holds (same decider, stamp
  not newer) is ignored, so re-broadcasts do not echo between agents. Without this check the
  table's self-refresh rule would accept an equal-stamp copy again and again.
* **Completion is final** (DecisionTable.complete). Every robot that reports a task completed is
  kept, the first one is the task's completer; a later report by another robot is passed on once
  (the mission monitor lists such tasks), a repeated report not at all.
* **Release (B.2.6 re-auction).** The owner of a task may give it back to the market: a
  ``released`` record from the decision's owner, not older than the decision, removes the
  decision. A decision older than the latest release of its task is stale and ignored; a newer
  one is accepted as the first decision of a new market round.
* **Release of a lost owner's tasks (option, faults ``recovery``).** With ``orphan_release``
  an agent may release a task of another owner that it believes lost (task_allocation.liveness):
  a ``released`` record whose sender is not the owner. It passes the authority check when it is
  not older than the decision and its sender decided that decision, or outranks the decision's
  authority, or the decision was made by the lost owner itself (whose authority cannot be beaten
  while it is silent), or by an agent that this agent's own liveness finds silent too
  (``decider_silent``): with two robots lost, a decision one lost robot made for the other would
  otherwise outrank every release for ever (measured: Test 4, robot2 and robot3 lost, task 200
  in seeds 3 and 14 of 20). Without the option such a record is dropped (status.check_status).
* **Round-robin re-broadcast.** ``next_rebroadcast`` gives one record per call, so that knowledge
  spreads multi-hop over the lossy channel at a bounded rate (the node calls it on a slow
  timer). The full cycle goes through what this agent knows in ascending task order: a
  completed task's first completion; otherwise the task's latest release, if any, and then its
  decision, if any. The release is re-sent even after a newer decision: an agent that missed it
  still holds the released decision, which may outrank the new one, and only the release clears
  it (without it two agents could each believe the other robot owns the task, for ever).
* **Recent news more often.** With ``recent_count`` > 0 every second call instead cycles through
  the latest records of the ``recent_count`` tasks whose knowledge changed last here (a new
  completion, decision or release). On a saturated link most offers are dropped, and a full
  cycle of a few dozen records takes minutes to get one copy through; this way what changed
  lately, e.g. the last completion BASE still waits for, is re-sent every few seconds while old
  knowledge keeps its slower cycle. The number of messages per second does not change.

``receive`` returns an ``Outcome``: the records that changed this agent's knowledge (to publish on
the local ``taskstatus`` and once, at once, on ``out/taskstatus``) and the conflicts to log.
"""
from collections import namedtuple

from task_allocation.authority import DecisionTable
from task_allocation.status import ASSIGNED, COMPLETED, RELEASED, StatusRecord

Outcome = namedtuple('Outcome', 'changes conflicts')
NOTHING = Outcome((), ())

TOO_MANY_TASKS = 'too many tasks'


class Arbiter:
    """Decision table plus completions and releases of agent ``self_id``.

    ``max_tasks`` bounds how many distinct task ids the tables hold (untrusted input cannot make
    them grow without bound); ``receive`` raises ValueError(TOO_MANY_TASKS) beyond it.
    """

    def __init__(self, self_id, allow_self_refresh=True, max_tasks=4096, recent_count=0, rule='authority',
                 orphan_release=False, equal_authority='keep', decider_silent=None):
        self.self_id = self_id
        self.orphan_release = orphan_release
        self.decider_silent = decider_silent   # agent -> bool, this agent's liveness (recovery only)
        self.max_tasks = max_tasks
        self.recent_count = recent_count
        self.table = DecisionTable(self_id, allow_self_refresh=allow_self_refresh, rule=rule,
                                   equal_authority=equal_authority)
        self._completions = {}     # task -> {robot: StatusRecord}, in order of arrival
        self._first = {}           # task -> StatusRecord of the first completion
        self._released = {}        # task -> StatusRecord of the latest release
        self._cursor = None        # (task, kind) re-broadcast last in the full cycle
        self._latest = {}          # task -> (change number, latest record that changed it)
        self._changes = 0
        self._recent_cursor = None # task re-broadcast last in the recent cycle
        self._calls = 0

    # -- inputs

    def suggest(self, task, owner, authority, bid, now):
        """A suggestion of this agent's own auction (decider = this agent)."""
        return self.receive(StatusRecord(task, ASSIGNED, self.self_id, owner, float(authority),
                                         float(bid), float(now)))

    def complete(self, task, now):
        """This robot completed `task`."""
        return self.receive(StatusRecord(task, COMPLETED, self.self_id, self.self_id, 0.0, 0.0, float(now)))

    def release(self, task, now):
        """Give an own task back to the market (re-auction). Nothing happens if this agent is not
        the task's owner in its own table."""
        if self.table.owner(task) != self.self_id:
            return NOTHING
        return self.receive(StatusRecord(task, RELEASED, self.self_id, self.self_id, 0.0, 0.0, float(now)))

    def release_lost(self, owner, authority, now):
        """Release every unfinished task of ``owner`` (believed lost) on this agent's authority
        (orphan_release only); the Outcome holds the releases that passed the check."""
        if not self.orphan_release or owner == self.self_id:
            return NOTHING
        changes = []
        for task in self.table.tasks_of(owner):
            outcome = self.receive(StatusRecord(task, RELEASED, self.self_id, owner, float(authority), 0.0,
                                                float(now)))
            changes.extend(outcome.changes)
        return Outcome(tuple(changes), ())

    def receive(self, record):
        """Take in one record (already validated with status.check_status) -> Outcome."""
        if not self._known(record.task) and len(self.tasks()) >= self.max_tasks:
            raise ValueError(TOO_MANY_TASKS)
        if record.status == ASSIGNED:
            outcome = self._on_decision(record)
        elif record.status == COMPLETED:
            outcome = self._on_completion(record)
        elif record.status == RELEASED:
            outcome = self._on_release(record)
        else:
            return NOTHING
        for changed in outcome.changes:
            self._changes += 1
            self._latest[changed.task] = (self._changes, changed)
        return outcome

    def _on_decision(self, record):
        task = record.task
        if task in self.table.completed:
            return NOTHING
        released = self._released.get(task)
        if released is not None and record.stamp <= released.stamp:
            return NOTHING
        old = self.table.decision(task)
        if old is not None and old.decider == record.sender and record.stamp <= old.stamp:
            return NOTHING
        accepted, conflict = self.table.propose(task, record.owner, record.sender, record.authority,
                                                record.bid, record.stamp)
        if not accepted:
            return NOTHING
        return Outcome((record,), (conflict,) if conflict is not None else ())

    def _on_completion(self, record):
        robots = self._completions.setdefault(record.task, {})
        if record.owner in robots:
            return NOTHING
        robots[record.owner] = record
        self._first.setdefault(record.task, record)
        self.table.complete(record.task, record.owner)
        return Outcome((record,), ())

    def _on_release(self, record):
        task = record.task
        if task in self.table.completed:
            return NOTHING
        previous = self._released.get(task)
        if previous is not None and record.stamp <= previous.stamp:
            return NOTHING
        old = self.table.decision(task)
        if old is not None and (old.owner != record.owner or old.stamp > record.stamp):
            return NOTHING
        if record.sender != record.owner:
            if not self.orphan_release:
                return NOTHING
            if old is not None and not (record.sender == old.decider or record.authority > old.authority
                                        or old.decider == old.owner
                                        or (self.decider_silent is not None and self.decider_silent(old.decider))):
                return NOTHING
        self.table.decisions.pop(task, None)
        self._released[task] = record
        return Outcome((record,), ())

    # -- views

    def _known(self, task):
        return task in self.table.decisions or task in self._completions or task in self._released

    def tasks(self):
        """Every task id this agent holds a record for, ascending."""
        return sorted(set(self.table.decisions) | set(self._completions) | set(self._released))

    def owner(self, task):
        return self.table.owner(task)

    def completers(self, task):
        """Robots that reported `task` completed, in order of arrival."""
        return list(self._completions.get(task, {}))

    def record(self, task):
        """The record that states this agent's knowledge of `task`: its first completion, else
        its decision, else its latest release; None for an unknown task."""
        if task in self._first:
            return self._first[task]
        decision = self.table.decision(task)
        if decision is not None:
            return StatusRecord(task, ASSIGNED, decision.decider, decision.owner, decision.authority,
                                decision.bid, decision.stamp)
        return self._released.get(task)

    def _entries(self):
        """(task, kind) pairs of the re-broadcast cycle, in cycle order."""
        out = []
        for task in self.tasks():
            if task in self._first:
                out.append((task, 0))
                continue
            if task in self._released:
                out.append((task, 1))
            if task in self.table.decisions:
                out.append((task, 2))
        return out

    def next_rebroadcast(self):
        """The next record to re-send (see the module docstring), or None."""
        self._calls += 1
        if self.recent_count > 0 and self._calls % 2 == 0 and self._latest:
            return self._next_recent()
        return self._next_in_cycle()

    def _next_recent(self):
        newest = sorted(self._latest, key=lambda t: self._latest[t][0])[-self.recent_count:]
        recent = sorted(newest)
        later = [t for t in recent if self._recent_cursor is None or t > self._recent_cursor]
        self._recent_cursor = later[0] if later else recent[0]
        return self._latest[self._recent_cursor][1]

    def _next_in_cycle(self):
        entries = self._entries()
        if not entries:
            return None
        later = [e for e in entries if self._cursor is None or e > self._cursor]
        self._cursor = later[0] if later else entries[0]
        task, kind = self._cursor
        if kind == 1:
            return self._released[task]
        return self.record(task)
