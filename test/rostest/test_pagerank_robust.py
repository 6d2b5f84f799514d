#!/usr/bin/env python3
"""rostest: on the Test 4 channel, with malformed trust tables and timestamp lists injected
straight onto agents' in/ topics, every agent keeps publishing finite PageRank in [0, 1], in
every 10 s window, and no node exits."""
import math
import threading
import unittest

import rosnode
import rospy
import rostest
from std_msgs.msg import Float32

from adaptive_autonomy.msg import IdStamp, IdStampArray, IdVal, IdValArray
from swarm_runtime.roster import agent_names

END, GAP = 120.0, 10.0
INJECT_FROM, INJECT_TO = 20.0, 80.0


def bad_tables():
    nan, inf = float('nan'), float('inf')
    return [IdValArray(id='robot2', data=[IdVal(id='robot1', value=nan)]),
            IdValArray(id='robot2', data=[IdVal(id='robot1', value=inf)]),
            IdValArray(id='robot2', data=[IdVal(id='robot1', value=-0.5)]),
            IdValArray(id='robot2', data=[IdVal(id='intruder', value=0.5)]),
            IdValArray(id='intruder', data=[IdVal(id='robot1', value=0.5)]),
            IdValArray(id='robot2', data=[IdVal(id='robot1', value=0.2), IdVal(id='robot1', value=0.2)]),
            IdValArray(id='robot2', data=[IdVal(id='robot1', value=0.001)] * 1000)]


def bad_stamps():
    return [IdStampArray(sender='robot2', data=[IdStamp(id='nobody', stamp=rospy.Time(1))]),
            IdStampArray(sender='robot2', data=[IdStamp(id='robot1', stamp=rospy.Time(1))] * 2),
            IdStampArray(sender='robot2', data=[IdStamp(id='robot3', stamp=rospy.Time(10 ** 9))]),
            IdStampArray(sender='', data=[])]


class PagerankRobustTest(unittest.TestCase):
    def test_finite_and_alive(self):
        base, robots = agent_names(rospy.get_param)
        agents = [base] + robots
        values = {a: [] for a in agents}
        done = threading.Event()

        def on_pr(msg, agent):
            values[agent].append((rospy.get_time(), msg.data))
            if rospy.get_time() >= END:
                done.set()
        for a in agents:
            rospy.Subscriber('/%s/MyPagerank' % a, Float32, on_pr, a)
        trust_pub = rospy.Publisher('/robot1/in/TrustTable', IdValArray, queue_size=100)
        stamp_pub = rospy.Publisher('/robot1/in/statestamp', IdStampArray, queue_size=100)
        sent = [0]

        def inject(_event):
            if INJECT_FROM <= rospy.get_time() <= INJECT_TO:
                for m in bad_tables():
                    trust_pub.publish(m)
                for m in bad_stamps():
                    stamp_pub.publish(m)
                sent[0] += 1
        rospy.Timer(rospy.Duration(1.0), inject)
        self.assertTrue(done.wait(360.0), 'did not reach %.0f s of sim time' % END)
        self.assertGreater(sent[0], 10)
        for a in agents:
            series = values[a]
            self.assertTrue(series, a)
            for t, v in series:
                self.assertTrue(math.isfinite(v) and 0.0 <= v <= 1.0, '%s: %r at %.1f s' % (a, v, t))
            times = [t for t, _ in series]
            self.assertLess(times[0], GAP)
            gaps = [b - a_ for a_, b in zip(times, times[1:])]
            self.assertLess(max(gaps), GAP, '%s stalled' % a)
        nodes = rospy.get_param('/scenario/nodes')
        running = set(rosnode.get_node_names())
        for r in robots:
            for n in nodes['robot']:
                self.assertIn('/%s/%s' % (r, n), running)
        for n in nodes['base']:
            self.assertIn('/%s/%s' % (base, n), running)


if __name__ == '__main__':
    rospy.init_node('test_pagerank_robust')
    rostest.rosrun('adaptive_autonomy', 'pagerank_test4', PagerankRobustTest)
