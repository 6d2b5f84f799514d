"""Mission verification at BASE (task_allocation.monitor)."""
import pytest

from task_allocation.mission import load_mission
from task_allocation.monitor import MissionMonitor

MISSION = {'name': 'm', 'root': 0, 'tasks': [
    {'id': 0, 'weight': 1.0, 'children': [1]},
    {'id': 1, 'weight': 1.0, 'children': [10, 11, 12]},
    {'id': 10, 'weight': 1.0, 'position': [1, 0, -5]},
    {'id': 11, 'weight': 1.0, 'position': [2, 0, -5]},
    {'id': 12, 'weight': 1.0, 'position': [3, 0, -5]},
]}


def monitor(start=100.0):
    return MissionMonitor(load_mission(MISSION), start_time=start)


def test_progress_and_verification():
    m = monitor()
    assert m.progress() == (0, 3, {})
    assert m.on_completed(10, 'robot1', 110.0)
    assert m.on_completed(11, 'robot2', 120.0)
    assert m.progress() == (2, 3, {'robot1': 1, 'robot2': 1})
    assert not m.verified and m.mission_time is None
    assert m.unfinished() == [12]
    assert m.on_completed(12, 'robot1', 150.0)
    assert m.verified
    assert m.mission_time == pytest.approx(50.0)         # 150 - start 100
    assert m.progress() == (3, 3, {'robot1': 2, 'robot2': 1})


def test_repeated_report_counts_once():
    m = monitor()
    assert m.on_completed(10, 'robot1', 110.0)
    assert not m.on_completed(10, 'robot1', 115.0)
    assert m.progress() == (1, 3, {'robot1': 1})
    assert m.duplicates() == {}


def test_task_completed_by_two_robots():
    m = monitor()
    m.on_completed(10, 'robot1', 110.0)
    m.on_completed(11, 'robot2', 113.0)
    m.on_completed(12, 'robot2', 114.0)
    m.on_completed(10, 'robot3', 130.0)         # the duplicate arrives after verification
    assert m.duplicates() == {10: ['robot1', 'robot3']}
    done, total, per_robot = m.progress()
    assert (done, total) == (3, 3)
    assert per_robot == {'robot1': 1, 'robot2': 2, 'robot3': 1}      # sums to 4 > done
    # Verification time is the arrival of the last *first* completion (114), not of the duplicate (130).
    assert m.mission_time == pytest.approx(14.0)


def test_unknown_or_meta_task_rejected():
    m = monitor()
    with pytest.raises(ValueError, match='not a simple task of the mission'):
        m.on_completed(99, 'robot1', 110.0)
    with pytest.raises(ValueError, match='not a simple task of the mission'):
        m.on_completed(1, 'robot1', 110.0)                 # a meta-task
    with pytest.raises(ValueError, match='empty robot name'):
        m.on_completed(10, '', 110.0)
    assert m.progress() == (0, 3, {})


def test_summary_last_line_is_the_verdict():
    m = monitor()
    m.on_completed(10, 'robot1', 110.0)
    m.on_completed(10, 'robot2', 111.0)
    text = m.summary(now=130.0)
    lines = text.splitlines()
    assert lines[0] == 'Mission m: 1/3 simple tasks completed (as known at BASE)'
    assert 'Unfinished tasks: 11, 12' in lines
    assert 'Task 10 completed by more than one robot: robot1, robot2' in lines
    assert lines[-1] == 'MISSION NOT VERIFIED: 1 of 3 tasks after 30.0 s'
    assert lines[-1] == m.verdict(130.0)
    m.on_completed(11, 'robot1', 140.0)
    m.on_completed(12, 'robot2', 145.5)
    lines = m.summary(now=200.0).splitlines()
    assert 'Unfinished tasks: none' in lines
    assert lines[-1] == 'MISSION VERIFIED: 3 tasks, mission time 45.5 s'
    assert lines[-1].startswith('MISSION VERIFIED')


def test_added_branch_grows_total_and_needs_completion():
    m = monitor()
    for t, when in ((10, 110.0), (11, 111.0), (12, 112.0)):
        m.on_completed(t, 'robot1', when)
    assert m.verified
    assert m.add_branch([{'id': 20, 'weight': 2.0, 'position': [0, 5, -5]}]) == [0, 20]
    assert m.progress()[:2] == (3, 4)
    assert not m.verified and m.mission_time is None
    assert m.summary(130.0).splitlines()[-1].startswith('MISSION NOT VERIFIED')
    m.on_completed(20, 'robot2', 160.0)
    assert m.verified and m.mission_time == pytest.approx(60.0)


def test_summary_counts_stranded_robots_from_the_energy_summary():
    m = monitor()
    m.on_completed(10, 'robot1', 110.0)
    m.on_completed(11, 'robot2', 120.0)
    m.energy = {'robots': {
        'robot1': {'used_wh': 3.0, 'depleted': {'time': 400.0, 'distance_home': 56.4, 'stranded': True}},
        'robot2': {'used_wh': 2.0, 'depleted': {'time': 420.0, 'distance_home': 6.1, 'stranded': False}},
        'robot3': {'used_wh': 1.0, 'depleted': None}}}
    lines = m.summary(now=500.0).splitlines()
    assert lines[-2] == ('Energy: 1 robot stranded (robot1 56.4 m from BASE at 400.0 s); '
                         '1 out of energy at BASE (robot2); 6.00 Wh used, 3.00 Wh per task')
    assert lines[-1].startswith('MISSION NOT VERIFIED')
    assert not any(line.startswith('Energy') for line in monitor().summary(now=1.0).splitlines())
