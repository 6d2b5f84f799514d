"""The improved-mode table: each option and the `mode:=improved` preset against the faithful mode.

    python3 -m analysis.improved_table results/improved      # -> markdown on stdout

Reads DIR/<config>/<test>/seed<N>/metrics.json (as ``make improved``'s sweep,
config/sweeps/improved.yaml, writes them) and gives per config and test: seeds, share verified, mission time (the verdict's;
median and 95 % percentile-bootstrap CI, analysis.stats) and its ratio to REFERENCE, conflicts
and wrong winners (thesis 8.4 counting, analysis.metrics.conflict_table: sum and the largest
seed; beside it the count by the decision each task ended with, ``wrong_winners_final``),
duplicate completions (tasks completed by 2+ robots, median and largest) and bytes offered to the
channel per task completed (median). ``--peer``: the allocators side by side (faithful, improved,
cbba, cbba_rounds; docs/cbba.md) with messages per task, tasks held by two robots at once
(analysis.derived.holdings) and the time of the first complete allocation.
"""
import glob
import json
import os
import re
import sys

from analysis import stats

REFERENCE = 133.4   # s: centralised min-makespan plan of the default mission (CP-SAT)
CONFIGS = ('faithful', 'arbitration', 'trust', 'battery', 'release', 'seed', 'autonomy', 'reauction', 'improved', 'cbba',
           'cbba_rounds', 'improved_autonomy',
           'faithful_recovery', 'improved_recovery', 'lowbatt_faithful', 'lowbatt_battery')


def seed_metrics(folder, only=None):
    """The metrics.json dicts of folder/seed<N>/, in seed order (a seed without a readable one is
    left out); ``only``: the seed numbers to read."""
    out = []
    for path in sorted(glob.glob(os.path.join(folder, 'seed*', 'metrics.json')),
                       key=lambda p: int(re.findall(r'seed(\d+)', p)[-1])):
        if only is not None and int(re.findall(r'seed(\d+)', path)[-1]) not in only:
            continue
        try:
            with open(path) as f:
                out.append(json.load(f))
        except (OSError, ValueError):
            pass
    return out


def row(metrics):
    """The table's numbers for one config and test (a list of metrics.json dicts)."""
    verified = [m for m in metrics if (m.get('verdict') or {}).get('verified') is True]
    times = [m.get('verdict_mission_time') for m in verified]
    conflicts = [(m.get('conflicts') or {}).get('count') for m in metrics]
    wrong = [(m.get('conflicts') or {}).get('wrong_winners') for m in metrics]
    wrong_final = [(m.get('conflicts') or {}).get('wrong_winners_final') for m in metrics]
    dups = [len((m.get('completions') or {}).get('duplicated_tasks') or []) for m in metrics]
    per_task, msgs_per_task = [], []
    for m in metrics:
        types = ((m.get('packets') or {}).get('types') or {}).values()
        done = (m.get('mission') or {}).get('tasks_completed')
        if done:
            per_task.append(sum(t.get('offered_bytes', 0) for t in types) / float(done))
            msgs_per_task.append(sum(t.get('offered_msgs', 0) for t in types) / float(done))
    held = [len((m.get('holdings') or {}).get('held_by_two') or []) for m in metrics if 'holdings' in m]
    held_long = [len((m.get('holdings') or {}).get('held_by_two_long') or []) for m in metrics if 'holdings' in m]
    first = [m['holdings']['first_complete_allocation'] for m in metrics
             if (m.get('holdings') or {}).get('first_complete_allocation') is not None]
    ci = stats.bootstrap_ci(times)
    med = stats.median(times) if times else None
    return {'seeds': len(metrics), 'verified': len(verified) / float(len(metrics)) if metrics else None,
            'time_median': med, 'time_ci': list(ci) if ci else None,
            'ratio': med / REFERENCE if med is not None else None,
            'conflicts_median': stats.median(conflicts) if conflicts else None,
            'wrong_total': sum(w or 0 for w in wrong), 'wrong_max': max((w or 0 for w in wrong), default=None),
            'wrong_final_total': sum(w or 0 for w in wrong_final),
            'dup_median': stats.median(dups) if dups else None, 'dup_max': max(dups, default=None),
            'bytes_per_task': stats.median(per_task) if per_task else None,
            'msgs_per_task': stats.median(msgs_per_task) if msgs_per_task else None,
            'held_two_median': stats.median(held) if held else None, 'held_two_max': max(held, default=None),
            'held_long_median': stats.median(held_long) if held_long else None,
            'held_long_max': max(held_long, default=None),
            'first_allocation': stats.median(first) if first else None, 'first_allocation_seeds': len(first)}


def table(root, only=None):
    """{config: {test: row}} for every config folder present under root (``only``: {config:
    seeds}, those seeds alone)."""
    out = {}
    for config in sorted(os.listdir(root), key=lambda c: (CONFIGS.index(c) if c in CONFIGS else 99, c)):
        folder = os.path.join(root, config)
        if not os.path.isdir(folder) or (only is not None and config not in only):
            continue
        for test in sorted(os.listdir(folder)):
            metrics = seed_metrics(os.path.join(folder, test), (only or {}).get(config))
            if metrics:
                out.setdefault(config, {})[test] = row(metrics)
    return out


def _f(v, fmt='%.1f'):
    return '-' if v is None else fmt % v


def markdown(data):
    lines = ['| config | test | seeds | verified | mission time median [95 %% CI] (s) | / %.1f s | conflicts (median) | '
             'wrong winners (sum / max per seed) | by final decision (sum) | duplicates (median / max) | '
             'bytes per task (median) |' % REFERENCE,
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for config, tests in data.items():
        for test, r in sorted(tests.items()):
            ci = '[%s, %s]' % (_f(r['time_ci'][0]), _f(r['time_ci'][1])) if r['time_ci'] else ''
            lines.append('| %s | %s | %d | %s | %s %s | %s | %s | %d / %s | %d | %s / %s | %s |' % (
                config, test, r['seeds'], _f(r['verified'], '%.2f'), _f(r['time_median']), ci,
                _f(r['ratio'], '%.2f'), _f(r['conflicts_median']), r['wrong_total'], _f(r['wrong_max'], '%d'),
                r['wrong_final_total'], _f(r['dup_median']), _f(r['dup_max'], '%d'), _f(r['bytes_per_task'], '%.0f')))
    return '\n'.join(lines) + '\n'


def peer_markdown(data):
    """The table of the allocators side by side (docs/cbba.md): the rows of ``table`` with the
    columns a peer comparison needs."""
    lines = ['| config | test | seeds | verified | mission time median [95 %% CI] (s) | / %.1f s | '
             'duplicates (median / max) | held by two at once: any / >= 10 s (median; max) | bytes per task | '
             'messages per task | first complete allocation (median s) |' % REFERENCE,
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for config, tests in data.items():
        for test, r in sorted(tests.items()):
            ci = '[%s, %s]' % (_f(r['time_ci'][0]), _f(r['time_ci'][1])) if r['time_ci'] else ''
            lines.append('| %s | %s | %d | %s | %s %s | %s | %s / %s | %s / %s; %s | %s | %s | %s |' % (
                config, test, r['seeds'], _f(r['verified'], '%.2f'), _f(r['time_median']), ci,
                _f(r['ratio'], '%.2f'), _f(r['dup_median']), _f(r['dup_max'], '%d'), _f(r['held_two_median']),
                _f(r['held_long_median']), _f(r['held_long_max'], '%d'), _f(r['bytes_per_task'], '%.0f'),
                _f(r['msgs_per_task'], '%.0f'),
                _f(r['first_allocation'])))
    return '\n'.join(lines) + '\n'


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    peer = argv[:1] == ['--peer']
    argv = argv[1:] if peer else argv
    if len(argv) != 1 or not os.path.isdir(argv[0]):
        sys.stderr.write('usage: python3 -m analysis.improved_table [--peer] RESULTS_DIR\n')
        return 2
    sys.stdout.write((peer_markdown if peer else markdown)(table(argv[0])))
    return 0


if __name__ == '__main__':
    sys.exit(main())
