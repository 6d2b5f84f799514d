#!/usr/bin/env python3
"""Benchmark of the live layouts: layout:=node (a process per node) against layout:=agent (a
process per agent), through run_scenario. Prints numbers, asserts nothing.

Each run is one `run_scenario ... layout:=L` with no bag and no time limit, watched from here (it
ends at --duration unverified, so its exit status is 1; anything else is a failed run):
* the real-time factor: the clock's `clock: reached duration ... (real-time factor F)` line, or
  its last `progress: sim T s, real-time factor F, ...` line (both are sim s / wall s since sim
  time started, the clock's own figure);
* CPU s: user + system of every process of the run (run_scenario, roslaunch, the master, every
  node; read from /proc) from the clock's start line to its end line, so start-up and teardown
  are left out; per sim s as well;
* memory: the largest sum over those processes of RSS (counts shared pages once per process)
  and of PSS (shares them out; /proc/<pid>/smaps_rollup), and PSS per agent: the total over
  the N + 1 agents (robots and BASE), global nodes and master included.

Modes (source build/setup.bash first; one live run at a time):
  bench/bench_layout.py [--agents 3] [--channel test2] [--step 0.05] [--speeds 5,10,15,20,30,40]
      [--duration 60]
    For each layout, speeds in increasing order until one is not held (achieved < 0.95 x
    speed): the highest speed held, CPU s and memory at each.
  bench/bench_layout.py --agents 50 --channel test4 --speed 1 --duration 180 [--layout agent]
    One run (the scale gate: the last progress line's real-time factor >= 0.95, memory
    <= 100 MB per agent). Prints the last progress line, its real-time factor and memory per agent.
  bench/bench_layout.py --cost 3,10,20 --duration 60 [--speed 1] [--json live.json]
    CPU s per sim s against N in both layouts; --json writes {"node": {N: cpu}, "agent": {...}}
    for bench/bench_scale.py --live.
Common: --nice N (default 10: the runs are niced), --logs DIR (each run's console output),
--profile (py-spy record of globalsync's, robot1's and BASE's agent process for 15 s from a
quarter of the run; needs py-spy, on PyPI).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time

RUNNER = [sys.executable, '-m', 'swarm_runtime.programs.run_scenario']
TICK = os.sysconf('SC_CLK_TCK')
PAGE_KB = os.sysconf('SC_PAGE_SIZE') / 1024.0

READY = re.compile(r'clock: (\d+) nodes ready')
PROGRESS = re.compile(r'progress: sim ([\d.]+) s, real-time factor ([\d.]+)')
END = re.compile(r'clock: reached duration ([\d.]+) s sim in ([\d.]+) s wall \(real-time factor ([\d.]+)\)')
VERDICT = re.compile(r'monitor: MISSION')


# -- /proc ------------------------------------------------------------------------------------

def _stat(pid):
    """(ppid, cpu s, rss kB) of a process, or None if it is gone."""
    try:
        with open('/proc/%d/stat' % pid) as f:
            text = f.read()
    except OSError:
        return None
    fields = text[text.rindex(')') + 2:].split()
    return int(fields[1]), (int(fields[11]) + int(fields[12])) / TICK, int(fields[21]) * PAGE_KB


def _pss_kb(pid):
    try:
        with open('/proc/%d/smaps_rollup' % pid) as f:
            for line in f:
                if line.startswith('Pss:'):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def _cmdline(pid):
    try:
        with open('/proc/%d/cmdline' % pid, 'rb') as f:
            return f.read().decode('utf-8', 'replace').split('\0')
    except OSError:
        return []


def role(pid):
    """What a process of the run is: roslaunch's log name without its number ('globalsync',
    'robot1-agent', 'BASE-monitor'), else the program (rosmaster, rosout, run_scenario)."""
    args = _cmdline(pid)
    for arg in args:
        if arg.startswith('__log:='):
            return re.sub(r'-\d+\.log$', '', os.path.basename(arg))
    for arg in args[:3]:
        if arg and not arg.startswith('-') and 'python' not in os.path.basename(arg):
            return os.path.basename(arg)
    return '?'


def tree(root):
    """{pid: (cpu s, rss kB)} of ``root`` and every descendant alive now."""
    stats = {}
    for name in os.listdir('/proc'):
        if name.isdigit():
            st = _stat(int(name))
            if st:
                stats[int(name)] = st
    children = {}
    for pid, (ppid, _, _) in stats.items():
        children.setdefault(ppid, []).append(pid)
    out, todo = {}, [root]
    while todo:
        pid = todo.pop()
        if pid in stats:
            out[pid] = stats[pid][1:]
            todo.extend(children.get(pid, ()))
    return out


class Watch(object):
    """Samples the run's processes: latest CPU per pid, CPU snapshots at marks, peak memory."""

    def __init__(self, root, period=1.0):
        self.root, self.period = root, period
        self.cpu = {}          # pid -> latest cpu s
        self.roles = {}        # pid -> role(pid)
        self.marks = {}        # name -> {pid: cpu s}
        self.rss_peak = self.pss_peak = 0.0
        self.agent_pss = []    # PSS MB of each agent process (layout:=agent), at the last memory sample
        self.processes = 0
        self.lock = threading.Lock()
        self.done = threading.Event()
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def sample(self, memory=False):
        now = tree(self.root)
        with self.lock:
            for pid, (cpu, _) in now.items():
                self.cpu[pid] = cpu
                if pid not in self.roles:
                    self.roles[pid] = role(pid)
            if memory:
                rss = sum(r for _, r in now.values()) / 1024.0
                pss = sum(_pss_kb(p) for p in now) / 1024.0
                self.rss_peak, self.pss_peak = max(self.rss_peak, rss), max(self.pss_peak, pss)
                self.processes = max(self.processes, len(now))
                agents = [p for p in now if '__name:=agent' in _cmdline(p)]
                if agents:
                    self.agent_pss = [_pss_kb(p) / 1024.0 for p in agents]
        return now

    def mark(self, name):
        self.sample(memory=True)
        with self.lock:
            self.marks[name] = dict(self.cpu)

    def loop(self):
        n = 0
        while not self.done.wait(self.period):
            self.sample(memory=(n % 5 == 0))
            n += 1

    def cpu_between(self, a, b):
        start, end = self.marks.get(a, {}), self.marks.get(b)
        if end is None:
            return float('nan')
        return sum(cpu - start.get(pid, 0.0) for pid, cpu in end.items())


    def cpu_by_role(self, a, b):
        """{role: cpu s between marks a and b}, robots' processes summed as 'robot*-<node>'."""
        start, end = self.marks.get(a, {}), self.marks.get(b) or {}
        out = {}
        for pid, cpu in end.items():
            name = re.sub(r'^robot\d+-', 'robot*-', self.roles.get(pid, '?'))
            out[name] = out.get(name, 0.0) + cpu - start.get(pid, 0.0)
        return out


def agent_pids(root, name):
    """Pids of the run's processes whose role (below) is ``name`` ('globalsync', 'robot1-agent')."""
    return [pid for pid in tree(root) if role(pid) == name]


def py_spy_profile(pid, seconds=15, top=12):
    """Where process ``pid`` spends its CPU: ``py-spy record`` for ``seconds`` (active threads
    only), summed as the top functions by own samples and by inclusive samples."""
    exe = shutil.which('py-spy')
    if not exe:
        return 'py-spy not installed (pip install py-spy)'
    raw = '/tmp/bench_layout_%d.txt' % pid
    proc = subprocess.run([exe, 'record', '--pid', str(pid), '--duration', str(seconds), '--rate', '100',
                           '--nonblocking', '--format', 'raw', '--output', raw],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                          timeout=seconds + 60)
    own, incl, total = {}, {}, 0
    try:
        with open(raw) as f:
            for line in f:
                stack, _, count = line.rstrip('\n').rpartition(' ')
                if not stack or not count.isdigit():
                    continue
                frames = [re.sub(r':\d+\)$', ')', fr) for fr in stack.split(';')]
                n = int(count)
                total += n
                own[frames[-1]] = own.get(frames[-1], 0) + n
                for fr in set(frames):
                    incl[fr] = incl.get(fr, 0) + n
        os.unlink(raw)
    except OSError:
        return proc.stdout
    if not total:
        return 'no samples'
    lines = ['%d samples at 100 Hz over %d s (active threads): %.0f %% of one core' % (
        total, seconds, 100.0 * total / (100 * seconds))]
    for title, table in (('own', own), ('inclusive', incl)):
        lines.append('  top by %s samples:' % title)
        for fr, n in sorted(table.items(), key=lambda kv: -kv[1])[:top]:
            lines.append('    %5.1f %%  %s' % (100.0 * n / total, fr))
    return '\n'.join(lines)


# -- one run ----------------------------------------------------------------------------------

def run(layout, agents, channel, speed, duration, step, nice=10, logs=None, profile=False):
    argv = RUNNER + ['layout:=%s' % layout, 'agents:=%d' % agents,
            'channel:=%s' % channel, 'speed:=%g' % speed, 'duration:=%g' % duration,
            'step:=%g' % step, 'time_limit:=0']
    t0 = time.time()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True, bufsize=1,
                            preexec_fn=(lambda: os.nice(nice)) if nice else None)
    watch = Watch(proc.pid)
    out = {'layout': layout, 'agents': agents, 'speed': speed, 'progress': None, 'rtf': None,
           'sim': None, 'end': None, 'ready_wall': None}
    lines = []
    profiled, profilers = [], []
    for line in proc.stdout:
        lines.append(line)
        if READY.search(line):
            watch.mark('ready')
            out['ready_wall'] = time.time() - t0
        m = PROGRESS.search(line)
        if m:
            watch.mark('progress')
            out['progress'] = line.strip()
            out['sim'], out['rtf'] = float(m.group(1)), float(m.group(2))
            if profile and not profilers and out['sim'] >= duration / 4:
                for who in ('globalsync', 'robot1-agent', 'BASE-agent'):
                    for pid in agent_pids(proc.pid, who):
                        thread = threading.Thread(target=lambda w=who, p=pid: profiled.append(
                            '--- py-spy of %s (pid %d): %s' % (w, p, py_spy_profile(p))), daemon=True)
                        thread.start()
                        profilers.append(thread)
        m = END.search(line)
        if m or VERDICT.search(line):
            if 'end' not in watch.marks:
                watch.mark('end')
            if m:
                out['end'] = line.strip()
                out['end_sim'], out['end_rtf'] = float(m.group(1)), float(m.group(3))
    proc.wait()
    watch.done.set()
    for thread in profilers:
        thread.join()
    out['status'] = proc.returncode
    out['wall'] = time.time() - t0
    # Steady part: clock start -> its end line (else -> the last progress line).
    last = 'end' if 'end' in watch.marks else 'progress'
    sim = out.get('end_sim') if last == 'end' and out.get('end_sim') else out['sim']
    out['cpu'] = watch.cpu_between('ready', last)
    out['cpu_per_sim_s'] = out['cpu'] / sim if sim else float('nan')
    out['cpu_by_role'] = {k: v / sim for k, v in watch.cpu_by_role('ready', last).items()} if sim else {}
    out['achieved'] = out.get('end_rtf', out['rtf'])
    out['rss_mb'], out['pss_mb'], out['processes'] = watch.rss_peak, watch.pss_peak, watch.processes
    out['pss_per_agent_mb'] = watch.pss_peak / (agents + 1)
    out['agent_process_pss_mb'] = (sum(watch.agent_pss) / len(watch.agent_pss)) if watch.agent_pss else None
    if logs:
        path = os.path.join(logs, 'bench_layout_%s_%d_%g.log' % (layout, agents, speed))
        with open(path, 'w') as f:
            f.writelines(lines)
        out['log'] = path
    out['profile'] = '\n'.join(profiled)
    return out


def fmt(x, spec='%.2f'):
    return '-' if x is None or x != x else spec % x


HEADER = '%-6s %6s %6s %8s %8s %8s %9s %9s %10s %9s %6s' % (
    'layout', 'agents', 'speed', 'achieved', 'cpu_s', 'cpu/sim', 'rss_MB', 'pss_MB', 'pss/agent', 'procs', 'exit')


def row(r):
    return '%-6s %6d %6g %8s %8s %8s %9s %9s %10s %9d %6s' % (
        r['layout'], r['agents'], r['speed'], fmt(r['achieved']), fmt(r['cpu'], '%.1f'),
        fmt(r['cpu_per_sim_s'], '%.3f'), fmt(r['rss_mb'], '%.0f'), fmt(r['pss_mb'], '%.0f'),
        fmt(r['pss_per_agent_mb'], '%.1f'), r['processes'], r['status'])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--agents', type=int, default=3)
    ap.add_argument('--channel', default='test2')
    ap.add_argument('--step', type=float, default=0.05)
    ap.add_argument('--duration', type=float, default=60.0, help='sim s per run')
    ap.add_argument('--speeds', default='5,10,15,20,30,40', help='speed sweep (default mode)')
    ap.add_argument('--speed', type=float, help='one run at this speed (the gate mode)')
    ap.add_argument('--layout', default='agent', choices=('node', 'agent'), help='layout of the one run')
    ap.add_argument('--layouts', default='node,agent', help='layouts of the sweeps')
    ap.add_argument('--cost', help='N,N,...: CPU s per sim s against N in both layouts')
    ap.add_argument('--json', help='--cost: write {"node": {N: cpu/sim s}, "agent": {...}} here')
    ap.add_argument('--nice', type=int, default=10)
    ap.add_argument('--logs', help='folder for each run\'s console output')
    ap.add_argument('--profile', action='store_true')
    a = ap.parse_args(argv)
    layouts = a.layouts.split(',')
    common = dict(channel=a.channel, duration=a.duration, step=a.step, nice=a.nice, logs=a.logs,
                  profile=a.profile)
    if a.cost:
        cost = {layout: {} for layout in layouts}
        print(HEADER)
        for n in [int(x) for x in a.cost.split(',')]:
            for layout in layouts:
                r = run(layout, n, speed=a.speed or 1.0, **common)
                print(row(r))
                sys.stdout.flush()
                cost[layout][n] = r['cpu_per_sim_s']
        if a.json:
            with open(a.json, 'w') as f:
                json.dump(cost, f, indent=1, sort_keys=True)
        return 0
    if a.speed is not None:
        r = run(a.layout, a.agents, speed=a.speed, **common)
        print(HEADER)
        print(row(r))
        print('last progress line: %s' % r['progress'])
        print('real-time factor (last progress line): %s   gate >= 0.95: %s' % (
            fmt(r['rtf']), 'met' if r['rtf'] is not None and r['rtf'] >= 0.95 else 'NOT met'))
        print('memory per agent (PSS of every process / %d agents): %.1f MB   gate <= 100 MB: %s' % (
            a.agents + 1, r['pss_per_agent_mb'], 'met' if r['pss_per_agent_mb'] <= 100 else 'NOT met'))
        print('CPU s per sim s by process: %s' % ', '.join(
            '%s %.3f' % kv for kv in sorted(r['cpu_by_role'].items(), key=lambda kv: -kv[1])[:8]))
        if r['agent_process_pss_mb']:
            print('one agent process alone: %.1f MB PSS on average' % r['agent_process_pss_mb'])
        if r['end']:
            print('end line: %s' % r['end'])
        print('(RSS sum %.0f MB over %d processes; start-up %.1f s wall; exit status %s)' % (
            r['rss_mb'], r['processes'], r['ready_wall'] or float('nan'), r['status']))
        if r['profile']:
            print('(with --profile: py-spy sampled during the run, so the figures above include it)')
            print(r['profile'])
        return 0
    print(HEADER)
    held = {}
    for layout in layouts:
        for speed in [float(x) for x in a.speeds.split(',')]:
            r = run(layout, a.agents, speed=speed, **common)
            print(row(r))
            sys.stdout.flush()
            if r['achieved'] is None or r['achieved'] < 0.95 * speed:
                break
            held[layout] = (speed, r['achieved'])
    for layout in layouts:
        speed, achieved = held.get(layout, (None, None))
        print('%s: highest speed held %s (achieved %s)' % (layout, fmt(speed, '%g'), fmt(achieved)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
