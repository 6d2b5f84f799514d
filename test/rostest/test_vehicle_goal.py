#!/usr/bin/env python3
"""rostest: the vehicle simulator drives a robot to its goal at the configured speed."""
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Int32

SPEED = 0.8
START = (1.0, 2.0, -5.0)
GOAL = (7.0, 10.0, -5.0)   # 10 m away -> 12.5 s


class VehicleGoalTest(unittest.TestCase):
    def setUp(self):
        self.odom = []
        self.battery = []
        self.cond = threading.Condition()
        rospy.Subscriber('/robot1/odom', Odometry, self.on_odom)
        rospy.Subscriber('/robot1/battery', Int32, lambda m: self.battery.append(m.data))
        self.goal_pub = rospy.Publisher('/robot1/goal', PoseStamped, queue_size=1, latch=True)

    def on_odom(self, msg):
        with self.cond:
            self.odom.append(msg)
            self.cond.notify_all()

    def position(self, msg):
        p = msg.pose.pose.position
        return (p.x, p.y, p.z)

    def test_reaches_goal_at_speed(self):
        with self.cond:
            self.assertTrue(self.cond.wait_for(lambda: self.odom, 30.0), 'no odometry')
            first = self.odom[-1]
        self.assertEqual(first.header.frame_id, 'odom')
        self.assertEqual(first.child_frame_id, 'base_link')
        self.assertEqual(self.position(first), START)
        goal = PoseStamped()
        goal.header.frame_id = 'odom'
        goal.pose.position.x, goal.pose.position.y, goal.pose.position.z = GOAL
        self.goal_pub.publish(goal)
        with self.cond:
            # The first odometry that moved tells when the goal was taken.
            self.assertTrue(self.cond.wait_for(lambda: any(self.position(m) != START for m in self.odom), 30.0))
            self.assertTrue(self.cond.wait_for(
                lambda: math.dist(self.position(self.odom[-1]), GOAL) < 1e-6, 60.0), 'goal not reached')
            msgs = list(self.odom)
        moving = [m for m in msgs if self.position(m) != START]
        t_last_still = max(m.header.stamp.to_sec() for m in msgs if self.position(m) == START)
        t_arrive = min(m.header.stamp.to_sec() for m in moving if math.dist(self.position(m), GOAL) < 1e-6)
        expected = math.dist(START, GOAL) / SPEED
        # The goal lands between two odometry steps (0.1 s sim at 10 Hz, coarser on a slow clock).
        self.assertGreaterEqual(t_arrive - t_last_still, expected - 1e-6)
        self.assertLessEqual(t_arrive - t_last_still, expected + 0.6)
        mid = [m for m in moving if math.dist(self.position(m), GOAL) > 1.0]
        self.assertTrue(mid)
        for m in mid[1:]:
            self.assertAlmostEqual(m.twist.twist.linear.x, SPEED, places=3)
        self.assertLess(self.battery[-1], 100)


if __name__ == '__main__':
    rospy.init_node('test_vehicle_goal')
    rostest.rosrun('adaptive_autonomy', 'vehicle_goal', VehicleGoalTest)
