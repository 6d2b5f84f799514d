"""movetogoal (thesis B.1.4): turns the plan's target into the vehicle's goal.

Subscribes: destination (geometry_msgs/PointStamped, the position of the task being executed,
  from execution, or the formation goal from swarmfollow)
Publishes:  goal (geometry_msgs/PoseStamped, frame odom) for the vehicle simulator
"""
import math

from geometry_msgs.msg import PointStamped, PoseStamped

from swarm_main.convert import goal_pose
from swarm_runtime.nodeutil import DropCounter, scenario_nodes


class MoveToGoal(object):
    def __init__(self, ctx):
        self.ctx = ctx
        self.drops = DropCounter(ctx)
        self.pub = ctx.publisher('goal', PoseStamped, queue_size=1)
        ctx.subscribe('destination', PointStamped, self.on_destination, queue_size=1,
                      required='execution' in scenario_nodes(ctx)['robot'])

    def on_destination(self, msg):
        p = msg.point
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            self.drops.drop('non-finite destination')
            return
        self.pub.publish(goal_pose(p, self.ctx.now()))
