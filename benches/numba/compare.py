"""rotordrop's drop against the numba reference of paper_drop.py: the same answer, then the
work and time each takes for it (docs/accuracy.md, "A compiled reference: numba").

    python3 benches/numba/compare.py agree     # figures at 100x tighter tolerances, both codes
    python3 benches/numba/compare.py work      # work-precision and CPU time per drop
    python3 benches/numba/compare.py           # both

Run from the repository root after `cargo build --release`, with numba and numpy installed
in a virtual environment of their own (neither is a dependency of rotordrop). Prints
Markdown tables. rotordrop runs as `target/release/rotordrop simulate problems/paper.toml
--json` with the accuracy guard off and every tolerance and the step floor times the factor,
as its guard's re-runs scale them.
"""

import json
import os
import statistics
import subprocess
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from paper_drop import Drop, load_problem  # noqa: E402

PROBLEM = "problems/paper.toml"
BINARY = "target/release/rotordrop"
FIGURES = ["peak_contact_force_n", "peak_contact_force_time_s", "max_rotor_radius_m",
           "min_rotor_sleeve_gap_m"]
DESIGNS = [(1.0e6, 2000.0), (9.1e5, 720.0), (3.0e6, 5000.0)]
SPEEDS = [20000.0, 30000.0]
SCALED_KEYS = ["rtol", "atol_position_m", "atol_angle_rad", "atol_velocity_m_per_s",
               "atol_spin_rad_per_s", "min_step_s"]
# Tolerance factors of the work-precision table, and that of the converged reference.
FACTORS = [1.0, 0.1, 0.01]
REFERENCE_FACTOR = 1e-4


def overrides(k_f, c_f, rpm):
    return {"buffer.stiffness_n_per_m": k_f, "buffer.damping_n_s_per_m": c_f,
            "rotor.speed_rpm": rpm}


def rotordrop(k_f, c_f, rpm, factor):
    """One `rotordrop simulate --json` run: its JSON and the process's CPU time (s)."""
    sim = load_problem(PROBLEM)["simulation"]
    args = [BINARY, "simulate", PROBLEM, "--json", "-j", "1",
            "--set", "simulation.accuracy_guard=\"off\""]
    for key, value in overrides(k_f, c_f, rpm).items():
        args += ["--set", f"{key}={value!r}"]
    for key in SCALED_KEYS:
        args += ["--set", f"simulation.{key}={sim[key] * factor!r}"]
    before = os.times()
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    after = os.times()
    cpu = (after.children_user - before.children_user) + (after.children_system -
                                                           before.children_system)
    return json.loads(out), cpu


def numba_drop(k_f, c_f, rpm):
    return Drop(load_problem(PROBLEM, overrides(k_f, c_f, rpm)))


def relative(a, b):
    return abs(a - b) / abs(b)


def agree(factor=0.01):
    """The four figures of both codes at every tolerance times `factor`."""
    print(f"Tolerances x {factor:g}, guard off: numba against rotordrop\n")
    print("| K_f (N/m) | C_f (N s/m) | rpm | peak F_n rotordrop | numba | rel. diff | "
          "peak time rel. diff | max rotor radius rel. diff | min rotor-sleeve gap rel. diff | "
          "steps acc./rej. rotordrop | numba |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    worst = 0.0
    for k_f, c_f in DESIGNS:
        for rpm in SPEEDS:
            rust, _ = rotordrop(k_f, c_f, rpm, factor)
            ours = numba_drop(k_f, c_f, rpm).run(factor)
            diffs = [relative(ours[f], rust[f]) for f in FIGURES]
            worst = max(worst, *diffs)
            print(f"| {k_f:.3g} | {c_f:g} | {rpm:g} | {rust[FIGURES[0]]:.6f} | "
                  f"{ours[FIGURES[0]]:.6f} | " + " | ".join(f"{d:.1e}" for d in diffs) +
                  f" | {rust['steps_accepted']} / {rust['steps_rejected']} | "
                  f"{ours['steps_accepted']} / {ours['steps_rejected']} |")
    print(f"\nlargest relative difference: {worst:.1e}")


def numba_cpu(drop, factor, repeats):
    """Median CPU time (s) of one numba drop over `repeats`, after the JIT's warm-up."""
    drop.run(factor)
    times = []
    for _ in range(repeats):
        start = time.process_time()
        drop.run(factor)
        times.append(time.process_time() - start)
    return statistics.median(times)


def work(k_f=1.0e6, c_f=2000.0, rpm=20000.0, repeats=21):
    """Peak error against a converged reference, counters and CPU time per drop, both codes."""
    reference, _ = rotordrop(k_f, c_f, rpm, REFERENCE_FACTOR)
    f_ref = reference["peak_contact_force_n"]
    drop = numba_drop(k_f, c_f, rpm)
    ours_ref = drop.run(REFERENCE_FACTOR)["peak_contact_force_n"]
    print(f"K_f {k_f:g}, C_f {c_f:g}, {rpm:g} rpm; reference (x {REFERENCE_FACTOR:g}): "
          f"rotordrop {f_ref:.6f} N, numba {ours_ref:.6f} N; load: {os.getloadavg()}\n")
    print("| tolerance x | code | peak error | accepted / rejected | RHS evaluations | "
          "integration (ms) | process CPU (ms) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for factor in FACTORS:
        runs = [rotordrop(k_f, c_f, rpm, factor) for _ in range(repeats)]
        rust = runs[0][0]
        wall = statistics.median(r["wall_time_s"] for r, _ in runs)
        cpu = statistics.median(c for _, c in runs)
        ours = drop.run(factor)
        ours_cpu = numba_cpu(drop, factor, repeats)
        for code, r, integration, process in (("rotordrop", rust, wall, cpu),
                                              ("numba", ours, ours_cpu, None)):
            process_ms = f"{process * 1e3:.1f}" if process is not None else ""
            print(f"| {factor:g} | {code} | "
                  f"{relative(r['peak_contact_force_n'], f_ref):.2e} | "
                  f"{r['steps_accepted']} / {r['steps_rejected']} | {r['rhs_evaluations']} | "
                  f"{integration * 1e3:.1f} | {process_ms} |")
        print(f"| {factor:g} | numba / rotordrop | | | | {ours_cpu / wall:.2f} | |")


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "both"
    if what in ("agree", "both"):
        agree()
        print()
    if what in ("work", "both"):
        work()
