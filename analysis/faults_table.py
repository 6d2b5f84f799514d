"""The fault table (owner liveness): faithful vs recovery under the fault files of config/faults/.

``write(root, out_md)`` reads ROOT/<test>/<scenario>/<mode>/ (seeds.json and seed<N>/run.bag,
metrics.json, as ``make faults``'s sweep, config/sweeps/faults.yaml, writes them with
``keep_bags``) and writes faults.md and faults.json: verified share, median mission time
(verified seeds), the re-auctioned tasks (distinct tasks whose owner's task was released by
another agent, i.e. by owner liveness, as recorded on any agent's taskstatus), the duplicated
tasks (completed by two robots, as the monitor counts them) and the lost work (tasks a lost
robot completed that never reached BASE from it), as means per seed.
"""
import json
import os
import statistics
import sys

SCENARIOS = [
    ('none', None, 'no fault'),
    ('lose_robot2', 'lose_robot2.yaml', 'robot2 lost at 100 s'),
    ('lose_robot2_robot3', 'lose_robot2_robot3.yaml', 'robot2 lost at 100 s and robot3 at 200 s'),
    ('blackout_all', 'blackout_all.yaml', '60 s blackout of every link at 150 s'),
    ('blackout_base', 'blackout_base.yaml', "BASE's links black out 100-400 s"),
]
MODES = ('faithful', 'recovery')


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


def summarise(root, test, scenario, mode):
    """The numbers of one cell from ROOT/<test>/<scenario>/<mode>/ (seeds.json, the bags), or None."""
    folder = os.path.join(root, test, scenario[0], mode)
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
            print('faults_table: %s: %s' % (seed_dir, err), file=sys.stderr)

    def mean(v):
        return statistics.mean(v) if v else None
    return {'seeds': len(seeds), 'verified': verified, 'mission_time_median': statistics.median(times) if times else None,
            'reauctioned_mean': mean(reauctioned), 'duplicates_mean': mean(duplicates), 'lost_work_mean': mean(lost)}


def fmt(v, pattern='%.1f'):
    return '-' if v is None else pattern % v


def write(root, out_md, tests=('test1', 'test4'), seeds='0-19', time_limit='1500', lost_limit='800'):
    """OUT_MD (faults.md) and faults.json next to it from ROOT; returns the markdown."""
    data, lines = {}, []
    for test in tests:
        lines += ['', '## %s' % test, '',
                  '| scenario | faithful: verified, mission time | recovery: verified, mission time, '
                  're-auctioned, duplicates, lost work | recovery overhead |', '|---|---|---|---|']
        base = None
        for scenario in SCENARIOS:
            row = {m: summarise(root, test, scenario, m) for m in MODES}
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
            % (seeds, time_limit, lost_limit)]
    text = '\n'.join(head + lines) + '\n'
    with open(out_md, 'w') as f:
        f.write(text)
    with open(os.path.join(os.path.dirname(out_md), 'faults.json'), 'w') as f:
        json.dump(data, f, indent=1, sort_keys=True)
    return text
