#!/usr/bin/env python3
"""Compare the per-seed metrics of two ``make reproduce`` (sweep ``summary: claims``) outputs:
OUT/summary.json's tests.<test>.seeds.<seed> (values, seed_metrics, metrics). Prints, per key of
metrics.json, how many seeds differ; ``source`` and ``figures`` (where the seed's files are,
which figures it drew) are listed apart, not counted as metric differences. Exit 1 if a metric
differs.

  python3 bench/compare_summaries.py BEFORE/summary.json AFTER/summary.json
"""
import json
import sys

APART = ('source', 'figures')


def seeds(path):
    with open(path) as f:
        doc = json.load(f)
    return {(t, s): e for t, d in doc['tests'].items() for s, e in d['seeds'].items()}


def main(argv):
    a, b = seeds(argv[0]), seeds(argv[1])
    if sorted(a) != sorted(b):
        print('different seeds: %s vs %s' % (sorted(a), sorted(b)))
        return 1
    differ, apart = {}, {}
    for key in sorted(a):
        x, y = a[key], b[key]
        for part in ('values', 'seed_metrics', 'seed_metrics_source'):
            if x.get(part) != y.get(part):
                differ.setdefault(part, []).append(key)
        mx, my = x['metrics'], y['metrics']
        for k in sorted(set(mx) | set(my)):
            if mx.get(k) != my.get(k):
                (apart if k in APART else differ).setdefault(k, []).append(key)
    print('%d seeds compared (%s)' % (len(a), ', '.join(sorted({t for t, _ in a}))))
    print('metric keys that differ: %s' % ({k: len(v) for k, v in differ.items()} or 'none'))
    print('apart (not metrics): %s' % ({k: len(v) for k, v in apart.items()} or 'none'))
    return 1 if differ else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
