"""Mission files and the task tree (task_allocation.mission), and the tree as known from Task
messages plus the bidding clock (task_allocation.tasking)."""
import math
import os
import re

import pytest
import yaml

from swarm_runtime.params import ParamError
from task_allocation.mission import (DEFAULT_AREA, MissionError, Task, load_mission,
                                     message_parent, mission_text, scale_mission)
from task_allocation.mission import main as mission_main
from task_allocation.tasking import (AUCTION, BAD_POSITION, BAD_WEIGHT, BIDDING, BiddingClock,
                                     SIMPLE_WITH_CHILDREN, Tasking, check_task_message,
                                     format_bidding_state, parse_bidding_state)
from unit import REPO

MISSIONS = os.path.join(REPO, 'config', 'missions')
BAD = os.path.join(REPO, 'test', 'data', 'bad_missions')


def small_dict(**overrides):
    data = {'name': 't', 'root': 0, 'tasks': [
        {'id': 0, 'weight': 1.0, 'children': [1, 2]},
        {'id': 1, 'weight': 2.0, 'children': [10, 11]},
        {'id': 2, 'weight': 0.5, 'children': [20]},
        {'id': 10, 'weight': 1.0, 'position': [1, 0, -5]},
        {'id': 11, 'weight': 3.0, 'parent': 1, 'position': [2, 0, -5]},
        {'id': 20, 'weight': 4.0, 'position': [3, 0, -5]},
    ]}
    data.update(overrides)
    return data


# ---------------------------------------------------------------------------- valid missions

def test_tree_structure_and_effective_values():
    tree = load_mission(small_dict())
    assert tree.name == 't' and tree.root == 0
    assert tree.tasks[0] == Task(0, None, (1, 2), 1.0, True, None)
    assert tree.tasks[11] == Task(11, 1, (), 3.0, False, (2.0, 0.0, -5.0))
    assert tree.simple_tasks() == [10, 11, 20]
    # Definition 1: own weight x every parent weight, root included.
    assert tree.effective_value(10) == pytest.approx(1.0 * 2.0 * 1.0)
    assert tree.effective_value(11) == pytest.approx(3.0 * 2.0 * 1.0)
    assert tree.effective_value(20) == pytest.approx(4.0 * 0.5 * 1.0)
    assert tree.effective_value(1) == pytest.approx(2.0)
    with pytest.raises(KeyError, match='task 99 is not in mission'):
        tree.effective_value(99)


def test_root_weight_counts_in_effective_value():
    data = small_dict()
    data['tasks'][0]['weight'] = 10.0
    assert load_mission(data).effective_value(20) == pytest.approx(4.0 * 0.5 * 10.0)


def test_message_parent_root_carries_own_id():
    tree = load_mission(small_dict())
    assert message_parent(tree.tasks[0]) == 0
    assert message_parent(tree.tasks[20]) == 2


def test_default_mission_matches_section_8():
    tree = load_mission(os.path.join(MISSIONS, 'default.yaml'))
    assert tree.name == 'default'
    simple = tree.simple_tasks()
    assert len(simple) >= 20
    metas = [t for t in tree.tasks.values() if t.metatask and t.id != tree.root]
    assert 2 <= len(metas) <= 4
    assert len({m.weight for m in metas}) == len(metas)       # differing weights
    xs = [tree.tasks[t].position[0] for t in simple]
    ys = [tree.tasks[t].position[1] for t in simple]
    assert 50 <= max(xs) - min(xs) <= 70 and 50 <= max(ys) - min(ys) <= 70
    assert all(tree.tasks[t].position[2] == -5.0 for t in simple)
    # Some waypoints lie in the Test 2 band (7..20 m from the start), some beyond 20 m.
    ranges = [math.hypot(tree.tasks[t].position[0], tree.tasks[t].position[1]) for t in simple]
    assert any(7 <= r <= 20 for r in ranges) and any(r > 20 for r in ranges)
    assert max(ranges) < 100


def test_small_mission_has_four_close_waypoints():
    tree = load_mission(os.path.join(MISSIONS, 'small.yaml'))
    assert len(tree.simple_tasks()) == 4
    for t in tree.simple_tasks():
        assert math.dist((0, 0, -5), tree.tasks[t].position) <= 15


def test_area_is_an_argument():
    data = small_dict()
    with pytest.raises(MissionError, match='task 20: position'):
        load_mission(data, area=((-2, -2, -10), (2, 2, 0)))
    assert load_mission(data, area=((-3, -3, -5), (3, 3, -5))).simple_tasks() == [10, 11, 20]


def test_default_area_documented_values():
    assert DEFAULT_AREA == ((-100.0, -100.0, -50.0), (100.0, 100.0, 0.0))


# ---------------------------------------------------------------------------- invalid missions

BAD_FILES = {
    'cycle.yaml': r'task 1: cycle 1 -> 2 -> 1',
    'unknown_child.yaml': r'task 1: unknown child 99',
    'unknown_parent.yaml': r'task 10: unknown parent 42',
    'parent_mismatch.yaml': r'task 11: parent 1 disagrees .*listed by 2',
    'unreachable.yaml': r'task 7: not reachable from root 0',
    'two_parents.yaml': r'task 10: listed as a child of both 1 and 2',
    'duplicate_id.yaml': r'task 10: duplicate id',
    'weight_nonpositive.yaml': r'task 10: weight must be a finite number > 0, got 0',
    'weight_nonfinite.yaml': r'task 10: weight must be a finite number > 0, got inf',
    'missing_position.yaml': r'task 10: a simple task \(no children\) needs a position',
    'position_outside_area.yaml': r'task 10: position \[150, 0, -5\] is outside the area x\[-100, 100\]',
    'metatask_with_position.yaml': r'task 1: a meta-task .* takes no position',
    'bad_id.yaml': r'task -3: id must be an integer',
    'unknown_key.yaml': r"task 10: unknown key 'postion'",
    'unknown_root.yaml': r'root 5 is not one of the tasks',
    'root_without_children.yaml': r'task 0: the root must be a meta-task',
    'missing_tasks.yaml': r"missing key 'tasks'",
    'malformed.yaml': r'malformed YAML',
}


def test_every_bad_file_is_tested():
    assert sorted(os.listdir(BAD)) == sorted(BAD_FILES)


@pytest.mark.parametrize('filename', sorted(BAD_FILES))
def test_bad_mission_file_is_rejected_naming_the_problem(filename):
    path = os.path.join(BAD, filename)
    with pytest.raises(MissionError, match=BAD_FILES[filename]) as err:
        load_mission(path)
    assert path in str(err.value)          # the message names the file


def test_missing_file():
    with pytest.raises(MissionError, match='nope.yaml: file not found'):
        load_mission(os.path.join(BAD, 'nope.yaml'))


def test_root_listed_as_child():
    data = small_dict()
    data['tasks'].append({'id': 5, 'weight': 1.0, 'children': [0]})
    with pytest.raises(MissionError, match='task 0: the root cannot be a child'):
        load_mission(data)


def test_self_loop_is_a_cycle():
    data = small_dict()
    data['tasks'][2]['children'] = [20, 2]
    with pytest.raises(MissionError, match='task 2: cycle 2 -> 2'):
        load_mission(data)


@pytest.mark.parametrize('weight', [-1.0, float('nan'), True, 'heavy', None])
def test_bad_weights(weight):
    data = small_dict()
    data['tasks'][4]['weight'] = weight
    with pytest.raises(MissionError, match='task 11: weight'):
        load_mission(data)


def test_id_beyond_uint32():
    data = small_dict()
    data['tasks'][0]['children'] = [1, 2, 2 ** 32]
    with pytest.raises(MissionError, match='task 0: children must be a list of task ids'):
        load_mission(data)


# ---------------------------------------------------------------------------- add_branch (7.6)

def test_add_branch_under_root():
    tree = load_mission(small_dict())
    changed = tree.add_branch([
        {'id': 7, 'weight': 3.0, 'children': [70]},
        {'id': 70, 'weight': 2.0, 'position': [0, 5, -5]},
    ])
    assert changed == [0, 7, 70]
    assert tree.tasks[0].children == (1, 2, 7)
    assert tree.tasks[7].parent == 0
    assert tree.simple_tasks() == [10, 11, 20, 70]
    assert tree.effective_value(70) == pytest.approx(2.0 * 3.0 * 1.0)


def test_bad_branch_leaves_tree_unchanged():
    tree = load_mission(small_dict())
    before = dict(tree.tasks)
    with pytest.raises(MissionError, match='task 10: duplicate id'):
        tree.add_branch([{'id': 10, 'weight': 1.0, 'position': [0, 0, -5]}])
    with pytest.raises(MissionError, match='task 8: position'):
        tree.add_branch([{'id': 8, 'weight': 1.0, 'position': [0, 0, 5]}])
    with pytest.raises(MissionError, match='task 8: parent 1 disagrees'):
        tree.add_branch([{'id': 8, 'weight': 1.0, 'parent': 1, 'position': [0, 0, -5]}])
    assert tree.tasks == before


# ---------------------------------------------------------------------------- Tasking

def feed(tasking, tree, stamp=1.0, skip=()):
    """Deliver every task of `tree` as a message, except ids in `skip`."""
    for t in tree.tasks.values():
        if t.id not in skip:
            tasking.on_task(t.id, message_parent(t), list(t.children), t.weight, t.metatask,
                            t.position, stamp)


def test_value_defined_only_when_all_ancestors_known():
    tree = load_mission(small_dict())
    tasking = Tasking()
    feed(tasking, tree, skip={0})            # the root message was lost
    assert tasking.is_known(10) and tasking.effective_value(10) is None
    assert tasking.market() == {}
    feed(tasking, tree)
    assert tasking.effective_value(10) == pytest.approx(2.0)
    assert tasking.market() == {10: ((1.0, 0.0, -5.0), 2.0), 11: ((2.0, 0.0, -5.0), 6.0),
                                20: ((3.0, 0.0, -5.0), 2.0)}


def test_messages_in_any_order_and_repeated():
    tree = load_mission(small_dict())
    a, b = Tasking(), Tasking()
    tasks = list(tree.tasks.values())
    for t in tasks + tasks:
        a.on_task(t.id, message_parent(t), list(t.children), t.weight, t.metatask, t.position, 1.0)
    for t in reversed(tasks):
        b.on_task(t.id, message_parent(t), list(t.children), t.weight, t.metatask, t.position, 1.0)
    assert a.market() == b.market() and len(a.market()) == 3


def test_newest_stamp_wins():
    tasking = Tasking()
    assert tasking.on_task(0, 0, [10], 1.0, True, None, 5.0)
    assert tasking.on_task(10, 0, [], 2.0, False, (0, 0, -5), 5.0)
    assert not tasking.on_task(0, 0, [10], 9.0, True, None, 4.0)      # older copy: ignored
    assert tasking.effective_value(10) == pytest.approx(2.0)
    assert tasking.on_task(0, 0, [10], 3.0, True, None, 6.0)          # newer: replaces
    assert tasking.effective_value(10) == pytest.approx(6.0)
    assert not tasking.on_task(0, 0, [10], 3.0, True, None, 7.0)      # newer, same content


def test_market_excludes_assigned_and_completed_and_release_returns():
    tree = load_mission(small_dict())
    tasking = Tasking()
    feed(tasking, tree)
    tasking.mark_assigned(10, 'robot1')
    tasking.mark_assigned(20, 'robot2')
    tasking.mark_completed(11)
    assert list(tasking.market()) == []
    assert tasking.owner(10) == 'robot1'
    assert list(tasking.assigned_to('robot1')) == [10]
    tasking.release(10)
    assert list(tasking.market()) == [10]
    tasking.mark_completed(20)
    tasking.release(20)
    assert list(tasking.market()) == [10]        # completed stays off the market
    assert tasking.assigned_to('robot2') == {}


def test_status_before_task_is_kept():
    tree = load_mission(small_dict())
    tasking = Tasking()
    tasking.mark_assigned(10, 'robot3')
    feed(tasking, tree)
    assert 10 not in tasking.market()
    assert list(tasking.assigned_to('robot3')) == [10]


def test_tasking_add_branch_puts_new_tasks_on_market():
    tree = load_mission(small_dict())
    tasking = Tasking()
    feed(tasking, tree)
    changed = tree.add_branch([{'id': 30, 'weight': 5.0, 'position': [0, 0, -5]}])
    new_on_market = tasking.add_branch([tree.tasks[i] for i in changed], stamp=2.0)
    assert new_on_market == [30]
    assert tasking.effective_value(30) == pytest.approx(5.0)
    assert tasking.task(0).children == (1, 2, 30)


def test_parent_cycle_from_messages_has_no_value():
    tasking = Tasking()
    tasking.on_task(1, 2, [2], 1.0, True, None, 1.0)
    tasking.on_task(2, 1, [1], 1.0, True, None, 1.0)
    tasking.on_task(3, 2, [], 1.0, False, (0, 0, 0), 1.0)
    assert tasking.effective_value(3) is None


@pytest.mark.parametrize('fields,reason', [
    ((10, 0, [], float('nan'), False, (0, 0, 0), 1.0), BAD_WEIGHT),
    ((10, 0, [], 0.0, False, (0, 0, 0), 1.0), BAD_WEIGHT),
    ((10, 0, [], 1.0, False, (0, float('inf'), 0), 1.0), BAD_POSITION),
    ((10, 0, [], 1.0, False, None, 1.0), BAD_POSITION),
    ((10, 0, [11], 1.0, False, (0, 0, 0), 1.0), SIMPLE_WITH_CHILDREN),
])
def test_bad_task_messages_rejected(fields, reason):
    assert check_task_message(*fields) == (False, reason)
    tasking = Tasking()
    with pytest.raises(ValueError, match=reason):
        tasking.on_task(*fields)
    assert not tasking.is_known(10)


def test_good_task_message_passes_check():
    assert check_task_message(10, 0, [], 1.0, False, (0, 0, -5), 1.0) == (True, '')
    assert check_task_message(0, 0, [1], 1.0, True, None, 1.0) == (True, '')


# ---------------------------------------------------------------------------- bidding clock

def test_parse_and_format_bidding_state():
    assert parse_bidding_state('bidding 12') == (BIDDING, 12)
    assert parse_bidding_state(' auction 3 ') == (AUCTION, 3)
    assert format_bidding_state(AUCTION, 7) == 'auction 7'
    for bad in ['', 'bidding', 'bid 1', 'auction -1', 'auction x', 'bidding 1 2', None]:
        with pytest.raises(ValueError, match='^bidding state must be .*, got %s$' % re.escape(repr(bad))):
            parse_bidding_state(bad)


def test_bidding_clock_schedule():
    clock = BiddingClock(bid_period=10.0, auction_period=5.0, start=100.0)
    # Round r: bidding in [100 + 15r, 110 + 15r), auction in [110 + 15r, 115 + 15r).
    assert clock.state(100.0) == (BIDDING, 0)
    assert clock.state(109.9) == (BIDDING, 0)
    assert clock.state(110.0) == (AUCTION, 0)
    assert clock.state(114.9) == (AUCTION, 0)
    assert clock.state(115.0) == (BIDDING, 1)
    assert clock.state(100.0 + 15 * 12 + 11) == (AUCTION, 12)
    assert clock.state(50.0) == (BIDDING, 0)               # before start
    assert clock.next_change(101.0) == 110.0
    assert clock.next_change(112.0) == 115.0
    assert parse_bidding_state(format_bidding_state(*clock.state(300.0))) == clock.state(300.0)


def test_bidding_clock_rejects_bad_periods():
    with pytest.raises(ParamError, match='bid_period'):
        BiddingClock(0.0, 5.0)
    with pytest.raises(ParamError, match='auction_period'):
        BiddingClock(1.0, float('nan'))


# ---- a mission's own area, scaling, the field mission

def _with_area(area, position=(500.0, 0.0, -5.0)):
    return {'root': 0, 'area': area, 'tasks': [{'id': 0, 'weight': 1, 'children': [1]},
                                               {'id': 1, 'weight': 1, 'position': list(position)}]}


def test_a_mission_file_area_replaces_the_argument_and_is_written_back():
    tree = load_mission(_with_area([[-600, -600, -100], [600, 600, 0]]))
    assert tree.area == tree.file_area == ((-600.0, -600.0, -100.0), (600.0, 600.0, 0.0))
    again = load_mission(yaml.safe_load(mission_text(tree)))
    assert again.file_area == tree.file_area
    with pytest.raises(MissionError, match=r'task 1: position \[500.0, 0.0, -5.0\] is outside the area x\[-10, 10\]'):
        load_mission(_with_area([[-10, -10, -10], [10, 10, 0]]))


def test_a_mission_without_area_writes_no_area():
    tree = load_mission(os.path.join(MISSIONS, 'small.yaml'))
    assert tree.file_area is None and 'area' not in yaml.safe_load(mission_text(tree))


@pytest.mark.parametrize('area, message', [
    ([[0, 0, 0], [1, 1, float('nan')]], 'with finite numbers'),
    ([[0, 0, 0], [1, 1, True]], r'area must be \(\(xmin'),
    ([[0, 0, 0], [1, 1, '1']], r'area must be \(\(xmin'),
    ([[0, 0], [1, 1]], 'with min <= max'),
])
def test_a_bad_file_area_is_one_line_naming_it(area, message):
    with pytest.raises(MissionError, match=message) as err:
        load_mission(_with_area(area))
    assert str(err.value).startswith('mission mission: area must be ') and '\n' not in str(err.value)


def test_scaling_multiplies_horizontal_distances_and_keeps_depths_and_values():
    tree = load_mission(os.path.join(MISSIONS, 'default.yaml'))
    big = scale_mission(tree, 10)
    assert big.name == 'default_x10' and big.file_area == ((-1000.0, -1000.0, -50.0), (1000.0, 1000.0, 0.0))
    for i, t in tree.tasks.items():
        if t.position is not None:
            x, y, z = t.position
            assert big.tasks[i].position == pytest.approx((10 * x, 10 * y, z))
        assert big.effective_value(i) == tree.effective_value(i)
    with pytest.raises(MissionError, match='scale must be a finite number > 0, got 0.0'):
        scale_mission(tree, 0)


@pytest.mark.parametrize('factor', [10, 50])
def test_the_scaled_default_missions_are_the_generators_output(tmp_path, factor):
    source = 'config/missions/default.yaml'
    out = tmp_path / 'scaled.yaml'
    cwd = os.getcwd()
    os.chdir(REPO)
    try:
        assert mission_main(['--scale', str(factor), source, str(out)]) == 0
    finally:
        os.chdir(cwd)
    with open(os.path.join(MISSIONS, 'default_x%d.yaml' % factor)) as f:
        assert f.read() == out.read_text(), 'regenerate: python3 -m task_allocation.mission --scale %d %s OUT' % (factor, source)


def test_the_field_mission_is_a_km_survey_with_nested_weighted_meta_tasks():
    tree = load_mission(os.path.join(MISSIONS, 'field.yaml'))
    waypoints = [tree.tasks[i].position for i in tree.simple_tasks()]
    assert len(waypoints) >= 32
    xs, ys = [p[0] for p in waypoints], [p[1] for p in waypoints]
    assert max(xs) - min(xs) == 1000.0 and max(ys) - min(ys) == 1000.0
    nearest = min(math.dist(a, b) for a in waypoints for b in waypoints if a != b)
    assert nearest > 100.0
    depth = max(len(list(_ancestors(tree, i))) for i in tree.simple_tasks())
    assert depth >= 3       # root -> survey -> block -> waypoint
    assert {tree.effective_value(i) for i in tree.simple_tasks()} == {1.0, 2.0, 3.0}
    with open(os.path.join(MISSIONS, '..', 'scenario.yaml')) as f:
        base = yaml.safe_load(f)['base_position']
    low, high = tree.file_area
    assert all(lo <= b <= hi for lo, b, hi in zip(low, base, high))


def _ancestors(tree, task_id):
    parent = tree.tasks[task_id].parent
    while parent is not None:
        yield parent
        parent = tree.tasks[parent].parent
