"""The simulated clock's schedule (no ROS): fixed sim steps at the wall rate the speed asks for.

Each tick advances sim time by ``step`` seconds and is due at wall time ``start + n * step /
speed``, so the clock ticks ``speed / step`` times per wall second. If the machine falls behind,
ticks are not skipped, so sim time stays evenly stepped and the achieved real-time factor drops
below ``speed`` instead.

Why the step, not the wall rate, is fixed: a coarse step quantises every delay in the run. At
speed 5 a 20 Hz wall clock stepped 0.25 s of sim time, more than the airtime of one Test 2
packet (80 B at 1 kbit/s = 0.64 s is only 2.5 steps) and five channel ticks (0.05 s). Measured
with 3 AUVs on 2 cores: speed 5 with a 0.05 s step (100 wall ticks/s) still holds 5.00x.
"""
from swarm_runtime.params import check


class ClockSchedule(object):
    def __init__(self, speed, step, start_sim=0.0):
        self.speed = check('speed', speed, float, low=0.0, low_open=True)
        self.step = check('step', step, float, low=0.0, low_open=True)
        self.start_sim = float(start_sim)
        self.ticks = 0

    @property
    def sim_step(self):
        return self.step

    @property
    def tick_hz(self):
        """Wall ticks per second."""
        return self.speed / self.step

    def sim_time(self, ticks=None):
        return self.start_sim + (self.ticks if ticks is None else ticks) * self.step

    def next_wall_due(self, wall_start):
        return wall_start + (self.ticks + 1) * self.step / self.speed

    def tick(self):
        self.ticks += 1
        return self.sim_time()


def coarse_step_warning(step, channel_tick):
    """The warning line when the clock step is coarser than the channel's tick, else None."""
    if channel_tick is not None and step > channel_tick + 1e-12:
        return ('clock step %.3f s sim is coarser than the channel tick %.3f s: every delay in '
                'this run is quantised to %.3f s' % (step, channel_tick, step))
    return None
