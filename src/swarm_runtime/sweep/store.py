"""OUT on the client: the lock, the package's commit, seed folders written atomically, resume.

A seed folder OUT/<layout>/seed<N>/ is written aside (OUT/.../.seed<N>.partial-<pid>/) and
renamed into place, so a folder under its own name is always complete; its sweep.json (written
last) holds the configuration hash (spec.config_hash, the commit included) and the run's
status. A rerun skips a seed whose folder has the same hash and a verdict (status 0 or 1).
"""
import fcntl
import hashlib
import json
import os
import shutil
import subprocess

from swarm_runtime.launch_args import package_dir

LOCK = '.sweep.lock'
RECORD = 'sweep.json'
_commit = None


class LockedError(RuntimeError):
    """OUT is in use by another sweep; str() is the line to print."""


def lock(out):
    """Hold OUT/.sweep.lock for this process (fcntl); LockedError if another sweep holds it."""
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, LOCK)
    f = open(path, 'a+')
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        raise LockedError('out:=%s is in use by another sweep (lock %s held)' % (out, path))
    f.seek(0)
    f.truncate()
    f.write('%d\n' % os.getpid())
    f.flush()
    return f


def commit():
    """git rev-parse HEAD of the package, else a hash of its source files (once per process)."""
    global _commit
    if _commit is None:
        root = package_dir()
        try:
            _commit = subprocess.run(['git', '-C', root, 'rev-parse', 'HEAD'], capture_output=True, text=True,
                                     check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            _commit = ''
        if not _commit:
            h = hashlib.sha256()
            for top in ('src', 'analysis', 'config', 'launch', 'msg'):
                for folder, dirs, files in os.walk(os.path.join(root, top)):
                    dirs[:] = sorted(d for d in dirs if d != '__pycache__')
                    for name in sorted(files):
                        with open(os.path.join(folder, name), 'rb') as f:
                            h.update(name.encode() + b'\0' + f.read())
            _commit = 'src-' + h.hexdigest()
    return _commit


def record(folder):
    """The sweep.json of a seed folder, or None."""
    try:
        with open(os.path.join(folder, RECORD)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def is_done(folder, config_hash):
    """True when the folder holds a complete run of this configuration (hash, status 0 or 1)."""
    r = record(folder)
    return bool(r) and r.get('hash') == config_hash and r.get('status') in (0, 1) and not r.get('analysis_error')


def write_seed(out, task, result, config_hash):
    """Write one seed's folder atomically: files aside, sweep.json last, then rename into place.
    The scratch path the worker used is replaced by the final folder in the text files."""
    final = os.path.join(out, task['folder'])
    parent = os.path.dirname(final)
    os.makedirs(parent, exist_ok=True)
    aside = os.path.join(parent, '.%s.partial-%d' % (os.path.basename(final), os.getpid()))
    shutil.rmtree(aside, ignore_errors=True)
    os.makedirs(aside)
    work = (result.get('workdir') or '').encode()
    for name, data in result['files'].items():
        if work and not name.endswith(('.bag', '.png')):
            data = data.replace(work, final.encode())
        with open(os.path.join(aside, name), 'wb') as f:
            f.write(data)
    rec = {k: result.get(k) for k in ('seed', 'status', 'verdict', 'mission_time', 'wall_s', 'analysis_error',
                                      'error', 'timeout')}
    rec.update(hash=config_hash, point=task['point'], test=task['test'], commit=commit())
    with open(os.path.join(aside, RECORD), 'w') as f:
        json.dump(rec, f, indent=1, sort_keys=True)
    old = None
    if os.path.exists(final):
        old = os.path.join(parent, '.%s.old-%d' % (os.path.basename(final), os.getpid()))
        os.rename(final, old)
    os.rename(aside, final)
    if old:
        shutil.rmtree(old, ignore_errors=True)
    return rec


def clean_partials(out, tasks):
    """Remove what a killed client left aside in the tasks' folders (never a complete seed folder)."""
    for parent in sorted({os.path.dirname(os.path.join(out, t['folder'])) for t in tasks}):
        try:
            names = os.listdir(parent)
        except OSError:
            continue
        for d in names:
            if d.startswith('.seed') and ('.partial-' in d or '.old-' in d):
                shutil.rmtree(os.path.join(parent, d), ignore_errors=True)


def write_seeds_json(out, sweep):
    """OUT/<layout>/seeds.json per (point, test), as ``batch seeds:=`` writes it."""
    for point, info in sweep.points.items():
        for test in info['tests']:
            folder = os.path.join(out, sweep.settings['layout'].format(point=point, test=test))
            seeds = [record(os.path.join(folder, 'seed%d' % s)) for s in info['seeds']]
            seeds = [{k: r.get(k) for k in ('seed', 'status', 'verdict', 'mission_time', 'wall_s', 'analysis_error')}
                     for r in seeds if r]
            if os.path.isdir(folder):
                with open(os.path.join(folder, 'seeds.json'), 'w') as f:
                    json.dump({'args': info['args'][test], 'seeds': seeds}, f, indent=1, sort_keys=True)
