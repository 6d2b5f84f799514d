#!/usr/bin/env python3
"""rostest: globalsync delivers with the model's delay and survives malformed input."""
import io
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import String

from adaptive_autonomy.msg import ChannelStats, StateRelay

# robot1 -> robot2: 15 m in the 7-23 m band of 1 kbit/s: 1000 * (23 - 15) / (23 - 7) = 500 bit/s.
RATE_BPS = 500.0
DIST = 15.0
# robot1 -> BASE: 5 m, inside min_dist: unlimited bandwidth, propagation delay only.
DIST_BASE = 5.0
BURST = 20
# The channel hands a message out at its first tick after arrival (0.02 s) and the clock steps
# 0.04 s; sending, delivering and reading the time each see the clock at a step boundary, so
# allow one channel tick plus two clock steps of quantisation.
TOLERANCE = 0.02 + 2 * 0.04 + 1e-6


def size_bits(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    return len(buf.getvalue()) * 8


class ChannelDelayTest(unittest.TestCase):
    def setUp(self):
        self.arrivals = []
        self.base_arrivals = []
        self.cond = threading.Condition()
        self.stats = None
        rospy.Subscriber('/robot2/in/state', StateRelay, self.on_state)
        rospy.Subscriber('/BASE/in/state', StateRelay, self.on_base_state)
        rospy.Subscriber('/channel/stats', ChannelStats, self.on_stats)
        self.pub = rospy.Publisher('/robot1/out/state', StateRelay, queue_size=50)
        self.bad = rospy.Publisher('/robot1/out/state', String, queue_size=10)

    def on_state(self, msg):
        with self.cond:
            self.arrivals.append((msg, rospy.get_time()))
            self.cond.notify_all()

    def on_base_state(self, msg):
        with self.cond:
            self.base_arrivals.append((msg, rospy.get_time()))
            self.cond.notify_all()

    def on_stats(self, msg):
        with self.cond:
            self.stats = msg
            self.cond.notify_all()

    def wait_for(self, pred, timeout=30.0):
        with self.cond:
            return self.cond.wait_for(pred, timeout)

    def wait_connected(self, pub):
        # globalsync subscribes with AnyMsg; wait until it is connected to us.
        self.assertTrue(self.wait_until(lambda: pub.get_num_connections() > 0))

    @staticmethod
    def wait_until(pred, timeout=30.0):
        ev = threading.Event()
        t = rospy.Timer(rospy.Duration(0.05), lambda _: pred() and ev.set())
        ok = ev.wait(timeout)
        t.shutdown()
        return ok

    def test_delay_matches_model(self):
        self.assertTrue(self.wait_until(lambda: rospy.get_time() > 0.5), 'clock not running')
        self.wait_connected(self.pub)
        self.wait_connected(self.bad)
        # A malformed message first: it must be counted and dropped, not crash the channel.
        self.bad.publish(String(data='not a state'))
        msgs = [StateRelay(sender='robot1', id='robot1', battery=90, task=i) for i in range(2)]
        t_send = rospy.get_time()
        for m in msgs:
            m.stamp = rospy.Time.from_sec(t_send)
            self.pub.publish(m)
        self.assertTrue(self.wait_for(lambda: len(self.arrivals) >= 2), 'no delivery')
        tx = size_bits(msgs[0]) / RATE_BPS
        prop = DIST / 1500.0
        (m1, t1), (m2, t2) = self.arrivals[:2]
        self.assertEqual((m1.task, m2.task), (0, 1))
        # The first arrives after its transmission and propagation; the second queues behind it.
        self.assertAlmostEqual(t1 - t_send, tx + prop, delta=TOLERANCE)
        self.assertAlmostEqual(t2 - t_send, 2 * tx + prop, delta=TOLERANCE)
        self.assertTrue(self.wait_for(lambda: self.stats is not None and self.stats.malformed >= 1))
        link = [l for l in self.stats.links if (l.src, l.dst, l.topic) == ('robot1', 'robot2', 'state')]
        self.assertEqual(len(link), 1)
        self.assertEqual(link[0].offered_msgs, 2)
        self.assertEqual(link[0].offered_bytes, 2 * size_bits(msgs[0]) // 8)
        # It is broadcast: BASE, 5 m away inside min_dist, got both after the propagation only.
        self.assertTrue(self.wait_for(lambda: len(self.base_arrivals) >= 2), 'no delivery to BASE')
        for _, t in self.base_arrivals[:2]:
            self.assertGreaterEqual(t - t_send, 0.0)
            self.assertLessEqual(t - t_send, DIST_BASE / 1500.0 + TOLERANCE)
        self.assertEqual(self.stats.malformed, 1)

    def test_inside_min_dist_a_burst_drains_at_once_and_none_is_lost(self):
        self.assertTrue(self.wait_until(lambda: rospy.get_time() > 0.5), 'clock not running')
        self.wait_connected(self.pub)
        with self.cond:
            before = len(self.base_arrivals)
        # 20 states of ~80 B: 13 s of airtime at 1 kbit/s, more than the queue bound of 20
        # would hold if they had to wait. Inside min_dist all arrive at once.
        t_send = rospy.get_time()
        for i in range(BURST):
            self.pub.publish(StateRelay(sender='robot1', id='robot1', battery=90, task=100 + i,
                                        stamp=rospy.Time.from_sec(t_send)))
        self.assertTrue(self.wait_for(lambda: len(self.base_arrivals) >= before + BURST), 'states lost')
        got = self.base_arrivals[before:before + BURST]
        self.assertEqual([m.task for m, _ in got], [100 + i for i in range(BURST)])
        self.assertLessEqual(max(t for _, t in got) - t_send, DIST_BASE / 1500.0 + TOLERANCE)


if __name__ == '__main__':
    rospy.init_node('test_channel_delay')
    rostest.rosrun('adaptive_autonomy', 'channel_delay', ChannelDelayTest)
