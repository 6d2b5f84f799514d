"""localstatemessage (thesis 7.2, B.1.3): compiles this agent's state into one StateRelay.

Subscribes: odom (nav_msgs/Odometry), plan (std_msgs/Int32, current task id, -1 none),
  battery (std_msgs/Int32); BASE has no odometry and uses /base_position.
Publishes:  state (adaptive_autonomy/StateRelay) at ~state_rate, once odometry is known.
Parameters (config/state_sync.yaml): ~state_rate (Hz sim); agent_name (the namespace's agent),
  /base_position (BASE only)
"""
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from std_msgs.msg import Int32

from adaptive_autonomy.msg import StateRelay
from swarm_runtime.convert import stamp
from swarm_runtime.nodeutil import agent_set, scenario_nodes


class LocalStateMessage(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.agent = ctx.raw_param('agent_name')
        base, _, _ = agent_set(ctx)
        nodes = scenario_nodes(ctx)
        self.position = None
        is_base = self.agent == base
        if is_base:
            self.position = Point(*ctx.raw_param('/base_position'))
        self.task = -1
        self.battery = 100
        # BASE has no vehicle, so nobody publishes its odom, plan or battery.
        simulated = not is_base and 'vehicle_simulator' in nodes['global']
        ctx.subscribe('odom', Odometry, self.on_odom, queue_size=1, required=simulated)
        ctx.subscribe('plan', Int32, self.on_plan, queue_size=1, required=not is_base and ('bidding' in nodes['robot'] or 'cbba' in nodes['robot']))
        ctx.subscribe('battery', Int32, self.on_battery, queue_size=1, required=simulated)
        self.pub = ctx.publisher('state', StateRelay, queue_size=1)
        ctx.timer(1.0 / ctx.param('~state_rate', low=0.0, low_open=True), self.on_timer)

    def on_odom(self, msg):
        self.position = msg.pose.pose.position

    def on_plan(self, msg):
        self.task = msg.data

    def on_battery(self, msg):
        self.battery = max(-128, min(127, msg.data))   # int8 field

    def on_timer(self, now):
        if self.position is None:
            return
        self.pub.publish(StateRelay(sender=self.agent, id=self.agent, stamp=stamp(now),
                                    battery=self.battery, pos=self.position,
                                    destination=Point(), task=self.task))
