"""Per-seed numbers for the thesis's claims that metrics.json does not carry.

``compute(run)`` takes an ``analysis.bagreader.RunData`` and returns plain data for one seed's
metrics.json under ``seed_metrics`` (the pipeline's hook: ``m['seed_metrics'] =
seedmetrics.compute(run)``). ``analysis.multiseed`` reads them, or computes them from the seed's
bag when a metrics.json lacks them. No ROS types; times are sim seconds since the clock started.

Rules (each number states its own):

* **PageRank volatility** (thesis 8.1 "minor disturbances", 8.3 "chaotic"): each agent's own
  PageRank (``/<agent>/MyPagerank``) read on a grid of ``window`` (10 s) steps, its value at a
  grid time being the latest sample at or before it; the volatility is the mean absolute change
  between consecutive grid times, from ``warmup`` (60 s, as the pagerank_test1 rostest) to the
  last sample. ``relative`` divides it by the mean PageRank 1/N, so 0.05 means a typical 10 s
  change of 5 % of an even share.
* **Outgoing-trust volatility** (9.1 "outgoing trust is severely unstable" in Test 4): the same
  on every (agent, other) series of ``metrics.trust_series`` (trust 0 where a table does not
  name the other), averaged over the pairs of an agent, then over agents.
* **Convergence to the centralised PageRank** (8.1 "converges to the same value"): at each own
  PageRank sample, the centralised PageRank of the latest trust table of every agent at or
  before it (``derived.centralised_pagerank``, the same trust tables); within when ``|own -
  centralised| <= tolerance x centralised`` (tolerance 1 %). Per agent: ``first_within`` (first
  such sample, s), ``settled`` (from when every later sample is within; None if the last is not),
  ``share_within`` (share of samples within, from ``first_within`` on). ``all_first_within``: the
  time by which every agent had been within (None if one never was).
* **Robots' PageRank spread** (8.1 "the same value for all AUVs"): each robot's mean own
  PageRank over the second half of the run; (max - min) / mean of those means.
* **Nearest neighbour, idle and busy** (9.3 "robots unnecessary stick together"): a robot is
  busy while its own authority table (its ``taskstatus``) holds a task ``assigned`` to it,
  idle otherwise; its distance to the nearest other robot (``metrics.nearest_neighbour``, 1 s
  grid) is split by that state. Medians over the grid points.
* **Task execution and the auction round** (9.3 "auctioning ... slower than the execution-rate
  of tasks"): for every completed task, the time from its start to its first completion; the
  start is the first record on the completing robot's own table that assigned the task to it,
  or the robot's previous completion if that came later (it drives to one task at a time).
  ``median_since_assignment`` counts from the assignment alone (waiting included). ``idle_share``:
  share of each robot's grid points from its first assignment to the last completion anywhere
  at which it was idle, mean over robots. ``round_period``: bid_period + auction_period from
  /scenario when it carries them, else config/mission.yaml's.
* **Saturation** (``saturation``): ``derived.saturation`` over the run's /channel/stats with the
  run's ``max_queue`` and queue discipline (``derived.queue_discipline``), and the share of time
  each agent's own PageRank sits at the floor (1-d)/N (``derived.floor_share``; mean over agents
  ``pagerank_floor_share``).
* **Where the traffic is** (``bands``): every pair of agents (BASE at its fixed position) on a
  ``dt`` grid from the first to the last position of the robots, classed by distance: inside
  min_dist (unlimited rate), the band min_dist..max_dist, beyond max_dist; ``pair_share`` the
  share of pair-time in each. ``conflicts``: each conflict event (``metrics.conflict_table``
  rows) classed by the distance between its two deciders at the later of the two decisions'
  stamps (BASE's position fixed; ``unknown`` without positions or stamps).
* **Duplicate completions**: tasks completed by more than one robot, and completions beyond one
  per task (``derived.completions``).
"""
import bisect
import math
import os

import yaml

from analysis import derived, metrics
from swarm_runtime.launch_args import package_dir

SCHEMA = 1
WINDOW = 10.0      # s: volatility grid
WARMUP = 60.0      # s: volatility is measured from here on
TOLERANCE = 0.01   # relative distance to the centralised PageRank counted as converged
DAMPING = 0.85     # config/trust.yaml, when /scenario does not carry it


def _value_at(times, values, t):
    i = bisect.bisect_right(times, t + 1e-9) - 1
    return values[i] if i >= 0 else None


def volatility(series, window=WINDOW, start=WARMUP):
    """Mean |change| of a step series [(t, v)] between grid times k*window >= start, or None
    with fewer than two grid points."""
    pts = sorted(series, key=lambda p: p[0])
    if not pts:
        return None
    times, values = [p[0] for p in pts], [p[1] for p in pts]
    t = max(start, times[0])
    k = int(math.ceil(t / window - 1e-9))
    grid = []
    while k * window <= times[-1] + 1e-9:
        grid.append(_value_at(times, values, k * window))
        k += 1
    grid = [v for v in grid if v is not None]
    if len(grid) < 2:
        return None
    return sum(abs(b - a) for a, b in zip(grid, grid[1:])) / (len(grid) - 1)


def _mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def pagerank_volatility(pagerank, robots, window=WINDOW, start=WARMUP):
    per = {a: volatility(s, window, start) for a, s in pagerank.items()}
    n = len(pagerank)
    m = _mean(per.values())
    return {'window': window, 'from': start, 'per_agent': per, 'mean': m,
            'robots_mean': _mean(per[r] for r in robots if r in per),
            'relative': m * n if m is not None and n else None}


def trust_volatility(trust, window=WINDOW, start=WARMUP):
    per = {}
    for a, tables in trust.items():
        pairs = metrics.trust_series(tables, a)
        per[a] = _mean(volatility(s, window, start) for s in pairs.values())
    return {'window': window, 'from': start, 'per_agent': per, 'mean': _mean(per.values())}


def convergence(pagerank, centralised, tolerance=TOLERANCE):
    """Per agent first_within / settled / share_within against the centralised PageRank."""
    per = {}
    for a, own in pagerank.items():
        ref = centralised.get(a) or []
        rt, rv = [p[0] for p in ref], [p[1] for p in ref]
        flags = []
        for t, v in sorted(own, key=lambda p: p[0]):
            c = _value_at(rt, rv, t)
            if c is None:
                continue
            flags.append((t, abs(v - c) <= tolerance * abs(c)))
        first = next((t for t, ok in flags if ok), None)
        settled = None
        for t, ok in reversed(flags):
            if not ok:
                break
            settled = t
        after = [ok for t, ok in flags if first is not None and t >= first]
        per[a] = {'first_within': first, 'settled': settled, 'samples': len(flags),
                  'share_within': sum(after) / len(after) if after else None}
    firsts = [p['first_within'] for p in per.values()]
    settles = [p['settled'] for p in per.values()]
    return {'tolerance': tolerance, 'per_agent': per,
            'all_first_within': max(firsts) if firsts and None not in firsts else None,
            'all_settled': max(settles) if settles and None not in settles else None,
            'agents_within': sum(1 for f in firsts if f is not None),
            'share_within_mean': _mean(p['share_within'] for p in per.values())}


def robot_spread(pagerank, robots, end):
    """Robots' mean own PageRank over [end/2, end] and their relative spread."""
    means = {}
    for r in robots:
        vals = [v for t, v in pagerank.get(r, []) if t >= end / 2.0]
        if vals:
            means[r] = sum(vals) / len(vals)
    m = _mean(means.values())
    spread = (max(means.values()) - min(means.values())) / m if len(means) > 1 and m else None
    return {'from': end / 2.0, 'robots': means, 'relative_spread': spread}


def busy_intervals(statuses, robot):
    """[(t, busy)] state changes of ``robot`` from its own table: busy while it holds a task
    assigned to it (a later record of the task, of any status or owner, replaces the earlier)."""
    held, out = set(), []
    for s in sorted((s for s in statuses if s['agent'] == robot), key=lambda s: s['t']):
        task = int(s['task'])
        if s['status'] == 'assigned' and (s['owner'] or s['sender']) == robot:
            held.add(task)
        else:
            held.discard(task)
        busy = bool(held)
        if not out or out[-1][1] != busy:
            out.append((s['t'], busy))
    return out


def _busy_at(changes, t):
    i = bisect.bisect_right([c[0] for c in changes], t + 1e-9) - 1
    return changes[i][1] if i >= 0 else False


def _median(xs):
    xs = sorted(xs)
    if not xs:
        return None
    n = len(xs)
    return xs[n // 2] if n % 2 else (xs[n // 2 - 1] + xs[n // 2]) / 2.0


def idle_and_busy(run, nn, completions):
    """Nearest-neighbour medians split by idle/busy, and the robots' idle share."""
    idle, busy, shares = [], [], []
    last_done = (completions.get('last_done') or {}).get('t')
    for r in run.robots:
        changes = busy_intervals(run.taskstatus, r)
        first_busy = next((t for t, b in changes if b), None)
        n_in, n_idle = 0, 0
        for t, d in nn.get(r, []):
            b = _busy_at(changes, t)
            (busy if b else idle).append(d)
            if first_busy is not None and last_done is not None and first_busy <= t <= last_done:
                n_in += 1
                n_idle += 0 if b else 1
        if n_in:
            shares.append(n_idle / n_in)
    return {'idle_median': _median(idle), 'busy_median': _median(busy),
            'idle_samples': len(idle), 'busy_samples': len(busy),
            'all_median': _median(idle + busy), 'idle_share': _mean(shares)}


def _round_period(scenario):
    bid, auction = scenario.get('bid_period'), scenario.get('auction_period')
    source = 'scenario'
    if bid is None or auction is None:
        try:
            with open(os.path.join(package_dir(), 'config', 'mission.yaml')) as f:
                cfg = yaml.safe_load(f) or {}
        except OSError:
            cfg = {}
        bid, auction = cfg.get('bid_period'), cfg.get('auction_period')
        source = 'config/mission.yaml'
    try:
        return float(bid) + float(auction), source
    except (TypeError, ValueError):
        return None, None


def execution_times(statuses, completions):
    """({task: completion - start}, {task: completion - first assignment}) for every completed
    task. The assignment is the first record on the completing robot's own table that assigned
    the task to it; the start is the later of that and the robot's previous first completion (a
    robot drives to one task at a time, so a task assigned early waits behind the one before)."""
    since_assigned, busy = {}, {}
    rows = sorted((r for r in completions['tasks'] if r['done_by'] is not None and r['done_t'] is not None),
                  key=lambda r: (r['done_t'], r['task']))
    previous = {}
    for row in rows:
        who, done = row['done_by'], row['done_t']
        starts = [s['t'] for s in statuses
                  if s['agent'] == who and int(s['task']) == row['task'] and s['status'] == 'assigned'
                  and (s['owner'] or s['sender']) == who and s['t'] <= done]
        if starts:
            since_assigned[row['task']] = done - min(starts)
            busy[row['task']] = done - max(min(starts), previous.get(who, -math.inf))
        previous[who] = done
    return busy, since_assigned


def _scenario_num(scenario, key):
    v = scenario.get(key)
    if v == 'inf':
        return math.inf
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def saturation(run, pagerank, damping):
    """derived.saturation of the run plus the PageRank floor shares (module docstring)."""
    scenario = run.scenario or {}
    max_queue = scenario.get('max_queue')
    out = derived.saturation(run.channel_samples, max_queue,
                             derived.queue_discipline(scenario.get('overrides'), max_queue))
    if out is None:
        return None
    n = len(set(run.agents) | set(run.pagerank) | set(run.trust))
    floor = derived.pagerank_floor(n, damping)
    shares = {}
    for a, pts in pagerank.items():
        share, _ = derived.floor_share(pts, floor)
        if share is not None:
            shares[a] = share
    out['pagerank_floor'] = floor
    out['pagerank_floor_share_by_agent'] = shares
    out['pagerank_floor_share'] = sum(shares.values()) / len(shares) if shares else None
    return out


def _position_at(track, times, t):
    i = bisect.bisect_right(times, t + 1e-9) - 1
    return track[max(i, 0)][1:4] if track else None


def band_of(d, min_dist, max_dist):
    """'inside' (< min_dist: unlimited rate), 'band' (min_dist..max_dist), 'beyond'."""
    if d < min_dist:
        return 'inside'
    return 'band' if d <= max_dist else 'beyond'


def bands(run, dt=1.0):
    """Pair-time by distance band and conflicts by where the deciders were (module docstring);
    None without min_dist/max_dist in /scenario."""
    scenario = run.scenario or {}
    lo, hi = _scenario_num(scenario, 'min_dist'), _scenario_num(scenario, 'max_dist')
    if lo is None or hi is None:
        return None
    tracks = {r: run.odom[r] for r in run.robots if run.odom.get(r)}
    base = scenario.get('base_position') or [0.0, 0.0, 0.0]
    fixed = {'BASE': tuple(float(v) for v in base[:3])}
    times = {r: [p[0] for p in tr] for r, tr in tracks.items()}

    def where(agent, t):
        if agent in fixed:
            return fixed[agent]
        return _position_at(tracks[agent], times[agent], t) if agent in tracks else None

    names = sorted(tracks) + sorted(fixed)
    pair_t = {'inside': 0.0, 'band': 0.0, 'beyond': 0.0}
    if tracks:
        t0 = min(tr[0][0] for tr in tracks.values())
        t1 = max(tr[-1][0] for tr in tracks.values())
        k = 0
        while t0 + k * dt <= t1:
            t = t0 + k * dt
            for i, a in enumerate(names):
                for b in names[i + 1:]:
                    pa, pb = where(a, t), where(b, t)
                    if pa is not None and pb is not None:
                        pair_t[band_of(math.dist(pa, pb), lo, hi)] += dt
            k += 1
    total = sum(pair_t.values())
    by_band = {'inside': 0, 'band': 0, 'beyond': 0, 'unknown': 0}
    for row in metrics.conflict_table(run.conflicts, run.taskstatus)['rows']:
        stamps = [s for s in (row.get('winner_stamp'), row.get('loser_stamp')) if s is not None]
        pa = where(row.get('winner_decider'), max(stamps)) if stamps else None
        pb = where(row.get('loser_decider'), max(stamps)) if stamps else None
        by_band['unknown' if pa is None or pb is None else band_of(math.dist(pa, pb), lo, hi)] += 1
    return {'min_dist': lo, 'max_dist': hi, 'pair_time': pair_t,
            'pair_share': {k: v / total for k, v in pair_t.items()} if total else None,
            'conflicts': by_band}


def compute(run, window=WINDOW, warmup=WARMUP, tolerance=TOLERANCE, dt=1.0, centralised=None):
    """Every number of the module docstring for one RunData (plain data, JSON-ready).

    ``centralised``: derived.centralised_pagerank(run.trust, d) when the caller has it already
    (the pipeline's series['pagerank_centralised']), else computed here."""
    scenario = run.scenario or {}
    try:
        damping = float(scenario.get('damping', DAMPING))
    except (TypeError, ValueError):
        damping = DAMPING
    robots = list(run.robots)
    pagerank = {a: run.pagerank[a] for a in metrics.sort_agents(run.pagerank)}
    if centralised is None:
        centralised = derived.centralised_pagerank(run.trust, damping) if run.trust else {}
    end = max([s[-1][0] for s in pagerank.values() if s] or [run.duration])
    comp = derived.completions(run.taskstatus, run.base_in_taskstatus, robots)
    robot_odom = {r: run.odom[r] for r in robots if r in run.odom}
    nn = metrics.nearest_neighbour(robot_odom, dt) if robot_odom else {}
    period, period_source = _round_period(scenario)
    exe, since_assigned = execution_times(run.taskstatus, comp)
    return {
        'schema': SCHEMA,
        'pagerank_volatility': pagerank_volatility(pagerank, robots, window, warmup),
        'trust_volatility': trust_volatility(run.trust, window, warmup),
        'pagerank_convergence': convergence(pagerank, centralised, tolerance),
        'pagerank_spread': robot_spread(pagerank, robots, end),
        'nearest_neighbour': idle_and_busy(run, nn, comp),
        'task_execution': {'per_task': {str(k): v for k, v in sorted(exe.items())},
                           'median': _median(exe.values()),
                           'median_since_assignment': _median(since_assigned.values()),
                           'round_period': period,
                           'round_period_source': period_source},
        'saturation': saturation(run, pagerank, damping),
        'bands': bands(run, dt),
        'duplicates': {'tasks': len(comp['duplicated_tasks']),
                       'extra_completions': comp['completions_sum'] - comp['tasks_completed']},
    }
