"""Numbers the report reads off a run beside ``analysis.metrics``'s tables: when tasks were done
and when BASE learnt it, drops by cause, the centralised PageRank reference, the capped task
utility and BASE's distance to the swarm. Plain data in, plain data out (no ROS, no matplotlib).

Times are sim seconds since the clock started (``analysis.bagreader``).

Rules (stated in the report too):

* **Completion anywhere**: a ``completed`` TaskStatus on any agent's own ``taskstatus`` topic,
  credited to its ``owner`` (``sender`` when empty), as ``metrics.mission_table`` does. A task's
  first completion is the earliest such record.
* **Completion at BASE**: a ``completed`` TaskStatus arriving on ``/BASE/in/taskstatus`` with an
  owner among the robots: exactly what the monitor counts (``nodes/monitor``). The monitor's
  mission time is the arrival of the last task's first completion at BASE.
* **Duplicates**: a task completed by more than one robot. Each robot is credited, so the
  per-robot counts sum to the tasks completed plus one per extra completion.
* **Drops by cause**: the LinkStats fields ``dropped_loss``, ``dropped_range``,
  ``dropped_queue``, and where a run has them (``OPTIONAL_CAUSES``) ``dropped_fault`` (issue 12)
  and the wire format's ``dropped_bad_tag``, ``dropped_unknown_sender``, ``dropped_replay``,
  ``dropped_sender_mismatch``, ``dropped_undecodable`` (issue 14: frames a receiver rejected).
  An aggregate is known only when every record in it carries the first three and all of them
  sum to its ``dropped_msgs`` (bags recorded before the fields existed give None).
"""
import math
import re
import warnings

import networkx

from analysis.metrics import message_type_name, nearest_neighbour, sort_agents

DROP_CAUSES = ('dropped_loss', 'dropped_range', 'dropped_queue')
COMPLETED = 'completed'
MAX_ITER = 10000   # power-iteration steps of the PageRank reference (d < 1 always converges)
_MISSION_TIME = re.compile(r'mission time (-?[0-9.]+) s')


# ---------------------------------------------------------------------------- completions

def completions(statuses, base_in, robots, not_before=None):
    """When each task was first completed anywhere and when its completion reached BASE.

    ``statuses``: records {'t', 'task', 'status', 'owner', 'sender'} of the agents' own
    taskstatus topics; ``base_in``: the same from /BASE/in/taskstatus; ``robots``: names.
    ``not_before``: records earlier than this are only bounds (a recorder that started late
    first hears old news at its start): their times are flagged and kept out of the delays.
    Returns {'tasks': [{task, done_t, done_by, base_t, base_by, delay, done_bound,
    base_bound}] by task (base_* and delay None if it never reached BASE; *_bound True when
    that time is "at or before"), 'tasks_completed', 'tasks_at_base', 'last_done' and
    'last_at_base' ({task, robot, t} or None), 'gap' (last_at_base.t - last_done.t),
    'delay_mean', 'delay_max' (over tasks with neither time a bound), 'per_robot' {robot:
    {completed, duplicates, at_base, task_ids, duplicate_ids}}, 'completions_sum',
    'duplicated_tasks'}.
    """
    robots = list(robots)
    done, by_robot = {}, {}
    for s in sorted(statuses, key=lambda s: s['t']):
        if s['status'] != COMPLETED:
            continue
        task, who = int(s['task']), s['owner'] or s['sender']
        done.setdefault(task, (s['t'], who))
        by_robot.setdefault(task, set()).add(who)
    at_base, base_robots = {}, {}
    for s in sorted(base_in, key=lambda s: s['t']):
        if s['status'] != COMPLETED or s['owner'] not in robots:
            continue
        task = int(s['task'])
        at_base.setdefault(task, (s['t'], s['owner']))
        base_robots.setdefault(task, set()).add(s['owner'])
    tasks = []

    def bound(rec):
        return bool(rec) and not_before is not None and rec[0] < not_before
    for task in sorted(set(done) | set(at_base)):
        d, b = done.get(task), at_base.get(task)
        tasks.append({'task': task, 'done_t': d[0] if d else None, 'done_by': d[1] if d else None,
                      'base_t': b[0] if b else None, 'base_by': b[1] if b else None,
                      'delay': b[0] - d[0] if b and d else None,
                      'done_bound': bound(d), 'base_bound': bound(b)})

    def last(table):
        if not table:
            return None
        task = max(table, key=lambda k: (table[k][0], k))
        return {'task': task, 'robot': table[task][1], 't': table[task][0]}

    duplicated = sorted(t for t, rs in by_robot.items() if len(rs) > 1)
    per_robot = {}
    for r in sort_agents(set(robots) | {w for rs in by_robot.values() for w in rs}):
        ids = sorted(t for t, rs in by_robot.items() if r in rs)
        dup = [t for t in ids if t in duplicated]
        per_robot[r] = {'completed': len(ids), 'duplicates': len(dup),
                        'at_base': sum(1 for rs in base_robots.values() if r in rs),
                        'task_ids': ids, 'duplicate_ids': dup}
    delays = [t['delay'] for t in tasks
              if t['delay'] is not None and not t['done_bound'] and not t['base_bound']]
    last_done, last_base = last(done), last(at_base)
    return {
        'tasks': tasks, 'tasks_completed': len(done), 'tasks_at_base': len(at_base),
        'last_done': last_done, 'last_at_base': last_base,
        'gap': last_base['t'] - last_done['t'] if last_done and last_base else None,
        'delay_mean': sum(delays) / len(delays) if delays else None,
        'delay_max': max(delays) if delays else None,
        'per_robot': per_robot,
        'completions_sum': sum(p['completed'] for p in per_robot.values()),
        'duplicated_tasks': duplicated,
    }


def verdict_mission_time(text):
    """The mission time the monitor wrote into its verdict ("... mission time 66.1 s"), or None."""
    m = _MISSION_TIME.search(text or '')
    return float(m.group(1)) if m else None


# ---------------------------------------------------------------------------- drops by cause

# Causes only some runs have (faults, issue 12; rejected frames, issue 14): a key of the result
# only when something was dropped for them.
OPTIONAL_CAUSES = ('dropped_fault', 'dropped_bad_tag', 'dropped_unknown_sender', 'dropped_replay',
                   'dropped_sender_mismatch', 'dropped_undecodable')


def _causes(records):
    """{cause: sum} over ``records``, or None unless every record's causes are known."""
    total = {c: 0 for c in DROP_CAUSES}
    optional = {c: 0 for c in OPTIONAL_CAUSES}
    for r in records:
        vals = [r.get(c) for c in DROP_CAUSES]
        extra = [int(r.get(c) or 0) for c in OPTIONAL_CAUSES]
        if any(v is None for v in vals) or sum(vals) + sum(extra) != int(r['dropped_msgs']):
            return None
        for c, v in zip(DROP_CAUSES, vals):
            total[c] += int(v)
        for c, v in zip(OPTIONAL_CAUSES, extra):
            optional[c] += v
    total.update({c: v for c, v in optional.items() if v})
    return total


def drop_causes(links):
    """Drops by cause per directed link and per message type, from the last LinkStats per
    (src, dst, topic). Returns {'links': {(src, dst): causes or None}, 'types': {type name:
    causes or None}, 'total': causes or None}; causes = {dropped_loss, dropped_range,
    dropped_queue} plus each of OPTIONAL_CAUSES that dropped something."""
    per_link, per_type = {}, {}
    for ln in links:
        per_link.setdefault((ln['src'], ln['dst']), []).append(ln)
        per_type.setdefault(message_type_name(ln['topic']), []).append(ln)
    return {'links': {k: _causes(v) for k, v in per_link.items()},
            'types': {k: _causes(v) for k, v in per_type.items()},
            'total': _causes(links) if links else None}


# ---------------------------------------------------------------------------- PageRank reference

def centralised_pagerank(trust, d=0.85):
    """The PageRank an omniscient observer computes from every agent's latest trust table.

    ``trust``: {agent: [(t, {other: normalised trust})]} (the agents' own TrustTable topics).
    From the first time every agent in ``trust`` has published a table, at every time a table
    is published, networkx.pagerank of the graph agent -> other with weight = trust (an agent
    whose table is empty links to every agent, networkx's dangling rule, as pagerank_trust does).
    Nodes are the publishers and every agent their tables name. Returns {agent: [(t, rank)]};
    the ranks at one time sum to 1.
    """
    publishers = set(trust)
    agents = sort_agents(publishers | {o for s in trust.values() for _, tab in s for o in tab})
    events = sorted(((t, a, tab) for a, series in trust.items() for t, tab in series),
                    key=lambda e: (e[0], e[1]))
    latest, out = {}, {a: [] for a in agents}
    i = 0
    while i < len(events):
        t = events[i][0]
        while i < len(events) and events[i][0] == t:
            latest[events[i][1]] = events[i][2]
            i += 1
        if len(latest) < len(publishers):
            continue
        g = networkx.DiGraph()
        g.add_nodes_from(agents)
        for a, tab in latest.items():
            for b, w in tab.items():
                if b != a and w > 0 and math.isfinite(w):
                    g.add_edge(a, b, weight=float(w))
        # The power iteration shrinks the error by d per step: 1e-9 takes ~130 steps at d = 0.85.
        with warnings.catch_warnings():   # networkx 2.x routes pagerank through a deprecated alias
            warnings.simplefilter('ignore', DeprecationWarning)
            ranks = networkx.pagerank(g, alpha=d, weight='weight', tol=1e-9, max_iter=MAX_ITER)
        for a in agents:
            out[a].append((t, float(ranks.get(a, 0.0))))
    return out


def pagerank_floor(n_agents, d=0.85):
    """(1 - d) / N: the PageRank of an agent that nobody's table reaches (thesis 5)."""
    return (1.0 - d) / n_agents if n_agents else None


# ---------------------------------------------------------------------------- task utility

def cap_series(series, cap):
    """Clip every value of {label: [(t, v)]} at ``cap``. Returns (clipped series, {'cap',
    'above': samples above the cap, 'max': largest raw value or None, 'above_by': {label: n}})."""
    clipped, above_by, peak = {}, {}, None
    for label, pts in series.items():
        clipped[label] = [(t, min(v, cap)) for t, v in pts]
        n = sum(1 for _, v in pts if v > cap)
        if n:
            above_by[label] = n
        for _, v in pts:
            peak = v if peak is None or v > peak else peak
    return clipped, {'cap': cap, 'above': sum(above_by.values()), 'max': peak, 'above_by': above_by}


# ---------------------------------------------------------------------------- BASE

def base_nearest(robot_odom, base_track, dt=1.0, base='BASE'):
    """BASE's distance to its nearest robot on the grid of ``metrics.nearest_neighbour``.
    ``base_track``: [(t, x, y, z)] (BASE's own state messages). [] without a track or robots."""
    if not base_track or not robot_odom:
        return []
    tracks = dict(robot_odom)
    tracks[base] = base_track
    return nearest_neighbour(tracks, dt)[base]


# ---------------------------------------------------------------------------- faults (issue 12)

def fault_spans(events):
    """/scenario/faults events -> [{'index', 'kind', 'subject', 'start', 'end'}] in file order;
    end None = the fault lasts to the end of the run (or its end was not recorded)."""
    spans = {}
    for e in sorted(events, key=lambda e: (e['t'], e['starting'])):
        span = spans.setdefault(e['index'], {'index': e['index'], 'kind': e['kind'], 'subject': e['subject'],
                                             'start': None, 'end': None})
        if e['starting']:
            span['start'] = e['t']
        else:
            span['end'] = e['t']
    return [spans[i] for i in sorted(spans)]
