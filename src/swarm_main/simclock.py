"""The simulated clock's schedule (no ROS): fixed sim steps at a fixed wall rate.

Each tick advances sim time by ``speed / tick_hz`` seconds and is due at wall time
``start + n / tick_hz``. If the machine falls behind, ticks are not skipped, so sim time stays
evenly stepped and the achieved real-time factor drops below ``speed`` instead.
"""
from swarm_main.params import check


class ClockSchedule(object):
    def __init__(self, speed, tick_hz, start_sim=0.0):
        self.speed = check('speed', speed, float, low=0.0, low_open=True)
        self.tick_hz = check('tick_hz', tick_hz, float, low=0.0, low_open=True)
        self.start_sim = float(start_sim)
        self.ticks = 0

    @property
    def sim_step(self):
        return self.speed / self.tick_hz

    def sim_time(self, ticks=None):
        return self.start_sim + (self.ticks if ticks is None else ticks) * self.sim_step

    def next_wall_due(self, wall_start):
        return wall_start + (self.ticks + 1) / self.tick_hz

    def tick(self):
        self.ticks += 1
        return self.sim_time()
