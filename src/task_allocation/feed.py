"""Releasing a mission's tasks to the swarm (thesis 7.5, 7.6, B.2.3) without ROS: the core of
the taskfeed node at BASE.

Release. "A simple task is released on the market by its parent meta-task" (7.5). The thesis
does not say when; this feed releases by auction round, ``per_round`` simple tasks per meta-task
per round:

* a meta-task is released with its parent (the root at the first round): it carries no work and
  other agents need it to compute effective values (Definition 1);
* at every round each released meta-task releases its next ``per_round`` simple children, in the
  order of its ``children`` list, so every branch of the tree has work on the market at once;
* ``per_round = 0`` releases the whole tree at the first round.

``release_round(r, now)`` catches up every round up to ``r`` not released yet (a missed round
still counts) and returns the newly released ids, parents before children. A released task keeps
its version stamp (``stamp(id)``), the time it was released or last changed, so a re-sent Task
message is the same message and ``Tasking`` keeps it only once.

Re-broadcast. The channel is lossy, so released tasks are sent again and again:
``next_broadcast()`` gives first every task released or changed and not sent yet; after that
every second call gives the next *open* task (released, simple, neither assigned nor completed as
far as BASE knows: ``mark_assigned``, ``mark_released``, ``mark_completed``), round-robin, so that
what the market still needs reaches a robot that passes by BASE within seconds; the other calls
cycle round-robin through every released task that still matters: simple tasks whose completion
has not reached BASE and meta-tasks with such a task below them. A finished mission sends
nothing.

Operator intervention (7.6). ``add_branch(entries, now)`` grows the tree under the root
(``mission.TaskTree.add_branch``, validated like a mission file, MissionError on a bad branch
with the tree unchanged). The root gets a new stamp (its children changed) and is sent again;
new meta-tasks are released at once, new simple tasks by the same per-round rule as the rest.
"""
from collections import deque

from swarm_runtime.params import check


class TaskFeed:
    def __init__(self, tree, per_round=1):
        self.tree = tree
        self.per_round = check('per_round', per_round, int, low=0)
        self._stamps = {}          # released id -> version stamp
        self._order = []           # released ids in release order
        self._completed = set()
        self._assigned = set()
        self._unsent = deque()     # released or changed, not broadcast since
        self._cursor = -1          # index into _order of the last round-robin broadcast
        self._open_cursor = None   # id of the last open task broadcast
        self._calls = 0
        self._next_round = 0

    # -- release

    def is_released(self, task_id):
        return task_id in self._stamps

    def stamp(self, task_id):
        return self._stamps[task_id]

    def released(self):
        """Released ids in release order."""
        return list(self._order)

    def _release(self, task_id, now, out):
        self._stamps[task_id] = float(now)
        self._order.append(task_id)
        self._unsent.append(task_id)
        out.append(task_id)

    def _release_metas(self, now, out):
        """Release the root and every meta-task whose parent is released (to a fixpoint)."""
        if not self.is_released(self.tree.root):
            self._release(self.tree.root, now, out)
        changed = True
        while changed:
            changed = False
            for task_id in list(self._order):
                for child in self.tree.tasks[task_id].children:
                    if not self.is_released(child) and self.tree.tasks[child].metatask:
                        self._release(child, now, out)
                        changed = True

    def _step(self, now, out):
        self._release_metas(now, out)
        for task_id in [t for t in self._order if self.tree.tasks[t].metatask]:
            pending = [c for c in self.tree.tasks[task_id].children
                       if not self.is_released(c) and not self.tree.tasks[c].metatask]
            for child in (pending if self.per_round == 0 else pending[:self.per_round]):
                self._release(child, now, out)

    def release_round(self, round_number, now):
        """Release what rounds up to `round_number` release -> newly released ids."""
        out = []
        while self._next_round <= round_number:
            self._step(now, out)
            self._next_round += 1
        return out

    # -- operator

    def add_branch(self, entries, now):
        """Grow the tree under the root -> ids released or changed now (root first)."""
        self.tree.add_branch(entries)
        out = []
        if self.is_released(self.tree.root):
            self._stamps[self.tree.root] = float(now)
            self._unsent.append(self.tree.root)
            out.append(self.tree.root)
            self._release_metas(now, out)
        return out

    # -- broadcast

    def mark_completed(self, task_id):
        """A completion of this simple task reached BASE: stop re-sending it."""
        self._completed.add(task_id)

    def mark_assigned(self, task_id):
        """BASE knows a decision for this task: it is no longer open."""
        self._assigned.add(task_id)

    def mark_released(self, task_id):
        """Its owner gave the task back to the market (re-auction): open again."""
        self._assigned.discard(task_id)

    def open_tasks(self):
        """Released simple tasks neither assigned nor completed as far as BASE knows, ascending."""
        return sorted(t for t in self._stamps if not self.tree.tasks[t].metatask
                      and t not in self._completed and t not in self._assigned)

    def _matters(self, task_id):
        task = self.tree.tasks[task_id]
        if not task.metatask:
            return task_id not in self._completed
        return any(self._matters(child) for child in task.children)

    def has_unsent(self):
        """True while a task released or changed and still mattering has not been sent yet."""
        while self._unsent and not self._matters(self._unsent[0]):
            self._unsent.popleft()
        return bool(self._unsent)

    def next_broadcast(self):
        """The id of the next Task message to send, or None when nothing needs sending."""
        if self.has_unsent():
            return self._unsent.popleft()
        self._calls += 1
        open_tasks = self.open_tasks() if self._calls % 2 == 0 else []
        if open_tasks:
            later = [t for t in open_tasks if self._open_cursor is None or t > self._open_cursor]
            self._open_cursor = later[0] if later else open_tasks[0]
            return self._open_cursor
        for _ in range(len(self._order)):
            self._cursor = (self._cursor + 1) % len(self._order)
            task_id = self._order[self._cursor]
            if self._matters(task_id):
                return task_id
        return None

    def done(self):
        """True when every simple task of the tree is released and completed."""
        return all(t in self._completed for t in self.tree.simple_tasks())
