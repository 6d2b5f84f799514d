"""The live view's content (swarm_main.view) on a hand-built state, and the visualizer node."""
import math

import yaml

from swarm_main import view
from task_allocation.mission import mission_text
from swarm_main.view import (ASSIGNED, COMPLETED, COMPLETED_TWICE, MARKET, TASK_COLOURS, WAITING,
                             ViewState, markers)
from unit import REPO
from unit.nodectx import make

SCENARIO = yaml.safe_dump({'robots': ['robot1', 'robot2', 'robot3'], 'base_position': [0.0, 0.0, 0.0],
                           'min_dist': 7.0, 'max_dist': 20.0, 'max_bps': 1000.0})
MISSION = yaml.safe_dump({'root': 0, 'tasks': [
    {'id': 0, 'weight': 1.0, 'children': [1, 2]},
    {'id': 1, 'weight': 1.0, 'children': [10, 11, 12]}, {'id': 2, 'weight': 1.0, 'children': [20, 21]},
    {'id': 10, 'weight': 1.0, 'position': [10.0, 0.0, -5.0]},
    {'id': 11, 'weight': 1.0, 'position': [20.0, 0.0, -5.0]},
    {'id': 12, 'weight': 1.0, 'position': [30.0, 0.0, -5.0]},
    {'id': 20, 'weight': 1.0, 'position': [0.0, 10.0, -5.0]},
    {'id': 21, 'weight': 1.0, 'position': [0.0, 20.0, -5.0]}]})


def hand_built():
    s = ViewState('BASE')
    assert s.on_scenario(SCENARIO)
    assert s.on_mission(MISSION) == 5
    s.on_position('robot1', (3.0, 0.0, -5.0))      # 3 m from BASE: unlimited
    s.on_position('robot2', (15.0, 0.0, -5.0))     # 12 m from robot1: in the band
    s.on_position('robot3', (0.0, 40.0, -5.0))     # far away: out of range of everyone
    s.on_battery('robot1', 87)
    s.on_battery('robot2', 55)
    for t in (10, 11, 12, 20):
        s.on_released(t)                          # 21: not yet released
    s.on_status(10, 'assigned', 'robot1', 5.0)
    s.on_status(11, 'assigned', 'robot1', 5.0)
    s.on_status(11, 'assigned', 'robot2', 6.0)   # a later decision wins: robot2 owns 11
    s.on_status(11, 'assigned', 'robot1', 5.5)   # an older one arriving late does not
    s.on_status(12, 'completed', 'robot1', 7.0)
    s.on_status(20, 'completed', 'robot2', 8.0)
    s.on_status(20, 'completed', 'robot3', 9.0)  # a second robot: completed twice
    s.on_plan('robot1', 10)
    s.on_plan('robot2', 11)
    s.on_plan('robot3', -1)                      # idle: no goal line
    s.on_links([('BASE', 'robot1', math.inf), ('robot1', 'BASE', math.inf), ('robot1', 'robot2', 615.0),
                ('robot2', 'robot3', 0.0), ('robot1', 'robot1', 1.0)])
    return s


def by(ms, ns):
    return {m['id']: m for m in ms if m['ns'] == ns}


def test_task_states():
    s = hand_built()
    assert s.task_state(10) == (ASSIGNED, 'robot1')
    assert s.task_state(11) == (ASSIGNED, 'robot2')
    assert s.task_state(12) == (COMPLETED, 'robot1')
    assert s.task_state(20) == (COMPLETED_TWICE, None)
    assert s.task_state(21) == (WAITING, None)
    s.on_status(10, 'released', 'robot1', 9.0)        # given back: on the market again
    assert s.task_state(10) == (MARKET, None)
    s.on_status(10, 'assigned', 'robot3', 10.0)
    assert s.task_state(10) == (ASSIGNED, 'robot3')


def test_every_marker_of_the_issue_for_a_hand_built_state():
    ms = markers(hand_built())
    assert {m['type'] for m in ms} <= set(view.MARKER_TYPES)
    assert len({(m['ns'], m['id']) for m in ms}) == len(ms)     # no two share a name
    # each vehicle, in its colour, with its name and battery
    vehicles = by(ms, 'vehicles')
    assert [vehicles[i]['position'] for i in range(3)] == [(3.0, 0.0, -5.0), (15.0, 0.0, -5.0), (0.0, 40.0, -5.0)]
    colours = [vehicles[i]['color'] for i in range(3)]
    assert len(set(colours)) == 3
    assert [m['text'] for m in by(ms, 'vehicle_labels').values()] == ['robot1 87%', 'robot2 55%', 'robot3']
    # BASE
    base = by(ms, 'base')
    assert base[0]['type'] == 'CUBE' and base[0]['position'] == (0.0, 0.0, 0.0) and base[1]['text'] == 'BASE'
    # every task, coloured by state; assigned in the owner's colour
    tasks = by(ms, 'tasks')
    assert sorted(tasks) == [10, 11, 12, 20, 21]
    assert tasks[10]['color'] == colours[0] and tasks[11]['color'] == colours[1]
    assert tasks[12]['color'] == TASK_COLOURS[COMPLETED]
    assert tasks[20]['color'] == TASK_COLOURS[COMPLETED_TWICE]
    assert tasks[21]['color'] == TASK_COLOURS[WAITING]
    assert len({tasks[t]['color'] for t in tasks}) == 5
    assert tasks[21]['position'] == (0.0, 20.0, -5.0)
    assert {m['text'] for m in by(ms, 'task_labels').values()} == {'10', '11', '12', '20', '21'}
    # robot -> current goal, in the robot's colour; none for the idle robot3
    goals = by(ms, 'goals')
    assert sorted(goals) == [0, 1]
    assert goals[0]['points'] == [(3.0, 0.0, -5.0), (10.0, 0.0, -5.0)] and goals[0]['color'] == colours[0]
    assert goals[1]['points'] == [(15.0, 0.0, -5.0), (20.0, 0.0, -5.0)]
    # links coloured by rate: one per pair (both directions and self links folded)
    links = list(by(ms, 'links').values())
    assert len(links) == 3
    solid = [m for m in links if len(m['points']) == 2]
    unlimited = [m for m in solid if m['color'] == view.UNLIMITED]
    assert len(unlimited) == 1 and set(unlimited[0]['points']) == {(0.0, 0.0, 0.0), (3.0, 0.0, -5.0)}
    band = [m for m in solid if m['color'] != view.UNLIMITED][0]
    assert band['color'] == (1.0 - 0.615, 0.615, 0.0, 1.0)
    dashed = [m for m in links if len(m['points']) > 2][0]           # robot2-robot3, out of range
    assert dashed['color'] == view.OUT_OF_RANGE and len(dashed['points']) % 2 == 0
    assert dashed['points'][0] == (15.0, 0.0, -5.0)
    # min_dist and max_dist around BASE
    ranges = by(ms, 'ranges')
    for k, r in ((0, 7.0), (1, 20.0)):
        pts = ranges[k]['points']
        assert ranges[k]['type'] == 'LINE_STRIP' and math.isclose(pts[0][0], pts[-1][0])
        assert all(math.isclose(math.hypot(x, y), r) for x, y, _ in pts)


def test_rate_colour_and_dashes():
    assert view.rate_colour(0.0, 1000.0) is None
    assert view.rate_colour(math.inf, 1000.0) == view.UNLIMITED
    assert view.rate_colour(1000.0, 1000.0) == (0.0, 1.0, 0.0, 1.0)
    assert view.rate_colour(100.0, math.inf) == view.UNLIMITED          # test1: every link unlimited
    pts = view.dashes((0.0, 0.0, 0.0), (10.0, 0.0, 0.0), dash=1.0)
    assert len(pts) == 10 and pts[:4] == [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (3.0, 0.0, 0.0)]


def test_test1_without_limits_draws_no_ranges():
    s = ViewState()
    s.on_scenario(yaml.safe_dump({'robots': ['robot1'], 'base_position': [0, 0, 0],
                                  'min_dist': float('inf'), 'max_dist': float('inf'), 'max_bps': float('inf')}))
    assert by(markers(s), 'ranges') == {}


def test_bad_input_is_ignored():
    s = ViewState()
    assert not s.on_scenario('[1, 2')
    assert s.on_mission('not: a mission') == 0
    s.on_position('robot1', (float('nan'), 0.0, 0.0))
    assert s.positions == {}


def test_mission_text_round_trips_through_the_view(tmp_path):
    from task_allocation.mission import load_mission
    import os
    path = os.path.join(REPO, 'config', 'missions', 'default.yaml')
    tree = load_mission(path)
    s = ViewState()
    assert s.on_mission(mission_text(tree)) == len(tree.simple_tasks()) == 24
    assert s.tasks == {t: tree.tasks[t].position for t in tree.simple_tasks()}
    again = load_mission(yaml.safe_load(mission_text(tree)))
    assert again.tasks == tree.tasks


def test_visualizer_node_publishes_the_markers_of_its_topics():
    from adaptive_autonomy.msg import ChannelStats, LinkStats, Task, TaskStatus
    from nav_msgs.msg import Odometry
    from std_msgs.msg import Int32, String
    from visualization_msgs.msg import Marker
    from swarm_runtime.convert import stamp
    ctx, node = make('visualizer', params={'/base_name': 'BASE'})
    ctx.deliver('/scenario', String(data=SCENARIO))
    ctx.deliver('/BASE/mission_tree', String(data=MISSION))
    ctx.deliver('/BASE/task', Task(id=10, metatask=False))
    odom = Odometry()
    odom.pose.pose.position.x, odom.pose.pose.position.z = 3.0, -5.0
    ctx.deliver('/robot1/odom', odom)
    ctx.deliver('/robot1/battery', Int32(data=87))
    ctx.deliver('/robot1/plan', Int32(data=10))
    ctx.deliver('/robot2/taskstatus', TaskStatus(id=11, status='completed', owner='robot2', stamp=stamp(4.0)))
    ctx.deliver('/channel/stats', ChannelStats(links=[LinkStats(src='BASE', dst='robot1', bps=math.inf)]))
    ctx.advance(1.0)
    arrays = ctx.published('/view/markers')
    assert len(arrays) == 2                           # ~rate 2 Hz
    ms = arrays[-1].markers
    assert ms[0].action == Marker.DELETEALL
    assert all(m.header.frame_id == 'odom' for m in ms)
    got = {(m.ns, m.id): m for m in ms[1:]}
    assert got[('vehicle_labels', 0)].text == 'robot1 87%'
    assert got[('tasks', 10)].type == Marker.CYLINDER
    c = got[('tasks', 11)].color
    assert (c.r, c.g, c.b, c.a) == TASK_COLOURS[COMPLETED]
    assert ('goals', 0) in got and ('links', 0) in got and ('ranges', 1) in got
    assert [p.x for p in got[('goals', 0)].points] == [3.0, 10.0]
