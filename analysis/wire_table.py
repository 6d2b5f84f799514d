"""The wire-format tables (config/sweeps/wire.yaml, `make wire`, docs/wire.md): packet sizes,
ros vs compact + auth, rounding, the intruder, selfish agents.

``write(root, points, out_md, layout)`` reads the bags the sweep keeps
(ROOT/<layout>/seed<N>/run.bag, Test 2; each read is cached next to its bag as
run.bag.read.pickle) and writes the markdown tables, and ROOT/packets.json (the packet sizes,
which analysis/multiseed.py puts into summary.md):
  packets   mean bytes per frame as delivered (/channel/stats) per topic for codec ros/compact
            x auth false/true (the first seed), next to the thesis's sizes and goals
  test2     drop rate, mean latency, mission time, verified share over seeds: ros/false vs
            compact/true
  rounding  from the exact (ros) bags: how often float16 bids change a round's winner, uint16
            authority changes a conflict's outcome, 8-bit trust changes a PageRank order
  intruder  config/faults/intruder.yaml with auth off and on (compact codec)
  selfish   each strategy of swarm_main.world.adversary for robot2, and each bound
            (task_allocation.bounds, receiver authority), against the same seed without the
            selfish agent
Every cell with seeds is mean +- sd over the seeds (n given). A seed without a bag (not run, or
failed) is left out of its row. ``python3 -m analysis.wire_table ROOT`` prints the tables of a
sweep's folder.
"""
import contextlib
import io
import json
import math
import os
import pickle
import sys
import types

import yaml

from swarm_main.channel.codec import AUTH_SCALE, TRUST_SCALE

THESIS = {'state': 83, 'statestamp': 88, 'TrustTable': 30, 'bid': 33, 'taskstatus': 41, 'task': None}
GOAL = {'state': 40, 'statestamp': 44, 'TrustTable': 15, 'bid': 16, 'taskstatus': 20, 'task': None}
TOPICS = ('state', 'statestamp', 'TrustTable', 'bid', 'taskstatus', 'task')
TEST = 'test2'
# (codec, auth) -> the sweep point of that wire
WIRE_POINTS = {('ros', 'false'): 'wire/ros', ('ros', 'true'): 'wire/ros_auth',
               ('compact', 'false'): 'wire/compact', ('compact', 'true'): 'wire/compact_auth'}
INTRUDER_POINTS = {'false': 'intruder/auth_off', 'true': 'intruder/auth_on'}
MAIN_POINT = 'wire/compact_auth'    # its seeds are the tables' seeds


class Runs(object):
    """The read results of the sweep's runs: ``get(point, seed)`` -> dict or None."""

    def __init__(self, root, layout='{point}/{test}'):
        self.root, self.layout = root, layout

    def get(self, point, seed):
        bag = os.path.join(self.root, self.layout.format(point=point, test=TEST), 'seed%d' % seed, 'run.bag')
        if not os.path.isfile(bag):
            return None
        try:
            r = read(bag)
        except Exception:   # a bag cut short: no result
            return None
        return r if r['stats'] is not None else None


def read(path):
    r = {'stats': None, 'verdict': None, 'adversary': None, 'conflicts': [], 'base_completed': {},
         'true_completed': {}, 'bids': [], 'trust': [], 'pagerank': {}, 'end': 0.0, 'rewards': {}, 'ages': {}}
    cache = path + '.read.pickle'
    if os.path.exists(cache) and os.path.getmtime(cache) >= os.path.getmtime(path):
        with open(cache, 'rb') as f:
            return pickle.load(f)
    import rosbag
    import rospy
    with rosbag.Bag(path) as bag:
        end = bag.get_end_time()
        r['end'] = end
        # the counters are cumulative: the last /channel/stats is the run's total
        for _, msg, _ in bag.read_messages(topics=['/channel/stats'], start_time=rospy.Time.from_sec(max(0.0, end - 5.0))):
            r['stats'] = msg
        wanted = [t for t in bag.get_type_and_topic_info().topics if t != '/channel/stats' and _wanted(t)]
        for topic, msg, t in bag.read_messages(topics=wanted):
            now = t.to_sec()
            if topic == '/channel/adversary':
                r['adversary'] = yaml.safe_load(msg.data)
            elif topic == '/BASE/mission_status':
                r['verdict'] = msg.data
            elif topic.endswith('/conflict'):
                r['conflicts'].append(msg)
            elif topic == '/BASE/in/taskstatus' and msg.status == 'completed':
                r['base_completed'].setdefault(msg.id, now)
            elif topic.startswith('/robot') and topic.endswith('/completed'):
                r['true_completed'].setdefault(msg.id, (now, topic.split('/')[1]))
            elif topic.startswith('/robot') and topic.endswith('/bid') and '/out/' not in topic and '/in/' not in topic:
                r['bids'].append((msg.id, msg.auction, msg.sender, msg.bid))
            elif topic.endswith('/out/TrustTable'):
                r['trust'].append((now, msg.id, {e.id: e.value for e in msg.data}))
            elif topic.endswith('/MyPagerank'):
                r['pagerank'].setdefault(topic.split('/')[1], []).append(msg.data)
            elif topic.endswith('/reward') and topic.count('/') == 2:
                key = (topic.split('/')[1], msg.id)          # (receiver, rewarded transmitter)
                r['rewards'][key] = r['rewards'].get(key, 0.0) + msg.value
            elif topic.endswith('/states') and topic.count('/') == 2 and msg.id != topic.split('/')[1]:
                key = (topic.split('/')[1], msg.id)          # (observer, whose state): age of its copy
                acc = r['ages'].setdefault(key, [0.0, 0])
                acc[0] += now - msg.stamp.to_sec()
                acc[1] += 1
    # plain objects (the bag's message classes are generated on the fly and do not pickle)
    r['stats'] = plain(r['stats'])
    r['conflicts'] = [plain(c) for c in r['conflicts']]
    with open(cache, 'wb') as f:
        pickle.dump(r, f)
    return r


def plain(msg):
    if msg is None or not hasattr(msg, '__slots__'):
        return msg
    out = types.SimpleNamespace()
    for k in msg.__slots__:
        v = getattr(msg, k)
        setattr(out, k, [plain(x) for x in v] if isinstance(v, list) else plain(v))
    return out


def _wanted(topic):
    return (topic in ('/channel/adversary', '/BASE/mission_status', '/BASE/in/taskstatus')
            or topic.endswith(('/conflict', '/out/TrustTable', '/MyPagerank'))
            or (topic.startswith('/robot') and topic.endswith(('/completed', '/bid')))
            or (topic.count('/') == 2 and topic.endswith(('/reward', '/states'))))


def mission_time(r):
    v = r['verdict'] or ''
    if 'MISSION VERIFIED' in v and 'mission time' in v:
        return float(v.split('mission time')[1].split()[0])
    return None


def per_topic(stats):
    rows = {}
    for ln in stats.links:
        row = rows.setdefault(ln.topic, [0, 0, 0, 0, 0.0])
        row[0] += ln.delivered_msgs
        row[1] += ln.delivered_bytes
        row[2] += ln.offered_msgs
        row[3] += ln.dropped_msgs
        row[4] += ln.mean_latency * ln.delivered_msgs
    return rows


def causes(stats):
    names = [n for n in stats.links[0].__slots__ if n.startswith('dropped_') and n != 'dropped_bytes'] if stats.links else []
    return {n[8:]: sum(getattr(ln, n) for ln in stats.links) for n in names if n != 'dropped_msgs'}


def roster_links(stats):
    return [ln for ln in stats.links if 'intruder' not in (ln.src, ln.dst)]


def summary(r):
    links = roster_links(r['stats'])
    off = sum(ln.offered_msgs for ln in links)
    drop = sum(ln.dropped_msgs for ln in links)
    dl = sum(ln.delivered_msgs for ln in links)
    lat = sum(ln.mean_latency * ln.delivered_msgs for ln in links)
    return {'drop': drop / off if off else None, 'latency': lat / dl if dl else None,
            'time': mission_time(r), 'bytes': sum(ln.offered_bytes for ln in links)}


def mean(xs):
    xs = [x for x in xs if x is not None]
    return sum(xs) / len(xs) if xs else None


def sd(xs):
    xs = [x for x in xs if x is not None]
    if len(xs) < 2:
        return None
    m = sum(xs) / len(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))


def fmt(x, f='%.1f'):
    return '-' if x is None else f % x


def ms(xs, f='%.1f'):
    """'mean +- sd' of the values that are not None."""
    m, d = mean(xs), sd(xs)
    return '-' if m is None else (f % m) + ('' if d is None else ' +- ' + (f % d))


# -- tables ----------------------------------------------------------------------------------------

def wire_run(runs, codec, auth, s):
    return runs.get(WIRE_POINTS[(codec, auth)], s)


def packets(runs, seeds):
    configs = [('ros', 'false'), ('ros', 'true'), ('compact', 'false'), ('compact', 'true')]
    res = {c: wire_run(runs, c[0], c[1], seeds[0]) for c in configs}
    print('\n### Packet sizes (B per frame as delivered, Test 2 seed %d, default mission)\n' % seeds[0])
    print('| topic | thesis | ros | ros+auth | compact | compact+auth | goal |')
    print('|---|---|---|---|---|---|---|')
    table = {}
    for t in TOPICS:
        cells = []
        for c in configs:
            row = per_topic(res[c]['stats']).get(t) if res[c] else None
            v = row[1] / row[0] if row and row[0] else None
            table.setdefault(t, {})['%s%s' % (c[0], '+auth' if c[1] == 'true' else '')] = v
            cells.append(fmt(v))
        print('| %s | %s | %s | %s |' % (t, THESIS[t] or '-', ' | '.join(cells), ('<= %d' % GOAL[t]) if GOAL[t] else '-'))
    if all(res.values()):
        with open(os.path.join(runs.root, 'packets.json'), 'w') as f:
            json.dump({'seed': seeds[0], 'test': 'test2', 'mean_bytes': table, 'thesis': THESIS, 'goal': GOAL}, f,
                      indent=1, sort_keys=True)
    return res


def test2(runs, seeds):
    print('\n### Test 2, ros vs compact+auth (default mission, 3 AUVs + BASE, batch)\n')
    print('| wire | seeds | drop rate | mean latency (s) | mission time (s) | verified | offered kB |')
    print('|---|---|---|---|---|---|---|')
    for codec, auth in (('ros', 'false'), ('compact', 'true')):
        rs = [r for r in (wire_run(runs, codec, auth, s) for s in seeds) if r is not None]
        m = [summary(r) for r in rs]
        print('| %s auth %s | %d | %s | %s | %s | %d/%d | %s |' % (
            codec, auth, len(rs), ms([x['drop'] for x in m], '%.3f'), ms([x['latency'] for x in m], '%.2f'),
            ms([x['time'] for x in m]), sum(1 for x in m if x['time'] is not None), len(rs),
            ms([x['bytes'] / 1000.0 for x in m], '%.0f')))


def half(x):
    import struct
    return struct.unpack('<e', struct.pack('<e', max(-65504.0, min(65504.0, x))))[0]


def centralised(tables, agents, d=0.85):
    pr = {a: 1.0 / len(agents) for a in agents}
    for _ in range(100):
        new = {a: (1 - d) / len(agents) for a in agents}
        for src, vals in tables.items():
            for dst, v in vals.items():
                if dst in new:
                    new[dst] += d * v
        pr = new
    return pr


def rounding(runs, seeds):
    print('\n### How often rounding changes a decision (exact ros bags, Test 2, seeds %s)\n' % ','.join(map(str, seeds)))
    bid_rounds = bid_flips = bid_ties = 0
    conf = conf_flips = 0
    pr_snap = pr_flips = pr_far = sat = nvals = 0
    pr_err = 0.0
    for s in seeds:
        r = wire_run(runs, 'ros', 'false', s)
        if r is None:
            continue
        groups = {}
        for task, rnd, sender, value in r['bids']:
            groups.setdefault((task, rnd), {})[sender] = value   # the last bid of a bidder counts
        for bids in groups.values():
            if len(bids) < 2:
                continue
            bid_rounds += 1
            exact = max(sorted(bids), key=lambda b: bids[b])
            q = {b: half(v) for b, v in bids.items()}
            best = max(q.values())
            if sum(1 for v in q.values() if v == best) > 1:
                bid_ties += 1
            if max(sorted(q), key=lambda b: q[b]) != exact:
                bid_flips += 1
        for c in r['conflicts']:
            conf += 1
            qa, qb = round(c.winner_authority * AUTH_SCALE), round(c.loser_authority * AUTH_SCALE)
            if (c.winner_authority > c.loser_authority) != (qa > qb):
                conf_flips += 1
        latest = {}
        for now, owner, vals in r['trust']:
            latest[owner] = vals
            nvals += len(vals)
            sat += sum(1 for v in vals.values() if v > 1.0)
            if len(latest) < 2:
                continue
            agents = sorted(set(latest) | {a for v in latest.values() for a in v})
            exact = centralised(latest, agents)
            quant = centralised({o: {a: min(round(v * TRUST_SCALE), 255) / TRUST_SCALE for a, v in vals.items()}
                                 for o, vals in latest.items()}, agents)
            pr_snap += 1
            pr_err = max(pr_err, max(abs(exact[a] - quant[a]) for a in agents))
            flipped = [(a, b) for a in agents for b in agents
                       if a != b and (exact[a] > exact[b]) != (quant[a] > quant[b])]
            if flipped:
                pr_flips += 1
                # the stated bound: 2 x d x (entries per agent <= 4) x 1/510 = 0.0067
                if any(abs(exact[a] - exact[b]) > 0.0067 for a, b in flipped):
                    pr_far += 1
    print('| decision | compared | changed by rounding | note |')
    print('|---|---|---|---|')
    print('| winning bid of a (task, round), float16 | %d rounds with >= 2 bids | %d (%d ties) | bound: bids closer than 2^-10 relative |'
          % (bid_rounds, bid_flips, bid_ties))
    print('| conflict outcome (authority), uint16 | %d conflicts | %d | bound: authorities closer than 3e-5 |'
          % (conf, conf_flips))
    print('| PageRank order of any pair (centralised PR of the latest tables), 8-bit trust | %d snapshots | %d '
          '(%d with the pair further apart than the bound 0.0067) | max abs PR error %.4f; %d of %d trust values > 1 '
          '(saturated at 1) |' % (pr_snap, pr_flips, pr_far, pr_err, sat, nvals))


def wrong_tasks(r):
    """Tasks BASE heard completed before any robot completed them (or that none did)."""
    wrong = 0
    for task, t_base in r['base_completed'].items():
        truth = r['true_completed'].get(task)
        if truth is None or truth[0] > t_base + 1e-9:
            wrong += 1
    return wrong


def forged_wins(r, authority=1.0):
    return sum(1 for c in r['conflicts'] if c.winner_authority == authority)


def intruder(runs, seeds):
    print('\n### Intruder (config/faults/intruder.yaml, Test 2, default mission, compact codec)\n')
    print('Frames counted per reception (a broadcast reaches up to 4 agents); mean +- sd over the seeds.\n')
    print('| auth | seeds | forged sent | forged accepted | replays sent | replays accepted | intruder frames dropped '
          'bad_tag / unknown_sender / replay | genuine frames dropped as replay | verified | mission time (s) | '
          'tasks BASE took as done before any robot | conflicts won with authority 1.0 |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for auth in ('false', 'true'):
        rows = []
        for s in seeds:
            r = runs.get(INTRUDER_POINTS[auth], s)
            if r is None:
                continue
            a = r['adversary'] or {}
            links = r['stats'].links
            rows.append({'fs': a.get('intruder_sent', {}).get('forged'), 'fa': a.get('intruder_accepted', {}).get('forged'),
                         'rs': a.get('intruder_sent', {}).get('replay'), 'ra': a.get('intruder_accepted', {}).get('replay'),
                         'bad': sum(ln.dropped_bad_tag for ln in links if ln.src == 'intruder'),
                         'unk': sum(ln.dropped_unknown_sender for ln in links if ln.src == 'intruder'),
                         'rep': sum(ln.dropped_replay for ln in links if ln.src == 'intruder'),
                         'gen': sum(ln.dropped_replay for ln in links if ln.src != 'intruder'),
                         'time': mission_time(r), 'wrong': wrong_tasks(r), 'wins': forged_wins(r)})
        col = lambda k, f='%.0f': ms([x[k] for x in rows], f)   # noqa: E731
        print('| %s | %d | %s | %s | %s | %s | %s / %s / %s | %s | %d/%d | %s | %s | %s |' % (
            auth, len(rows), col('fs'), col('fa'), col('rs'), col('ra'), col('bad'), col('unk'), col('rep'), col('gen'),
            sum(1 for x in rows if x['time'] is not None), len(rows), col('time', '%.1f'), col('wrong', '%.1f'),
            col('wins', '%.1f')))


# -- selfish agents ------------------------------------------------------------------------------

SELFISH = 'robot2'
RIVALS = ('robot1', 'robot3')
# variant -> label (the points base/<variant> and selfish/<strategy>/<variant> of the sweep file)
VARIANTS = {
    'faithful': 'faithful',
    'recv': 'faithful + receiver authority (authority node)',
    'trustcap': 'faithful + trust cap 0.5',
    'bidcap': 'faithful + bid cap',
    'improved': 'improved (bid first)',
    'improved_bidcap': 'improved + bid cap',
}
# (thesis item, strategy, spare, variant, what bounds it): one row each
ROWS = [
    ('(d)', 'claim', False, 'faithful', 'receiver authority (next row)'),
    ('(d)', 'claim', False, 'recv', 'the receiver computes the authority itself'),
    ('(e)', 'inflate', False, 'faithful', 'bid cap (next row)'),
    ('(e)', 'inflate', False, 'bidcap', 'receivers cap a bid at value / distance'),
    ('(c)', 'reciprocity', False, 'faithful', 'trust cap (next row)'),
    ('(c)', 'reciprocity', False, 'trustcap', 'no share above 0.5 of a table'),
    ('(a)', 'preempt', False, 'faithful', '-'),
    ('(b)', 'withhold', False, 'faithful', 'the other agents relay the same frames'),
    ('(a)+(b) thesis', 'preempt', True, 'faithful', '-'),
    ('(e)', 'inflate', False, 'improved', 'bid cap (next row)'),
    ('(e)', 'inflate', False, 'improved_bidcap', 'receivers cap a bid at -(distance)'),
]


def selfish_point(strategy, spare, variant):
    """The sweep point of a selfish robot2 (config/faults/selfish_<strategy>[_spare].yaml)."""
    return 'selfish/%s%s/%s' % (strategy, '_spare' if spare else '', variant)


def base_run(runs, variant, s):
    """The run of a variant without a selfish agent (the faithful one is compact + auth's)."""
    if variant == 'faithful':
        return wire_run(runs, 'compact', 'true', s)
    return runs.get('base/' + variant, s)


def selfish_metrics(r):
    pr = r['pagerank']
    return {'pr': mean(pr.get(SELFISH, [])), 'rivals': mean([mean(pr.get(a, [])) for a in RIVALS]),
            'won': sum(1 for c in r['conflicts'] if c.winner_decider == SELFISH),
            'lost': sum(1 for c in r['conflicts'] if c.loser_decider == SELFISH),
            'tasks': sum(1 for _, who in r['true_completed'].values() if who == SELFISH),
            'time': mission_time(r), 'share': reward_share(r), 'age': victims_age(r)}


def reward_share(r):
    """robot2's share of the state rewards (7.3.1: the source of trust) the other agents give."""
    total = sum(v for (by, _), v in r['rewards'].items() if by != SELFISH)
    return sum(v for (by, who), v in r['rewards'].items() if by != SELFISH and who == SELFISH) / total if total else None


def victims_age(r):
    """Mean age (s) of the states the other agents hold of each other (not of robot2): what
    robot2 withholding relays would make older."""
    acc = [v for (obs, who), v in r['ages'].items() if SELFISH not in (obs, who)]
    n = sum(v[1] for v in acc)
    return sum(v[0] for v in acc) / n if n else None


def selfish(runs, seeds):
    print('\n### Selfish robot2 (Test 2, default mission, compact codec, auth on, batch)\n')
    print('Each cell: mean without -> mean with the selfish robot2 on the same seeds, and the mean +- sd of the '
          'per-seed change. PageRank is each robot\'s own MyPagerank averaged over the run; conflict records '
          'count one per agent whose table changed ("won"/"lost": robot2 was the winning / overturned decider); '
          'tasks = tasks robot2 completed.\n')
    print('| 9.5.1 | strategy | rule / bound | seeds | robot2 PageRank | rivals\' PageRank | robot2 share of rewards | '
          'age of the others\' states (s) | conflicts won | conflicts lost | tasks by robot2 | mission time (s) | '
          'verified | frames altered / withheld | bound hits (honest) | what bounds it |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    for item, strategy, spare, variant, bound in ROWS:
        pairs, alt, wh, hits, honest = [], [], [], [], []
        for s in seeds:
            base = base_run(runs, variant, s)
            sel = runs.get(selfish_point(strategy, spare, variant), s)
            if base is None or sel is None:
                continue
            pairs.append((selfish_metrics(base), selfish_metrics(sel)))
            a = sel['adversary'] or {}
            alt.append(a.get('selfish_altered', 0))
            wh.append(a.get('selfish_withheld', 0))
            hits.append(a.get('trust_capped', 0) + a.get('bids_capped', 0))
            honest.append(a.get('trust_capped_honest', 0) + a.get('bids_capped_honest', 0))

        def cell(k, f='%.1f'):
            b, w = [p[0][k] for p in pairs], [p[1][k] for p in pairs]
            d = [y - x for x, y in zip(b, w) if x is not None and y is not None]
            return '%s -> %s (%s)' % (fmt(mean(b), f), fmt(mean(w), f), ms(d, f))
        verified = '%d/%d' % (sum(1 for p in pairs if p[1]['time'] is not None), len(pairs))
        print('| %s | %s%s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s / %s | %s (%s) | %s |' % (
            item, strategy, ' spare' if spare else '', VARIANTS[variant], len(pairs),
            cell('pr', '%.3f'), cell('rivals', '%.3f'), cell('share', '%.3f'), cell('age', '%.2f'),
            cell('won'), cell('lost'), cell('tasks'), cell('time'),
            verified, fmt(mean(alt), '%.0f'), fmt(mean(wh), '%.0f'), fmt(mean(hits), '%.0f'), fmt(mean(honest), '%.0f'),
            bound))
    # the bid cap without a selfish agent: does it touch honest bids?
    print('\nThe bid cap without a selfish agent (same seeds): the same run as without the cap?\n')
    print('| seed | no selfish, bid cap: mission time (s) | no selfish, no cap | same run? |')
    print('|---|---|---|---|')
    for s in seeds:
        cap, plain = base_run(runs, 'bidcap', s), base_run(runs, 'faithful', s)
        if cap is None or plain is None:
            continue
        print('| %d | %s | %s | %s |' % (s, fmt(mission_time(cap)), fmt(mission_time(plain)),
                                         'yes' if same_run(cap, plain) else 'no'))


def same_run(a, b):
    """Same verdict, conflicts and completions (what the tables count)."""
    key = lambda r: (r['verdict'], [(c.task, c.winner_decider, c.loser_decider) for c in r['conflicts']],   # noqa: E731
                     sorted(r['true_completed'].items()))
    return key(a) == key(b)


PARTS = {'packets': packets, 'test2': test2, 'rounding': rounding, 'intruder': intruder, 'selfish': selfish}


def text(runs, seeds, parts=tuple(PARTS), title='## Wire-format measurements (make wire)'):
    """The markdown of the tables of ``parts`` over ``seeds``."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        print('%s, seeds %s' % (title, ','.join(map(str, seeds))))
        for part in parts:
            PARTS[part](runs, seeds)
    return out.getvalue()


def write(root, points, out_md, layout='{point}/{test}'):
    """Write the tables of a wire sweep's folder to OUT_MD (and ROOT/packets.json)."""
    seeds = sorted((points.get(MAIN_POINT) or {}).get('seeds') or [])
    md = text(Runs(root, layout), seeds)
    with open(out_md, 'w') as f:
        f.write(md)
    return md


def main(argv=None):
    """wire_table ROOT [SEEDS]: the tables of a wire sweep's folder (seeds: those of its main point)."""
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        sys.exit('usage: python3 -m analysis.wire_table ROOT [SEEDS, e.g. 0-9]')
    root = argv[0]
    if len(argv) > 1:
        from swarm_runtime.batch.cli import parse_seeds
        seeds = parse_seeds(argv[1])
    else:
        folder = os.path.join(root, MAIN_POINT, TEST)
        seeds = sorted(int(n[4:]) for n in os.listdir(folder) if n.startswith('seed') and n[4:].isdigit()) \
            if os.path.isdir(folder) else []
    sys.stdout.write(write(root, {MAIN_POINT: {'seeds': seeds}}, os.path.join(root, 'tables.md')))


if __name__ == '__main__':
    main()
