"""`make run` from a fresh shell (the workspace not sourced, nearly empty environment) with a
fault file: the variables are checked before setup where that needs no workspace, and the fault
file's entries after the workspace is sourced (scripts/experiment); the run ends with the
verdict's status and a report. Batch runtime, about 15 s wall a run."""
import os
import subprocess

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def make_run(tmp_path, *variables):
    env = {'PATH': '/usr/bin:/bin', 'HOME': os.environ.get('HOME', str(tmp_path))}
    return subprocess.run(['make', '-s', '-C', REPO, 'run', 'RUNTIME=batch', 'TEST=test1'] + list(variables),
                          env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          timeout=600, cwd=str(tmp_path))


def test_make_run_with_faults_and_recovery_from_a_fresh_shell_is_verified_with_a_report(tmp_path):
    out = tmp_path / 'on'
    proc = make_run(tmp_path, 'FAULTS=config/faults/lose_robot2.yaml', 'RECOVERY=true', 'OUT=%s' % out)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert 'MISSION VERIFIED: 24 tasks' in proc.stdout
    assert 'experiment: report at %s/report.md' % out in proc.stdout
    assert (out / 'report.md').is_file() and (out / 'metrics.json').is_file()


def test_make_run_with_faults_without_recovery_ends_unverified_with_status_1(tmp_path):
    out = tmp_path / 'off'
    proc = make_run(tmp_path, 'FAULTS=config/faults/lose_robot2.yaml', 'OUT=%s' % out)
    assert proc.returncode == 2   # make's status for a failed recipe
    assert 'MISSION NOT VERIFIED: 21 of 24 tasks after 3000.0 s' in proc.stdout, proc.stdout[-3000:]
    assert 'experiment: scenario ended with status 1' in proc.stdout
    assert (out / 'report.md').is_file()   # an unverified run is still analysed
    assert 'Error 1' in proc.stderr, proc.stderr[-2000:]   # the recipe's status: experiment's 1


def test_make_run_refuses_a_bad_fault_entry_after_sourcing_the_workspace(tmp_path):
    bad = tmp_path / 'faults.yaml'
    bad.write_text('faults:\n  - {lose: robot9, at: 100}\n')
    out = tmp_path / 'bad'
    proc = make_run(tmp_path, 'FAULTS=%s' % bad, 'OUT=%s' % out)
    assert proc.returncode == 2 and 'Error 2' in proc.stderr, proc.stderr[-2000:]
    lines = [l for l in proc.stderr.splitlines() if l.startswith('experiment: ')]
    assert len(lines) == 1 and "unknown robot 'robot9'" in lines[0] and 'faults:=' in lines[0], proc.stderr
    assert not out.exists()   # nothing run, nothing analysed
