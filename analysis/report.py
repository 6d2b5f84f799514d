"""Markdown: the per-run report (report.md) and the summary across Tests 1-4 (summary.md).

Both are rendered from the metrics dict that is also written to metrics.json, so the report and
the JSON never disagree.
"""
import json
import math
import os

# The thesis's results (8.4, 8.5) and channel set-up (8, table of tests).
THESIS_CONFLICTS = {'test1': 3, 'test2': 9, 'test3': 1, 'test4': 6}
THESIS_WRONG_WINNERS = {'test1': 0, 'test2': 4, 'test3': 1, 'test4': 3}
THESIS_PACKET_BYTES = {'State': 83, 'Statestamp': 88, 'Trust': 30, 'Bidd': 33, 'Taskstatus': 41}
THESIS_TRUST_BPS = 120.0   # Trust at 0.5 Hz, per agent (8.5)
THESIS_CHANNEL = {'test1': (math.inf, math.inf, math.inf), 'test2': (7, 20, 1000),
                  'test3': (7, 20, 2000), 'test4': (0, 100, 1000)}
TESTS = ('test1', 'test2', 'test3', 'test4')
# Why our sizes are not the thesis's (8.5): the wire formats differ.
PACKET_FORMAT_NOTE = (
    'Sizes are our ROS serialisation (what globalsync charges as airtime), not the thesis\'s '
    'format, which it does not describe: our messages name agents by string (e.g. "robot1", '
    '4 B length + 6 B) where the thesis\'s 30 B Trust cannot have held three named entries; '
    'Trust names the sender and each trusted agent (~14 B per entry), so it grows with the '
    'agents in contact; TaskStatus carries two float32 fields more than the thesis\'s '
    '(authority, bid: the decider\'s PageRank and the winning bid, so a relayed decision can be '
    'arbitrated and a conflict logged with both bids); State adds the task being worked on.')
CONFIG_KEYS = ('channel', 'agents', 'seed', 'speed', 'step', 'channel_tick', 'mission', 'min_dist',
               'max_dist', 'max_bps', 'max_loss', 'max_queue')
_CONFIG_LABELS = {'speed': 'speed factor', 'step': 'clock step [s sim]', 'channel_tick': 'channel tick [s sim]',
                  'min_dist': 'min dist [m]', 'max_dist': 'max dist [m]', 'max_bps': 'max bps [bit/s]',
                  'max_loss': 'loss at max dist', 'max_queue': 'queue per link [messages, 0 = unbounded]'}
DASH = '—'


def fmt(value, digits=3):
    """Table cell: None -> dash, bool -> yes/no, float -> ``digits`` decimals (trailing zeros cut)."""
    if value is None:
        return DASH
    if isinstance(value, bool):
        return 'yes' if value else 'no'
    if isinstance(value, float):
        if math.isinf(value):
            return '∞' if value > 0 else '-∞'
        if math.isnan(value):
            return DASH
        s = '%.*f' % (digits, value)
        return s.rstrip('0').rstrip('.') if '.' in s else s
    if isinstance(value, (list, tuple)):
        return ', '.join(fmt(v, digits) for v in value) or DASH
    if value == 'inf':
        return '∞'
    return str(value).replace('\n', ' ')


def md_table(headers, rows):
    """A Markdown table; cells are formatted with ``fmt`` unless already strings; '|' is escaped."""
    def cell(c):
        return (c if isinstance(c, str) else fmt(c)).replace('|', '\\|')
    lines = ['| ' + ' | '.join(headers) + ' |', '|' + '|'.join('---' for _ in headers) + '|']
    for row in rows:
        lines.append('| ' + ' | '.join(cell(c) for c in row) + ' |')
    return '\n'.join(lines)


def _figure(md, title, fname, missing):
    if fname:
        md.append('![%s](%s)\n' % (title, fname))
    else:
        md.append('_%s_\n' % missing)


def render_report(m):
    """report.md text from a metrics dict (see ``analysis.pipeline`` for its schema)."""
    md = ['# Run `%s`\n' % m['bag']]
    md.append('Bag: `%s`%s. Duration %s s, %d messages. Times are sim time since the bag start.\n'
              % (m['source'], ' (run stopped early: read from a reindexed copy)' if m['reindexed'] else '',
                 fmt(m['duration']), m['messages']))

    md.append('## Configuration\n')
    cfg = m['config']
    if cfg.get('present'):
        md.append(md_table(['setting', 'value'],
                           [[_CONFIG_LABELS.get(k, k), fmt(cfg.get(k))] for k in CONFIG_KEYS]) + '\n')
    else:
        md.append('_No /scenario message in the bag; configuration unknown._\n')
    md.append('Agents seen in the bag: %s; robots: %s.\n' % (fmt(m['agents']), fmt(m['robots'])))

    md.append('## Monitor verdict\n')
    v = m['verdict']
    if v['text'] is None:
        md.append('_No /BASE/mission_status message (run cut off before the verdict?)._\n')
    else:
        md.append('**%s** (at %s s)\n' % (fmt(v['text']), fmt(v['time'])))

    figs = m['figures']
    md.append('## PageRank over time\n')
    _figure(md, 'PageRank over time', figs.get('pagerank'), 'No MyPagerank messages recorded.')
    if m['pagerank_final']:
        md.append(md_table(['agent', 'last PageRank'],
                           [[a, fmt(p, 4)] for a, p in m['pagerank_final'].items()]) + '\n')
    md.append('## Individual task utility over time\n')
    _figure(md, 'Individual task utility over time', figs.get('task_utility'),
            'No task_utility messages recorded.')
    md.append('## Distance to nearest neighbour over time\n')
    md.append('Resampled every %s s using each robot\'s latest pose at or before the grid time.\n'
              % fmt(m['nearest_neighbour_dt']))
    _figure(md, 'Distance to nearest neighbour over time', figs.get('nearest_neighbour'),
            'Fewer than two robots with odometry.')
    md.append('## Trust\n')
    md.append('Outgoing normalised trust each agent gives the others (its /<agent>/TrustTable); '
              'an agent missing from a table counts as 0.\n')
    if not figs.get('trust'):
        md.append('_No TrustTable messages recorded._\n')
    for agent, fname in figs.get('trust', {}).items():
        md.append('### %s\n' % agent)
        _figure(md, '%s trust' % agent, fname, '')

    c = m['conflicts']
    md.append('## Conflicts and wrong winners (thesis 8.4)\n')
    md.append(md_table(['conflicts', 'wrong winners', 'tasks with a conflict', 'of them never completed at BASE',
                        'conflict records', 'same-owner records'],
                       [[c['count'], c['wrong_winners'], c.get('conflicted_tasks'),
                         c.get('unfinished_conflicted_tasks'), c['records'], c['same_owner_records']]]) + '\n')
    md.append('As thesis 8.4 counts them. A conflict is one overturn event: a decision replaced by a '
              'decision with a different owner on higher PageRank, identified by both decisions '
              '(decider, owner, stamp); copies logged at several agents count once, the same pair '
              'overturned again in a later round counts again. A wrong winner is a task that ended '
              '(first completion accepted at BASE) with a robot whose bid was below that of a robot '
              'it competed with in the task\'s conflicts, comparing the bids the two decisions were '
              'made on, in their latest event. A conflicted task BASE never saw completed is not '
              'counted as a wrong winner.\n')
    if c['rows']:
        md.append(md_table(['task', 'winner', 'by', 'winner bid', 'loser', 'by', 'loser bid',
                            'logged at', 'first at [s]'],
                           [[r['task'], r['winner'], r['winner_decider'], fmt(r['winner_bid'], 4),
                             r['loser'], r['loser_decider'], fmt(r['loser_bid'], 4),
                             fmt(r['logged_at']), fmt(r['first_time'])] for r in c['rows']]) + '\n')
    if c.get('tasks'):
        md.append(md_table(['task', 'ended with', 'conflicts', 'bids compared (ended with vs other)', 'wrong winner'],
                           [[t['task'], t['final_owner'] or 'not completed at BASE', t['events'],
                             '; '.join('%s vs %s %s' % (fmt(b['final_bid'], 4), b['robot'], fmt(b['robot_bid'], 4))
                                       for b in t['beaten']) or DASH,
                             fmt(t['wrong'])] for t in c['tasks']]) + '\n')

    sd = m.get('state_delivery')
    if sd and any(sd[b]['offered'] for b in sd):
        md.append('## State delivery by distance band\n')
        md.append('Every state an agent sent on out/state is one offer to every other agent; it is '
                  'delivered when the receiver\'s in/state carries it. Band by the distance when sent: '
                  'inside min_dist the thesis\'s channel is unlimited (no airtime, no loss), so nothing '
                  'there should be lost or late beyond a clock step.\n')
        md.append(md_table(['band', 'offered', 'delivered', 'lost', 'lost share', 'latency median [s]',
                            'p95 [s]', 'max [s]'],
                           [[b, sd[b]['offered'], sd[b]['delivered'], sd[b]['lost'], fmt(sd[b]['lost_share']),
                             fmt(sd[b]['latency_median']), fmt(sd[b]['latency_p95']), fmt(sd[b]['latency_max'])]
                            for b in ('inside', 'band', 'beyond') if sd[b]['offered']]) + '\n')

    p = m['packets']
    md.append('## Packet size and channel use per message type (thesis 8.5)\n')
    if p['types']:
        md.append('From the last /channel/stats (%d messages; counters cover %s s). Size = delivered '
                  'bytes / delivered messages (offered when nothing was delivered). bps = 8 x bytes / '
                  'duration; "per link" is the mean over the directed links that carried the type, '
                  'i.e. what one agent\'s stream costs one link. %s\n'
                  % (p['stats_messages'], fmt(p['duration']), PACKET_FORMAT_NOTE))
        md.append(md_table(['message', 'topic', 'size [B]', 'basis', 'offered', 'delivered', 'dropped',
                            'bps offered (all links)', 'bps delivered (all links)', 'bps per link',
                            'bps per sender'],
                           [[name, r['topic'], fmt(r['mean_bytes'], 1), fmt(r['basis']), r['offered_msgs'],
                             r['delivered_msgs'], r['dropped_msgs'], fmt(r['bps_offered'], 1),
                             fmt(r['bps_delivered'], 1), fmt(r['bps_per_link'], 1),
                             fmt(r['bps_per_sender'], 1)] for name, r in p['types'].items()]) + '\n')
    else:
        md.append('_No /channel/stats messages recorded._\n')

    mi = m['mission']
    md.append('## Mission\n')
    md.append('Mission time (last task\'s first completion report): **%s s**. Tasks completed: %d. '
              'Decisions ("assigned" reports): %d.\n'
              % (fmt(mi['mission_time']), mi['tasks_completed'], mi['decisions']))
    robots = sorted(set(mi['tasks_per_robot']) | set(mi['distance_travelled']),
                    key=lambda r: m['robots'].index(r) if r in m['robots'] else len(m['robots']))
    if robots:
        md.append(md_table(['robot', 'tasks completed', 'task ids', 'distance travelled [m]'],
                           [[r, mi['tasks_per_robot'].get(r, 0), fmt(mi['task_ids_per_robot'].get(r, [])),
                             fmt(mi['distance_travelled'].get(r), 2)] for r in robots]) + '\n')

    md.append('## Links: delivered, dropped and latency\n')
    if m['links']:
        md.append(md_table(['src', 'dst', 'offered', 'delivered', 'dropped', 'drop rate',
                            'delivered [B]', 'dropped [B]', 'mean latency [s]', 'max latency [s]',
                            'queue'],
                           [[r['src'], r['dst'], r['offered_msgs'], r['delivered_msgs'], r['dropped_msgs'],
                             fmt(r['drop_rate']), r['delivered_bytes'], r['dropped_bytes'],
                             fmt(r['mean_latency']), fmt(r['max_latency']), r['queue_length']]
                            for r in m['links']]) + '\n')
    else:
        md.append('_No /channel/stats messages recorded._\n')
    return '\n'.join(md)


# ---------------------------------------------------------------------------- summary

def find_test_metrics(results_dir, test):
    """Where ``test``'s metrics.json is, or None. Tried in order: results/<test>/metrics.json;
    the first results/<test>/*/metrics.json (sorted); the last results/<test>_*/metrics.json
    (sorted, i.e. the newest run of ``rosbag record -o <test>``, which appends a timestamp)."""
    direct = os.path.join(results_dir, test, 'metrics.json')
    if os.path.isfile(direct):
        return direct
    sub = os.path.join(results_dir, test)
    if os.path.isdir(sub):
        found = sorted(os.path.join(sub, d, 'metrics.json') for d in os.listdir(sub)
                       if os.path.isfile(os.path.join(sub, d, 'metrics.json')))
        if found:
            return found[0]
    if os.path.isdir(results_dir):
        stamped = sorted(os.path.join(results_dir, d, 'metrics.json') for d in os.listdir(results_dir)
                         if d.startswith(test + '_')
                         and os.path.isfile(os.path.join(results_dir, d, 'metrics.json')))
        if stamped:
            return stamped[-1]
    return None


def load_results(results_dir, tests=TESTS):
    """{test: metrics dict or None}."""
    out = {}
    for t in tests:
        p = find_test_metrics(results_dir, t)
        if p is None:
            out[t] = None
        else:
            with open(p) as f:
                out[t] = json.load(f)
    return out


def _get(m, *keys):
    for k in keys:
        if m is None or not isinstance(m, dict):
            return None
        m = m.get(k)
    return m


def render_summary(results):
    """summary.md text from {test: metrics or None}; thesis numbers sit next to ours."""
    tests = list(results)
    md = ['# Tests 1-4 against the thesis\n']
    missing = [t for t in tests if results[t] is None]
    if missing:
        md.append('_No metrics.json for: %s._\n' % ', '.join(missing))

    md.append('## Channel set-up\n')
    rows = []
    for t in tests:
        th = THESIS_CHANNEL.get(t, (None,) * 3)
        cfg = _get(results[t], 'config') or {}
        rows.append([t, fmt(cfg.get('min_dist')), fmt(float(th[0]) if th[0] is not None else None),
                     fmt(cfg.get('max_dist')), fmt(float(th[1]) if th[1] is not None else None),
                     fmt(cfg.get('max_bps')), fmt(float(th[2]) if th[2] is not None else None)])
    md.append(md_table(['test', 'min dist [m]', 'thesis', 'max dist [m]', 'thesis', 'max bps', 'thesis'],
                       rows) + '\n')

    md.append('## Conflicts and wrong winners (8.4)\n')
    md.append(md_table(['test', 'conflicts', 'thesis', 'wrong winners', 'thesis'],
                       [[t, fmt(_get(results[t], 'conflicts', 'count')), fmt(THESIS_CONFLICTS.get(t)),
                         fmt(_get(results[t], 'conflicts', 'wrong_winners')),
                         fmt(THESIS_WRONG_WINNERS.get(t))] for t in tests]) + '\n')

    md.append('## Packet size per message type [bytes] (8.5)\n')
    md.append(PACKET_FORMAT_NOTE + '\n')
    names = [n for n in THESIS_PACKET_BYTES]
    for t in tests:
        for n in (_get(results[t], 'packets', 'types') or {}):
            if n not in names:
                names.append(n)
    md.append(md_table(['message'] + tests + ['thesis'],
                       [[n] + [fmt(_get(results[t], 'packets', 'types', n, 'mean_bytes'), 1) for t in tests]
                        + [fmt(THESIS_PACKET_BYTES.get(n))] for n in names]) + '\n')

    md.append('## Trust channel use per agent [bit/s] (8.5: 30 B at 0.5 Hz)\n')
    md.append('Ours: mean over links of 8 x offered Trust bytes / duration (one agent\'s stream on '
              'one link).\n')
    md.append(md_table(['test', 'trust bps per agent', 'thesis'],
                       [[t, fmt(_get(results[t], 'trust_bps_per_agent'), 1), fmt(THESIS_TRUST_BPS, 1)]
                        for t in tests]) + '\n')

    md.append('## State delivery by distance band\n')
    md.append('Share of the states sent that never arrived, and the median / maximum latency of '
              'those that did, by the sender-receiver distance when sent (inside min_dist the '
              'thesis\'s channel is unlimited).\n')
    rows = []
    for t in tests:
        for band in ('inside', 'band'):
            row = _get(results[t], 'state_delivery', band)
            if row and row.get('offered'):
                rows.append([t, band, row['offered'], fmt(row['lost_share']), fmt(row['latency_median']),
                             fmt(row['latency_max'])])
    md.append(md_table(['test', 'band', 'offered', 'lost share', 'latency median [s]', 'max [s]'], rows)
              + '\n' if rows else '_No relayed states recorded._\n')

    md.append('## Mission\n')
    rows = []
    for t in tests:
        per_robot = _get(results[t], 'mission', 'tasks_per_robot') or {}
        rows.append([t, fmt(_get(results[t], 'verdict', 'text')),
                     fmt(_get(results[t], 'mission', 'mission_time')),
                     fmt(_get(results[t], 'mission', 'tasks_completed')),
                     ', '.join('%s %d' % kv for kv in per_robot.items()) or DASH])
    md.append(md_table(['test', 'verdict', 'mission time [s]', 'tasks completed', 'tasks per robot'],
                       rows) + '\n')
    return '\n'.join(md)


def write_summary(results_dir, out_path, tests=TESTS):
    """Read results_dir/test1..test4/metrics.json and write the summary Markdown; returns it."""
    text = render_summary(load_results(results_dir, tests))
    d = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(d, exist_ok=True)
    with open(out_path, 'w') as f:
        f.write(text)
    return text
