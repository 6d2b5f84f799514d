"""The energy table of docs/energy.md from a sweep's seeds (config/sweeps/energy.yaml):
``python3 -m analysis.energy_table OUT [OUT ...]`` reads OUT/<point>/test2/seed<N>/metrics.json and
prints one Markdown row per point of ``ROWS`` that has seeds. Mission time: median over the
verified seeds with the 95 % percentile-bootstrap interval (analysis.stats); robots stranded: the
mean with its interval and the seeds with any; energy per task: the median of metrics.json
``energy.per_task_wh``; tasks re-auctioned because of energy: ``energy.released``."""
import glob
import json
import os
import sys

from analysis import stats

ROWS = [('faithful', 'faithful (thesis drain)'), ('improved', 'improved'),
        ('energy_model', 'improved + energy model'), ('energy_aware', 'improved + energy-aware, exact model'),
        ('aware_err_low', 'energy-aware, error x0.8 (-20 %)'), ('aware_err_high', 'energy-aware, error x1.2 (+20 %)'),
        ('aware_err_half', 'energy-aware, error x0.5 (-50 %)'), ('aware_no_reserve', 'energy-aware, exact, reserve 0'),
        ('aware_err_low_no_reserve', 'energy-aware, error x0.8, reserve 0'),
        ('energy_model_5wh', '5 Wh: improved + energy model'), ('energy_aware_5wh', '5 Wh: energy-aware, exact model'),
        ('aware_err_low_5wh', '5 Wh: energy-aware, error x0.8 (-20 %)'),
        ('aware_err_high_5wh', '5 Wh: energy-aware, error x1.2 (+20 %)')]
HEADER = ('| configuration | seeds | verified | mission time, median [95 % CI] (s) | robots stranded: mean [95 % CI], '
          'seeds with any | energy per task, median (Wh) | tasks re-auctioned because of energy, median [min, max] |\n'
          '|---|---|---|---|---|---|---|')


def row(label, runs):
    """One Markdown row for ``runs`` [(seed, metrics dict)]."""
    seeds = sorted(s for s, _ in runs)
    ms = [m for _, m in runs]
    verified = [m for m in ms if (m.get('verdict') or {}).get('verified')]
    times = [m['verdict_mission_time'] for m in verified if m.get('verdict_mission_time') is not None]
    energy = [m.get('energy') for m in ms]
    if all(e is None for e in energy):
        strand, per, rel = 'none (no model)', '-', '-'
    else:
        energy = [e for e in energy if e is not None]
        s = [e['stranded'] for e in energy]
        d = stats.describe(s, stat='mean')
        strand = '%.1f [%.1f, %.1f], %d of %d' % (d['mean'], d['ci'][0], d['ci'][1], sum(1 for x in s if x), len(s))
        per_task = [e['per_task_wh'] for e in energy if e.get('per_task_wh') is not None]
        per = '%.2f' % stats.median(per_task) if per_task else '-'
        r = [e['released'] for e in energy]
        rel = '%g [%d, %d]' % (stats.median(r), min(r), max(r))
    t = '-'
    if times:
        d = stats.describe(times, stat='median')
        t = '%.0f [%.0f, %.0f]' % (d['median'], d['ci'][0], d['ci'][1])
    return '| %s | %d (%d-%d) | %d/%d | %s | %s | %s | %s |' % (label, len(ms), seeds[0], seeds[-1], len(verified),
                                                             len(ms), t, strand, per, rel)


def table(outs):
    lines = [HEADER]
    for point, label in ROWS:
        runs = []
        for out in outs:
            for f in sorted(glob.glob(os.path.join(out, point, 'test2', 'seed*', 'metrics.json'))):
                with open(f) as fh:
                    runs.append((int(os.path.basename(os.path.dirname(f))[len('seed'):]), json.load(fh)))
        if runs:
            lines.append(row(label, runs))
    return '\n'.join(lines)


if __name__ == '__main__':
    print(table(sys.argv[1:]))
