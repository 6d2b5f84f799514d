"""Tests 1-4 over many seeds: results/<test>/seeds/seed<N>/metrics.json -> summary.md, summary.json,
box plots, and the thesis's claims with a verdict (``analysis.claims``).

``load(results)`` reads every seed's metrics.json (as the batch runner's analysis wrote it,
``analysis.pipeline``); ``values(m)`` flattens one into the scalar metrics of ``METRICS``;
``summarise(results)`` writes the files; ``sensitivity(root, out)`` does the same for a sweep
(results/sensitivity/<param>=<value>/<test>/seed<N>/metrics.json).

The per-seed numbers the claims need beyond metrics.json (PageRank volatility, convergence to the
centralised PageRank, nearest neighbour while idle, task execution) are ``seed_metrics``
(``analysis.seedmetrics``): read from metrics.json when the pipeline wrote them, else computed
from the seed's run.bag next to it (and marked so in summary.json).

Statistics (``analysis.stats``): median, mean and the 95 % percentile-bootstrap interval of the
median (10000 resamples, seed 0; of the mean for the share of runs verified).
"""
import json
import logging
import os
import re

from analysis import claims, improved_table, stats
from analysis.report import (PACKET_FORMAT_NOTE, THESIS_CONFLICTS, THESIS_PACKET_BYTES,
                             THESIS_TRUST_BPS, THESIS_WRONG_WINNERS, fmt, md_table)

log = logging.getLogger('rosout')
SCHEMA = 1
TESTS = ('test1', 'test2', 'test3', 'test4')
PACKET_TYPES = ('State', 'Statestamp', 'Trust', 'Bidd', 'Taskstatus', 'Task')
_SEED_DIR = re.compile(r'^seed(\d+)$')


def _get(d, *path):
    for p in path:
        if not isinstance(d, dict):
            return None
        d = d.get(p)
    return d


def _num(v):
    if isinstance(v, bool):
        return 1.0 if v else 0.0
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def _mission_time(m):
    """Mission time verified at BASE: the monitor's, else the bag's arrival of the last completion."""
    if _get(m, 'verdict', 'verified') is not True:
        return None
    t = _num(m.get('verdict_mission_time'))
    return t if t is not None else _num(_get(m, 'completions', 'last_at_base', 't'))


def _dup_tasks(m):
    d = _get(m, 'completions', 'duplicated_tasks')
    return float(len(d)) if isinstance(d, list) else None


def _trust_hz(m):
    row, duration = _get(m, 'packets', 'types', 'Trust'), _num(_get(m, 'packets', 'duration'))
    if not isinstance(row, dict) or not row.get('links') or not duration:
        return None
    return row['offered_msgs'] / row['links'] / duration


def _offered_bytes(m, typ):
    row = _get(m, 'packets', 'types', typ)
    if not isinstance(row, dict) or not row.get('offered_msgs'):
        return None
    return row['offered_bytes'] / row['offered_msgs']


def _converged(sm):
    conv = _get(sm, 'pagerank_convergence')
    if not isinstance(conv, dict) or not conv.get('per_agent'):
        return None
    return 1.0 if conv.get('all_first_within') is not None else 0.0


# name -> (label, unit, getter(metrics, seed_metrics), stat of the interval)
METRICS = {
    'conflicts': ('conflicts (8.4)', '', lambda m, s: _get(m, 'conflicts', 'count'), 'median'),
    'wrong_winners': ('wrong winners (8.4)', '', lambda m, s: _get(m, 'conflicts', 'wrong_winners'), 'median'),
    'verified': ('share of runs verified at BASE', '', lambda m, s: 1.0 if _get(m, 'verdict', 'verified') is True else 0.0, 'mean'),
    'mission_time': ('mission time, verified at BASE', 's', lambda m, s: _mission_time(m), 'median'),
    'duplicate_tasks': ('duplicate completions (tasks done by 2+ robots)', '', lambda m, s: _dup_tasks(m), 'median'),
    'state_lost_inside': ('states lost, inside min_dist', 'share', lambda m, s: _get(m, 'state_delivery', 'inside', 'lost_share'), 'median'),
    'state_lost_band': ('states lost, min_dist..max_dist', 'share', lambda m, s: _get(m, 'state_delivery', 'band', 'lost_share'), 'median'),
    'state_latency_inside': ('state latency (median), inside min_dist', 's', lambda m, s: _get(m, 'state_delivery', 'inside', 'latency_median'), 'median'),
    'state_latency_band': ('state latency (median), min_dist..max_dist', 's', lambda m, s: _get(m, 'state_delivery', 'band', 'latency_median'), 'median'),
    'pagerank_volatility': ('PageRank volatility, mean abs change per 10 s', '', lambda m, s: _get(s, 'pagerank_volatility', 'mean'), 'median'),
    'pagerank_volatility_relative': ('PageRank volatility / (1/N)', '', lambda m, s: _get(s, 'pagerank_volatility', 'relative'), 'median'),
    'pagerank_convergence_time': ('time until every agent is within 1 % of the centralised PageRank', 's',
                                  lambda m, s: _get(s, 'pagerank_convergence', 'all_first_within'), 'median'),
    'pagerank_all_converged': ('share of runs in which every agent got within 1 %', '', lambda m, s: _converged(s), 'mean'),
    'pagerank_share_within': ('share of PageRank samples within 1 % (after the first)', '',
                              lambda m, s: _get(s, 'pagerank_convergence', 'share_within_mean'), 'median'),
    'pagerank_robot_spread': ('robots\' PageRank spread, 2nd half (max-min)/mean', '',
                              lambda m, s: _get(s, 'pagerank_spread', 'relative_spread'), 'median'),
    'trust_volatility': ('outgoing-trust volatility, mean abs change per 10 s', '', lambda m, s: _get(s, 'trust_volatility', 'mean'), 'median'),
    'nn_idle': ('nearest robot while idle (median)', 'm', lambda m, s: _get(s, 'nearest_neighbour', 'idle_median'), 'median'),
    'nn_busy': ('nearest robot while busy (median)', 'm', lambda m, s: _get(s, 'nearest_neighbour', 'busy_median'), 'median'),
    'energy_stranded': ('robots stranded (out of energy away from BASE)', '',
                        lambda m, s: _get(m, 'energy', 'stranded'), 'mean'),
    'energy_stranded_any': ('share of runs with a robot stranded', '',
                            lambda m, s: None if _get(m, 'energy', 'stranded') is None
                            else float(_get(m, 'energy', 'stranded') > 0), 'mean'),
    'energy_per_task': ('energy per task completed', 'Wh', lambda m, s: _get(m, 'energy', 'per_task_wh'), 'median'),
    'energy_released': ('tasks re-auctioned because of energy', '', lambda m, s: _get(m, 'energy', 'released'),
                        'median'),
    'idle_share': ('share of mission time robots were idle', '', lambda m, s: _get(s, 'nearest_neighbour', 'idle_share'), 'median'),
    'exec_median': ('time a task took, its start to its completion (median)', 's', lambda m, s: _get(s, 'task_execution', 'median'), 'median'),
    'round_period': ('auction round (bid + auction period)', 's', lambda m, s: _get(s, 'task_execution', 'round_period'), 'median'),
    'trust_bps_per_link': ('Trust bps per link', 'bit/s', lambda m, s: m.get('trust_bps_per_agent'), 'median'),
    'trust_hz_per_link': ('Trust messages per second per link (offered)', 'Hz', lambda m, s: _trust_hz(m), 'median'),
    'trust_offered_bytes': ('Trust size, offered', 'B', lambda m, s: _offered_bytes(m, 'Trust'), 'median'),
}
def _latency(m):
    """Mean channel latency over every delivered message (LinkStats mean_latency weighted by delivered)."""
    rows = [r for r in (m.get('channel_links') or []) if _num(r.get('delivered_msgs')) and _num(r.get('mean_latency')) is not None]
    n = sum(_num(r['delivered_msgs']) for r in rows)
    return sum(_num(r['delivered_msgs']) * _num(r['mean_latency']) for r in rows) / n if n else None


def _floor_share(m, s):
    v = _get(s, 'saturation', 'pagerank_floor_share')
    return v if v is not None else _get(m, 'health', 'pagerank_floor_share')


def _robot_floor_share(s):
    by = _get(s, 'saturation', 'pagerank_floor_share_by_agent') or {}
    vals = [v for a, v in by.items() if a != 'BASE']
    return sum(vals) / len(vals) if vals else None


METRICS.update({
    'pagerank_floor_share': ('own PageRank at the floor (1-d)/N, share of time (mean over agents)', 'share',
                             _floor_share, 'median'),
    'pagerank_floor_share_robots': ('robots\' own PageRank at the floor, share of time', 'share',
                                    lambda m, s: _robot_floor_share(s), 'median'),
    'offered_bps_per_link': ('offered bit rate per link (all topics)', 'bit/s',
                             lambda m, s: _get(s, 'saturation', 'offered_bps_mean'), 'median'),
    'band_load': ('offered / link rate, min_dist..max_dist', '', lambda m, s: _get(s, 'saturation', 'band_load'), 'median'),
    'band_overloaded_share': ('share of band time the offer exceeded the rate', 'share',
                              lambda m, s: _get(s, 'saturation', 'band_overloaded_share'), 'median'),
    'queue_mean': ('messages waiting per link (time mean)', '', lambda m, s: _get(s, 'saturation', 'queue_mean'), 'median'),
    'queue_fill': ('queue occupancy / max_queue', 'share', lambda m, s: _get(s, 'saturation', 'queue_fill'), 'median'),
    'queue_full_share': ('share of time a link\'s queue was at max_queue', 'share',
                         lambda m, s: _get(s, 'saturation', 'queue_full_share'), 'median'),
    'latency_mean': ('channel latency, mean over delivered messages', 's', lambda m, s: _latency(m), 'median'),
    'dropped_share_queue': ('messages dropped at full queues, share of offered', 'share',
                            lambda m, s: _get(m, 'health', 'dropped_share_by_cause', 'dropped_queue'), 'median'),
    'pairs_inside': ('agent pairs inside min_dist (unlimited), share of pair-time', 'share',
                     lambda m, s: _get(s, 'bands', 'pair_share', 'inside'), 'median'),
    'pairs_band': ('agent pairs in min_dist..max_dist, share of pair-time', 'share',
                   lambda m, s: _get(s, 'bands', 'pair_share', 'band'), 'median'),
    'pairs_beyond': ('agent pairs beyond max_dist, share of pair-time', 'share',
                     lambda m, s: _get(s, 'bands', 'pair_share', 'beyond'), 'median'),
})
for _b in ('inside', 'band', 'beyond'):
    METRICS['conflicts_' + _b] = ('conflicts with the deciders %s' % {'inside': 'inside min_dist', 'band': 'in the band',
                                                                        'beyond': 'beyond max_dist'}[_b], '',
                                  (lambda b: lambda m, s: _get(s, 'bands', 'conflicts', b))(_b), 'median')
for _t in PACKET_TYPES:
    METRICS['delivered_share_' + _t] = ('%s delivered share' % _t, 'share',
                                        (lambda t: lambda m, s: _get(s, 'saturation', 'delivered_share', t))(_t), 'median')
SATURATION_METRICS = ('pagerank_floor_share', 'pagerank_floor_share_robots', 'offered_bps_per_link', 'band_load',
                      'band_overloaded_share', 'queue_mean', 'queue_fill', 'queue_full_share', 'dropped_share_queue',
                      'latency_mean') + tuple('delivered_share_' + t for t in PACKET_TYPES) + (
                      'pairs_inside', 'pairs_band', 'pairs_beyond', 'conflicts_inside', 'conflicts_band', 'conflicts_beyond')
FIDELITY_DOC = 'docs/fidelity.md'
for _t in PACKET_TYPES:
    METRICS['packet_bytes_' + _t] = ('%s packet size' % _t, 'B',
                                     (lambda t: lambda m, s: _get(m, 'packets', 'types', t, 'mean_bytes'))(_t), 'median')
    METRICS['bps_per_link_' + _t] = ('%s bps per link' % _t, 'bit/s',
                                     (lambda t: lambda m, s: _get(m, 'packets', 'types', t, 'bps_per_link'))(_t), 'median')

# The rows of each test's table in summary.md (packets have their own table).
TABLE_METRICS = ('conflicts', 'wrong_winners', 'mission_time', 'verified', 'duplicate_tasks',
                 'state_lost_inside', 'state_lost_band', 'state_latency_inside', 'state_latency_band',
                 'pagerank_volatility', 'pagerank_volatility_relative', 'pagerank_convergence_time',
                 'pagerank_all_converged', 'pagerank_share_within', 'pagerank_robot_spread',
                 'trust_volatility', 'nn_idle', 'nn_busy', 'idle_share', 'exec_median')


def thesis_value(test, metric):
    """The thesis's number for a metric of a test, None when it gives none."""
    if metric == 'conflicts':
        return THESIS_CONFLICTS.get(test)
    if metric == 'wrong_winners':
        return THESIS_WRONG_WINNERS.get(test)
    if metric.startswith('packet_bytes_'):
        return THESIS_PACKET_BYTES.get(metric[len('packet_bytes_'):])
    if metric in ('trust_bps_per_link', 'bps_per_link_Trust'):
        return THESIS_TRUST_BPS
    return None


def values(m, sm):
    """{metric: float or None} of one seed."""
    out = {}
    for name, (_, _, get, _) in METRICS.items():
        try:
            out[name] = _num(get(m, sm or {}))
        except (TypeError, AttributeError, KeyError):
            out[name] = None
    return out


def _seed_metrics_from_bag(folder):
    bag = os.path.join(folder, 'run.bag')
    if not os.path.isfile(bag):
        return None
    try:
        from analysis import bagreader, seedmetrics
        return seedmetrics.compute(bagreader.read_run(bag))
    except Exception as err:   # a damaged bag: the seed still counts for metrics.json's numbers
        log.warning('%s: seed metrics not computed (%s: %s)', bag, type(err).__name__, err)
        return None


def load_test(folder, from_bags=True, jobs=None):
    """{seed: {'path', 'metrics', 'seed_metrics', 'seed_metrics_source'}} of folder/seed<N>/metrics.json."""
    tree = load_folders({'_': folder}, from_bags, jobs)
    return tree['_']


def load_folders(folders, from_bags=True, jobs=None, only=None):
    """{key: {seed: entry}} for {key: folder}; the seed metrics missing from metrics.json are
    computed from the bags in ``jobs`` worker processes (default: every core). ``only``: {key:
    seeds} to read no other seed folders of those keys (a sweep's own seeds)."""
    out, todo = {}, []
    for key, folder in folders.items():
        out[key] = {}
        if not os.path.isdir(folder):
            continue
        for name in os.listdir(folder):
            mt = _SEED_DIR.match(name)
            path = os.path.join(folder, name, 'metrics.json')
            if not mt or not os.path.isfile(path):
                continue
            if only and key in only and int(mt.group(1)) not in only[key]:
                continue
            try:
                with open(path) as f:
                    m = json.load(f)
            except (OSError, ValueError) as err:
                log.warning('%s: unreadable (%s); seed left out', path, err)
                continue
            sm = m.get('seed_metrics')
            # seed metrics from before saturation existed are computed again from the bag
            entry = {'path': path, 'metrics': m, 'seed_metrics': sm,
                     'seed_metrics_source': 'metrics.json' if sm is not None else None}
            out[key][int(mt.group(1))] = entry
            if (sm is None or 'saturation' not in sm) and from_bags and os.path.isfile(os.path.join(folder, name, 'run.bag')):
                todo.append(entry)
    if todo:
        folders_todo = [os.path.dirname(e['path']) for e in todo]
        n = min(jobs or os.cpu_count() or 1, len(todo))
        if n > 1:
            import multiprocessing
            with multiprocessing.get_context('fork').Pool(n) as pool:
                results = pool.map(_seed_metrics_from_bag, folders_todo)
        else:
            results = [_seed_metrics_from_bag(f) for f in folders_todo]
        for e, sm in zip(todo, results):
            if sm is not None:
                e['seed_metrics'], e['seed_metrics_source'] = sm, 'run.bag'
    return {k: dict(sorted(v.items())) for k, v in out.items()}


def load(results, tests=TESTS, from_bags=True, jobs=None, only=None):
    """{test: {seed: entry}} from results/<test>/seeds/ (``only``: {test: seeds})."""
    return load_folders({t: os.path.join(results, t, 'seeds') for t in tests}, from_bags, jobs, only)


def samples(tree):
    """{test: {metric: [value per seed, seed order]}} for analysis.claims."""
    out = {}
    for t, seeds in tree.items():
        vals = [values(e['metrics'], e['seed_metrics']) for e in seeds.values()]
        out[t] = {k: [v[k] for v in vals] for k in METRICS}
    return out


def configs(tree):
    """{test: (min_dist, max_dist, max_bps)} from the seeds' /scenario (the first seed that has it)."""
    out = {}
    for t, seeds in tree.items():
        for e in seeds.values():
            cfg = _get(e['metrics'], 'config') or {}
            trip = tuple(_num(cfg.get(k)) if cfg.get(k) != 'inf' else float('inf')
                         for k in ('min_dist', 'max_dist', 'max_bps'))
            if None not in trip:
                out[t] = trip
                break
    return out


def describe_all(smp):
    """{test: {metric: stats.describe(...)}}."""
    return {t: {k: stats.describe(v, METRICS[k][3]) for k, v in ms.items()} for t, ms in smp.items()}


# ---------------------------------------------------------------------------- figures

BOX_FIGURES = (('conflicts', 'conflicts (thesis 8.4)', None),
               ('wrong_winners', 'wrong winners (thesis 8.4)', None),
               ('mission_time', 'mission time verified at BASE [s]',
                'verified seeds only; the thesis gives no mission time'),
               ('pagerank_volatility_relative', 'PageRank volatility per 10 s / (1/N)',
                'the thesis shows PageRank in figures 7-11 only (no numbers)'))


def box_figure(smp, metric, ylabel, path, tests=TESTS, title=None):
    """Box plot per test of one metric, every seed as a dot, the thesis's value as a red diamond.
    Returns what it drew: {test: (values, thesis value or None)}."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    data = {t: list(stats.clean((smp.get(t) or {}).get(metric) or [])) for t in tests}
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=100)
    pos = list(range(1, len(tests) + 1))
    present = [(p, data[t]) for p, t in zip(pos, tests) if data[t]]
    if present:
        ax.boxplot([v for _, v in present], positions=[p for p, _ in present], widths=0.5,
                   showfliers=False, medianprops={'color': 'tab:blue', 'linewidth': 2})
    for p, t in zip(pos, tests):
        vs = data[t]
        n = len(vs)
        # deterministic spread of the dots so equal counts do not hide each other
        xs = [p + (0.3 * ((i % 7) / 6.0 - 0.5) if n > 1 else 0.0) for i in range(n)]
        ax.scatter(xs, vs, s=12, color='0.35', alpha=0.6, zorder=3,
                   label='one seed' if p == pos[0] and n else None)
    marked = False
    drawn = {}
    for p, t in zip(pos, tests):
        tv = thesis_value(t, metric)
        drawn[t] = (data[t], tv)
        if tv is not None:
            ax.scatter([p], [tv], marker='D', s=60, color='tab:red', zorder=4,
                       label='thesis (one run)' if not marked else None)
            marked = True
    ax.set_xticks(pos)
    totals = {t: len((smp.get(t) or {}).get(metric) or []) for t in tests}
    ax.set_xticklabels(['%s\n(%s seeds)' % (t.replace('test', 'Test '), len(data[t]) if len(data[t]) == totals[t]
                                           else '%d of %d' % (len(data[t]), totals[t])) for t in tests])
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=9)
    ax.grid(True, axis='y', alpha=0.3)
    if any(data.values()) or marked:
        ax.legend(loc='best', fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return drawn


# ---------------------------------------------------------------------------- summary.md

def _ci(d, digits=3):
    return '%s - %s' % (fmt(d['ci'][0], digits), fmt(d['ci'][1], digits)) if d['ci'] else fmt(None)


def _test_table(desc, t):
    rows = []
    for k in TABLE_METRICS:
        label, unit, _, stat = METRICS[k]
        d = desc[t][k]
        rows.append(['%s%s' % (label, ' [%s]' % unit if unit else ''), d['n'], fmt(d['median']), fmt(d['mean']),
                     _ci(d) + (' (of the mean)' if stat == 'mean' and d['ci'] else ''),
                     fmt(thesis_value(t, k))])
    return md_table(['metric', 'seeds', 'median', 'mean', '95 % CI', 'thesis'], rows)


def _packet_table(desc, tests):
    rows = []
    for typ in PACKET_TYPES:
        rows.append(['%s [B]' % typ] + [fmt(desc[t]['packet_bytes_' + typ]['median'], 1) for t in tests]
                    + [fmt(THESIS_PACKET_BYTES.get(typ))])
    for typ in PACKET_TYPES:
        th = THESIS_TRUST_BPS if typ == 'Trust' else None
        rows.append(['%s bps per link' % typ] + [fmt(desc[t]['bps_per_link_' + typ]['median'], 1) for t in tests]
                    + [fmt(th, 0) + (' (at 0.5 Hz)' if th else '')])
    return md_table(['message (median over seeds)'] + [t.replace('test', 'Test ') for t in tests] + ['thesis'], rows)


# Wire format: the packet sizes of both codecs, with and without authentication, as `make wire`
# (config/sweeps/wire.yaml, out:=results/wire) measured them on Test 2.
WIRE_PACKETS = os.path.join('wire', 'packets.json')
_WIRE_TOPICS = (('state', 'State'), ('statestamp', 'Statestamp'), ('TrustTable', 'Trust'), ('bid', 'Bidd'),
                ('taskstatus', 'Taskstatus'), ('task', 'Task'))
_WIRE_COLUMNS = ('ros', 'ros+auth', 'compact', 'compact+auth')


def wire_packet_table(results):
    """summary.md's packet table for both codecs from RESULTS/wire/packets.json, or a
    line saying how to make it."""
    path = os.path.join(results, WIRE_PACKETS)
    head = '## Packet size by wire format\n\n'
    try:
        with open(path) as f:
            doc = json.load(f)
        sizes = doc['mean_bytes']
    except (OSError, ValueError, KeyError, TypeError):
        return head + '_No %s: `make wire` measures both codecs (config/sweeps/wire.yaml)._\n' % WIRE_PACKETS
    rows = []
    for topic, typ in _WIRE_TOPICS:
        got = sizes.get(topic) or {}
        goal = (doc.get('goal') or {}).get(topic)
        rows.append(['%s [B]' % typ, fmt(THESIS_PACKET_BYTES.get(typ))] + [fmt(got.get(c), 1) for c in _WIRE_COLUMNS]
                    + ['<= %d' % goal if goal else fmt(None)])
    return (head + 'Mean bytes per frame as delivered (/channel/stats), Test 2 seed %s, default mission, batch. '
            'ros = the ROS serialisation (the faithful default, the table above); compact = '
            'swarm_main.channel.codec; +auth = 2-byte sequence number and 4-byte HMAC tag (swarm_main.channel.auth). '
            'Goal: the issue\'s budget with tag and sequence number.\n\n' % doc.get('seed')
            + md_table(['message', 'thesis'] + list(_WIRE_COLUMNS) + ['goal'], rows) + '\n')


def improved_mode_table(results):
    """summary.md's improved-mode table (analysis.improved_table) from RESULTS/improved, as
    `make improved` writes it, or a line saying how to make it."""
    head = '## Improved mode against the faithful mode\n\n'
    folder = os.path.join(results, 'improved')
    data = improved_table.table(folder) if os.path.isdir(folder) else {}
    if not data:
        return head + '_No improved/: `make improved` runs the faithful mode, each option and the preset._\n'
    return (head + 'Batch, default mission, 3 AUVs; mission time relative to the %.1f s centralised plan; '
            'wrong winners by thesis 8.4 and by the decision each task ended with (README, Improved mode).\n\n'
            % improved_table.REFERENCE + improved_table.markdown(data))


def _headline(tree, desc, tests):
    def cell(t, k, digits=3):
        d = desc[t][k]
        return '%s [%s]' % (fmt(d['median'], digits), _ci(d, digits)) if d['n'] else fmt(None)
    rows = [[t.replace('test', 'Test '), len(tree.get(t) or {}), fmt(desc[t]['verified']['mean']),
             cell(t, 'conflicts'), fmt(THESIS_CONFLICTS.get(t)), cell(t, 'wrong_winners'),
             fmt(THESIS_WRONG_WINNERS.get(t)), cell(t, 'mission_time', 1)] for t in tests]
    return md_table(['test', 'seeds', 'share verified', 'conflicts: median [95 % CI]', 'thesis',
                     'wrong winners', 'thesis', 'mission time [s]'], rows)


def claims_table(rows):
    return md_table(['#', 'thesis', 'claim', 'thesis value', 'test used', 'ours', 'verdict', 'why'],
                    [[str(i + 1), r['section'], r['claim'], r['thesis'], r['test'], r['ours'],
                      '**%s**' % r['verdict'], r['why']] for i, r in enumerate(rows)])


def fidelity_link(out_md):
    """docs/fidelity.md relative to the folder of a summary.md."""
    root = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
    return os.path.relpath(os.path.join(root, FIDELITY_DOC), os.path.dirname(os.path.abspath(out_md)))


def render(tree, smp, desc, rows, figures, tests=TESTS, title='# Tests 1-4 over seeds against the thesis',
           doc_link=None):
    md = [title + '\n']
    counts = ', '.join('%s: %d' % (t.replace('test', 'Test '), len(tree.get(t) or {})) for t in tests)
    md.append('The thesis reports one unseeded run per test; here every test ran once per seed (%s seeds) '
              'on the batch runtime, 3 AUVs and BASE. Each number is the median over the seeds, the mean, '
              'and the 95 %% percentile-bootstrap interval of the median (%d resamples, seed %d), next to '
              'the thesis\'s value where it gives one. Every seed\'s numbers are in summary.json.\n'
              % (counts, stats.RESAMPLES, stats.SEED))
    md.append(_headline(tree, desc, tests) + '\n')
    md.append('## Claims of the thesis and their verdicts\n')
    md.append('Rules: a thesis number is reproduced when it lies within the central %s-%s %% of our seeds '
              '(its percentile rank, ties half); an ordering between tests by a one-sided Mann-Whitney U test '
              '(p < %s); "similar" when a two-sided test finds no difference; a level by the bootstrap '
              'interval of the median. The PageRank claims rest on the thesis\'s figures (no data in its '
              'text): our statistics read the words next to them. Definitions: analysis/seedmetrics.py.\n'
              % (fmt(claims.CENTRAL[0]), fmt(claims.CENTRAL[1]), fmt(claims.ALPHA)))
    md.append(claims_table(rows) + '\n')
    counts_v = {}
    for r in rows:
        counts_v[r['verdict']] = counts_v.get(r['verdict'], 0) + 1
    md.append('Verdicts: %s.\n' % ', '.join('%d %s' % (n, v) for v, n in sorted(counts_v.items())))
    md.append('Why a claim is not reproduced or not comparable, with the evidence: [%s](%s).\n'
              % (FIDELITY_DOC, doc_link or FIDELITY_DOC))
    md.append('## Distributions\n')
    for key, _, _ in BOX_FIGURES:
        if figures.get(key):
            md.append('![%s](%s)\n' % (key, figures[key]))
    md.append('One seed\'s figures per test (PageRank, trust, task utility, nearest neighbour) are in '
              'its folder: %s.\n' % ', '.join(
                  '[%s](%s)' % (t.replace('test', 'Test '), os.path.join(t, 'seeds', 'seed%d' % min(tree[t]), 'report.md'))
                  for t in tests if tree.get(t)))
    for t in tests:
        md.append('## %s\n' % t.replace('test', 'Test '))
        if not tree.get(t):
            md.append('_No seeds (results/%s/seeds/seed*/metrics.json)._\n' % t)
            continue
        missing = [s for s, e in tree[t].items() if e['seed_metrics'] is None]
        md.append(_test_table(desc, t) + '\n')
        if missing:
            md.append('_Seeds without seed metrics (no seed_metrics in metrics.json and no readable run.bag): %s._\n'
                      % ', '.join(map(str, missing)))
    md.append('## Saturation and where the traffic is\n')
    md.append('Median over seeds (analysis/derived.py saturation, analysis/seedmetrics.py bands): offered bit '
              'rate per link against the link\'s rate where it is finite, queue occupancy, delivered share per '
              'message type, the time at the PageRank floor, and where the agents and the conflicts\' deciders '
              'were. Why claims are not reproduced: %s.\n' % FIDELITY_DOC)
    md.append(md_table(['metric'] + [t.replace('test', 'Test ') for t in tests],
                       [['%s%s' % (METRICS[k][0], ' [%s]' % METRICS[k][1] if METRICS[k][1] else '')]
                        + [fmt(desc[t][k]['median']) if tree.get(t) else fmt(None) for t in tests]
                        for k in SATURATION_METRICS]) + '\n')
    md.append('## Packet size and channel use (thesis 8.5)\n')
    md.append(_packet_table(desc, tests) + '\n')
    md.append('The formats differ. ' + PACKET_FORMAT_NOTE + '\n')
    return '\n'.join(md)


def _entry_json(e):
    return {'metrics_json': e['path'], 'values': values(e['metrics'], e['seed_metrics']),
            'seed_metrics_source': e['seed_metrics_source'], 'seed_metrics': e['seed_metrics'],
            'metrics': e['metrics']}


def summarise(results, out_md=None, out_json=None, figdir=None, tests=TESTS, from_bags=True, only=None,
              folders=None):
    """Write summary.md, summary.json and the box plots; returns {'md', 'json', 'figures', 'claims', 'seeds'}.
    ``only``: {test: seeds} to summarise those seeds alone (a sweep's); ``folders``: {test: seed
    folder} instead of results/<test>/seeds/."""
    out_md = out_md or os.path.join(results, 'summary.md')
    out_json = out_json or os.path.join(os.path.dirname(out_md), 'summary.json')
    figdir = figdir or os.path.dirname(out_md)
    os.makedirs(figdir, exist_ok=True)
    tree = (load_folders({t: folders.get(t, os.path.join(results, t, 'seeds')) for t in tests}, from_bags, only=only)
            if folders else load(results, tests, from_bags, only=only))
    smp = samples(tree)
    desc = describe_all(smp)
    rows = claims.evaluate(smp, configs(tree))
    figures = {}
    for key, ylabel, title in BOX_FIGURES:
        fname = 'summary_%s.png' % key
        box_figure(smp, key, ylabel, os.path.join(figdir, fname), tests, title)
        figures[key] = os.path.relpath(os.path.join(figdir, fname), os.path.dirname(os.path.abspath(out_md)))
    with open(out_md, 'w') as f:
        f.write(render(tree, smp, desc, rows, figures, tests, doc_link=fidelity_link(out_md)) + '\n' + wire_packet_table(results) + '\n'
                + improved_mode_table(results))
    doc = {'schema': SCHEMA,
           'stats': {'resamples': stats.RESAMPLES, 'seed': stats.SEED, 'level': stats.LEVEL,
                     'interval': 'percentile bootstrap of the median (of the mean for shares)'},
           'metrics': {k: {'label': v[0], 'unit': v[1], 'interval_of': v[3]} for k, v in METRICS.items()},
           'tests': {t: {'seeds': {str(s): _entry_json(e) for s, e in tree[t].items()},
                         'summary': desc[t]} for t in tests},
           'claims': rows, 'figures': figures}
    with open(out_json, 'w') as f:
        json.dump(_jsonable(doc), f, allow_nan=False, separators=(',', ':'))
    return {'md': out_md, 'json': out_json, 'figures': figures, 'claims': rows,
            'seeds': {t: sorted(tree[t]) for t in tests}}


def _jsonable(x):
    if isinstance(x, float):
        if x != x:
            return None
        if x in (float('inf'), float('-inf')):
            return 'inf' if x > 0 else '-inf'
        return x
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    return x


# ---------------------------------------------------------------------------- command line

USAGE = """examples:
  summarise_seeds results                      results/test1..4/seeds/seed*/metrics.json ->
                                               results/summary.md, summary.json, summary_*.png
  summarise_seeds results --tests test1,test2  only these tests
  summarise_seeds --sensitivity results/sensitivity results/sensitivity.md

Exit status 0 when written (also with tests that have no seeds: the summary says so), 2 for a
missing results folder or a bad option."""


def main(argv=None):
    import argparse
    import sys
    p = argparse.ArgumentParser(prog='summarise_seeds', formatter_class=argparse.RawDescriptionHelpFormatter,
                                description='Summarise Tests 1-4 over seeds against the thesis (median, mean, '
                                            '95 %% bootstrap interval, claim verdicts, box plots).',
                                epilog=USAGE)
    p.add_argument('results', metavar='RESULTS', help='folder holding <test>/seeds/seed<N>/metrics.json '
                                                      '(with --sensitivity: the sweep folder)')
    p.add_argument('output', metavar='SUMMARY.md', nargs='?', help='default RESULTS/summary.md; '
                                                                 'summary.json and the figures go next to it')
    p.add_argument('--tests', default=','.join(TESTS), help='comma-separated tests (default %(default)s)')
    p.add_argument('--sensitivity', action='store_true', help='summarise a one-at-a-time sweep instead')
    p.add_argument('--no-bags', action='store_true', help='do not compute missing seed metrics from run.bag')
    p.add_argument('-q', '--quiet', action='store_true', help='print errors only')
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.ERROR if args.quiet else logging.WARNING,
                        format='summarise_seeds: %(levelname)s: %(message)s')
    logging.getLogger('rospy').setLevel(logging.WARNING)
    logging.getLogger('matplotlib').setLevel(logging.WARNING)
    tests = tuple(t for t in args.tests.split(',') if t)
    bad = [t for t in tests if t not in TESTS]
    if bad or not tests:
        sys.stderr.write('summarise_seeds: --tests %s: valid: a comma-separated subset of %s\n'
                         % (args.tests, ','.join(TESTS)))
        return 2
    if not os.path.isdir(args.results):
        sys.stderr.write('summarise_seeds: no such results folder: %s\n' % args.results)
        return 2
    if args.sensitivity:
        out = args.output or os.path.join(os.path.dirname(os.path.abspath(args.results)), 'sensitivity.md')
        sensitivity(args.results, out, from_bags=not args.no_bags)
        if not args.quiet:
            print('wrote %s' % out)
        return 0
    res = summarise(args.results, args.output, tests=tests, from_bags=not args.no_bags)
    if not args.quiet:
        print('summarise_seeds: %s; wrote %s, %s and %d figures'
              % (', '.join('%s %d seeds' % (t, len(s)) for t, s in res['seeds'].items()), res['md'], res['json'],
                 len(res['figures'])))
    return 0


# ---------------------------------------------------------------------------- sensitivity

# The parameters of `make sensitivity` (config/sweeps/sensitivity.yaml names its points <name>=<value>;
# the names must match): what each is and its value in the default configuration, for the table.
# name -> (what it is, the value of the default configuration)
SWEEP_DEFAULTS = {'reward_k': ('trust reward K (state_sync.yaml)', 0.75),
                  'relay_threshold': ('relay threshold [s] (state_sync.yaml)', 2.0),
                  'max_queue': ('queue per link [messages] (channel.yaml)', 20),
                  'max_loss': ('loss at max_dist (channels/test*.yaml)', 0.5),
                  'bid_period': ('bidding phase of an auction round [s] (mission.yaml)', 15.0),
                  'state_rate': ('state compiled and sent [Hz] (state_sync.yaml)', 1.0)}
SENS_TESTS = ('test2', 'test4')
SENS_METRICS = {'conflicts': 'conflicts', 'wrong_winners': 'wrong winners', 'verified': 'verified',
                'mission_time': 'mission time [s]', 'pagerank_volatility_relative': 'PageRank volatility'}
SENS_CLAIMS = ('conflicts_test2', 'conflicts_test4', 'wrong_test2', 'wrong_test4', 't4_chaotic_vs_t2',
               't4_trust_unstable', 'auction_slower', 'clump_idle')
_POINT = re.compile(r'^([A-Za-z_]+)=(.+)$')


def load_sweep(root, tests=SENS_TESTS, from_bags=True, only=None):
    """{(param, value text): {test: {seed: entry}}} of root/<param>=<value>/<test>/seed<N>/.

    root/default/ (the default configuration, run once) counts as the default value of every
    parameter of ``SWEEP_DEFAULTS`` that has a point of its own. ``only``: {point name: seeds}."""
    folders = {}
    for name in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        if os.path.isdir(os.path.join(root, name)) and (name == 'default' or _POINT.match(name)):
            for t in tests:
                folders[(name, t)] = os.path.join(root, name, t)
    loaded = load_folders(folders, from_bags, only=only and {(n, t): v for n, v in only.items() for t in tests})
    out, default = {}, None
    for name in sorted({k[0] for k in folders}):
        per_test = {t: loaded[(name, t)] for t in tests}
        if name == 'default':
            default = per_test
        else:
            mt = _POINT.match(name)
            out[(mt.group(1), mt.group(2))] = per_test
    if default is not None:
        for p in sorted({k[0] for k in out}):
            if p in SWEEP_DEFAULTS and not any(k[0] == p and _value_key(k[1])[1] == float(SWEEP_DEFAULTS[p][1])
                                               for k in out):
                out[(p, fmt(float(SWEEP_DEFAULTS[p][1])))] = default
    return out


def _value_key(text):
    try:
        return (0, float(text), text)
    except ValueError:
        return (1, 0.0, text)


def sensitivity(root, out_md, tests=SENS_TESTS, from_bags=True, only=None):
    """results/sensitivity.md (+ sensitivity.json, sensitivity.png next to it) from a sweep."""
    sweep = load_sweep(root, tests, from_bags, only)
    points = {}
    for (param, value), tree in sweep.items():
        smp = samples(tree)
        verdicts = {r['id']: r['verdict'] for r in claims.evaluate(smp, configs(tree))}
        points[(param, value)] = {'describe': describe_all(smp),
                                  'seeds': {t: sorted(tree[t]) for t in tests},
                                  'verdicts': {c: verdicts.get(c) for c in SENS_CLAIMS}}
    params = [p for p in SWEEP_DEFAULTS if any(k[0] == p for k in points)]
    params += sorted({k[0] for k in points} - set(params))
    md = ['# Sensitivity: one parameter at a time, Tests 2 and 4\n',
          'Each row changes one parameter from the default configuration (the others as in config/); '
          'each cell is the median over the seeds with its 95 % bootstrap interval. The verdicts are those '
          'of summary.md\'s claim table computed on these seeds alone (fewer seeds than `make reproduce`, '
          'so a rank test has less power).\n']
    header = ['parameter', 'value', 'seeds'] + ['%s %s' % (t.replace('test', 'T'), SENS_METRICS[k])
                                                for t in tests for k in SENS_METRICS]
    rows = []
    for p in params:
        for key in sorted((k for k in points if k[0] == p), key=lambda k: _value_key(k[1])):
            d = points[key]['describe']
            default = SWEEP_DEFAULTS.get(p, (None, None))[1]
            is_default = default is not None and _value_key(key[1])[1] == float(default)
            rows.append([p, key[1] + (' (default)' if is_default else ''),
                         '/'.join(str(len(points[key]['seeds'][t])) for t in tests)]
                        + ['%s [%s]' % (fmt(d[t][k]['median']), _ci(d[t][k], 2)) for t in tests for k in SENS_METRICS])
    md.append(md_table(header, rows) + '\n')
    md.append('## Which conclusions hold across the range\n')
    crow = []
    for c in SENS_CLAIMS:
        by_verdict = {}
        for p in params:
            for key in sorted((k for k in points if k[0] == p), key=lambda k: _value_key(k[1])):
                by_verdict.setdefault(points[key]['verdicts'][c], []).append('%s=%s' % key)
        if len(by_verdict) == 1:
            crow.append([c, 'yes (%s)' % next(iter(by_verdict)), 'every point'])
        else:
            crow.append([c, 'no', '; '.join('%s: %s' % (v, ', '.join(ps)) for v, ps in sorted(by_verdict.items()))])
    md.append(md_table(['claim', 'same verdict everywhere', 'points by verdict'], crow) + '\n')
    fig = os.path.join(os.path.dirname(out_md), 'sensitivity.png')
    if points:
        sensitivity_figure(points, params, tests, fig)
        md.append('![sensitivity](%s)\n' % os.path.relpath(fig, os.path.dirname(os.path.abspath(out_md))))
    else:
        md.append('_No sweep points in %s._\n' % root)
    with open(out_md, 'w') as f:
        f.write('\n'.join(md))
    with open(os.path.splitext(out_md)[0] + '.json', 'w') as f:
        json.dump(_jsonable({'%s=%s' % k: v for k, v in points.items()}), f, allow_nan=False, separators=(',', ':'))
    return points


def sensitivity_figure(points, params, tests, path, metric='conflicts'):
    """One panel per parameter: median ``metric`` (with its interval) against the value, per test."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    n = max(len(params), 1)
    cols = min(3, n)
    rows_n = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows_n, cols, figsize=(4.0 * cols, 3.0 * rows_n), dpi=100, squeeze=False)
    for ax, p in zip(axes.flat, params):
        keys = sorted((k for k in points if k[0] == p), key=lambda k: _value_key(k[1]))
        xs = list(range(len(keys)))
        for i, t in enumerate(tests):
            ds = [points[k]['describe'][t][metric] for k in keys]
            med = [d['median'] if d['median'] is not None else float('nan') for d in ds]
            lo = [m - d['ci'][0] if d['ci'] else 0.0 for m, d in zip(med, ds)]
            hi = [d['ci'][1] - m if d['ci'] else 0.0 for m, d in zip(med, ds)]
            ax.errorbar([x + 0.08 * (i - 0.5) for x in xs], med, yerr=[lo, hi], marker='o', capsize=3,
                        label=t.replace('test', 'Test '))
        ax.set_xticks(xs)
        ax.set_xticklabels([k[1] for k in keys])
        ax.set_title(SWEEP_DEFAULTS.get(p, (p,))[0], fontsize=9)
        ax.set_ylabel(METRICS[metric][0].split(' (')[0])
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(params):]:
        ax.axis('off')
    fig.suptitle('%s: median over seeds, 95 %% bootstrap interval; one parameter changed at a time'
                 % METRICS[metric][0].split(' (')[0], fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
