#!/usr/bin/env python3
"""rostest: /clock advances `step` sim seconds per tick, at speed x wall time."""
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Clock

SPEED, STEP = 4.0, 0.2   # 20 wall ticks per second


class ClockSpeedTest(unittest.TestCase):
    def test_speed_factor(self):
        ticks = []
        done = threading.Event()

        def on_clock(msg):
            ticks.append((time.time(), msg.clock.to_sec()))   # wall time: what we measure against
            if len(ticks) >= 100:
                done.set()
        rospy.Subscriber('/clock', Clock, on_clock)
        self.assertTrue(done.wait(30.0), 'clock too slow or not running')
        sims = [s for _, s in ticks]
        steps = {round(b - a, 6) for a, b in zip(sims, sims[1:])}
        self.assertEqual(steps, {STEP})
        (w0, s0), (w1, s1) = ticks[0], ticks[-1]
        # 5 s of wall time; the schedule is absolute, so jitter does not accumulate.
        self.assertAlmostEqual((s1 - s0) / (w1 - w0), SPEED, delta=0.15 * SPEED)


if __name__ == '__main__':
    rospy.init_node('test_clock_speed')
    rostest.rosrun('adaptive_autonomy', 'clock_speed', ClockSpeedTest)
