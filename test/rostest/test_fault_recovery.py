#!/usr/bin/env python3
"""rostest (fault_recovery.test): a robot lost live, recovery on. Checks that /scenario/faults
announces the loss, that robot1 stops (its odometry no longer moves after the loss), that another
agent releases robot1's task by owner liveness (a "released" TaskStatus sent by another agent
than the owner, not before owner_timeout after the loss) and that BASE verifies the mission. The
monitor stays up after its verdict (exit_on_verdict false); this test ends the launch."""
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from adaptive_autonomy.msg import FaultEvent, TaskStatus
from swarm_runtime.roster import agent_names
from swarm_runtime.ros_runtime import Wiring


class FaultRecoveryTest(unittest.TestCase):
    def test_lost_robot_task_released_and_mission_verified(self):
        base, robots = agent_names(rospy.get_param)
        timeout = float(rospy.get_param('/%s/authority/owner_timeout' % base))
        lock = threading.Lock()
        events, releases, odom, verdict = [], [], [], {}
        done = threading.Event()

        def on_fault(msg):
            with lock:
                events.append((msg.stamp.to_sec(), msg.kind, msg.subject, msg.starting))

        def on_status(msg, agent):
            if msg.status == 'released' and msg.owner == 'robot1' and msg.sender != 'robot1':
                with lock:
                    releases.append((rospy.get_time(), agent, msg.id))

        def on_odom(msg):
            p = msg.pose.pose.position
            with lock:
                odom.append((msg.header.stamp.to_sec(), p.x, p.y, p.z))

        def on_verdict(msg):
            if msg.data.startswith('MISSION') and not done.is_set():
                verdict['text'], verdict['sim'] = msg.data, rospy.get_time()
                done.set()

        wiring = Wiring()
        wiring.subscribe('/scenario/faults', FaultEvent, on_fault, queue_size=20)
        for a in [base] + robots:
            if a != 'robot1':
                wiring.subscribe('/%s/taskstatus' % a, TaskStatus, on_status, a, queue_size=200)
        wiring.subscribe('/robot1/odom', Odometry, on_odom, queue_size=50)
        wiring.subscribe('/%s/mission_status' % base, String, on_verdict)
        self.assertEqual(wiring.wait(timeout=240.0), [])
        self.assertTrue(done.wait(280.0), 'no verdict from the monitor')
        with lock:
            self.assertIn((15.0, 'lose', 'robot1', True), events)
            self.assertTrue(releases, 'nobody released robot1\'s task')
            self.assertGreater(min(t for t, _, _ in releases), timeout)   # last state > 0 s, + timeout
            after = [p[1:] for p in odom if p[0] >= 15.5]
            self.assertTrue(after and all(p == after[0] for p in after), 'robot1 moved after it was lost')
        self.assertTrue(verdict['text'].startswith('MISSION VERIFIED'), verdict['text'])


if __name__ == '__main__':
    rospy.init_node('test_fault_recovery')
    rostest.rosrun('adaptive_autonomy', 'fault_recovery', FaultRecoveryTest)
