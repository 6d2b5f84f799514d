"""Task execution of one robot (thesis B.1.4, C.4.5) without ROS.

The robot drives to the first task of its plan. Within ``tolerance`` metres of the task's
position (3-D distance, bound included) the task is completed: ``step`` reports it once and the
robot moves on to whatever the plan says next. The plan comes from the bidding process, which
learns of the completion only through the authority check, so for a short while the plan may
still name the task just completed: such a task is never driven to or reported again.

``step(plan_task, task_position, own_position)`` -> ``Step(destination, completed, executing)``:

* ``plan_task`` None (no plan, thesis -1), a task completed here already, or an unknown position
  (the Task message has not arrived, or no odometry yet): nothing to do, ``executing`` False.
* within tolerance: ``completed`` is the task id, ``executing`` False (the robot is free until
  the next plan arrives).
* otherwise ``destination`` is the task position and ``executing`` True.
"""
import math
from collections import namedtuple

from swarm_runtime import checks

Step = namedtuple('Step', 'destination completed executing')
IDLE = Step(None, None, False)


class Executor:
    def __init__(self, tolerance):
        if not checks.is_finite(tolerance) or tolerance <= 0:
            raise ValueError('tolerance must be a finite number > 0, got %r' % (tolerance,))
        self.tolerance = float(tolerance)
        self.done = set()

    def step(self, plan_task, task_position, own_position):
        if plan_task is None or plan_task in self.done or task_position is None or own_position is None:
            return IDLE
        if math.dist(own_position, task_position) <= self.tolerance:
            self.done.add(plan_task)
            return Step(None, plan_task, False)
        return Step(tuple(task_position), None, True)
