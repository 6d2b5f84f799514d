"""``BoundedTasking``: a ``tasking.Tasking`` that holds at most ``max_tasks`` tasks, so Task
messages from other agents cannot grow an agent's memory without bound (no ROS here).

The message <-> record conversions that used to live here are in ``swarm_main.convert``.
"""
from task_allocation.tasking import Tasking

TOO_MANY_TASKS = 'too many tasks'


class BoundedTasking(Tasking):
    """Tasking with at most `max_tasks` known tasks: a Task message for a new id beyond that
    raises ValueError(TOO_MANY_TASKS); known ids are still updated."""

    def __init__(self, max_tasks):
        super().__init__()
        self.max_tasks = max_tasks
        self._count = 0

    def on_task(self, task_id, parent, children, weight, metatask, position, stamp):
        new = not self.is_known(task_id)
        if new and self._count >= self.max_tasks:
            raise ValueError(TOO_MANY_TASKS)
        changed = super().on_task(task_id, parent, children, weight, metatask, position, stamp)
        if new and self.is_known(task_id):
            self._count += 1
        return changed
