"""improved_table: the faithful mode, each improved-mode option alone and the `mode:=improved`
preset on Tests 1-4 with the batch runtime; then analysis.improved_table -> OUT/table.md.

usage: improved_table [seeds:=0-19] [out:=results/improved] [jobs:=1] [tests:="test1 test2 test3 test4"]
                      [configs:="faithful arbitration ... improved"] [option_seeds:=SEEDS]
                      [option_tests:=TESTS] [extra:=1]

Each argument may also come from the environment in upper case (SEEDS=0-4 CONFIGS="faithful
improved" TESTS=test1 improved_table; `make improved` sets SEEDS, OUT, JOBS and EXTRA); an
argument wins over the environment. option_seeds and option_tests are the seeds and tests of every
config but faithful and improved (fewer runs for single options). A config other than faithful and
improved is config/options/<config>.yaml. extra:=1 adds owner liveness with a lost robot (Test 2,
faithful and improved) and batteries that run flat during the mission (Test 1, drain 1 %/m,
faithful and with the battery option). Long (about an hour of CPU at 20 seeds); not in make test.
Needs a sourced workspace.

Run N of config C on test T lands in OUT/C/T/ (seeds.json, seed<N>/). Exit status: 0 the table
is written (an unverified seed is a result, not a failure), 2 a bad argument, else the table's.
"""
import os
import subprocess
import sys

from swarm_runtime.launch_args import package_dir

CONFIGS = 'faithful arbitration trust release seed autonomy battery reauction improved'
PRESETS = ('faithful', 'improved')   # modes by name; every other config is an options file
DEFAULTS = (('seeds', '0-19'), ('out', 'results/improved'), ('jobs', '1'),
            ('tests', 'test1 test2 test3 test4'), ('configs', CONFIGS),
            ('option_seeds', None), ('option_tests', None), ('extra', '0'))


def options(argv, environ):
    """The settings: name:=value arguments over the environment's NAME over the defaults;
    ValueError (the one line to print) for an unknown argument."""
    opts = {name: environ.get(name.upper()) or default for name, default in DEFAULTS}
    for token in argv:
        name, sep, value = token.partition(':=')
        if not sep or name not in opts:
            raise ValueError('%s: valid: %s (name:=value)' % (token, ', '.join(n for n, _ in DEFAULTS)))
        opts[name] = value
    opts['option_seeds'] = opts['option_seeds'] or opts['seeds']
    opts['option_tests'] = opts['option_tests'] or opts['tests']
    return opts


def mode_of(config):
    if config in PRESETS:
        return config
    return os.path.join(package_dir(), 'config', 'options', '%s.yaml' % config)


def batch(opts, test, seeds, out, *args):
    """One batch run over the seeds; its status is not checked (an unverified seed is a result)."""
    cmd = [sys.executable, '-m', 'swarm_runtime.batch', 'channel:=%s' % test, 'agents:=3', 'seeds:=%s' % seeds,
           'out:=%s' % out, 'jobs:=%s' % opts['jobs'], 'duration:=0', 'time_limit:=3000'] + list(args)
    env = dict(os.environ)
    env.setdefault('PYTHONHASHSEED', '0')   # as the batch runtime pins it (without re-executing)
    print('improved_table: %s' % ' '.join(cmd[2:]), flush=True)
    subprocess.call(cmd, env=env)


def run_all(opts):
    out = opts['out']
    for config in opts['configs'].split():
        preset = config in PRESETS
        seeds = opts['seeds'] if preset else opts['option_seeds']
        tests = opts['tests'] if preset else opts['option_tests']
        for test in tests.split():
            batch(opts, test, seeds, os.path.join(out, config, test), 'mode:=%s' % mode_of(config))
    if opts['extra'] == '1':
        faults = 'faults:=%s' % os.path.join(package_dir(), 'config', 'faults', 'lose_robot2.yaml')
        batch(opts, 'test2', opts['seeds'], os.path.join(out, 'faithful_recovery', 'test2'), 'recovery:=true', faults)
        batch(opts, 'test2', opts['seeds'], os.path.join(out, 'improved_recovery', 'test2'), 'recovery:=true', faults,
              'mode:=improved')
        for config in ('faithful', 'battery'):
            batch(opts, 'test1', opts['seeds'], os.path.join(out, 'lowbatt_%s' % config, 'test1'),
                  'mode:=%s' % mode_of(config), 'set:=/vehicle_simulator/battery_drain_per_metre=1.0')


def write_table(out):
    """analysis.improved_table over OUT, to the screen and OUT/table.md; its status."""
    import io
    from analysis import improved_table
    stdout, sys.stdout = sys.stdout, io.StringIO()
    try:
        status = improved_table.main([out])
        text = sys.stdout.getvalue()
    finally:
        sys.stdout = stdout
    sys.stdout.write(text)
    if status == 0:
        with open(os.path.join(out, 'table.md'), 'w') as f:
            f.write(text)
    return status


def main(argv=None):
    """improved_table's command line; returns the exit status (module docstring)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if any(a in ('-h', '--help') for a in argv):
        sys.stdout.write(__doc__)
        return 0
    try:
        opts = options(argv, os.environ)
    except ValueError as err:
        sys.stderr.write('improved_table: %s\n' % err)
        return 2
    run_all(opts)
    os.makedirs(opts['out'], exist_ok=True)
    return write_table(opts['out'])
