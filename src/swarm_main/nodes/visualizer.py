"""visualizer: the swarm as one RViz MarkerArray, from recorded topics only.

One per scenario (``view:=true`` on scenario.launch / run_scenario), or fed by ``rosbag play``
(launch/replay.launch): it reads nothing but topics a bag holds, so a replay draws what the live
run drew. What is drawn and how a task's state is decided: swarm_main.view.

Subscribes: /scenario (std_msgs/String, latched: robots, BASE's position, min_dist, max_dist,
  max_bps), /channel/stats (adaptive_autonomy/ChannelStats: each link's current bit rate),
  /<base>/mission_tree (std_msgs/String, latched, taskfeed: every task from t = 0),
  /<base>/task (adaptive_autonomy/Task: released tasks), and once /scenario has named the
  robots: /<agent>/taskstatus (every agent's authority), /<robot>/odom, /<robot>/battery
  (std_msgs/Int32), /<robot>/plan (std_msgs/Int32: the task it works on). None is required
  (an observer never holds up the start of sim time).
Publishes:  /view/markers (visualization_msgs/MarkerArray, frame ``odom``): a DELETEALL marker,
  then every marker of swarm_main.view.markers, ~rate times per sim second.
Parameters: ~rate (Hz sim, config/visualizer.yaml), /base_name (config/scenario.yaml).
"""
import functools

from nav_msgs.msg import Odometry
from std_msgs.msg import Int32, String
from visualization_msgs.msg import Marker, MarkerArray

from adaptive_autonomy.msg import ChannelStats, Task, TaskStatus
from swarm_runtime.convert import point, stamp
from swarm_runtime.nodeutil import DropCounter
from swarm_main.view import ViewState, markers

TOPIC = '/view/markers'
FRAME = 'odom'   # REP 105: the world-fixed frame the simulator's odometry is in
TYPES = {'SPHERE': Marker.SPHERE, 'CUBE': Marker.CUBE, 'CYLINDER': Marker.CYLINDER,
         'TEXT': Marker.TEXT_VIEW_FACING, 'LINE_LIST': Marker.LINE_LIST, 'LINE_STRIP': Marker.LINE_STRIP}


def marker_msg(m, seconds):
    """A plain marker dict (swarm_main.view) as a visualization_msgs/Marker."""
    from geometry_msgs.msg import Point
    from std_msgs.msg import ColorRGBA
    msg = Marker(ns=m['ns'], id=m['id'], type=TYPES[m['type']], action=Marker.ADD, text=m['text'])
    msg.header.frame_id = FRAME
    msg.header.stamp = stamp(seconds)
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = m['position']
    msg.pose.orientation.w = 1.0
    msg.scale.x, msg.scale.y, msg.scale.z = m['scale']
    msg.color = ColorRGBA(*m['color'])
    msg.points = [Point(*p) for p in m['points']]
    return msg


def marker_array(plain, seconds):
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = FRAME
    clear.header.stamp = stamp(seconds)
    return MarkerArray(markers=[clear] + [marker_msg(m, seconds) for m in plain])


class Visualizer(object):
    def __init__(self, ctx):
        self.ctx = ctx
        period = 1.0 / ctx.param('~rate', low=0.0, low_open=True)
        self.base = ctx.raw_param('/base_name')
        self.state = ViewState(self.base)
        self.drops = DropCounter(ctx)
        self.followed = set()
        self.pub = ctx.publisher(TOPIC, MarkerArray, queue_size=1)
        ctx.subscribe('/scenario', String, self.on_scenario, queue_size=1, required=False)
        ctx.subscribe('/channel/stats', ChannelStats, self.on_stats, queue_size=1, required=False)
        ctx.subscribe('/%s/mission_tree' % self.base, String, self.on_mission, queue_size=1, required=False)
        ctx.subscribe('/%s/task' % self.base, Task, self.on_task, queue_size=50, required=False)
        self.follow(self.base, robot=False)
        ctx.timer(period, self.on_timer)

    def follow(self, agent, robot=True):
        """Subscribe to ``agent``'s recorded topics (once)."""
        if agent in self.followed:
            return
        self.followed.add(agent)
        ctx = self.ctx
        ctx.subscribe('/%s/taskstatus' % agent, TaskStatus, self.on_status, queue_size=100, required=False)
        if robot:
            ctx.subscribe('/%s/odom' % agent, Odometry, functools.partial(self.on_odom, agent),
                          queue_size=1, required=False)
            ctx.subscribe('/%s/battery' % agent, Int32, functools.partial(self.on_battery, agent),
                          queue_size=1, required=False)
            ctx.subscribe('/%s/plan' % agent, Int32, functools.partial(self.on_plan, agent),
                          queue_size=1, required=False)

    def on_scenario(self, msg):
        if not self.state.on_scenario(msg.data):
            self.drops.drop('scenario: not a YAML mapping')
            return
        for robot in self.state.robots:
            self.follow(robot)

    def on_mission(self, msg):
        if not self.state.on_mission(msg.data):
            self.drops.drop('mission_tree: no simple task with a position')

    def on_task(self, msg):
        if not msg.metatask:
            self.state.on_released(msg.id)

    def on_status(self, msg):
        self.state.on_status(msg.id, msg.status, msg.owner, msg.stamp.to_sec())

    def on_odom(self, robot, msg):
        self.state.on_position(robot, point(msg.pose.pose.position))

    def on_battery(self, robot, msg):
        self.state.on_battery(robot, msg.data)

    def on_plan(self, robot, msg):
        self.state.on_plan(robot, msg.data)

    def on_stats(self, msg):
        self.state.on_links([(link.src, link.dst, link.bps) for link in msg.links])

    def on_timer(self, now):
        self.pub.publish(marker_array(markers(self.state), now))

    def diagnostics(self, now):
        """For swarm_runtime.diagnostics: what the view holds."""
        return {'values': {'robots': len(self.state.robots), 'tasks': len(self.state.tasks),
                           'links': len(self.state.links)}}
