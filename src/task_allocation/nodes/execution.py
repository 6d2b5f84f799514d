"""execution (thesis B.1.4, C.4.5), robots only: drives to the first task of the plan.

Sends the position of the plan's first task to movetogoal as the destination. Within
~tolerance metres of it the task is completed: a "completed" TaskStatus goes to the authority
check (which records it and passes it on towards BASE) and the robot moves on with the next plan
(task_allocation.execution.Executor).

Subscribes: plan (std_msgs/Int32 from bidding, -1 none), odom (nav_msgs/Odometry), task, in/task
  (adaptive_autonomy/Task: task positions; bad messages dropped and counted)
Publishes:  destination (geometry_msgs/PointStamped, frame odom, at once when it changes and
  again at ~execution_rate), executing (std_msgs/Bool, at ~execution_rate and on change),
  completed (adaptive_autonomy/TaskStatus "completed", owner = this robot)
Parameters (config/mission.yaml): ~tolerance (m, > 0), ~execution_rate (Hz sim), ~max_tasks;
  agent_name
Energy-aware (config/energy.yaml ~energy_aware; off = the thesis): subscribes home (std_msgs/Bool,
  from bidding); while true the destination is /base_position and executing stays true (swarmfollow
  keeps quiet), whatever the plan says.
"""
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Int32

from adaptive_autonomy.msg import Task, TaskStatus
from swarm_main.convert import point_stamped
from swarm_runtime.convert import point
from task_allocation.convert import receive_task, status_msg
from swarm_runtime.nodeutil import DropCounter
from swarm_runtime.options import option
from swarm_runtime.params import ParamError
from task_allocation.execution import Executor
from task_allocation.messages import BoundedTasking
from task_allocation.status import COMPLETED, StatusRecord


class Execution(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        try:
            self.core = Executor(ctx.param('~tolerance', low=0.0, low_open=True))
        except ValueError as err:
            if isinstance(err, ParamError):
                raise
            raise ParamError('parameter ~tolerance: %s' % err)
        self.tasking = BoundedTasking(ctx.param('~max_tasks', kind=int, low=1))
        self.drops = DropCounter(ctx)
        self.plan = None
        self.position = None
        self.executing = None
        self.destination = None
        self.destination_pub = ctx.publisher('destination', PointStamped, queue_size=1)
        self.executing_pub = ctx.publisher('executing', Bool, queue_size=1)
        self.completed_pub = ctx.publisher('completed', TaskStatus, queue_size=10)
        ctx.subscribe('plan', Int32, self.on_plan, queue_size=1)
        ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1)
        # task: only taskfeed (BASE) publishes it, so a robot's is never connected.
        ctx.subscribe('task', Task, self.on_task, queue_size=50, required=False)
        ctx.subscribe('in/task', Task, self.on_task, queue_size=50)
        ctx.timer(1.0 / ctx.param('~execution_rate', low=0.0, low_open=True), self.on_timer)
        self.home = None    # BASE's position while coming home
        if option(ctx, 'energy_aware', kind=bool):
            self.base = tuple(float(v) for v in ctx.raw_param('/base_position'))
            ctx.subscribe('home', Bool, self.on_home, queue_size=1, required=False)

    def on_home(self, msg):
        self.home = self.base if msg.data else None
        self.step(self.ctx.now(), periodic=False)

    def on_task(self, msg):
        receive_task(self.tasking, self.drops, msg)

    def on_plan(self, msg):
        self.plan = msg.data if msg.data >= 0 else None
        self.step(self.ctx.now(), periodic=False)

    def on_odom(self, msg):
        self.position = point(msg.pose.pose.position)

    def on_timer(self, now):
        self.step(now, periodic=True)

    def step(self, now, periodic):
        if self.home is not None:
            if periodic or self.destination != self.home:
                self.destination_pub.publish(point_stamped(self.home, now))
            self.destination = self.home
            if periodic or not self.executing:
                self.executing = True
                self.executing_pub.publish(Bool(data=True))
            return
        task = self.tasking.task(self.plan) if self.plan is not None else None
        position = task.position if task is not None and not task.metatask else None
        result = self.core.step(self.plan, position, self.position)
        if result.completed is not None:
            self.ctx.loginfo('execution: %s completed task %d', self.agent, result.completed)
            self.completed_pub.publish(status_msg(StatusRecord(result.completed, COMPLETED, self.agent,
                                                               self.agent, 0.0, 0.0, now)))
        if result.destination is not None and (periodic or result.destination != self.destination):
            self.destination_pub.publish(point_stamped(result.destination, now))
        self.destination = result.destination
        if periodic or result.executing != self.executing:
            self.executing = result.executing
            self.executing_pub.publish(Bool(data=result.executing))
