"""Ctrl-C from Python: a long lcform.run or lcform.compare in a subprocess
stops after SIGINT with KeyboardInterrupt (the simulator polls for signals
between steps about every 50 ms; compare checks between episodes) before
its end, and leaves nothing written. Events and counts, not seconds: the
process ends killed by SIGINT (an uncaught KeyboardInterrupt); a run's
KeyboardInterrupt comes while the simulator runs (raised by its stop poll),
not once it has run to the end; a compare has done fewer episodes than its
suite holds. How soon the stop comes is a matter for benchmarks/."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import lcform

# How long the test waits for the process after SIGINT: a guard against a
# hang, not a measure of speed (the stop comes within 50 ms of steps or one
# episode; a run or compare that ignored it would end on its own within it,
# and then fail on the events below).
HANG_GUARD = 300  # [s]

# A run of 2e7 steps (tens of seconds to minutes) that records little. Its
# SIGINT handler says whether it ran inside _lcform.simulate (from the stop
# poll) or after it returned (the run not stopped, the signal handled late).
LONG_RUN = """
import signal, sys
import lcform
from lcform import _lcform
inside = [False]


def watch(frame, event, arg):
    if arg is _lcform.simulate:
        inside[0] = event == "c_call"


def on_sigint(signum, frame):
    print("inside the simulator:", inside[0], flush=True)
    raise KeyboardInterrupt


signal.signal(signal.SIGINT, on_sigint)
sys.setprofile(watch)
print("started", flush=True)
lcform.run(sys.argv[1], set={"world.target": None, "simulation.duration": 200000,
                             "simulation.record_every": 100000,
                             "leader.reference": {"type": "line", "speed": 0.1}})
print("finished", flush=True)
"""

# A suite of 400 episodes (about a minute) whose results would be written;
# it says how many episodes were done when the KeyboardInterrupt came.
COMPARE_EPISODES = 400
LONG_COMPARE = """
import lcform, sys
suite = '''
name: long
seed: 1
base_scenario: {base}
methods:
  - name: limit_cycle
    reference: {{type: limit_cycle, r_v: 0}}
families:
  - {{type: single_obstacle, seeds: {episodes}}}
'''
done = [0]


def progress(count, total):
    done[0] = count


print("started", flush=True)
try:
    lcform.compare(suite, jobs={jobs}, progress=progress).write("out_long", figures=False)
except KeyboardInterrupt:
    print("episodes done:", done[0], flush=True)
    raise
print("finished", flush=True)
"""


def interrupt(script, cwd, *args):
    """Runs `script`, sends SIGINT 0.3 s after it says it started; (returncode, stdout, stderr)."""
    env = dict(os.environ)
    package = os.path.dirname(os.path.dirname(os.path.abspath(lcform.__file__)))  # this lcform, from any folder
    env["PYTHONPATH"] = os.pathsep.join([package] + [p for p in [env.get("PYTHONPATH")] if p])
    proc = subprocess.Popen([sys.executable, "-c", script, *map(str, args)], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        if line != "started\n":
            proc.kill()
            pytest.fail(f"the script did not start: {proc.communicate()[1]}")
        time.sleep(0.3)
        assert proc.poll() is None, proc.stderr.read()
        proc.send_signal(signal.SIGINT)
        try:
            out, err = proc.communicate(timeout=HANG_GUARD)
        except subprocess.TimeoutExpired:
            pytest.fail(f"still running {HANG_GUARD} s after SIGINT: it hangs")
        return proc.returncode, out, err
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def said(out, prefix):
    """The values of the lines of `out` that start with `prefix`."""
    return [line[len(prefix):].strip() for line in out.splitlines() if line.startswith(prefix)]


def test_ctrl_c_stops_a_long_run(paper, tmp_path):
    code, out, err = interrupt(LONG_RUN, tmp_path, paper)
    assert code == -signal.SIGINT and "KeyboardInterrupt" in err, (code, err)
    # Handled by the simulator's stop poll, while it ran: not after the run's end.
    assert said(out, "inside the simulator:") == ["True"], out
    assert "finished" not in out
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("jobs", [2])
def test_ctrl_c_stops_a_long_compare_and_writes_nothing(paper, tmp_path, jobs):
    script = textwrap.dedent(LONG_COMPARE.format(base=paper, jobs=jobs, episodes=COMPARE_EPISODES))
    code, out, err = interrupt(script, tmp_path)
    assert code == -signal.SIGINT and "KeyboardInterrupt" in err, (code, err)
    assert "finished" not in out
    done = said(out, "episodes done:")
    assert len(done) == 1 and 0 <= int(done[0]) < COMPARE_EPISODES, out  # stopped between episodes, before the end
    assert os.listdir(tmp_path) == []  # no results folder, no staging folder
