#!/usr/bin/env python3
"""rostest: globalsync delivers with the model's delay and survives malformed input."""
import io
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import String

from adaptive_autonomy.msg import ChannelStats, StateRelay

RATE_BPS = 1000.0
DIST = 15.0
# One clock step (0.04 s sim) plus one channel tick (0.02 s) of quantisation, with margin.
TOLERANCE = 0.1


def size_bits(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    return len(buf.getvalue()) * 8


class ChannelDelayTest(unittest.TestCase):
    def setUp(self):
        self.arrivals = []
        self.cond = threading.Condition()
        self.stats = None
        rospy.Subscriber('/robot2/in/state', StateRelay, self.on_state)
        rospy.Subscriber('/channel/stats', ChannelStats, self.on_stats)
        self.pub = rospy.Publisher('/robot1/out/state', StateRelay, queue_size=10)
        self.bad = rospy.Publisher('/robot1/out/state', String, queue_size=10)

    def on_state(self, msg):
        with self.cond:
            self.arrivals.append((msg, rospy.get_time()))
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
        # It is broadcast: BASE got it too (BASE is 15.8 m away, inside min_dist 20 m).
        to_base = [l for l in self.stats.links if (l.src, l.dst, l.topic) == ('robot1', 'BASE', 'state')]
        self.assertEqual(to_base[0].offered_msgs, 2)
        self.assertEqual(self.stats.malformed, 1)


if __name__ == '__main__':
    rospy.init_node('test_channel_delay')
    rostest.rosrun('adaptive_autonomy', 'channel_delay', ChannelDelayTest)
