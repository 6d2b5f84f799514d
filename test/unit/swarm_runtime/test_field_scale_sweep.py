"""config/sweeps/field_scale.yaml: it loads (the scaled default mission on Test 2 and the modem channel, the
field timing and the 1 km survey on the modem channel, 5 seeds each), every point runs
4 AUVs with its mission, speed and mode, long runs record lighter, and each point's time limit is
5 x the makespan of the centralised plan (analysis.central_plan) of its mission at its speed."""
import math
import os

from analysis.central_plan import central_plan, start_positions, waypoints_of
from swarm_runtime.sweep import spec
from task_allocation.mission import load_mission
import pytest

from unit import REPO

SWEEP = os.path.join(REPO, 'config', 'sweeps', 'field_scale.yaml')


@pytest.fixture(scope='module')
def sweep(tmp_path_factory):
    return spec.load(SWEEP, {'out': str(tmp_path_factory.mktemp('out'))})   # checks every point (slow)


def test_the_field_scale_sweep_loads_with_its_grid(sweep):
    s = sweep
    grid = {(t['test'], os.path.basename(t['args']['mission']), t['args']['auv_speed'],
             os.path.basename(t['args']['mode'])) for t in s.tasks}
    scaled = {(c, 'default%s.yaml' % x, v, m) for c in ('test2', 'micromodem') for x in ('', '_x10', '_x50')
              for v in ('0.5', '1.5') for m in ('faithful', 'improved')}
    timing = {('micromodem', 'default%s.yaml' % x, v, 'field_timing_improved.yaml')
              for x in ('_x10', '_x50') for v in ('0.5', '1.5')}
    survey = {('micromodem', 'field.yaml', '1.5', m) for m in ('improved', 'field_timing_improved.yaml')}
    assert grid == scaled | timing | survey
    assert len(s.tasks) == len(grid) * 5
    assert all(t['args']['agents'] == '4' for t in s.tasks)
    assert all(t['args']['set'] == '/globalsync/stats_period=10.0,/scenario/diagnostics/period=60.0'
               for t in s.tasks)


def test_each_time_limit_is_five_central_plans(sweep):
    s = sweep
    longest = {}    # the plan does not depend on the speed: its makespan is the longest route / speed
    for t in s.tasks:
        mission = t['args']['mission']
        if mission not in longest:
            plan = central_plan(waypoints_of(load_mission(mission)), start_positions(4), 1.0)
            longest[mission] = plan['makespan']
        makespan = longest[mission] / float(t['args']['auv_speed'])
        assert float(t['args']['time_limit']) == math.ceil(5 * makespan), t['point']
