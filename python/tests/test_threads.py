"""Runs release the GIL, and Ctrl-C stops a long run cleanly, leaving a file that resumes."""

import os
import signal
import subprocess
import sys
import threading
import time

import rotordrop
from conftest import PAPER, SMALL


def test_a_python_thread_keeps_running_during_a_drop():
    problem = rotordrop.load(PAPER)
    # The drop must last long enough to be cut into tenths that each hold several counts, on a
    # fast machine too: its length is doubled until it takes a quarter of a second alone.
    duration = 0.3
    while True:
        alone = time.perf_counter()
        problem.simulate(duration=duration)
        alone = time.perf_counter() - alone
        if alone >= 0.25 or duration >= 20.0:
            break
        duration *= 2.0
    counted = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
            if n % 1000 == 0:
                counted.append(time.perf_counter())

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.05)
        start = time.perf_counter()
        problem.simulate(duration=duration)
        end = time.perf_counter()
    finally:
        stop.set()
        thread.join()
    during = [t for t in counted if start < t < end]
    # Were the GIL held, the counter could not run at all until the drop returned; released,
    # it runs throughout. Asked for: counts in most tenths of the drop (all ten when the
    # machine is idle, fewer when other processes take the cores).
    tenths = {int(10 * (t - start) / (end - start)) for t in during}
    assert len(tenths) >= 6, (
        f"the counter ran only in tenths {sorted(tenths)} of a {end - start:.3f} s drop "
        f"({duration} s simulated; {alone:.3f} s alone)"
    )


#: A sweep started in a child process that prints `started` once two cases are stored.
CHILD = """
import signal, sys, rotordrop
# A shell starts background jobs with SIGINT ignored, and Python keeps an ignored SIGINT: the
# child takes Ctrl-C as a terminal's foreground process does, whoever started the tests.
signal.signal(signal.SIGINT, signal.default_int_handler)
def progress(event):
    if event["kind"] == "cases" and event["done"] >= 2:
        print("started", flush=True)
try:
    rotordrop.load(sys.argv[1]).sweep(out=sys.argv[2], progress=progress)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(130)
print("finished", flush=True)
"""


def test_ctrl_c_stops_a_sweep_cleanly_and_it_resumes(tmp_path):
    problem = tmp_path / "long.toml"
    # 300 cases of 0.1 s drops: seconds of work, so that the interrupt lands mid-run.
    long = SMALL.replace("points = 3", "points = 75").replace("duration_s = 0.05", "duration_s = 0.1")
    problem.write_text(long, encoding="utf-8")
    out = tmp_path / "long.csv"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(problem), str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "started"
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=60)
    assert child.returncode == 130, (stdout, stderr)
    assert "interrupted" in stdout
    assert "panicked" not in stderr
    stored = [l for l in out.read_text(encoding="utf-8").splitlines()[2:] if l]
    assert 2 <= len(stored) < 300
    resumed = rotordrop.load(problem).sweep(out=out, progress=False)
    assert resumed.skipped == len(stored)
    assert resumed.evaluated == 300 - len(stored)
    assert len(resumed["objective"]) == 300
