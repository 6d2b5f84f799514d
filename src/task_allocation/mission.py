"""The weighted task tree of a mission (thesis 7.6), loaded from a YAML mission file.

Mission file format
-------------------
::

    name: default            # optional; defaults to the file's stem ("mission" for a dict)
    area: [[xmin, ymin, zmin], [xmax, ymax, zmax]]   # optional; default: the area argument
    root: 0                  # id of the root meta-task
    tasks:
      - {id: 0, weight: 1.0, children: [1, 2]}        # root meta-task
      - {id: 1, weight: 2.0, children: [10, 11]}      # meta-task
      - {id: 10, weight: 1.0, position: [x, y, z]}    # simple task: a waypoint for one AUV
      - {id: 11, weight: 1.0, parent: 1, position: [x, y, z]}

Keys of a task entry (no others are accepted, so a typo such as ``postion`` is an error):

* ``id`` (required): integer in [0, 2**32 - 1] (it travels in a uint32), unique.
* ``weight`` (required): finite number > 0.
* ``children`` (optional): list of ids. A task with a non-empty list is a meta-task; a task with
  none (or ``[]``) is a simple task.
* ``position`` (simple tasks only, required there): ``[x, y, z]`` in metres, world frame, inside
  the area.
* ``parent`` (optional, redundant): if given, it must name the task whose ``children`` lists this
  one; the root has no parent.

The tree structure comes from the ``children`` lists. The root must be a meta-task, every task must
be reachable from the root, and each task has at most one parent, so cycles are errors.

Area
----
``load_mission(source, area)`` checks every position against ``area = ((xmin, ymin, zmin),
(xmax, ymax, zmax))``, bounds included. ``DEFAULT_AREA`` is x, y in [-100, 100] m and z in
[-50, 0] m (z up, the surface at 0), which covers the Test 4 range (links up to 100 m). A mission
file's own top-level ``area`` (same form, finite numbers, min <= max) replaces the argument for
that mission (a field-scale survey, config/missions/field.yaml); ``TaskTree.file_area`` keeps it
and ``mission_text`` writes it back (a file without one is written as before).

Errors
------
Every problem raises ``MissionError``; its message names the file (or "mission <name>") and, when
one task is at fault, ``task <id>``. A missing file or malformed YAML gets a message saying so.

Effective value (Definition 1): a task's weight times the weight of every ancestor up to and
including the root. ``chain_value`` computes it over any (possibly partial) set of tasks, so the
``Tasking`` view built from received messages uses the same definition.
"""
import math
import os
from dataclasses import dataclass
from typing import Optional, Tuple

import yaml

from swarm_runtime import checks
from swarm_runtime.checks import UINT32_MAX

DEFAULT_AREA = ((-100.0, -100.0, -50.0), (100.0, 100.0, 0.0))

_TASK_KEYS = {'id', 'weight', 'children', 'position', 'parent'}
_MISSION_KEYS = {'name', 'root', 'tasks', 'area'}


class MissionError(ValueError):
    """A mission file or branch is invalid. str(err) names the source and the task id."""


@dataclass(frozen=True)
class Task:
    """One node of the task tree.

    parent: the parent's id, None for the root. children: tuple of ids (empty for a simple task).
    metatask: True when the task has children. position: (x, y, z) of a simple task, else None.
    """
    id: int
    parent: Optional[int]
    children: Tuple[int, ...]
    weight: float
    metatask: bool
    position: Optional[Tuple[float, float, float]]


def message_parent(task):
    """The value for Task.msg's uint32 `parent`: the root carries its own id (it has no parent)."""
    return task.id if task.parent is None else task.parent


def chain_value(tasks, task_id):
    """Definition 1 over whatever tasks are known: weight x every ancestor weight up to the root.

    `tasks` maps id -> Task; the root is the task whose parent is None. Returns None when the task
    or an ancestor is not in `tasks` (the value is not defined yet), or when the parent chain loops
    (only possible with untrusted messages).
    """
    value = 1.0
    seen = set()
    current = task_id
    while current is not None:
        task = tasks.get(current)
        if task is None or current in seen:
            return None
        seen.add(current)
        value *= task.weight
        current = task.parent
    return value


class TaskTree:
    """A validated mission tree. Build it with `load_mission`; `add_branch` grows it at runtime.

    Attributes: name, root (id), area, tasks (dict id -> Task, in file order), file_area (the
    mission file's own area, or None when the area came from the argument).
    """

    def __init__(self, name, root, tasks, area, file_area=None):
        self.name = name
        self.root = root
        self.tasks = tasks
        self.area = area
        self.file_area = file_area

    def effective_value(self, task_id):
        """Definition 1 for a task of this tree; KeyError for an unknown id."""
        if task_id not in self.tasks:
            raise KeyError('task %r is not in mission %s' % (task_id, self.name))
        return chain_value(self.tasks, task_id)

    def simple_tasks(self):
        """Ids of the simple tasks (the waypoints), sorted."""
        return sorted(t.id for t in self.tasks.values() if not t.metatask)

    def add_branch(self, entries):
        """Attach new tasks under the root: graceful human intervention (7.6).

        `entries` are task entries in the mission-file format. Those that no other new entry lists
        as a child hang directly under the root (a `parent` key, if present, must be the root).
        The whole grown tree is validated as a mission file would be; on error the tree is
        unchanged. Returns the ids whose Task message is new or changed: the root first (its
        children grew), then the new tasks in entry order.
        """
        source = 'branch for mission %s' % self.name
        if not isinstance(entries, list) or not entries:
            raise MissionError('%s: expected a non-empty list of task entries' % source)
        listed = set()
        for entry in entries:
            if isinstance(entry, dict) and isinstance(entry.get('children'), list):
                listed.update(c for c in entry['children'] if isinstance(c, int))
        tops = [e['id'] for e in entries
                if isinstance(e, dict) and isinstance(e.get('id'), int) and e['id'] not in listed]
        existing = [_entry_of(t) for t in self.tasks.values()]
        for entry in existing:
            if entry['id'] == self.root:
                entry['children'] = entry['children'] + tops
        grown = _build(self.name, self.root, existing + list(entries), self.area, source)
        self.tasks = grown.tasks
        return [self.root] + [e['id'] for e in entries]


def load_mission(source, area=DEFAULT_AREA):
    """Load and validate a mission from a YAML file path or an already-parsed dict -> TaskTree.

    Raises MissionError (see the module docstring for the format and every rule).
    """
    if isinstance(source, dict):
        data = source
        where = 'mission %s' % source.get('name', 'mission')
        default_name = 'mission'
    else:
        path = os.fspath(source)
        where = 'mission file %s' % path
        default_name = os.path.splitext(os.path.basename(path))[0]
        try:
            with open(path) as f:
                data = yaml.safe_load(f)
        except FileNotFoundError:
            raise MissionError('%s: file not found' % where)
        except OSError as err:
            raise MissionError('%s: cannot read (%s)' % (where, err.strerror))
        except yaml.YAMLError as err:
            raise MissionError('%s: malformed YAML (%s)' % (where, _one_line(err)))
    if not isinstance(data, dict):
        raise MissionError('%s: expected a mapping with keys root and tasks' % where)
    unknown = sorted(set(data) - _MISSION_KEYS, key=str)
    if unknown:
        raise MissionError('%s: unknown key %r' % (where, unknown[0]))
    for key in ('root', 'tasks'):
        if key not in data:
            raise MissionError('%s: missing key %r' % (where, key))
    if not isinstance(data['tasks'], list) or not data['tasks']:
        raise MissionError('%s: tasks must be a non-empty list' % where)
    name = str(data.get('name', default_name))
    if 'area' in data:      # the mission's own area replaces the argument
        file_area = _check_area(data['area'], where, finite=True)
        tree = _build(name, data['root'], data['tasks'], file_area, where)
        tree.file_area = file_area
        return tree
    return _build(name, data['root'], data['tasks'], _check_area(area, where), where)


# ---------------------------------------------------------------------------- validation

def _number(value):
    """float(value) for a number (not a bool or text, which float() would also take)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(value)
    return float(value)


def _one_line(err):
    return ' '.join(str(err).split())


def _check_area(area, where, finite=False):
    """((xmin, ymin, zmin), (xmax, ymax, zmax)) as floats; ``finite``: no inf or nan (a file's)."""
    try:
        convert = _number if finite else float
        low, high = (tuple(convert(v) for v in corner) for corner in area)
    except (TypeError, ValueError):
        raise MissionError('%s: area must be ((xmin, ymin, zmin), (xmax, ymax, zmax)), got %r'
                           % (where, area))
    if finite and not all(math.isfinite(v) for v in low + high):
        raise MissionError('%s: area must be ((xmin, ymin, zmin), (xmax, ymax, zmax)) with finite numbers,'
                           ' got %r' % (where, area))
    if len(low) != 3 or len(high) != 3 or any(lo > hi for lo, hi in zip(low, high)):
        raise MissionError('%s: area must be ((xmin, ymin, zmin), (xmax, ymax, zmax)) with min <= max,'
                           ' got %r' % (where, area))
    return low, high


def _entry_of(task):
    """A Task back in mission-file form (for re-validating a grown tree)."""
    entry = {'id': task.id, 'weight': task.weight, 'children': list(task.children)}
    if task.position is not None:
        entry['position'] = list(task.position)
    return entry


def _check_entry(entry, area, where):
    """Per-entry checks; returns (id, weight, children list, position or None)."""
    if not isinstance(entry, dict):
        raise MissionError('%s: every task entry must be a mapping, got %r' % (where, entry))
    if 'id' not in entry:
        raise MissionError('%s: task entry without id: %r' % (where, entry))
    task_id = entry['id']
    if not checks.is_task_id(task_id):
        raise MissionError('%s: task %r: id must be an integer in [0, %d]' % (where, task_id, UINT32_MAX))
    here = '%s: task %d' % (where, task_id)
    unknown = sorted(set(entry) - _TASK_KEYS, key=str)
    if unknown:
        raise MissionError('%s: unknown key %r' % (here, unknown[0]))
    weight = entry.get('weight')
    if not checks.is_finite(weight) or weight <= 0:
        raise MissionError('%s: weight must be a finite number > 0, got %r' % (here, weight))
    children = entry.get('children')
    if children is None:
        children = []
    if not isinstance(children, list) or not all(checks.is_task_id(c) for c in children):
        raise MissionError('%s: children must be a list of task ids, got %r' % (here, children))
    if len(set(children)) != len(children):
        raise MissionError('%s: a child is listed twice in %r' % (here, children))
    position = entry.get('position')
    if children:
        if position is not None:
            raise MissionError('%s: a meta-task (it has children) takes no position' % here)
        return task_id, float(weight), children, None
    if position is None:
        raise MissionError('%s: a simple task (no children) needs a position [x, y, z]' % here)
    if (not isinstance(position, list) or len(position) != 3
            or not all(checks.is_finite(v) for v in position)):
        raise MissionError('%s: position must be [x, y, z] with finite numbers, got %r' % (here, position))
    low, high = area
    if not all(lo <= v <= hi for v, lo, hi in zip(position, low, high)):
        raise MissionError('%s: position %r is outside the area x[%g, %g] y[%g, %g] z[%g, %g]'
                           % (here, position, low[0], high[0], low[1], high[1], low[2], high[2]))
    return task_id, float(weight), children, tuple(float(v) for v in position)


def _find_cycle(children):
    """A list of ids forming a cycle in the child graph (first one found, file order), or None."""
    done, on_path = set(), set()
    for start in children:
        if start in done:
            continue
        path = [start]
        pending = [iter(children[start])]    # one child iterator per node on the path
        on_path.add(start)
        while pending:
            child = next(pending[-1], None)
            if child is None:
                node = path.pop()
                pending.pop()
                on_path.discard(node)
                done.add(node)
            elif child in on_path:
                return path[path.index(child):] + [child]
            elif child not in done:
                path.append(child)
                pending.append(iter(children[child]))
                on_path.add(child)
    return None


def _build(name, root, entries, area, where):
    """Validate raw entries and return a TaskTree; raises MissionError on the first problem."""
    checked = {}
    for entry in entries:
        task_id, weight, children, position = _check_entry(entry, area, where)
        if task_id in checked:
            raise MissionError('%s: task %d: duplicate id' % (where, task_id))
        checked[task_id] = (entry, weight, children, position)

    if not checks.is_task_id(root) or root not in checked:
        raise MissionError('%s: root %r is not one of the tasks' % (where, root))
    children_of = {task_id: c[2] for task_id, c in checked.items()}
    for task_id, children in children_of.items():
        for child in children:
            if child not in checked:
                raise MissionError('%s: task %d: unknown child %d' % (where, task_id, child))
    cycle = _find_cycle(children_of)
    if cycle:
        raise MissionError('%s: task %d: cycle %s' % (where, cycle[0], ' -> '.join(map(str, cycle))))

    parent_of = {}
    for task_id, children in children_of.items():
        for child in children:
            if child in parent_of:
                raise MissionError('%s: task %d: listed as a child of both %d and %d'
                                   % (where, child, parent_of[child], task_id))
            parent_of[child] = task_id
    if root in parent_of:
        raise MissionError('%s: task %d: the root cannot be a child (listed by %d)'
                           % (where, root, parent_of[root]))
    if not children_of[root]:
        raise MissionError('%s: task %d: the root must be a meta-task with children' % (where, root))
    for task_id, (entry, _, _, _) in checked.items():
        if 'parent' not in entry:
            continue
        declared = entry['parent']
        if declared is not None and (not checks.is_task_id(declared) or declared not in checked):
            raise MissionError('%s: task %d: unknown parent %r' % (where, task_id, declared))
        if declared != parent_of.get(task_id):
            actual = parent_of.get(task_id)
            raise MissionError('%s: task %d: parent %r disagrees with the children lists (%s)'
                               % (where, task_id, declared,
                                  'no task lists it' if actual is None else 'listed by %d' % actual))

    # With one parent each and no cycle, a task is reachable iff its parent chain ends at the root.
    for task_id in checked:
        top = task_id
        while top in parent_of:
            top = parent_of[top]
        if top != root:
            raise MissionError('%s: task %d: not reachable from root %d' % (where, task_id, root))

    tasks = {task_id: Task(task_id, parent_of.get(task_id), tuple(children), weight,
                           bool(children), position)
             for task_id, (_, weight, children, position) in checked.items()}
    return TaskTree(name, root, tasks, area)


def mission_text(tree):
    """A task tree (TaskTree) as mission-file YAML, for the latched
    mission topic: what the view needs to draw every task from t = 0."""
    tasks = []
    for t in tree.tasks.values():
        entry = {'id': int(t.id), 'weight': float(t.weight), 'children': [int(c) for c in t.children]}
        if t.position is not None:
            entry['position'] = [float(v) for v in t.position]
        tasks.append(entry)
    doc = {'name': str(tree.name), 'root': int(tree.root), 'tasks': tasks}
    if getattr(tree, 'file_area', None) is not None:   # only a mission file's own area
        doc['area'] = [[float(v) for v in corner] for corner in tree.file_area]
    return yaml.safe_dump(doc, default_flow_style=None)


# ---------------------------------------------------------------------------- scaling

def scale_mission(tree, factor):
    """A copy of ``tree`` with every horizontal distance times ``factor``: each waypoint's x and y
    and the area's x, y bounds are scaled, depths (z) are kept (a survey 10x wider is not 10x
    deeper). The tree, weights and ids are unchanged; the name gets ``_x<factor>`` and the copy
    carries its area as its own (``file_area``), so it loads under the default area argument."""
    factor = float(factor)
    if not (math.isfinite(factor) and factor > 0.0):
        raise MissionError('mission %s: scale must be a finite number > 0, got %r' % (tree.name, factor))

    def scaled(p):
        return (p[0] * factor, p[1] * factor, p[2])
    tasks = {i: Task(t.id, t.parent, t.children, t.weight, t.metatask,
                     None if t.position is None else scaled(t.position)) for i, t in tree.tasks.items()}
    area = tuple(scaled(corner) for corner in tree.area)
    return TaskTree('%s_x%g' % (tree.name, factor), tree.root, tasks, area, file_area=area)


def main(argv=None):
    """``python3 -m task_allocation.mission --scale F IN OUT``: write IN scaled by F to OUT."""
    import argparse
    parser = argparse.ArgumentParser(prog='python3 -m task_allocation.mission',
                                     description='Write a mission file with every horizontal distance scaled.')
    parser.add_argument('--scale', type=float, required=True, help='factor for x and y (z kept)')
    parser.add_argument('source', help='mission file to scale')
    parser.add_argument('output', help='mission file to write')
    args = parser.parse_args(argv)
    try:
        tree = scale_mission(load_mission(args.source), args.scale)
    except MissionError as err:
        parser.exit(2, '%s\n' % err)
    with open(args.output, 'w') as f:
        f.write(scaled_header(args.source, args.scale) + mission_text(tree))
    return 0


def scaled_header(source, factor):
    """The comment a scaled mission file starts with: what it is and how to make it again."""
    return ('# %s x %g (horizontal distances and area; depths kept), generated by\n'
            '#   python3 -m task_allocation.mission --scale %g %s OUT\n'
            % (os.path.basename(source), factor, factor, source))


if __name__ == '__main__':
    raise SystemExit(main())
