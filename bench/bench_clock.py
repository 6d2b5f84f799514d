#!/usr/bin/env python3
"""Benchmark: 10 simulated minutes of the 3-AUV Test 2 scenario at speed factors 1, 5 and 10.

Prints, per speed factor: wall time from start-up to end, sim seconds run, wall time of the
simulated part, CPU
time of every process of the scenario (user + system, from the runner's children), and the
achieved real-time factor (sim seconds / wall seconds of the simulated part).
Usage: bench/bench_clock.py [--sim-seconds 600] [--speeds 1 5 10] [--agents 3] [--channel test2]
Needs the workspace sourced (make bench does it). The runs end at the clock's duration before the
mission is verified, so their exit status is 1 (not verified); anything else is a failed run.
"""
import argparse
import os
import re
import resource
import subprocess
import sys
import time

RUNNER = [sys.executable, '-m', 'swarm_runtime.programs.run_scenario']


def run_once(speed, sim_seconds, agents, channel, log_dir):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    proc = subprocess.run(RUNNER + ['agents:=%d' % agents, 'channel:=%s' % channel,
                           'speed:=%g' % speed, 'duration:=%g' % sim_seconds,
                           # the mission must not end the run early: no mission monitor verdict
                           # before `duration` (the default mission takes longer than 10 min)
                           'time_limit:=0'],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    wall = time.time() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(os.path.join(log_dir, 'bench_speed%g.log' % speed), 'w') as f:
        f.write(proc.stdout)
    # The clock logs its progress as 'sim S s, real-time factor R'; the last line covers the run.
    found = re.findall(r'sim ([\d.]+) s, real-time factor ([\d.]+)', proc.stdout)
    end = re.search(r'reached duration ([\d.]+) s sim in ([\d.]+) s wall', proc.stdout)
    if end:
        sim, sim_wall = float(end.group(1)), float(end.group(2))
    elif found:
        sim, rtf = float(found[-1][0]), float(found[-1][1])
        sim_wall = sim / rtf
    else:
        sim, sim_wall = float('nan'), float('nan')
    return proc.returncode, wall, sim, sim_wall, cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--sim-seconds', type=float, default=600.0)
    ap.add_argument('--speeds', type=float, nargs='+', default=[1.0, 5.0, 10.0])
    ap.add_argument('--agents', type=int, default=3)
    ap.add_argument('--channel', default='test2')
    ap.add_argument('--logs', default='/tmp', help='folder for each run\'s output')
    a = ap.parse_args()
    print('%-6s %10s %8s %12s %10s %8s %6s' % ('speed', 'wall_s', 'sim_s', 'sim_wall_s', 'cpu_s', 'rtf', 'exit'))
    for speed in a.speeds:
        code, wall, sim, sim_wall, cpu = run_once(speed, a.sim_seconds, a.agents, a.channel, a.logs)
        print('%-6g %10.1f %8.1f %12.1f %10.1f %8.2f %6d' % (speed, wall, sim, sim_wall, cpu,
                                                              sim / sim_wall, code))
        sys.stdout.flush()


if __name__ == '__main__':
    main()
