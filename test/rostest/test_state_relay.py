#!/usr/bin/env python3
"""rostest: states relayed across the swarm reach every agent; a silent owner's state goes stale.

The test plays robot3, 10 m from robot1 and out of range (18 m) of BASE (20 m) and robot2
(30 m); robot1 and robot2 (20 m) cannot hear each other either, so it takes two hops. It
publishes robot3's state on /robot3/out/state once a second until SILENT_AT, then stops.
"""
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point

from adaptive_autonomy.msg import IdVal, StateRelay

SILENT_AT, END = 40.0, 70.0


class StateRelayTest(unittest.TestCase):
    def test_relay_and_staleness(self):
        latest = {}          # (viewer, owner) -> (stamp, sender of the copy)
        rewards = []
        lock = threading.Lock()
        done = threading.Event()

        def on_states(msg, viewer):
            with lock:
                latest[(viewer, msg.id)] = msg.stamp.to_sec()
            if rospy.get_time() >= END:
                done.set()

        def on_in_state(msg, viewer):
            with lock:
                latest[(viewer, msg.id, 'via')] = msg.sender
        for v in ('BASE', 'robot1', 'robot2'):
            rospy.Subscriber('/%s/states' % v, StateRelay, on_states, v)
            rospy.Subscriber('/%s/in/state' % v, StateRelay, on_in_state, v)
        rospy.Subscriber('/robot2/reward', IdVal, lambda m: rewards.append((m.id, m.value)))
        pub = rospy.Publisher('/robot3/out/state', StateRelay, queue_size=5)

        def speak(_event):
            now = rospy.get_time()
            if 0 < now < SILENT_AT:
                pub.publish(StateRelay(sender='robot3', id='robot3', stamp=rospy.Time.from_sec(now),
                                       battery=80, pos=Point(-20, 0, 0), destination=Point(), task=-1))
        rospy.Timer(rospy.Duration(1.0), speak)
        self.assertTrue(done.wait(180.0), 'did not reach %.0f s of sim time' % END)
        with lock:
            snap = dict(latest)
        agents = ('BASE', 'robot1', 'robot2', 'robot3')
        for viewer in ('BASE', 'robot1', 'robot2'):
            for owner in agents:
                self.assertIn((viewer, owner), snap, '%s never learnt %s' % (viewer, owner))
        # BASE cannot hear robot3: its copy came through robot1; robot2's through BASE.
        self.assertEqual(snap[('BASE', 'robot3', 'via')], 'robot1')
        self.assertEqual(snap[('robot2', 'robot3', 'via')], 'BASE')
        self.assertEqual(snap[('robot2', 'robot1', 'via')], 'BASE')
        # robot3 fell silent: everyone's copy is from before SILENT_AT, while the live agents'
        # states are fresh (a few seconds old at most).
        for viewer in ('BASE', 'robot1', 'robot2'):
            self.assertLess(snap[(viewer, 'robot3')], SILENT_AT)
            self.assertGreater(snap[(viewer, 'robot3')], SILENT_AT - 10.0)
            for owner in ('BASE', 'robot1', 'robot2'):
                self.assertGreater(snap[(viewer, owner)], END - 10.0, '%s sees %s stale' % (viewer, owner))
        # BASE earned robot2's trust rewards for relaying, each in [0, 1].
        self.assertTrue(any(i == 'BASE' for i, _ in rewards))
        self.assertFalse(any(i in ('robot1', 'robot3') for i, _ in rewards))
        self.assertTrue(all(0.0 <= v <= 1.0 for _, v in rewards))


if __name__ == '__main__':
    rospy.init_node('test_state_relay')
    rostest.rosrun('adaptive_autonomy', 'state_relay', StateRelayTest)
