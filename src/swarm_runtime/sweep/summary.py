"""What a sweep writes from its seed folders: OUT/summary.md + summary.json, and the tables of
the experiments (``tables:`` of the sweep file).

The sweep's summary (``summary: sweep``): per point and test, the seeds, the share verified,
the median mission time with its 95 % percentile-bootstrap interval (analysis.stats), conflicts
(median), wrong winners (sum, largest), duplicate completions (median, largest), bytes offered
per task completed (median) — analysis.improved_table.row — and the point's own ``metrics``
(analysis.multiseed.METRICS: median or mean with its interval). ``summary: claims`` writes
analysis.multiseed's summary instead (Tests 1-4 against the thesis, the claims' verdicts; the
layout must be ``{test}/seeds``, as ``make reproduce`` has it). The table ``kind: fidelity`` writes
that summary per point (OUT/<point>/) and analysis.fidelity's table of the points.
"""
import json
import os

from analysis import improved_table, multiseed, stats
from analysis.report import fmt, md_table


def sweep_summary(sweep):
    """{point: {test: row}} of the sweep's own seeds, written to OUT/summary.md and summary.json."""
    s = sweep.settings
    data = {}
    for point, info in sweep.points.items():
        for test in info['tests']:
            metrics = improved_table.seed_metrics(os.path.join(s['out'], s['layout'].format(point=point, test=test)),
                                                   only=set(info['seeds']))
            row = improved_table.row(metrics)
            row.pop('ratio', None)
            extra = {}
            for name in info['metrics']:
                vals = [multiseed.values(m, m.get('seed_metrics'))[name] for m in metrics]
                extra[name] = stats.describe(vals, multiseed.METRICS[name][3])
            row['metrics'] = extra
            data.setdefault(point, {})[test] = row
    rows = []
    for point, tests in data.items():
        for test, r in tests.items():
            ci = '[%s, %s]' % (fmt(r['time_ci'][0], 1), fmt(r['time_ci'][1], 1)) if r['time_ci'] else ''
            extra = '; '.join('%s %s [%s]' % (k, fmt(d['median'] if multiseed.METRICS[k][3] == 'median' else d['mean']),
                                              ', '.join(fmt(c) for c in d['ci']) if d['ci'] else '-')
                              for k, d in r['metrics'].items())
            rows.append([point, test, r['seeds'], fmt(r['verified'], 2), '%s %s' % (fmt(r['time_median'], 1), ci),
                         fmt(r['conflicts_median']), '%d / %s' % (r['wrong_total'], fmt(r['wrong_max'], 0)),
                         '%s / %s' % (fmt(r['dup_median']), fmt(r['dup_max'], 0)), fmt(r['bytes_per_task'], 0),
                         extra or '-'])
    md = ['# Sweep %s\n' % sweep.name,
          (sweep.doc.get('description') or '').strip() + '\n',
          'Seeds %s, tests %s; every seed\'s folder is OUT/%s/seed<N>/. Mission time: median over the '
          'verified seeds with the 95 %% percentile-bootstrap interval of the median (%d resamples, seed %d).\n'
          % (_ranges(s['seeds']), ', '.join(s['tests']), s['layout'], stats.RESAMPLES, stats.SEED),
          md_table(['point', 'test', 'seeds', 'verified', 'mission time median [95 % CI] (s)', 'conflicts (median)',
                    'wrong winners (sum / max)', 'duplicates (median / max)', 'bytes per task (median)',
                    'point metrics: median [95 % CI]'], rows) + '\n']
    with open(os.path.join(s['out'], 'summary.md'), 'w') as f:
        f.write('\n'.join(md))
    with open(os.path.join(s['out'], 'summary.json'), 'w') as f:
        json.dump(multiseed._jsonable({'sweep': sweep.name, 'seeds': s['seeds'], 'tests': s['tests'],
                                       'layout': s['layout'], 'points': data}), f, indent=1, allow_nan=False)
    return data


def _ranges(seeds):
    parts, start = [], None
    for i, v in enumerate(seeds):
        if start is None:
            start = v
        if i + 1 == len(seeds) or seeds[i + 1] != v + 1:
            parts.append(str(start) if start == v else '%d-%d' % (start, v))
            start = None
    return ','.join(parts)


def claims_summary(sweep):
    """analysis.multiseed's summary of Tests 1-4 (OUT/summary.md, summary.json, box plots)."""
    s = sweep.settings
    only = {t: set(sweep.points[p]['seeds']) for p in sweep.points for t in sweep.points[p]['tests']}
    rel = os.path.relpath(s['out'])
    root = rel if not rel.startswith('..') else s['out']   # as `summarise_seeds results` names the seeds
    return multiseed.summarise(root, tests=tuple(t for t in multiseed.TESTS if t in only), only=only)


def fidelity_table(sweep, path):
    """The queue-discipline table (``kind: fidelity``): analysis.multiseed's claims summary of each
    point (a discipline) in OUT/<point>/summary.md, summary.json, then analysis.fidelity's table of
    them at path. A test a point does not run is read from the first point that runs it (Test 1:
    an unlimited channel never queues, so the discipline cannot change a run)."""
    from analysis import fidelity
    s = sweep.settings
    rel = os.path.relpath(s['out'])
    root = rel if not rel.startswith('..') else s['out']
    first = {}
    for p, info in sweep.points.items():
        for t in info['tests']:
            first.setdefault(t, p)
    for p, info in sweep.points.items():
        folders, only = {}, {}
        for t in multiseed.TESTS:
            src = p if t in info['tests'] else first.get(t, p)
            folders[t] = os.path.join(root, s['layout'].format(point=src, test=t))
            only[t] = set(sweep.points[src]['seeds']) if t in sweep.points[src]['tests'] else set()
        multiseed.summarise(os.path.join(root, p), tests=multiseed.TESTS, only=only, folders=folders)
    text = fidelity.table(s['out'], list(sweep.points))
    with open(path, 'w') as f:
        f.write(text)


def tables(sweep):
    """Each ``tables:`` entry of the sweep file; [(kind, path written)]."""
    s = sweep.settings
    written = []
    seeds = {p: info['seeds'] for p, info in sweep.points.items()}
    for table in s['tables']:
        kind, opts = table['kind'], table.get('options') or {}
        if kind == 'sensitivity':
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'sensitivity.md')))
            multiseed.sensitivity(s['out'], path, tests=tuple(s['tests']),
                                  only={p: set(v) for p, v in seeds.items()})
        elif kind == 'improved':
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'table.md')))
            with open(path, 'w') as f:
                f.write(improved_table.markdown(improved_table.table(s['out'], only={p: set(v) for p, v in seeds.items()})))
        elif kind == 'faults':
            from analysis import faults_table
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'faults.md')))
            faults_table.write(s['out'], path, tests=s['tests'], seeds=_ranges(s['seeds']),
                               time_limit=opts.get('time_limit', '-'), lost_limit=opts.get('lost_limit', '-'))
        elif kind == 'fidelity':
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'table.md')))
            fidelity_table(sweep, path)
        elif kind == 'field_scale':
            from analysis import field_scale
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'table.md')))
            field_scale.write(s['out'], sweep.points, path, layout=s['layout'])
        elif kind == 'recovery':
            from analysis import recovery_table
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'recovery.md')))
            recovery_table.write(s['out'], sweep.points, path, layout=s['layout'])
        elif kind == 'security':
            from analysis import security_table
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'security.md')))
            security_table.write(s['out'], sweep.points, path, layout=s['layout'], tests=s['tests'])
        elif kind == 'wire':
            from analysis import wire_table
            path = os.path.normpath(os.path.join(s['out'], table.get('out', 'tables.md')))
            wire_table.write(s['out'], sweep.points, path, layout=s['layout'])
        written.append((kind, path))
    return written
