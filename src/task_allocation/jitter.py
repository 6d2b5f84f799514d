"""Jittered send periods for the channel senders of the task-allocation nodes (no ROS).

Every agent's periodic timers run on the same simulated clock, started at the same sim time, so
senders with equal periods offer their messages to a link at the same instants, tick after tick.
On a saturated link (Test 2: the state and trust traffic alone fills 1 kbit/s) the drop-tail
queue then takes or refuses them in the same order every time, and a message that loses that
race once loses it for ever: in a measured Test 2 run all three robots, 5 m from BASE, re-sent a
completion every 48 s for 15 minutes and no copy reached BASE. Drawing each gap at random from
``period * uniform(1 - jitter, 1 + jitter)`` (the mean stays ``period``) breaks the lock-step, as
network protocols do with their timers.

``Jitter(period, jitter, key)``: ``key`` seeds the draws (e.g. "<seed>/<agent>/<node>"), so a run
is repeatable as far as ROS scheduling allows. ``next_delay(period=None)`` -> seconds until the
next send (``period`` replaces the mean for this gap only; the draw sequence is the same).
"""
import random
import zlib

from swarm_runtime.params import check


class Jitter:
    def __init__(self, period, jitter, key=''):
        self.period = check('period', period, float, low=0.0, low_open=True)
        self.jitter = check('jitter', jitter, float, low=0.0, high=1.0, high_open=True)
        self._rng = random.Random(zlib.crc32(str(key).encode()))

    def next_delay(self, period=None):
        mean = self.period if period is None else period
        return mean * self._rng.uniform(1.0 - self.jitter, 1.0 + self.jitter)
