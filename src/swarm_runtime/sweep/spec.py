"""The sweep file (docs/sweeps.md) and the command line's overrides -> a checked Sweep.

``load(path, overrides)`` reads the yaml, applies ``tests:=``, ``seeds:=``, ``points:=`` and the
output options, checks every key and every (point, test)'s scenario arguments the way the batch
runner does (unknown ``set:=`` key, missing mission, fault or options file, bad range), and
returns a Sweep whose ``tasks`` are one dict per (point, test, seed). A bad value raises
SweepError, whose str() is the one line to print, naming the key.

A task carries the contents of the files it names (mission, faults, options), not only their
paths, so a worker without the client's file system can run it (``seed.materialise``).
"""
import hashlib
import json
import os

import yaml

from swarm_runtime import launch_args
from swarm_runtime.launch_args import package_dir

TOP_KEYS = ('description', 'tests', 'seeds', 'layout', 'figures', 'keep_bags', 'wall_limit', 'summary',
            'tables', 'metrics', 'defaults', 'points')
# A point's keys besides the scenario arguments of launch/scenario.launch.
POINT_KEYS = ('set', 'tests', 'seeds', 'metrics')
FILE_ARGS = ('mission', 'faults', 'mode')     # arguments whose value may be a file that travels
SUMMARIES = ('sweep', 'claims')
TABLES = ('sensitivity', 'faults', 'improved', 'fidelity', 'field_scale', 'recovery', 'security', 'wire')
OPTIONS = ('out', 'engine', 'jobs', 'scheduler', 'tests', 'seeds', 'points', 'fresh', 'keep_bags', 'figures',
           'wall_limit')
ENGINES = ('local', 'dask')
TESTS = ('test1', 'test2', 'test3', 'test4')   # the thesis's tests: the default


def channels():
    """Every channel a sweep may name: the thesis's tests and config/channels/*.yaml."""
    return tuple(TESTS) + tuple(c for c in launch_args.channel_names() if c not in TESTS)


class SweepError(ValueError):
    """A bad sweep file or option; str() is the one line to print."""


def parse_seeds(text, key):
    from swarm_runtime.batch.cli import UsageError, parse_seeds as batch_seeds
    try:
        return batch_seeds(str(text))
    except UsageError as err:
        raise SweepError('%s: %s' % (key, str(err).split(': ', 1)[-1]))


def _bool(value, key):
    if isinstance(value, bool):
        return value
    if str(value).lower() in ('true', 'false'):
        return str(value).lower() == 'true'
    raise SweepError('%s: %s: valid: true or false' % (key, value))


def _list(value, key):
    if isinstance(value, str):
        value = [v for v in value.replace(',', ' ').split() if v]
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise SweepError('%s: valid: a list of names' % key)
    return value


def _resolve(path, base):
    """A file argument: absolute, else relative to the package (config/...), else to the sweep file."""
    if os.path.isabs(path):
        return path
    for root in (package_dir(), base):
        candidate = os.path.join(root, path)
        if os.path.exists(candidate):
            return os.path.abspath(candidate)
    return os.path.abspath(os.path.join(package_dir(), path))


def parse_options(argv):
    """(sweep file, {option: text}) from FILE name:=value ...; SweepError for an unknown option."""
    from swarm_runtime import launch_args
    spec = launch_args.spec_from_launch()
    files, opts, args = [], {}, {}
    for token in argv:
        name, sep, value = token.partition(':=')
        if not sep:
            files.append(token)
        elif name in OPTIONS:
            opts[name] = value
        elif name == 'set':     # set:=KEY=VALUE,...: overrides for every point, over the file's
            for item in (v for v in value.split(',') if v):
                key, eq, val = item.partition('=')
                if not eq or not key:
                    raise SweepError('set:=%s: valid: KEY=VALUE,... (the batch runner\'s set:=)' % value)
                opts.setdefault('set', {})[key] = val
        elif name in spec and name not in ('bag', 'seed', 'channel'):
            args[name] = value      # a scenario argument for every point, over the file's
        else:
            raise SweepError('%s: unknown option; valid: %s and the scenario arguments'
                             % (token, ', '.join(o + ':=' for o in OPTIONS)))
    if args:
        opts['args'] = args
    if len(files) != 1:
        raise SweepError('one sweep file expected (config/sweeps/*.yaml), got %s' % (' '.join(files) or 'none'))
    return files[0], opts


class Sweep(object):
    """A checked sweep: name, path, text, settings (dict), points {name: point dict}, tasks [dict]."""

    def __init__(self, path, text, doc, opts):
        self.path, self.text, self.opts = path, text, opts
        self.name = os.path.splitext(os.path.basename(path))[0]
        self.doc = doc
        self.tasks = []


def load(path, opts=None):
    """The Sweep of a sweep file with the command line's ``opts`` (parse_options)."""
    opts = dict(opts or {})
    real = path if os.path.isfile(path) else _resolve(path, os.getcwd())
    if not os.path.isfile(real) and os.path.isfile(os.path.join(package_dir(), 'config', 'sweeps', path + '.yaml')):
        real = os.path.join(package_dir(), 'config', 'sweeps', path + '.yaml')
    try:
        with open(real) as f:
            text = f.read()
        doc = yaml.safe_load(text)
    except OSError:
        raise SweepError('%s: sweep file not found' % path)
    except yaml.YAMLError as err:
        raise SweepError('%s: not yaml (%s)' % (path, str(err).splitlines()[0]))
    if not isinstance(doc, dict):
        raise SweepError('%s: valid: a mapping of %s' % (path, ', '.join(TOP_KEYS)))
    for key in doc:
        if key not in TOP_KEYS:
            raise SweepError('%s: unknown key; valid: %s' % (key, ', '.join(TOP_KEYS)))
    sweep = Sweep(os.path.abspath(real), text, doc, opts)
    base = os.path.dirname(sweep.path)
    s = {}
    s['tests'] = _list(opts.get('tests', doc.get('tests', list(TESTS))), 'tests')
    for t in s['tests']:
        if t not in channels():
            raise SweepError('tests: %s: valid: %s' % (t, ', '.join(channels())))
    s['seeds'] = parse_seeds(opts.get('seeds', doc.get('seeds', '0-19')), 'seeds')
    s['layout'] = doc.get('layout', '{point}/{test}')
    if not isinstance(s['layout'], str) or '{test}' not in s['layout']:
        raise SweepError('layout: %s: valid: a folder pattern with {test} (and {point} for several points)'
                         % s['layout'])
    s['figures'] = _bool(opts.get('figures', doc.get('figures', False)), 'figures')
    s['keep_bags'] = _bool(opts.get('keep_bags', doc.get('keep_bags', False)), 'keep_bags')
    s['fresh'] = _bool(opts.get('fresh', False), 'fresh')
    try:
        s['wall_limit'] = float(opts.get('wall_limit', doc.get('wall_limit', 1800)))
        if not s['wall_limit'] > 0:
            raise ValueError
    except (TypeError, ValueError):
        raise SweepError('wall_limit: %s: valid: wall seconds per seed > 0'
                         % opts.get('wall_limit', doc.get('wall_limit')))
    s['summary'] = doc.get('summary', 'sweep')
    if s['summary'] not in SUMMARIES:
        raise SweepError('summary: %s: valid: %s' % (s['summary'], ', '.join(SUMMARIES)))
    s['tables'] = doc.get('tables') or []
    if not isinstance(s['tables'], list):
        raise SweepError('tables: valid: a list of {kind, out}')
    for i, table in enumerate(s['tables']):
        if not isinstance(table, dict) or table.get('kind') not in TABLES or set(table) - {'kind', 'out', 'options'}:
            raise SweepError('tables[%d]: valid: {kind: %s, out: FILE relative to OUT, options: {...}}'
                             % (i, '|'.join(TABLES)))
    s['metrics'] = _metrics(doc.get('metrics', []), 'metrics')
    s['engine'] = opts.get('engine', 'local')
    if s['engine'] not in ENGINES:
        raise SweepError('engine:=%s: valid: %s' % (s['engine'], ', '.join(ENGINES)))
    try:
        s['jobs'] = int(opts.get('jobs', os.cpu_count() or 1))
        if s['jobs'] < 1:
            raise ValueError
    except ValueError:
        raise SweepError('jobs:=%s: valid: a whole number >= 1' % opts.get('jobs'))
    s['scheduler'] = opts.get('scheduler') or None
    if s['scheduler'] and s['engine'] != 'dask':
        raise SweepError('scheduler:=%s: needs engine:=dask' % s['scheduler'])
    s['out'] = os.path.abspath(opts.get('out') or os.path.join('results', 'sweeps', sweep.name))
    if os.path.exists(s['out']) and not os.path.isdir(s['out']):
        raise SweepError('out:=%s: valid: a directory' % s['out'])
    sweep.settings = s
    defaults = doc.get('defaults') or {}
    if not isinstance(defaults, dict):
        raise SweepError('defaults: valid: a mapping of a point\'s keys')
    points = doc.get('points') or {'default': {}}
    if not isinstance(points, dict):
        raise SweepError('points: valid: a mapping of point name -> overrides')
    if 'points' in opts:
        chosen = _list(opts['points'], 'points:')
        for p in chosen:
            if p not in points:
                raise SweepError('points:=%s: no point %s; valid: %s' % (opts['points'], p, ', '.join(points)))
        points = {p: points[p] for p in points if p in chosen}
    if len(points) > 1 and '{point}' not in s['layout']:
        raise SweepError('layout: %s: several points need {point} in it' % s['layout'])
    sweep.points = {}
    for name, point in points.items():
        key = 'points.%s' % name
        if point is None:
            point = {}
        if not isinstance(point, dict) or not str(name).strip() or '..' in str(name):
            raise SweepError('%s: valid: a mapping of overrides under a folder name' % key)
        merged = dict(defaults)
        merged_set = dict(defaults.get('set') or {})
        merged.update(point)
        merged.update(opts.get('args') or {})
        merged_set.update(point.get('set') or {})
        merged_set.update(opts.get('set') or {})
        merged['set'] = merged_set
        sweep.points[str(name)] = _point_tasks(sweep, str(name), merged, key, base)
    return sweep


def _metrics(value, key):
    from analysis.multiseed import METRICS
    value = value or []
    if isinstance(value, str):
        value = value.split(',')
    if not isinstance(value, list):
        raise SweepError('%s: valid: a list of metric names (analysis/multiseed.py METRICS)' % key)
    for m in value:
        if m not in METRICS:
            raise SweepError('%s: %s: unknown metric; valid: %s' % (key, m, ', '.join(METRICS)))
    return list(value)


def _point_tasks(sweep, name, point, key, base):
    """Check one point against the launch's arguments and add its tasks to sweep.tasks."""
    from swarm_runtime import launch_args
    from swarm_runtime.batch.cli import UsageError, parse as batch_parse
    s = sweep.settings
    spec = launch_args.spec_from_launch()
    for k in point:
        if k not in POINT_KEYS and k not in spec:
            raise SweepError('%s.%s: unknown key; valid: %s and the scenario arguments (%s)'
                             % (key, k, ', '.join(POINT_KEYS), ', '.join(a for a in spec if a != 'bag')))
    if 'bag' in point or 'seed' in point:
        raise SweepError('%s: bag and seed are the sweep\'s' % key)
    tests = s['tests'] if 'tests' not in point else [t for t in _list(point['tests'], key + '.tests') if t in s['tests']]
    for t in _list(point.get('tests', s['tests']), key + '.tests'):
        if t not in channels():
            raise SweepError('%s.tests: %s: valid: %s' % (key, t, ', '.join(channels())))
    seeds = s['seeds'] if 'seeds' not in point or 'seeds' in sweep.opts else parse_seeds(point['seeds'], key + '.seeds')
    metrics = s['metrics'] + [m for m in _metrics(point.get('metrics'), key + '.metrics') if m not in s['metrics']]
    if not isinstance(point['set'], dict):
        raise SweepError('%s.set: valid: a mapping of parameter -> value' % key)
    tokens = []
    for k, v in point.items():
        if k in POINT_KEYS:
            continue
        v = _text(v)
        if k in FILE_ARGS and v and (k != 'mode' or v.endswith('.yaml')):
            v = _resolve(v, base)
        tokens.append('%s:=%s' % (k, v))
    if point['set']:
        tokens.append('set:=' + ','.join('%s=%s' % (k, _text(v)) for k, v in point['set'].items()))
    # The seed that draws its figures without ``figures: true``: the lowest of the sweep file's
    # range, whatever seeds:= this run has, so a seed's metrics.json (its ``figures`` entry) is
    # the same on every engine, in any order and on a resume of a part of the range.
    figure_seed = parse_seeds(point.get('seeds', sweep.doc.get('seeds', '0-19')), key + '.seeds')[0]
    info = {'tests': tests, 'seeds': seeds, 'metrics': metrics, 'args': {}}
    for test in tests:
        try:
            args, _ = batch_parse(['channel:=' + test, 'duration:=0'] + tokens)
        except UsageError as err:
            raise SweepError('%s: %s' % (key, err))
        files = {}
        for k in FILE_ARGS:
            v = args.get(k)
            if v and os.path.isfile(v):
                with open(v, 'rb') as f:
                    files[k] = {'path': v, 'content': f.read()}
        info['args'][test] = args
        folder = s['layout'].format(point=name, test=test)
        for seed in seeds:
            task = {'point': name, 'test': test, 'seed': seed, 'folder': os.path.join(folder, 'seed%d' % seed),
                    'args': dict(args, seed=str(seed)), 'files': files, 'keep_bags': s['keep_bags'],
                    'figures': s['figures'] or seed == figure_seed, 'sweep': sweep.text}
            sweep.tasks.append(task)
    return info


def _text(v):
    if isinstance(v, bool):
        return 'true' if v else 'false'
    return str(v)


def config_hash(task, commit):
    """The hash of what decides a seed's folder: its arguments, the files' contents, the output
    options and the package's commit (not the sweep file's text: other points do not matter)."""
    doc = {'args': task['args'], 'files': {k: [f['path'], hashlib.sha256(f['content']).hexdigest()]
                                           for k, f in sorted(task['files'].items())},
           'keep_bags': task['keep_bags'], 'figures': task['figures'], 'commit': commit}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()
