#!/usr/bin/env python3
"""rostest: with view:=true the visualizer publishes one MarkerArray in frame odom holding every
robot, BASE and every task of the mission, and every node of the scenario publishes its own
status on /diagnostics."""
import threading
import unittest

import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from visualization_msgs.msg import Marker, MarkerArray

from swarm_runtime.roster import agent_names


class ViewUpTest(unittest.TestCase):
    def test_markers_and_diagnostics(self):
        base, robots = agent_names(rospy.get_param)
        with open(rospy.get_param('/scenario/mission')) as f:
            tasks = {t['id'] for t in yaml.safe_load(f)['tasks'] if not t.get('children')}
        nodes = rospy.get_param('/scenario/nodes')
        expected = ({'/%s/%s' % (r, n) for r in robots for n in nodes['robot']}
                    | {'/%s/%s' % (base, n) for n in nodes['base']}
                    | {'/' + n for n in nodes['global']} | {'/visualizer'})
        lock = threading.Lock()
        seen = set()
        full_view = threading.Event()
        all_nodes = threading.Event()
        last = {}

        def on_markers(msg):
            got = {(m.ns, m.id) for m in msg.markers if m.action == Marker.ADD}
            frames = {m.header.frame_id for m in msg.markers}
            if ({('vehicles', i) for i in range(len(robots))} <= got and ('base', 0) in got
                    and {('tasks', t) for t in tasks} <= got and frames == {'odom'}):
                last['msg'] = msg
                full_view.set()

        def on_diag(msg):
            with lock:
                for s in msg.status:
                    seen.add(s.name)
                if expected <= seen:
                    all_nodes.set()
        subs = [rospy.Subscriber('/view/markers', MarkerArray, on_markers),
                rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag)]
        self.assertTrue(full_view.wait(300.0), 'no MarkerArray with every robot, BASE and task')
        self.assertEqual(last['msg'].markers[0].action, Marker.DELETEALL)
        self.assertTrue(all_nodes.wait(120.0), 'no /diagnostics status from %s' % sorted(expected - seen))
        for s in subs:
            s.unregister()


if __name__ == '__main__':
    rospy.init_node('test_view_up')
    rostest.rosrun('adaptive_autonomy', 'view_up', ViewUpTest)
