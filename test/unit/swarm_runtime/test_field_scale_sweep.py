"""config/sweeps/field_scale.yaml: it loads (12 points on Test 2, 5 seeds each), every point runs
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
    assert len(s.tasks) == 12 * 5 and {t['test'] for t in s.tasks} == {'test2'}
    grid = {(os.path.basename(t['args']['mission']), t['args']['auv_speed'], t['args']['mode'])
            for t in s.tasks}
    assert grid == {('default%s.yaml' % x, v, m) for x in ('', '_x10', '_x50') for v in ('0.5', '1.5')
                    for m in ('faithful', 'improved')}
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
