"""Bag -> series + metrics -> PNGs, report.md and metrics.json.

``compute(run, dt)`` is pure (RunData in, plain data out). ``analyse_bag(path, outdir)`` does the
whole job for one bag and ``analyse_path(path, outdir)`` for a bag or a folder of bags.

metrics.json (schema 1) holds every table number:

* ``bag``, ``source``, ``reindexed``, ``start_time`` (absolute sim s), ``duration`` (s), ``messages``
* ``config``: ``present`` (bool) and channel, agents, seed, speed, mission, min_dist, max_dist,
  max_bps from /scenario (null when absent; infinite values as the string "inf")
* ``verdict``: ``text``, ``verified`` (true/false/null), ``time`` (s)
* ``agents``, ``robots``; ``pagerank_final`` {agent: last PageRank}
* ``conflicts``: metrics.conflict_table: ``count``, ``wrong_winners``, ``records``,
  ``same_owner_records``, ``conflicted_tasks``, ``unfinished_conflicted_tasks``, ``rows`` (one
  per overturn event), ``tasks`` (one per task with a conflict)
* ``packets``: ``duration`` (s the counters cover), ``stats_messages``, ``types`` {State, Statestamp,
  Trust, Bidd, Taskstatus, Task, other: {topic, offered/delivered/dropped _msgs/_bytes,
  mean_bytes, basis, links, senders, bps_offered, bps_delivered, bps_per_link, bps_per_sender}}
* ``trust_bps_per_agent``: packets.types.Trust.bps_per_link (the thesis's 120 bps)
* ``mission``: ``mission_time``, ``tasks_completed``, ``decisions``, ``tasks_per_robot``,
  ``task_ids_per_robot``, ``distance_travelled`` {robot: m}
* ``links``: per (src, dst) [src, dst, counters, drop_rate, mean_latency, max_latency,
  queue_length]; ``channel_links``: the last LinkStats per (src, dst, topic) as recorded
* ``state_delivery``: {inside, band, beyond: {offered, delivered, lost, lost_share,
  latency_median, latency_p95, latency_max}} (metrics.state_delivery_by_band)
* ``nearest_neighbour_dt`` (s); ``figures``: {pagerank, task_utility, nearest_neighbour: file or
  null, trust: {agent: file}}
"""
import json
import logging
import math
import os

from analysis import figures, metrics
from analysis.report import CONFIG_KEYS, render_report

log = logging.getLogger('rosout')
SCHEMA = 1


def _jsonable(x):
    """Make ``x`` strict JSON: non-finite floats become "inf"/"-inf"/null, tuples lists."""
    if isinstance(x, float):
        if math.isnan(x):
            return None
        if math.isinf(x):
            return 'inf' if x > 0 else '-inf'
        return x
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, set)):
        return [_jsonable(v) for v in x]
    return x


def compute(run, dt=1.0):
    """(metrics dict without ``figures``, series) for a RunData. See the module docstring."""
    robot_odom = {r: run.odom[r] for r in run.robots if r in run.odom}
    series = {
        'pagerank': {a: run.pagerank[a] for a in metrics.sort_agents(run.pagerank)},
        'task_utility': {r: run.task_utility[r] for r in metrics.sort_agents(run.task_utility)},
        'nearest_neighbour': metrics.nearest_neighbour(robot_odom, dt),
        'trust': {a: metrics.trust_series(run.trust[a], a) for a in metrics.sort_agents(run.trust)},
    }
    scenario = run.scenario or {}
    config = {'present': run.scenario is not None}
    config.update({k: scenario.get(k) for k in CONFIG_KEYS})
    duration = run.channel_last_time if run.channel_last_time else run.duration
    packets = metrics.packet_table(run.channel_links, duration)
    m = {
        'schema': SCHEMA,
        'bag': run.name, 'source': run.source, 'reindexed': run.reindexed,
        'start_time': run.start_time, 'duration': run.duration, 'messages': run.message_count,
        'config': config,
        'verdict': metrics.verdict(run.mission_status),
        'agents': run.agents, 'robots': run.robots,
        'pagerank_final': {a: s[-1][1] for a, s in series['pagerank'].items() if s},
        'conflicts': metrics.conflict_table(run.conflicts, run.taskstatus),
        'packets': {'duration': duration, 'stats_messages': run.channel_messages, 'types': packets},
        'trust_bps_per_agent': packets.get('Trust', {}).get('bps_per_link'),
        'mission': metrics.mission_table(run.taskstatus, run.robots, robot_odom),
        'links': metrics.link_table(run.channel_links),
        'state_delivery': _state_delivery(run, scenario),
        'channel_links': run.channel_links,
        'nearest_neighbour_dt': dt,
    }
    return m, series


def _num(value, default):
    try:
        return float(value)
    except (TypeError, ValueError):
        return default


def _state_delivery(run, scenario):
    """metrics.state_delivery_by_band with the run's channel limits (infinite when unknown)."""
    base = scenario.get('base_position') or [0.0, 0.0, 0.0]
    fixed = {'BASE': tuple(float(v) for v in base)}
    return metrics.state_delivery_by_band(run.state_relays, run.odom, run.agents,
                                          _num(scenario.get('min_dist'), math.inf),
                                          _num(scenario.get('max_dist'), math.inf), fixed=fixed)


def draw(series, outdir, config=None):
    """Write the PNGs into ``outdir``. Returns (files, plotted): file names (None when there was
    nothing to draw) and what each figure plotted, {label: (xs, ys)}."""
    config = config or {}
    files, plotted = {'trust': {}}, {'trust': {}}

    def num(v):
        try:
            return float(v)
        except (TypeError, ValueError):
            return None

    jobs = [('pagerank', figures.pagerank_figure, {}),
            ('task_utility', figures.task_utility_figure, {}),
            ('nearest_neighbour', figures.nearest_neighbour_figure,
             {'min_dist': num(config.get('min_dist')), 'max_dist': num(config.get('max_dist'))})]
    for key, fn, kw in jobs:
        data = {k: v for k, v in series[key].items() if v}
        if data:
            files[key] = key + '.png'
            plotted[key] = fn(data, os.path.join(outdir, files[key]), **kw)
        else:
            files[key], plotted[key] = None, {}
    for agent, tr in series['trust'].items():
        if any(tr.values()):
            fname = 'trust_%s.png' % agent
            files['trust'][agent] = fname
            plotted['trust'][agent] = figures.trust_figure(agent, tr, os.path.join(outdir, fname))
    return files, plotted


def analyse_run(run, outdir, dt=1.0):
    """Figures, report.md and metrics.json for a RunData; returns {'metrics', 'series', 'plotted'}."""
    os.makedirs(outdir, exist_ok=True)
    m, series = compute(run, dt)
    m['figures'], plotted = draw(series, outdir, m['config'])
    m = _jsonable(m)
    with open(os.path.join(outdir, 'metrics.json'), 'w') as f:
        json.dump(m, f, indent=1, allow_nan=False)
    with open(os.path.join(outdir, 'report.md'), 'w') as f:
        f.write(render_report(m))
    return {'metrics': m, 'series': series, 'plotted': plotted}


def analyse_bag(path, outdir, dt=1.0):
    """Read the bag at ``path`` (``.bag`` or ``.bag.active``) and analyse it into ``outdir``."""
    from analysis.bagreader import read_run   # rosbag only where a bag is read
    return analyse_run(read_run(path), outdir, dt)


def analyse_path(path, outdir, dt=1.0):
    """A bag into ``outdir``, or every bag of a folder into ``outdir/<bagname>/``.

    Returns [(bag path, output dir, error string or None)]; one bad bag does not stop the rest.
    """
    from analysis.bagreader import bag_name, find_bags
    if os.path.isdir(path):
        jobs = [(b, os.path.join(outdir, bag_name(b))) for b in find_bags(path)]
    else:
        jobs = [(path, outdir)]
    done = []
    for bag, out in jobs:
        try:
            analyse_bag(bag, out, dt)
            done.append((bag, out, None))
        except Exception as err:  # report and go on with the next bag
            log.error('%s: %s', bag, err)
            done.append((bag, out, '%s: %s' % (type(err).__name__, err)))
    return done
