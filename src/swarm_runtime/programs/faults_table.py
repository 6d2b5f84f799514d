"""faults_table: faithful vs recovery (owner liveness) under the fault files of config/faults/.

usage: faults_table [seeds:=0-19] [tests:=test1,test4] [out:=results/faults] [jobs:=1]
                    [time_limit:=1500] [lost_limit:=800] [table_only:=true] [skip_done:=true]
                    [modes:=faithful,recovery] [options:=config/options/equal_authority.yaml]

For each test, each scenario (no fault; robot2 lost; robot2 and robot3 lost; a blackout of every link;
BASE's links blacked out: config/faults/) and each mode
(faithful, recovery:=true) it runs the batch runner over the seeds into
OUT/<test>/<scenario>/<mode>/ (seeds.json, seed<N>/run.bag, metrics.json), then writes
OUT/faults.md and OUT/faults.json: verified share, median mission time (verified seeds), the
re-auctioned tasks (distinct tasks whose owner's task was released by another agent, i.e. by
owner liveness, as recorded on any agent's taskstatus), the duplicated tasks (completed by two
robots, as the monitor counts them) and the lost work (tasks a lost robot completed that never
reached BASE from it), as means per seed. table_only:=true rebuilds the table from OUT;
skip_done:=true skips the runs whose seeds.json exists. lost_limit:= is the time limit of the
faithful runs that lose a robot: in the thesis's protocol the lost robot keeps its unfinished
tasks for ever, so those runs only ever end at the limit (checked to 1500 s), and a limit of
about twice the slowest no-fault mission saves most of the table's CPU. options:= passes a file
of options to every run (batch ``mode:=FILE``, e.g. the tie-break of config/options/
equal_authority.yaml); modes:= runs only some of the two columns.
Needs a sourced workspace (source build/setup.bash). Exit status: 0 the table is written (an
unverified seed is a result, not a failure), 2 a bad argument.
"""
import json
import os
import statistics
import subprocess
import sys

from swarm_runtime.launch_args import package_dir

SCENARIOS = [
    ('none', None, 'no fault'),
    ('lose_robot2', 'lose_robot2.yaml', 'robot2 lost at 100 s'),
    ('lose_robot2_robot3', 'lose_robot2_robot3.yaml', 'robot2 lost at 100 s and robot3 at 200 s'),
    ('blackout_all', 'blackout_all.yaml', '60 s blackout of every link at 150 s'),
    ('blackout_base', 'blackout_base.yaml', "BASE's links black out 100-400 s"),
]
MODES = ('faithful', 'recovery')


class UsageError(ValueError):
    """A bad argument; str() is the one line to print."""


def options(argv):
    """The name:=value arguments over the defaults; UsageError for an unknown one."""
    opts = {'seeds': '0-19', 'tests': 'test1,test4', 'out': 'results/faults', 'jobs': '1',
            'time_limit': '1500', 'lost_limit': '800', 'table_only': 'false', 'skip_done': 'false',
            'modes': ','.join(MODES), 'options': ''}
    for token in argv:
        name, sep, value = token.partition(':=')
        if not sep or name not in opts:
            raise UsageError('%s: valid: %s (name:=value)' % (token, ', '.join(opts)))
        opts[name] = value
    return opts


def run(test, scenario, mode, opts):
    out = os.path.join(opts['out'], test, scenario[0], mode)
    if opts['skip_done'] == 'true' and os.path.exists(os.path.join(out, 'seeds.json')):
        return
    limit = opts['lost_limit'] if mode == 'faithful' and scenario[0].startswith('lose') else opts['time_limit']
    cmd = [sys.executable, '-m', 'swarm_runtime.batch', 'channel:=' + test, 'agents:=3', 'seeds:=' + opts['seeds'],
           'out:=' + out, 'jobs:=' + opts['jobs'], 'duration:=0', 'time_limit:=' + limit,
           'recovery:=%s' % ('true' if mode == 'recovery' else 'false')]
    if scenario[1]:
        cmd.append('faults:=' + os.path.join(package_dir(), 'config', 'faults', scenario[1]))
    if opts['options']:
        cmd.append('mode:=' + os.path.abspath(opts['options']))
    print('faults_table: %s' % ' '.join(cmd), flush=True)
    env = dict(os.environ)
    env.setdefault('PYTHONHASHSEED', '0')   # as the batch runtime pins it (without re-executing)
    subprocess.call(cmd, env=env)


def bag_counts(bag_path, lost_robots):
    """(re-auctioned tasks, lost work) of one run's bag."""
    import rosbag
    released, done_by, at_base = set(), {}, set()
    with rosbag.Bag(bag_path) as bag:
        wanted = [t for t in bag.get_type_and_topic_info().topics if t == '/BASE/in/taskstatus' or (
            t.count('/') == 2 and t.rsplit('/', 1)[1] in ('taskstatus', 'completed'))]
        for topic, msg, _t in bag.read_messages(topics=wanted):
            if topic.endswith('/taskstatus') and '/in/' not in topic and '/out/' not in topic:
                if msg.status == 'released' and msg.sender != msg.owner:
                    released.add(msg.id)
            elif topic.endswith('/completed'):
                done_by.setdefault(topic.split('/')[1], set()).add(msg.id)
            elif topic == '/BASE/in/taskstatus' and msg.status == 'completed':
                at_base.add((msg.id, msg.owner))
    lost = sum(1 for r in lost_robots for t in done_by.get(r, ()) if (t, r) not in at_base)
    return len(released), lost


def summarise(test, scenario, mode, opts):
    folder = os.path.join(opts['out'], test, scenario[0], mode)
    try:
        with open(os.path.join(folder, 'seeds.json')) as f:
            seeds = json.load(f)['seeds']
    except (IOError, OSError, ValueError, KeyError):
        return None
    lost_robots = {'lose_robot2': ['robot2'], 'lose_robot2_robot3': ['robot2', 'robot3']}.get(scenario[0], [])
    verified, times, reauctioned, duplicates, lost = 0, [], [], [], []
    for s in seeds:
        ok = s.get('status') == 0 and str(s.get('verdict', '')).startswith('MISSION VERIFIED')
        verified += ok
        if ok:
            times.append(s['mission_time'])
        seed_dir = os.path.join(folder, 'seed%d' % s['seed'])
        try:
            with open(os.path.join(seed_dir, 'metrics.json')) as f:
                duplicates.append(len(json.load(f)['completions']['duplicated_tasks']))
        except (IOError, OSError, ValueError, KeyError, TypeError):
            pass
        try:
            r, l = bag_counts(os.path.join(seed_dir, 'run.bag'), lost_robots)
            reauctioned.append(r)
            lost.append(l)
        except Exception as err:   # an unreadable bag leaves its counts out
            print('faults_table: %s: %s' % (seed_dir, err))

    def mean(v):
        return statistics.mean(v) if v else None
    return {'seeds': len(seeds), 'verified': verified, 'mission_time_median': statistics.median(times) if times else None,
            'reauctioned_mean': mean(reauctioned), 'duplicates_mean': mean(duplicates), 'lost_work_mean': mean(lost)}


def fmt(v, pattern='%.1f'):
    return '-' if v is None else pattern % v


def table(opts):
    tests = opts['tests'].split(',')
    data, lines = {}, []
    for test in tests:
        lines += ['', '## %s' % test, '',
                  '| scenario | faithful: verified, mission time | recovery: verified, mission time, '
                  're-auctioned, duplicates, lost work | recovery overhead |', '|---|---|---|---|']
        base = None
        for scenario in SCENARIOS:
            row = {m: summarise(test, scenario, m, opts) for m in MODES}
            data['%s/%s' % (test, scenario[0])] = row
            f, r = row['faithful'], row['recovery']
            if f is None and r is None:
                continue
            if scenario[0] == 'none':
                base = (f or r)['mission_time_median']    # the no-fault run (recovery changes nothing there)
            over = ('%+.1f s' % (r['mission_time_median'] - base)
                    if r and base is not None and r['mission_time_median'] is not None else '-')
            lines.append('| %s | %s | %s | %s |' % (
                scenario[2],
                '%d/%d, %s s' % (f['verified'], f['seeds'], fmt(f['mission_time_median'])) if f else '-',
                '%d/%d, %s s, %s, %s, %s' % (
                    r['verified'], r['seeds'], fmt(r['mission_time_median']), fmt(r['reauctioned_mean'], '%.2f'),
                    fmt(r['duplicates_mean'], '%.2f'), fmt(r['lost_work_mean'], '%.2f')) if r else '-',
                over))
    head = ['# Faults and recovery (owner liveness)', '',
            'Batch runner, 3 robots + BASE, default mission, seeds %s, time limit %s s sim (%s s for the '
            'faithful runs that lose a robot). Mission time: '
            'median over the verified seeds (the monitor\'s verdict). Re-auctioned, duplicates, lost work: '
            'mean per seed. Overhead: recovery\'s median mission time minus the faithful no-fault median.'
            % (opts['seeds'], opts['time_limit'], opts['lost_limit'])]
    os.makedirs(opts['out'], exist_ok=True)
    with open(os.path.join(opts['out'], 'faults.md'), 'w') as f:
        f.write('\n'.join(head + lines) + '\n')
    with open(os.path.join(opts['out'], 'faults.json'), 'w') as f:
        json.dump(data, f, indent=1, sort_keys=True)
    print('\n'.join(head + lines))


def main(argv=None):
    """faults_table's command line; returns the exit status (module docstring)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if any(a in ('-h', '--help') for a in argv):
        sys.stdout.write(__doc__)
        return 0
    try:
        opts = options(argv)
        bad = [m for m in opts['modes'].split(',') if m not in MODES]
        if bad:
            raise UsageError('modes:=%s: valid: %s' % (opts['modes'], ', '.join(MODES)))
    except UsageError as err:
        sys.stderr.write('faults_table: %s\n' % err)
        return 2
    if opts['table_only'] != 'true':
        for test in opts['tests'].split(','):
            for scenario in SCENARIOS:
                for mode in opts['modes'].split(','):
                    run(test, scenario, mode, opts)
    table(opts)
    return 0
