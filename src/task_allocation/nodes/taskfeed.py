"""taskfeed (thesis 7.5, 7.6, B.2.3), BASE only: releases the mission's task tree to the swarm.

Loads and validates the mission file (task_allocation.mission); an invalid file stops the node
at once with one line naming the file and the task, exit status 2, before sim time starts.
Releases tasks by auction round (task_allocation.feed: meta-tasks with their parent,
~release_per_round simple tasks per meta-task per round, 0 = all at once) and sends them at
~task_rate (each gap jittered by +-~send_jitter, task_allocation.jitter), new ones first, then
round-robin until their completion has reached BASE, because the channel is lossy; every second
send is a task still open on the market, as far as BASE knows. With ~resend_rate > 0 (improved mode
option) the round-robin re-sends go at that rate instead, new and changed tasks still at
~task_rate. The operator can add a branch
under the root while the mission runs (graceful human intervention, 7.6).

Subscribes: /Biddingstate (std_msgs/String: a new round releases tasks),
  taskstatus (adaptive_autonomy/TaskStatus, BASE's authority check: completions stop re-sending,
  decisions and releases tell which tasks are still open on the market),
  add_branch (std_msgs/String: YAML, a list of task entries in the mission-file format, or a
  mapping with key `tasks`; entries not listed as a child of another new entry hang under the
  root. A bad branch is logged and ignored.)
Publishes:  out/task and task (adaptive_autonomy/Task: to the swarm and to BASE's own auction),
  branch_added (std_msgs/String: the YAML of every accepted branch, for the monitor),
  mission_tree (std_msgs/String, latched: the whole tree as mission-file YAML, again after a branch)
Parameters: ~mission (path; default /scenario/mission, set by scenario.launch's `mission` arg),
  config/mission.yaml: ~area ([[xmin, ymin, zmin], [xmax, ymax, zmax]] m), ~release_per_round
  (int >= 0), ~task_rate (Hz sim), ~resend_rate (Hz sim, 0 = task_rate), ~send_jitter (0..1)
  (mode:=improved may override release_per_round, task_rate and resend_rate, swarm_runtime.options);
  agent_name, /scenario/seed
"""
import yaml
from std_msgs.msg import String

from adaptive_autonomy.msg import Task, TaskStatus
from swarm_runtime.nodeutil import jitter_key
from swarm_runtime.options import option
from swarm_runtime.params import ParamError
from task_allocation.convert import task_msg
from task_allocation.feed import TaskFeed as Feed
from task_allocation.jitter import Jitter
from task_allocation.mission import MissionError, load_mission, mission_text
from task_allocation.status import ASSIGNED, COMPLETED, RELEASED
from task_allocation.tasking import parse_bidding_state


def load_configured_mission(ctx):
    """The mission of ~mission (or /scenario/mission) in ~area; a bad one is a ParamError."""
    path = ctx.raw_param('~mission', None) or ctx.raw_param('/scenario/mission', '')
    if not path:
        raise ParamError('parameter ~mission: missing (no mission file given)')
    try:
        return load_mission(path, ctx.raw_param('~area'))
    except MissionError as err:
        raise ParamError(str(err))


class TaskFeed(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        self.feed = Feed(load_configured_mission(ctx), option(ctx, 'release_per_round', kind=int, low=0))
        self.jitter = Jitter(1.0 / option(ctx, 'task_rate', low=0.0, low_open=True),
                             ctx.param('~send_jitter', low=0.0, high=1.0, high_open=True),
                             jitter_key(ctx, self.agent, 'taskfeed'))
        resend_rate = option(ctx, 'resend_rate', low=0.0)
        self.resend_period = 1.0 / resend_rate if resend_rate > 0.0 else None
        self.out_pub = ctx.publisher('out/task', Task, queue_size=10)
        self.local_pub = ctx.publisher('task', Task, queue_size=50)
        self.branch_pub = ctx.publisher('branch_added', String, queue_size=10)
        # Latched, so a bag (and the view, swarm_main.view) holds every task from t = 0.
        self.tree_pub = ctx.publisher('mission_tree', String, latch=True, queue_size=1)
        self.tree_pub.publish(String(data=mission_text(self.feed.tree)))
        ctx.subscribe('/Biddingstate', String, self.on_bidding_state, queue_size=5)
        ctx.subscribe('taskstatus', TaskStatus, self.on_status, queue_size=100)
        ctx.subscribe('add_branch', String, self.on_add_branch, queue_size=5, required=False)
        self.schedule()
        ctx.loginfo('taskfeed: mission %s, %d simple tasks', self.feed.tree.name,
                    len(self.feed.tree.simple_tasks()))

    def on_bidding_state(self, msg):
        try:
            _, round_number = parse_bidding_state(msg.data)
        except ValueError:
            return
        released = self.feed.release_round(round_number, self.ctx.now())
        if released:
            self.ctx.loginfo('taskfeed: round %d releases %s', round_number, released)

    def on_status(self, msg):
        if msg.id not in self.feed.tree.tasks:
            return
        if msg.status == COMPLETED:
            self.feed.mark_completed(msg.id)
        elif msg.status == ASSIGNED:
            self.feed.mark_assigned(msg.id)
        elif msg.status == RELEASED:
            self.feed.mark_released(msg.id)

    def on_add_branch(self, msg):
        try:
            data = yaml.safe_load(msg.data)
            entries = data.get('tasks') if isinstance(data, dict) else data
            changed = self.feed.add_branch(entries, self.ctx.now())
        except (yaml.YAMLError, MissionError, TypeError, ValueError, AttributeError) as err:
            self.ctx.logerr('taskfeed: branch rejected: %s', ' '.join(str(err).split()))
            return
        self.ctx.loginfo('taskfeed: branch added under the root: %s', changed)
        self.branch_pub.publish(String(data=yaml.safe_dump(entries)))
        self.tree_pub.publish(String(data=mission_text(self.feed.tree)))

    def schedule(self):
        # Before the first release nothing is a re-send: the first tasks go out at task_rate.
        resend = self.resend_period is not None and bool(self.feed.released()) and not self.feed.has_unsent()
        self.ctx.timer(self.jitter.next_delay(self.resend_period if resend else None), self.on_timer, oneshot=True)

    def on_timer(self, _now):
        self.schedule()
        task_id = self.feed.next_broadcast()
        if task_id is None:
            return
        msg = task_msg(self.agent, self.feed.tree.tasks[task_id], self.feed.stamp(task_id))
        self.out_pub.publish(msg)
        self.local_pub.publish(msg)
