#!/usr/bin/env python3
"""rostest: scenario.launch brings up every node of config/nodes.yaml for every agent, the
clock runs, every robot publishes odometry and every agent has its in/ topics."""
import threading
import unittest

import rosgraph
import rosnode
import rospy
import rostest
from nav_msgs.msg import Odometry

from swarm_runtime.roster import agent_names


class LaunchUpTest(unittest.TestCase):
    def test_all_agents_up(self):
        base, robots = agent_names(rospy.get_param)
        nodes = rospy.get_param('/scenario/nodes')
        expected = ({'/%s/%s' % (r, n) for r in robots for n in nodes['robot']}
                    | {'/%s/%s' % (base, n) for n in nodes['base']}
                    | {'/' + n for n in nodes['global']})
        # Sim time starts only once every listed node reported ready.
        started = threading.Event()
        rospy.Timer(rospy.Duration(0.1), lambda _: started.set(), oneshot=True)
        self.assertTrue(started.wait(300.0), 'the clock never started')
        running = set(rosnode.get_node_names())
        helpers = {'/rosout', '/clock', rospy.get_name()}
        self.assertEqual(running - helpers, expected)
        for n in expected:
            self.assertTrue(rospy.get_param('/scenario/ready' + n), n)
        got = set()
        done = threading.Event()

        def on_odom(msg, robot):
            got.add(robot)
            if got == set(robots):
                done.set()
        subs = [rospy.Subscriber('/%s/odom' % r, Odometry, on_odom, r) for r in robots]
        self.assertTrue(done.wait(60.0), 'odometry missing from %s' % (set(robots) - got))
        for s in subs:
            s.unregister()
        topics = {t for t, _ in rosgraph.Master(rospy.get_name()).getPublishedTopics('')}
        relayed = rospy.get_param('/globalsync/topics')
        for agent in [base] + robots:
            for t in relayed:
                self.assertIn('/%s/in/%s' % (agent, t), topics)


if __name__ == '__main__':
    rospy.init_node('test_launch_up')
    rostest.rosrun('adaptive_autonomy', 'launch_up', LaunchUpTest)
