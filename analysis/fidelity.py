"""The queue-discipline table: every claim's verdict and the channel's health per discipline.

``table(out, disciplines)`` reads OUT/<discipline>/summary.json (``analysis.multiseed`` over
OUT/<discipline>/<test>/seeds/, as ``make fidelity`` (config/sweeps/fidelity.yaml) writes them) and
returns markdown: one row per claim with its verdict under each discipline, then per test and
discipline the seeds, share verified, mission time, channel latency, share of time at the
PageRank floor, queue drops and conflicts (medians over seeds). A discipline without a
summary.json is a column of dashes. With OUT/<first discipline>/summary.json it adds Test 3
against Test 2 (``compare``: medians and a two-sided Mann-Whitney U per metric: where the agents
were, band occupancy, conflicts by where the deciders were), and with OUT/live_test1/seed<N>/
metrics.json (live runs of Test 1, ``analysis_bag`` of each) those against the batch seeds of
Test 1 (``live_vs_batch``: conflicts, wrong winners, PageRank volatility, mission time). No ROS.
"""
import json
import os

from analysis import stats
from analysis.report import fmt, md_table

LABELS = {'drop_newest': 'drop_newest (default)', 'drop_oldest': 'drop_oldest',
          'unbounded': 'unbounded (max_queue 0)', 'per_topic': 'per_topic'}
TESTS = ('test1', 'test2', 'test3', 'test4')
# (metric of analysis.multiseed.METRICS, column label, digits)
HEALTH = (('verified', 'share verified', 2), ('mission_time', 'mission time [s]', 1),
          ('latency_mean', 'latency [s]', 2), ('state_latency_band', 'state latency, band [s]', 2),
          ('pagerank_floor_share', 'at PageRank floor', 2), ('pagerank_floor_share_robots', 'robots at floor', 2),
          ('dropped_share_queue', 'dropped at full queue', 3), ('delivered_share_Trust', 'Trust delivered', 2),
          ('conflicts', 'conflicts', 1), ('wrong_winners', 'wrong winners', 1))


def load(out, discipline):
    """OUT/<discipline>/summary.json as a dict, or None."""
    try:
        with open(os.path.join(out, discipline, 'summary.json')) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _seeds(doc, test):
    return len(((doc or {}).get('tests') or {}).get(test, {}).get('seeds') or {})


def _median(doc, test, metric):
    d = (((doc or {}).get('tests') or {}).get(test) or {}).get('summary', {}).get(metric) or {}
    return d.get('mean') if metric == 'verified' else d.get('median')


def claims_rows(docs, disciplines):
    """[[#, section, claim, verdict per discipline...]] in the claims' order of the first summary."""
    first = next((d for d in docs.values() if d and d.get('claims')), None)
    if first is None:
        return []
    rows = []
    for i, c in enumerate(first['claims']):
        cells = []
        for disc in disciplines:
            doc = docs.get(disc)
            match = [r for r in (doc or {}).get('claims') or [] if r.get('id') == c.get('id')]
            cells.append('%s (%s)' % (match[0]['verdict'], match[0]['ours']) if match else fmt(None))
        rows.append([str(i + 1), c['section'], c['claim']] + cells)
    return rows


def counts(doc):
    """'17 reproduced, 4 not reproduced, 4 not comparable' of one summary."""
    n = {}
    for r in (doc or {}).get('claims') or []:
        n[r['verdict']] = n.get(r['verdict'], 0) + 1
    return ', '.join('%d %s' % (v, k) for k, v in sorted(n.items())) or fmt(None)


def table(out, disciplines):
    """The markdown of OUT/table.md (module docstring)."""
    docs = {d: load(out, d) for d in disciplines}
    seeds = {d: {t: _seeds(docs[d], t) for t in TESTS} for d in disciplines}
    md = ['# Queue disciplines: the thesis\'s claims and the channel under each\n',
          'Tests 1-4 on the batch runtime under each queue discipline of the channel (config/channel.yaml '
          '`queue_discipline`, `max_queue`; docs/fidelity.md says what each changes). Seeds per test: %s. '
          'Verdicts by analysis/claims.py over those seeds (OUT/<discipline>/summary.md has the rules and '
          'intervals); a cell is "verdict (our number)".\n'
          % '; '.join('%s %s' % (d, ', '.join('%s %d' % (t.replace('test', 'T'), n) for t, n in seeds[d].items()))
                      for d in disciplines),
          md_table(['discipline', 'verdicts'], [[LABELS.get(d, d), counts(docs[d])] for d in disciplines]) + '\n',
          '## Every claim\n',
          md_table(['#', 'thesis', 'claim'] + [LABELS.get(d, d) for d in disciplines],
                   claims_rows(docs, disciplines)) + '\n',
          '## Mission, latency and the PageRank floor (medians over seeds)\n']
    rows = []
    for t in TESTS:
        for d in disciplines:
            rows.append([t.replace('test', 'Test '), LABELS.get(d, d), seeds[d][t]]
                        + [fmt(_median(docs[d], t, k), digits) for k, _, digits in HEALTH])
    md.append(md_table(['test', 'discipline', 'seeds'] + [label for _, label, _ in HEALTH], rows) + '\n')
    md.append('"latency": the channel\'s mean latency over every delivered message (LinkStats mean_latency '
              'weighted by deliveries); "at PageRank floor": share of time an agent\'s own PageRank is at '
              '(1-d)/N, mean over agents (BASE included; "robots" without BASE); "dropped at full queue": '
              'share of all offered messages.\n')
    md.extend(extra_sections(out, docs, disciplines))
    return '\n'.join(md)


# Test 3 against Test 2: where the traffic is and what it costs (analysis.multiseed.METRICS names)
COMPARE = ('conflicts', 'wrong_winners', 'mission_time', 'pairs_inside', 'pairs_band', 'pairs_beyond',
           'conflicts_inside', 'conflicts_band', 'conflicts_beyond', 'state_lost_band', 'state_latency_band',
           'band_load', 'band_overloaded_share', 'queue_mean', 'dropped_share_queue', 'delivered_share_Bidd',
           'delivered_share_Taskstatus', 'delivered_share_Trust', 'pagerank_floor_share')


def seed_values(doc, test, metric):
    """One value per seed of a summary.json (None where a seed has none)."""
    seeds = (((doc or {}).get('tests') or {}).get(test) or {}).get('seeds') or {}
    return [(e.get('values') or {}).get(metric) for _, e in sorted(seeds.items(), key=lambda kv: int(kv[0]))]


def compare(doc, a, b, metrics=COMPARE):
    """[[metric, median a, median b, p two-sided]] of two tests of one summary.json."""
    labels = (doc or {}).get('metrics') or {}
    rows = []
    for k in metrics:
        x, y = seed_values(doc, a, k), seed_values(doc, b, k)
        _, p = stats.mann_whitney_u(x, y, 'two-sided')
        label = (labels.get(k) or {}).get('label', k)
        rows.append([label, fmt(stats.median(x)), fmt(stats.median(y)), fmt(p, 3)])
    return rows


LIVE = ('conflicts', 'wrong_winners', 'mission_time', 'pagerank_volatility_relative', 'pagerank_robot_spread',
        'trust_volatility', 'latency_mean')


def load_seeds(folder):
    """{seed: metrics.json} of folder/seed<N>/."""
    out = {}
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        path = os.path.join(folder, name, 'metrics.json')
        if name.startswith('seed') and name[4:].isdigit() and os.path.isfile(path):
            with open(path) as f:
                out[int(name[4:])] = json.load(f)
    return out


def live_vs_batch(live, doc, test='test1', metrics=LIVE):
    """[[metric, live: median (per seed list), batch: median (per seed list), p two-sided]]."""
    from analysis import multiseed
    per_live = {k: [] for k in metrics}
    for _, m in sorted(live.items()):
        v = multiseed.values(m, m.get('seed_metrics'))
        for k in metrics:
            per_live[k].append(v.get(k))
    rows = []
    for k in metrics:
        x, y = per_live[k], seed_values(doc, test, k)
        _, p = stats.mann_whitney_u(x, y, 'two-sided')
        rows.append([multiseed.METRICS[k][0], '%s (%s)' % (fmt(stats.median(x)), ', '.join(fmt(v) for v in x)),
                     '%s (%s)' % (fmt(stats.median(y)), ', '.join(fmt(v) for v in y)), fmt(p, 3)])
    return rows


def extra_sections(out, docs, disciplines):
    md = []
    base = docs.get(disciplines[0]) if disciplines else None
    if base:
        md.append('## Test 3 against Test 2 (%s)\n' % LABELS.get(disciplines[0], disciplines[0]))
        md.append(md_table(['metric', 'Test 2', 'Test 3', 'p (two-sided U)'], compare(base, 'test2', 'test3')) + '\n')
        md.append('Pairs: every pair of agents (BASE included) on a 1 s grid, by distance; conflicts by the distance '
                  'between the two deciders at the later decision (analysis/seedmetrics.py bands).\n')
    live = load_seeds(os.path.join(out, 'live_test1'))
    if live and base:
        md.append('## Test 1: live runs against batch seeds\n')
        md.append('Live: `run_scenario channel:=test1 speed:=5 layout:=node seed:=N` (%d runs: seeds %s) while a batch '
                  'sweep loaded the machine; batch: the seeds of %s. Medians, every seed in brackets.\n'
                  % (len(live), ', '.join(map(str, sorted(live))), disciplines[0]))
        md.append(md_table(['metric', 'live', 'batch', 'p (two-sided U)'], live_vs_batch(live, base)) + '\n')
    return md


def main(argv=None):
    """The table alone (the sweep writes it too): ``python3 -m analysis.fidelity OUT [DISCIPLINE ...]``."""
    import sys
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ('-h', '--help'):
        sys.stdout.write('usage: python3 -m analysis.fidelity OUT [DISCIPLINE ...] -> OUT/table.md\n')
        return 0 if argv else 2
    out, disciplines = argv[0], argv[1:] or list(LABELS)
    text = table(out, disciplines)
    with open(os.path.join(out, 'table.md'), 'w') as f:
        f.write(text)
    sys.stdout.write(text)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
