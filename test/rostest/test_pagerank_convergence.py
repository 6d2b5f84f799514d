#!/usr/bin/env python3
"""rostest: on the unlimited channel the distributed PageRank agrees with the centralised one.

Each time BASE publishes its PageRank, the latest PageRank of every agent is compared with the
centralised PageRank (pagerank_trust.pagerank, checked against networkx in the unit tests) of
the latest trust table of every agent. From 60 s of sim time to the end of the run:
  - averaged over a 5 s window, every agent is within 3.5 % of the centralised value;
  - no single sample is more than 5 % off the centralised value of some moment in the last
    LAG = 4 s (two trust-table periods): the iteration may trail the tables, never wander.
Why 3.5 %: with the 0.05 s clock step and one process per node the worst 5 s window was
2.3-2.6 % in three runs of 2026-12-13 (1.4 % with the old 0.2 s step); the timers' phases
differ per process, so a table is up to one period old when a PageRank is computed. The
batch runtime, on exact sim time, holds 2 % at every sample (test/integration/test_batch.py).
The window absorbs the iteration's lag: trust tables arrive at 0.5 Hz, so the distributed
iteration is one table behind, and the tables themselves move by a few percent as rewards
expire (the thesis's "minor disturbances" in fig. 7). A same-instant sample check failed CI at
5.07 % (robot3, 134.1 s) where the tables had just moved; comparing against the last LAG seconds
keeps the check on what the distributed iteration promises (tracking, one table late), while a
wrong rank (damping, normalisation, a lost neighbour) is off by far more than 5 % throughout.
"""
import math
import threading
import unittest

import rospy
import rostest
from std_msgs.msg import Float32

from adaptive_autonomy.msg import IdValArray
from pagerank_trust.pagerank import pagerank
from swarm_runtime.roster import agent_names

SETTLE, END, WINDOW, LAG = 60.0, 150.0, 5.0, 4.0
AVG_TOL, SAMPLE_TOL = 0.035, 0.05


class PagerankConvergenceTest(unittest.TestCase):
    def test_converges_to_centralised(self):
        base, robots = agent_names(rospy.get_param)
        agents = [base] + robots
        lock = threading.Lock()
        pr, tables, samples = {}, {}, []
        done = threading.Event()

        def on_pr(msg, agent):
            with lock:
                pr[agent] = msg.data
                if agent == base and len(pr) == len(agents) and len(tables) == len(agents):
                    samples.append((rospy.get_time(), dict(pr), pagerank(tables)))
                if rospy.get_time() >= END:
                    done.set()

        def on_table(msg):
            with lock:
                tables[msg.id] = {e.id: e.value for e in msg.data}
        for a in agents:
            rospy.Subscriber('/%s/MyPagerank' % a, Float32, on_pr, a)
            rospy.Subscriber('/%s/TrustTable' % a, IdValArray, on_table)
        self.assertTrue(done.wait(360.0), 'did not reach %.0f s of sim time' % END)
        with lock:
            late = [s for s in samples if s[0] >= SETTLE]
        self.assertGreater(len(late), 50)
        for t, mine, central in late:
            recent = [s[2] for s in samples if t - LAG <= s[0] <= t]
            for a in agents:
                self.assertTrue(math.isfinite(mine[a]) and 0 <= mine[a] <= 1)
                off = min(abs(mine[a] - c[a]) / c[a] for c in recent)
                self.assertLess(off, SAMPLE_TOL, '%s at %.1f s: %.4f vs centralised %.4f (%.1f %% off '
                                'every centralised value of the last %.0f s)'
                                % (a, t, mine[a], central[a], 100 * off, LAG))
            window = [s for s in samples if t - WINDOW < s[0] <= t]
            for a in agents:
                m = sum(s[1][a] for s in window) / len(window)
                c = sum(s[2][a] for s in window) / len(window)
                self.assertLess(abs(m - c) / c, AVG_TOL, '%s around %.1f s: %.4f vs %.4f' % (a, t, m, c))
        # The thesis's observation: the agents' ranks are close to each other (fig. 7).
        final = late[-1][2]
        self.assertLess(max(final.values()) - min(final.values()), 0.5 / len(agents))


if __name__ == '__main__':
    rospy.init_node('test_pagerank_convergence')
    rostest.rosrun('adaptive_autonomy', 'pagerank_test1', PagerankConvergenceTest)
