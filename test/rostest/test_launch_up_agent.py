#!/usr/bin/env python3
"""rostest (launch_up_agent.test): with layout:=agent every agent is one process /<agent>/agent
that runs every node class of config/nodes.yaml, each class reports ready under its own name,
every agent publishes its PageRank, and the mission is verified at BASE."""
import threading
import unittest

import rosnode
import rospy
import rostest
from std_msgs.msg import Float32, String

from swarm_runtime.roster import agent_names
from swarm_runtime.ros_runtime import Wiring


class LaunchUpAgentTest(unittest.TestCase):
    def test_agents_up_rank_and_verify(self):
        base, robots = agent_names(rospy.get_param)
        agents = [base] + robots
        nodes = rospy.get_param('/scenario/nodes')
        lock = threading.Lock()
        ranks, verdict = {}, {}
        ranked, verified = threading.Event(), threading.Event()

        def on_rank(msg, agent):
            with lock:
                ranks.setdefault(agent, msg.data)
                if len(ranks) == len(agents):
                    ranked.set()

        def on_verdict(msg):
            if msg.data.startswith('MISSION'):
                verdict['text'] = msg.data
                verified.set()
        wiring = Wiring()
        for a in agents:
            wiring.subscribe('/%s/MyPagerank' % a, Float32, on_rank, a, queue_size=5)
        wiring.subscribe('/%s/mission_status' % base, String, on_verdict)
        self.assertEqual(wiring.wait(timeout=60.0), [])
        # Sim time starts only once every listed node class reported ready.
        started = threading.Event()
        rospy.Timer(rospy.Duration(0.1), lambda _: started.set(), oneshot=True)
        self.assertTrue(started.wait(60.0), 'the clock never started')

        # One process per agent, plus the global nodes: nothing else runs.
        running = set(rosnode.get_node_names()) - {'/rosout', rospy.get_name()}
        self.assertEqual(running, {'/%s/agent' % a for a in agents}
                         | {'/' + n for n in nodes['global'] + ['clock']})
        # Readiness per node class, under the node layout's names (the clock waits for these).
        for a in agents:
            for n in nodes['base' if a == base else 'robot']:
                self.assertTrue(rospy.get_param('/scenario/ready/%s/%s' % (a, n), False), (a, n))
        # Private parameters where the node layout has them.
        self.assertTrue(rospy.has_param('/%s/bidding/min_distance' % robots[0]))

        self.assertTrue(ranked.wait(60.0), 'no PageRank from %s' % (set(agents) - set(ranks)))
        for a, rank in ranks.items():
            self.assertTrue(0.0 < rank <= 1.0, (a, rank))
        self.assertTrue(verified.wait(60.0), 'no verdict from the monitor')
        self.assertTrue(verdict['text'].startswith('MISSION VERIFIED'), verdict['text'])


if __name__ == '__main__':
    rospy.init_node('test_launch_up_agent')
    rostest.rosrun('adaptive_autonomy', 'launch_up_agent', LaunchUpAgentTest)
