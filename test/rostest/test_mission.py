#!/usr/bin/env python3
"""rostest: a whole thesis mission (section 8), 3 AUVs + BASE, checked from what the agents
publish. Parameters (private, from the .test file):
  ~sim_time_limit (s sim): the mission must be verified at BASE by then;
  ~strict_duplicates (bool): a task completed by two robots is allowed only where a conflict
    was logged for it (Test 1); off, duplicates are only reported (Test 2).
The scenario runs with the monitor's exit_on_verdict off, so this test reads the verdict and ends
the launch itself."""
import threading
import time
import unittest

import rospy
import rostest
from std_msgs.msg import String

from adaptive_autonomy.msg import Conflict, TaskStatus
from swarm_runtime.roster import agent_names
from task_allocation.mission import load_mission
from swarm_runtime.ros_runtime import Wiring


class MissionTest(unittest.TestCase):
    def test_mission_verified_at_base(self):
        limit = float(rospy.get_param('~sim_time_limit'))
        strict = bool(rospy.get_param('~strict_duplicates'))
        base, robots = agent_names(rospy.get_param)
        tree = load_mission(rospy.get_param('/scenario/mission'))
        lock = threading.Lock()
        completed_by = {}          # task -> robots that reported it themselves
        at_base = set()            # tasks whose completion reached BASE over the channel
        conflicts = {}             # task -> records
        verdict = {}
        done = threading.Event()

        def on_status(msg, agent):
            if msg.status != 'completed':
                return
            with lock:
                if agent in robots and msg.sender == agent and msg.owner == agent:
                    completed_by.setdefault(msg.id, set()).add(agent)

        def on_base_in(msg):
            if msg.status == 'completed':
                with lock:
                    at_base.add(msg.id)

        def on_out(msg, agent):
            # The authority checks re-broadcast what they know (first completions included) on
            # out/taskstatus over and over, so a completion made before this test's
            # subscriptions connected (sim time may start first) is still seen. What BASE
            # re-broadcasts as completed has reached BASE: BASE completes nothing itself.
            if msg.status != 'completed' or msg.owner not in robots or msg.sender != msg.owner:
                return
            with lock:
                completed_by.setdefault(msg.id, set()).add(msg.owner)
                if agent == base:
                    at_base.add(msg.id)

        def on_conflict(msg):
            with lock:
                conflicts.setdefault(msg.task, []).append(msg)

        def on_verdict(msg):
            if msg.data.startswith('MISSION') and not done.is_set():
                verdict['text'], verdict['sim'] = msg.data, rospy.get_time()
                done.set()

        # Subscriptions that are sure to connect (swarm_runtime.ros_runtime.Wiring: rospy may miss one when
        # some 45 processes start at once).
        wiring = Wiring()
        for a in [base] + robots:
            wiring.subscribe('/%s/taskstatus' % a, TaskStatus, on_status, a, queue_size=200)
            wiring.subscribe('/%s/conflict' % a, Conflict, on_conflict, queue_size=200)
            wiring.subscribe('/%s/out/taskstatus' % a, TaskStatus, on_out, a, queue_size=200)
        wiring.subscribe('/%s/in/taskstatus' % base, TaskStatus, on_base_in, queue_size=500)
        wiring.subscribe('/%s/mission_status' % base, String, on_verdict)
        self.assertEqual(wiring.wait(timeout=240.0), [])
        wall_budget = float(rospy.get_param('~wall_budget', 1e9))
        start = time.time()
        while not done.wait(1.0):
            self.assertLess(time.time() - start, wall_budget, 'no verdict from the monitor in time')
        rospy.loginfo('mission test: %s (at sim %.1f s)', verdict['text'], verdict['sim'])
        self.assertTrue(verdict['text'].startswith('MISSION VERIFIED'), verdict['text'])
        self.assertLessEqual(verdict['sim'], limit)
        simple = set(tree.simple_tasks())
        with lock:
            self.assertEqual(simple - at_base, set(), 'completions that never reached BASE')
            self.assertEqual(simple - set(completed_by), set(), 'tasks no robot reported completed')
            duplicates = {t: sorted(r) for t, r in completed_by.items() if len(r) > 1}
            unexplained = {t: r for t, r in duplicates.items() if t not in conflicts}
        rospy.loginfo('mission test: duplicates %s, conflicts on tasks %s', duplicates, sorted(conflicts))
        if strict:
            self.assertEqual(unexplained, {}, 'tasks completed by two robots without a conflict logged')


if __name__ == '__main__':
    rospy.init_node('test_mission')
    rostest.rosrun('adaptive_autonomy', 'mission', MissionTest)
