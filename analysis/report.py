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
CONFIG_KEYS = ('runtime', 'channel', 'agents', 'seed', 'speed', 'step', 'channel_tick', 'mission', 'min_dist',
               'max_dist', 'max_bps', 'max_loss', 'max_queue')
_CONFIG_LABELS = {'agents': 'robots (BASE comes on top)', 'speed': 'speed factor', 'step': 'clock step [s sim]', 'channel_tick': 'channel tick [s sim]',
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


# Display names of the message types; metrics.json keeps the thesis's keys ('Bidd').
MESSAGE_LABELS = {'Bidd': 'Bid (thesis: Bidd)'}
DROP_CAUSE_HEADERS = ['lost (random)', 'out of range', 'queue full']
BPS_ALL_LINKS_NOTE = (
    '"bps offered (all links)" is 8 x the bytes of that type offered to the channel, summed over '
    'every directed link, per second of the run: the load the type puts on the whole channel, '
    'not a link\'s rate; one link carries at most max_bps%s, so compare "bps per link" with that.')


def thesis_test(cfg):
    """'test2' for the thesis's Test 2 (channel test2 or a path ending in test2.yaml), else None."""
    ch = os.path.basename(str((cfg or {}).get('channel') or ''))
    ch = ch[:-len('.yaml')] if ch.endswith('.yaml') else ch
    return ch if ch in TESTS else None


def robot_count(m):
    """Robots of the run: /scenario's agents (a count, or a list with BASE), else those seen."""
    agents = (m.get('config') or {}).get('agents')
    if isinstance(agents, bool):
        agents = None
    if isinstance(agents, int):
        return agents
    if isinstance(agents, list):
        return len([a for a in agents if a != 'BASE'])
    return len(m.get('robots') or [])


def title(m):
    """'Thesis Test 2: 3 AUVs + BASE, channel test2, seed 0' (or the bag name without /scenario)."""
    cfg = m.get('config') or {}
    if not cfg.get('present'):
        return 'Run `%s` (no /scenario in the bag: configuration unknown)' % m['bag']
    test = thesis_test(cfg)
    head = ('Thesis Test %s' % test[-1]) if test else 'Run `%s`' % m['bag']
    return '%s: %d AUVs + BASE, channel %s, seed %s' % (head, robot_count(m), fmt(cfg.get('channel')),
                                                         fmt(cfg.get('seed')))


LATE_START = 1.0   # s: a bag starting later than this after the clock misses part of the run


def bag_start(m):
    """The bag's first message on the report's time base."""
    return m['start_time'] - m.get('time_origin', 0.0)


def time_base(m):
    """The sentence that states the report's one time base (and warns of a late recorder)."""
    start = bag_start(m)
    span = 'the bag covers %s-%s s' % (fmt(start, 2), fmt(start + m['duration'], 2))
    if m.get('time_origin'):
        return ('Times are seconds since the bag start (the bag is not on sim time); %s.' % span)
    text = ('Every time in this report is sim time in seconds since the clock started (sim time 0: '
            'the time the nodes run on and the monitor\'s log and verdict give); %s.' % span)
    if m['messages'] and start > LATE_START:
        text += (' **The recorder started %s s after the clock**: what happened before is not in the '
                 'bag (the first task releases and bids, early completions), and a task whose first '
                 'completion record is at the bag\'s start was completed at or before it ("≤" in the '
                 'task table).' % fmt(start, 2))
    return text


def _event(e):
    return (e['task'], e['robot'], fmt(e['t'], 2)) if e else (DASH, DASH, DASH)


def mission_events(m):
    """The two events that end a mission and the gap between them, as Markdown lines."""
    co = m.get('completions') or {}
    done, base = co.get('last_done'), co.get('last_at_base')
    lines = [md_table(['event', 'task', 'robot', 'sim time [s]'],
                      [['last first completion anywhere: the last task done'] + list(_event(done)),
                       ['arrival at BASE of the last first completion: the monitor\'s mission time']
                       + list(_event(base))]) + '\n']
    vt = m.get('verdict_mission_time')
    if base and vt is not None:
        lines.append('The monitor\'s verdict gives %s s for the second event: its own clock when the '
                     'report arrived, rounded to 0.1 s. The bag\'s time is when the recorder received '
                     'the same message, which can differ by a clock step or two (here by %s s).\n'
                     % (fmt(vt, 2), fmt(abs(base['t'] - vt), 2)))
    if co.get('gap') is not None:
        lines.append('**Finding: BASE verified the mission %s s after the last task was done.** That '
                     'gap is the channel carrying the news: a completion reaches BASE only as a '
                     'TaskStatus relayed over the acoustic links, queued, delayed and possibly lost '
                     'on the way (per task: mean %s s, max %s s from the first completion anywhere to '
                     'its arrival at BASE, over the tasks whose both times the bag saw). The swarm '
                     'finished its work at the first time; command central could only know it at the '
                     'second.\n'
                     % (fmt(co['gap'], 2), fmt(co.get('delay_mean'), 2), fmt(co.get('delay_max'), 2)))
    return lines


def completion_lines(m):
    """Per-robot completions (with duplicates and what reached BASE) and their reconciliation."""
    co = m.get('completions') or {}
    mi = m['mission']
    per = co.get('per_robot') or {}
    robots = sorted(set(per) | set(mi['distance_travelled']),
                    key=lambda r: m['robots'].index(r) if r in m['robots'] else len(m['robots']))
    lines = []
    dup = co.get('duplicated_tasks') or []
    lines.append('Tasks completed: **%s** distinct tasks (%s of them reached BASE). %s\n' % (
        fmt(co.get('tasks_completed')), fmt(co.get('tasks_at_base')),
        ('The per-robot column sums to %d: %d task%s (%s) %s completed by more than one robot, and '
         'every robot that completed one is credited with it.'
         % (co['completions_sum'], len(dup), '' if len(dup) == 1 else 's', fmt(dup),
            'was' if len(dup) == 1 else 'were')) if dup else
        'No task was completed twice, so the per-robot column sums to the same number.'))
    if robots:
        lines.append(md_table(
            ['robot', 'tasks completed', 'of them also done by another robot', 'reached BASE (monitor)',
             'task ids', 'distance travelled [m]'],
            [[r, per.get(r, {}).get('completed', 0), per.get(r, {}).get('duplicates', 0),
              per.get(r, {}).get('at_base', 0), fmt(per.get(r, {}).get('task_ids', [])),
              fmt(mi['distance_travelled'].get(r), 2)] for r in robots]) + '\n')
        lines.append('"Tasks completed" counts a completion wherever it was recorded (any agent\'s '
                     'taskstatus, credited to the owner). "Reached BASE" is what the monitor counts and '
                     'logs ("Completed per robot"): a completion counts there only once its report '
                     'arrived on /BASE/in/taskstatus, so a robot whose report was lost, still queued, or '
                     'arrived after the verdict shows fewer there.\n')
    tasks = co.get('tasks') or []
    if tasks:
        def when(t, is_bound):   # a late recorder's first records may be old news: bounds
            return ('≤ ' if is_bound else '') + fmt(t, 2)
        lines.append(md_table(['task', 'first completed by', 'at [s]', 'reached BASE from', 'at [s]',
                               'delay [s]'],
                              [[t['task'], fmt(t['done_by']), when(t['done_t'], t.get('done_bound')),
                                fmt(t['base_by']), when(t['base_t'], t.get('base_bound')), delay_cell(t)]
                               for t in tasks]) + '\n')
    if mi.get('decisions') is not None:
        lines.append('Decisions ("assigned" reports): %s.\n' % fmt(mi['decisions']))
    return lines


def summary_conflicts(m, test):
    """The summary's conflicts table: ours beside the thesis's for ``test`` (8.4)."""
    c = m['conflicts']
    return md_table(['thesis 8.4', 'ours', 'thesis%s' % (' (Test %s)' % test[-1] if test else '')],
                    [['conflicts', fmt(c['count']), fmt(THESIS_CONFLICTS.get(test))],
                     ['wrong winners', fmt(c['wrong_winners']), fmt(THESIS_WRONG_WINNERS.get(test))]]) + '\n'


def summary_packets(m):
    """The summary's packet sizes and Trust rate beside the thesis's (8.5)."""
    types = (m.get('packets') or {}).get('types') or {}
    rows = [[MESSAGE_LABELS.get(n, n) + ' size [B]', fmt((types.get(n) or {}).get('mean_bytes'), 1), fmt(b)]
            for n, b in THESIS_PACKET_BYTES.items()]
    rows.append(['Trust per link [bit/s] (thesis: at 0.5 Hz)', fmt(m.get('trust_bps_per_agent'), 1),
                 fmt(THESIS_TRUST_BPS, 1)])
    return md_table(['thesis 8.5', 'ours', 'thesis'], rows) + '\n'


def summary_lines(m):
    """The paragraph and tables at the top of report.md."""
    cfg = m.get('config') or {}
    test = thesis_test(cfg)
    v = m['verdict']
    co = m.get('completions') or {}
    lines = ['## Summary\n']
    if cfg.get('present'):
        what = ('Thesis Test %s (min dist %s m, max dist %s m, max %s bit/s, loss %s at max dist)'
                % (test[-1], fmt(cfg.get('min_dist')), fmt(cfg.get('max_dist')), fmt(cfg.get('max_bps')),
                   fmt(cfg.get('max_loss'))) if test else
                'Channel %s (min dist %s m, max dist %s m, max %s bit/s)'
                % (fmt(cfg.get('channel')), fmt(cfg.get('min_dist')), fmt(cfg.get('max_dist')),
                   fmt(cfg.get('max_bps'))))
        what += ' with %d AUVs and BASE, seed %s, mission `%s`' % (
            robot_count(m), fmt(cfg.get('seed')), os.path.basename(str(cfg.get('mission') or '')) or DASH)
    else:
        what = 'Run `%s` (configuration unknown)' % m['bag']
    verdict = ('**%s**' % v['text']) if v['text'] else 'no verdict recorded (run cut off?)'
    text = '%s: %s.' % (what, verdict)
    done, base = co.get('last_done'), co.get('last_at_base')
    if done:
        text += (' %s distinct tasks were completed%s; the last task was done at %s s sim'
                 % (fmt(co.get('tasks_completed')),
                    ' (%d of them twice or more)' % len(co['duplicated_tasks']) if co.get('duplicated_tasks') else '',
                    fmt(done['t'], 2)))
        if base:
            text += (' and BASE learnt of the last completion at %s s, %s s later: the channel\'s delay '
                     'on the news, not work' % (fmt(base['t'], 2), fmt(co['gap'], 2)))
        text += '.'
    text += (' Below, our numbers beside the thesis\'s for Test %s; the thesis reports one run per '
             'test, and this is one run (one seed).' % test[-1] if test else
             ' Below, our numbers beside the thesis\'s (its conflicts are per test, so none apply here).')
    lines.append(text + '\n')
    lines.append(summary_conflicts(m, test))
    lines.append(summary_packets(m))
    return lines


def pagerank_lines(m):
    """The text and table under pagerank.png."""
    ref = m.get('pagerank_reference') or {}
    own, central = m.get('pagerank_final') or {}, ref.get('centralised_final') or {}
    lines = ['Solid: each agent\'s own PageRank (/<agent>/MyPagerank), computed from the trust tables '
             'that reached it over the channel. Dotted, same colour: the centralised PageRank '
             '(networkx, d = %s) of the latest trust table of every agent, as an observer who sees '
             'every table at once would compute it; those sum to 1 at every time. The own values need '
             'not sum to 1: each agent iterates on its own, partly stale and partly missing set of '
             'tables (no two agents see the same graph), a table that does not arrive within the '
             'table timeout contributes nothing, so a cut-off agent falls to the floor (1-d)/N = %s '
             '(N = %s agents), while tables that arrive late keep old ranks alive.\n'
             % (fmt(ref.get('damping')), fmt(ref.get('floor'), 4), fmt(ref.get('agents')))]
    if own or central:
        agents = list(own) + [a for a in central if a not in own]
        rows = [[a, fmt(own.get(a), 4), fmt(central.get(a), 4)] for a in agents]
        rows.append(['sum', fmt(sum(own.values()), 4) if own else DASH,
                     fmt(sum(central.values()), 4) if central else DASH])
        lines.append(md_table(['agent', 'last own PageRank', 'last centralised'], rows) + '\n')
    return lines


def utility_lines(m):
    """The text under task_utility.png: what was capped."""
    cap = m.get('task_utility_cap') or {}
    if cap.get('cap') is None:
        return []
    text = ('Task utility = effective value / travel distance (thesis Definition 3) of the task a '
            'robot executes, 0 when idle. It grows as 1/distance while the robot closes on its '
            'waypoint, so just before arrival it spikes (an artefact of the definition, not a better '
            'task). The figure is capped at **%s 1/m**: ' % fmt(cap['cap']))
    if cap.get('above'):
        text += ('%d sample%s above it (%s; largest %s 1/m), drawn at the cap as triangles.'
                 % (cap['above'], ' was' if cap['above'] == 1 else 's were',
                    ', '.join('%s %d' % kv for kv in cap['above_by'].items()), fmt(cap['max'], 2)))
    else:
        text += 'no sample was above it.'
    return [text + '\n']


def delay_cell(t):
    """A task's delay to BASE; a lower bound when only its completion time is a bound, unknown
    when its arrival at BASE is one too."""
    if t['delay'] is None or t.get('base_bound'):
        return DASH
    return ('≥ ' if t.get('done_bound') else '') + fmt(t['delay'], 2)


def causes_cells(causes):
    """The three drop-cause cells, dashes when the bag does not carry them."""
    if not causes:
        return [DASH] * 3
    return [causes['dropped_loss'], causes['dropped_range'], causes['dropped_queue']]


def causes_note(m):
    dc = m.get('drop_causes') or {}
    if dc.get('total') is None and m.get('links'):
        return ('Drops by cause are dashes: this bag\'s /channel/stats does not carry them (recorded '
                'before LinkStats had dropped_loss/_range/_queue, or by a globalsync that did not fill '
                'them, so they do not add up to dropped).')
    return ('Drops by cause: lost (random) = the loss draw failed inside the band (probability rising '
            'from 0 at min_dist to max_loss at max_dist); out of range = no bit rate when the message '
            'would start (at or beyond max_dist, or a position not known yet); queue full = offered to a '
            'link already holding max_queue messages (drop-tail).')


def fault_lines(m):
    """The faults of the run (issue 12, /scenario/faults), marked as bands on every figure."""
    spans = m.get('faults') or []
    if not spans:
        return []
    total = (m.get('drop_causes') or {}).get('total') or {}
    rows = [[s['index'], s['kind'], s['subject'], fmt(s['start']), fmt(s['end']) if s['end'] is not None else 'end of run']
            for s in spans]
    return ['## Faults\n', md_table(['#', 'kind', 'subject', 'from [s]', 'to [s]'], rows) + '\n',
            'Each fault is a shaded band on every time-series figure. Messages the faults dropped '
            '(dropped_fault: lost robot, blackout, extra loss): %s.\n' % fmt(total.get('dropped_fault', 0))]


def render_report(m):
    """report.md text from a metrics dict (see ``analysis.pipeline`` for its schema)."""
    md = ['# %s\n' % title(m)]
    md.extend(summary_lines(m))
    md.append('Bag: `%s`%s. Duration %s s, %d messages. %s\n'
              % (m['source'], ' (run stopped early: read from a reindexed copy)' if m['reindexed'] else '',
                 fmt(m['duration']), m['messages'], time_base(m)))

    md.append('## Configuration\n')
    cfg = m['config']
    if cfg.get('present'):
        md.append(md_table(['setting', 'value'],
                           [[_CONFIG_LABELS.get(k, k), fmt(cfg.get(k))] for k in CONFIG_KEYS]) + '\n')
    else:
        md.append('_No /scenario message in the bag; configuration unknown._\n')
    md.append('Agents seen in the bag: %s; robots: %s.\n' % (fmt(m['agents']), fmt(m['robots'])))

    md.extend(fault_lines(m))
    md.append('## Monitor verdict\n')
    v = m['verdict']
    if v['text'] is None:
        md.append('_No /BASE/mission_status message (run cut off before the verdict?)._\n')
    else:
        md.append('**%s** (published at %s s)\n' % (fmt(v['text']), fmt(v['time'], 2)))
        md.append('The monitor\'s mission time is when the last task\'s first completion reached BASE; '
                  'it is the second of the two events in [Mission](#mission), where the gap to the '
                  'first is named.\n')

    figs = m['figures']
    md.append('## PageRank over time\n')
    _figure(md, 'PageRank over time', figs.get('pagerank'), 'No MyPagerank messages recorded.')
    md.extend(pagerank_lines(m))
    md.append('## Individual task utility over time\n')
    _figure(md, 'Individual task utility over time', figs.get('task_utility'),
            'No task_utility messages recorded.')
    md.extend(utility_lines(m))
    md.append('## Distance to nearest neighbour over time\n')
    md.append('Resampled every %s s using each robot\'s latest pose at or before the grid time. A '
              'robot\'s line is its distance to the nearest other robot (as thesis figures 20 and 34); '
              'the BASE line (black) is BASE\'s distance to its nearest robot, from BASE\'s own state '
              'messages. Lines that coincide (two robots that are each other\'s nearest) differ in '
              'style and markers.\n'
              % fmt(m['nearest_neighbour_dt']))
    _figure(md, 'Distance to nearest neighbour over time', figs.get('nearest_neighbour'),
            'Fewer than two robots with odometry.')
    md.append('## Trust\n')
    md.append('Outgoing normalised trust each agent gives the others (its /<agent>/TrustTable); '
              'an agent missing from a table counts as 0. A table is normalised to sum 1 before '
              'PageRank (7.3.2), so an agent in contact with one other agent only gives it all its '
              'trust: a lone contact shows as 1.0 however little was exchanged (a robot always also '
              'gives BASE its constant base trust, so for a robot the lone entry is BASE).\n')
    if not figs.get('trust'):
        md.append('_No TrustTable messages recorded._\n')
    for agent, fname in figs.get('trust', {}).items():
        md.append('### %s\n' % agent)
        _figure(md, '%s trust' % agent, fname, '')

    c = m['conflicts']
    md.append('## Conflicts and wrong winners (thesis 8.4)\n')
    md.append(md_table(['conflicts', 'wrong winners', 'by final decision', 'tasks with a conflict',
                        'of them never completed at BASE', 'conflict records', 'same-owner records'],
                       [[c['count'], c['wrong_winners'], c.get('wrong_winners_final'), c.get('conflicted_tasks'),
                         c.get('unfinished_conflicted_tasks'), c['records'], c['same_owner_records']]]) + '\n')
    md.append('As thesis 8.4 counts them. A conflict is one overturn event: a decision replaced by a '
              'decision with a different owner on higher PageRank, identified by both decisions '
              '(decider, owner, stamp); copies logged at several agents count once, the same pair '
              'overturned again in a later round counts again. A wrong winner is a task that ended '
              '(first completion accepted at BASE) with a robot whose bid was below that of a robot '
              'it competed with in the task\'s conflicts, comparing the bids the two decisions were '
              'made on, in their latest event. A conflicted task BASE never saw completed is not '
              'counted as a wrong winner. "By final decision" compares instead the bid of the decision '
              'the final owner\'s own table held when it completed the task.\n')
    if c['rows']:
        md.append(md_table(['task', 'winner', 'by', 'winner bid', 'loser', 'by', 'loser bid',
                            'logged at', 'first at [s]'],
                           [[r['task'], r['winner'], r['winner_decider'], fmt(r['winner_bid'], 4),
                             r['loser'], r['loser_decider'], fmt(r['loser_bid'], 4),
                             fmt(r['logged_at']), fmt(r['first_time'])] for r in c['rows']]) + '\n')
    if c.get('tasks'):
        md.append(md_table(['task', 'ended with', 'conflicts', 'bids compared (ended with vs other)', 'wrong winner',
                            'final decision bid', 'wrong by it'],
                           [[t['task'], t['final_owner'] or 'not completed at BASE', t['events'],
                             '; '.join('%s vs %s %s' % (fmt(b['final_bid'], 4), b['robot'], fmt(b['robot_bid'], 4))
                                       for b in t['beaten']) or DASH,
                             fmt(t['wrong']), fmt(t.get('ended_bid'), 4), fmt(t.get('wrong_final'))]
                            for t in c['tasks']]) + '\n')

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
                  'i.e. what one agent\'s stream costs one link. %s %s\n'
                  % (p['stats_messages'], fmt(p['duration']), PACKET_FORMAT_NOTE,
                     BPS_ALL_LINKS_NOTE % (' = %s bit/s' % fmt(m['config'].get('max_bps'))
                                           if m['config'].get('max_bps') is not None else '')))
        type_causes = (m.get('drop_causes') or {}).get('types') or {}
        md.append(md_table(['message', 'topic', 'size [B]', 'basis', 'offered', 'delivered', 'dropped']
                           + DROP_CAUSE_HEADERS +
                           ['bps offered (all links)', 'bps delivered (all links)', 'bps per link',
                            'bps per sender'],
                           [[MESSAGE_LABELS.get(name, name), r['topic'], fmt(r['mean_bytes'], 1), fmt(r['basis']),
                             r['offered_msgs'], r['delivered_msgs'], r['dropped_msgs']]
                            + causes_cells(type_causes.get(name)) +
                            [fmt(r['bps_offered'], 1), fmt(r['bps_delivered'], 1), fmt(r['bps_per_link'], 1),
                             fmt(r['bps_per_sender'], 1)] for name, r in p['types'].items()]) + '\n')
        md.append(causes_note(m) + '\n')
    else:
        md.append('_No /channel/stats messages recorded._\n')

    md.append('## Mission\n')
    md.extend(mission_events(m))
    md.extend(completion_lines(m))

    md.append('## Links: delivered, dropped and latency\n')
    if m['links']:
        link_causes = {(src, dst): c for src, dst, c in (m.get('drop_causes') or {}).get('links', [])}
        md.append(md_table(['src', 'dst', 'offered', 'delivered', 'dropped'] + DROP_CAUSE_HEADERS +
                           ['drop rate', 'delivered [B]', 'dropped [B]', 'mean latency [s]', 'max latency [s]',
                            'queue'],
                           [[r['src'], r['dst'], r['offered_msgs'], r['delivered_msgs'], r['dropped_msgs']]
                            + causes_cells(link_causes.get((r['src'], r['dst']))) +
                            [fmt(r['drop_rate']), r['delivered_bytes'], r['dropped_bytes'],
                             fmt(r['mean_latency']), fmt(r['max_latency']), r['queue_length']]
                            for r in m['links']]) + '\n')
        md.append(causes_note(m) + '\n')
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
                       [[MESSAGE_LABELS.get(n, n)] + [fmt(_get(results[t], 'packets', 'types', n, 'mean_bytes'), 1)
                                                        for t in tests]
                        + [fmt(THESIS_PACKET_BYTES.get(n))] for n in names]) + '\n')

    md.append('## Trust channel use per agent [bit/s] (8.5: 30 B at 0.5 Hz)\n')
    md.append('Ours: mean over links of 8 x offered Trust bytes / duration (one agent\'s stream on '
              'one link).\n')
    md.append(md_table(['test', 'trust bps per agent', 'thesis'],
                       [[t, fmt(_get(results[t], 'trust_bps_per_agent'), 1), fmt(THESIS_TRUST_BPS, 1)]
                        for t in tests]) + '\n')

    md.append('## Mission\n')
    md.append('Sim time since the clock started. "Last task done": the last task\'s first completion '
              'anywhere; "reached BASE": its arrival at BASE, the monitor\'s mission time; the gap is '
              'the channel\'s delay on the news. Tasks per robot count each robot that completed a '
              'task, so they sum to more than the tasks completed when a task was done twice.\n')
    rows = []
    for t in tests:
        per_robot = _get(results[t], 'completions', 'per_robot') or {}
        dup = _get(results[t], 'completions', 'duplicated_tasks')
        rows.append([t, fmt(_get(results[t], 'verdict', 'text')),
                     fmt(_get(results[t], 'completions', 'last_done', 't'), 2),
                     fmt(_get(results[t], 'completions', 'last_at_base', 't'), 2),
                     fmt(_get(results[t], 'completions', 'gap'), 2),
                     fmt(_get(results[t], 'completions', 'tasks_completed')),
                     fmt(len(dup) if dup is not None else None),
                     ', '.join('%s %d' % (r, p['completed']) for r, p in per_robot.items()) or DASH])
    md.append(md_table(['test', 'verdict', 'last task done [s]', 'reached BASE [s]', 'gap [s]',
                        'tasks completed', 'done twice', 'tasks per robot'], rows) + '\n')
    return '\n'.join(md)


def write_summary(results_dir, out_path, tests=TESTS):
    """Read results_dir/test1..test4/metrics.json and write the summary Markdown; returns it."""
    text = render_summary(load_results(results_dir, tests))
    d = os.path.dirname(os.path.abspath(out_path))
    os.makedirs(d, exist_ok=True)
    with open(out_path, 'w') as f:
        f.write(text)
    return text
