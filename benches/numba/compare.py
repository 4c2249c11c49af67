"""rotordrop's drop against the numba reference of paper_drop.py: the same answer, then the
work and time each takes for it (docs/accuracy.md, "A compiled reference: numba").

    python3 benches/numba/compare.py agree     # figures at 100x tighter tolerances, both codes
    python3 benches/numba/compare.py work      # work-precision and time, 20000 and 30000 rpm
    python3 benches/numba/compare.py instructions   # instructions per drop, under valgrind
    python3 benches/numba/compare.py pairs     # other Runge-Kutta pairs on the same model
    python3 benches/numba/compare.py race      # the race velocity's tolerance loosened alone
    python3 benches/numba/compare.py implicit  # scipy's implicit methods on the same model
    python3 benches/numba/compare.py           # agree and work

Run from the repository root after `cargo build --release`, with numba and numpy (and scipy,
for `pairs` and `implicit`) installed in a virtual environment of their own (none is a dependency of
rotordrop). Prints
Markdown tables. rotordrop runs as `target/release/rotordrop simulate problems/paper.toml
--json` with the accuracy guard off and every tolerance and the step floor times the factor,
as its guard's re-runs scale them.
"""

import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from paper_drop import N, Drop, load_problem, rhs  # noqa: E402

PROBLEM = "problems/paper.toml"
BINARY = "target/release/rotordrop"
FIGURES = ["peak_contact_force_n", "peak_contact_force_time_s", "max_rotor_radius_m",
           "min_rotor_sleeve_gap_m"]
# The bundled design, two others rolling on the race, and one bouncing with rotor - sleeve
# collisions (the buffer's contact law at work).
DESIGNS = [(1.0e6, 2000.0), (9.1e5, 720.0), (3.0e6, 5000.0), (2.0e5, 500.0)]
SPEEDS = [20000.0, 30000.0]
SCALED_KEYS = ["rtol", "atol_position_m", "atol_angle_rad", "atol_velocity_m_per_s",
               "atol_spin_rad_per_s", "min_step_s"]
# Tolerance factors of the work-precision table, and that of the converged reference.
FACTORS = [1.0, 0.1, 0.01]
REFERENCE_FACTOR = 1e-4
# scipy's explicit pairs of order 3(2), 5(4) (Dormand-Prince, as rotordrop's) and 8(5,3).
PAIRS = ["RK23", "RK45", "DOP853"]
# scipy's implicit methods (Radau IIA of order 5, variable-order BDF, LSODA switching between
# Adams and BDF), beside the explicit pair rotordrop uses.
IMPLICIT = ["RK45", "Radau", "BDF", "LSODA"]
# Drops of the race table: the bundled design, and the recommendation of problems/paper.toml
# at two speeds and drop phases of its robust set.
RACE_DROPS = [(1.0e6, 2000.0, 20000.0, 0.0), (1.0e6, 2000.0, 30000.0, 0.0),
              (9.47e5, 679.0, 30000.0, 180.0), (9.47e5, 679.0, 10000.0, 90.0)]


def overrides(k_f, c_f, rpm):
    return {"buffer.stiffness_n_per_m": k_f, "buffer.damping_n_s_per_m": c_f,
            "rotor.speed_rpm": rpm}


def simulate_args(k_f, c_f, rpm, factor, duration=None):
    """The `rotordrop simulate --json` command of one drop, tolerances times `factor`."""
    sim = load_problem(PROBLEM)["simulation"]
    args = [BINARY, "simulate", PROBLEM, "--json", "-j", "1",
            "--set", "simulation.accuracy_guard=\"off\""]
    if duration is not None:
        args += ["--duration", repr(duration)]
    for key, value in overrides(k_f, c_f, rpm).items():
        args += ["--set", f"{key}={value!r}"]
    for key in SCALED_KEYS:
        args += ["--set", f"simulation.{key}={sim[key] * factor!r}"]
    return args


def rotordrop(k_f, c_f, rpm, factor, duration=None):
    """One `rotordrop simulate --json` run: its JSON and the process's CPU time (s)."""
    args = simulate_args(k_f, c_f, rpm, factor, duration)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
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


def work(k_f=1.0e6, c_f=2000.0, rpm=20000.0, repeats=41):
    """Peak error against a converged reference, counters and time per drop of both codes,
    the drops run in turn (rotordrop, numba, numba with the midpoint evaluation, ...) so that
    the machine's load weighs on all alike."""
    reference, _ = rotordrop(k_f, c_f, rpm, REFERENCE_FACTOR)
    f_ref = reference["peak_contact_force_n"]
    drop = numba_drop(k_f, c_f, rpm)
    ours_ref = drop.run(REFERENCE_FACTOR)["peak_contact_force_n"]
    # rotordrop's process CPU less that of a drop of 0.1 ms (5 steps): the drop's own.
    start_cpu = statistics.median(rotordrop(k_f, c_f, rpm, 1.0, 1e-4)[1] for _ in range(repeats))
    print(f"K_f {k_f:g}, C_f {c_f:g}, {rpm:g} rpm; reference (x {REFERENCE_FACTOR:g}): "
          f"rotordrop {f_ref:.6f} N, numba {ours_ref:.6f} N; {repeats} drops each in turn; "
          f"rotordrop's process without the drop: {start_cpu * 1e3:.1f} ms CPU; "
          f"load average before: {os.getloadavg()[0]:.2f}\n")
    print("| tolerance x | code | peak error | accepted / rejected | RHS evaluations | "
          "integration wall (ms), median | min | numba's wall / rotordrop's (median of the "
          "turns) | CPU per drop (ms), median | numba's CPU / rotordrop's |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for factor in FACTORS:
        drop.run(factor)
        drop.run(factor, midpoint=True)
        rows = {"rotordrop": [], "numba": [], "numba + midpoint": []}
        for _ in range(repeats):
            rust, cpu = rotordrop(k_f, c_f, rpm, factor)
            rows["rotordrop"].append((rust, rust["wall_time_s"], cpu))
            for code, midpoint in (("numba", False), ("numba + midpoint", True)):
                start = time.process_time()
                ours = drop.run(factor, midpoint=midpoint)
                rows[code].append((ours, ours["wall_time_s"], time.process_time() - start))
        rows["rotordrop"] = [(r, w, c - start_cpu) for r, w, c in rows["rotordrop"]]
        rust_walls = [w for _, w, _ in rows["rotordrop"]]
        rust_cpu = statistics.median(c for _, _, c in rows["rotordrop"])
        for code, runs in rows.items():
            r = runs[0][0]
            walls = [w for _, w, _ in runs]
            ratio = statistics.median(w / rw for w, rw in zip(walls, rust_walls))
            cpu = statistics.median(c for _, _, c in runs)
            print(f"| {factor:g} | {code} | "
                  f"{relative(r['peak_contact_force_n'], f_ref):.2e} | "
                  f"{r['steps_accepted']} / {r['steps_rejected']} | {r['rhs_evaluations']} | "
                  f"{statistics.median(walls) * 1e3:.1f} | {min(walls) * 1e3:.1f} | "
                  f"{ratio:.2f} | {cpu * 1e3:.1f} | {cpu / rust_cpu:.2f} |")
    print(f"\nload average after: {os.getloadavg()[0]:.2f}")


def scipy_peak(drop, method, factor):
    """The peak race force of `drop` integrated by scipy's `method` with rotordrop's tolerances
    (the same error norm) times `factor`, located on the method's dense output around the five
    largest step ends, the RHS evaluations it took (a finite-difference Jacobian's columns
    included), its accepted steps, Jacobians and LU decompositions."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import minimize_scalar

    p, sin_psi, cos_psi = drop.params, drop.sin_psi, drop.cos_psi
    scratch = np.zeros(N)
    calls = [0]

    def f(_t, y):
        calls[0] += 1
        dy = np.zeros(N)
        rhs(y, p, sin_psi, cos_psi, dy)
        return dy

    def force(y):
        return rhs(y, p, sin_psi, cos_psi, scratch)[0]

    sim = drop.sim
    sol = solve_ivp(f, (0.0, sim["duration_s"]), drop.y0, method=method,
                    rtol=sim["rtol"] * factor, atol=drop.atol(factor),
                    max_step=sim["max_step_s"], first_step=1e-7, dense_output=True)
    evaluations = calls[0]
    ends = np.array([force(sol.y[:, i]) for i in range(sol.t.size)])
    peak = ends.max()
    for i in np.argsort(ends)[-5:]:
        lo, hi = sol.t[max(i - 1, 0)], sol.t[min(i + 1, sol.t.size - 1)]
        found = minimize_scalar(lambda t: -force(sol.sol(t)), bounds=(lo, hi),
                                method="bounded", options={"xatol": 1e-12})
        peak = max(peak, -found.fun)
    return {"peak": peak, "evaluations": evaluations, "steps": sol.t.size - 1,
            "jacobians": sol.njev, "lu": sol.nlu}


def methods_table(methods, factors, k_f=1.0e6, c_f=2000.0):
    """Peak error against the converged reference, RHS evaluations, accepted steps, Jacobians
    and LU decompositions of scipy's `methods` on the reference's model (the same error norm,
    scipy's step controller) at each tolerance factor."""
    print(f"K_f {k_f:g}, C_f {c_f:g}; scipy's methods on the numba model's RHS, rotordrop's "
          "tolerances and norm\n")
    print("| rpm | tolerance x | method | peak error | RHS evaluations | accepted steps | "
          "Jacobians | LU decompositions |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for rpm in SPEEDS:
        drop = numba_drop(k_f, c_f, rpm)
        reference = drop.run(REFERENCE_FACTOR)["peak_contact_force_n"]
        for factor in factors:
            for method in methods:
                r = scipy_peak(drop, method, factor)
                print(f"| {rpm:g} | {factor:g} | {method} | "
                      f"{relative(r['peak'], reference):.2e} | {r['evaluations']} | "
                      f"{r['steps']} | {r['jacobians']} | {r['lu']} |", flush=True)


def race(factors=(1.0, 0.3, 0.1), loosened=10.0):
    """The reference's own DOPRI5 with the race velocity's tolerance alone `loosened`, at
    every tolerance times each of `factors`, against the bundled tolerances: peak error
    against the converged reference and RHS evaluations."""
    print(f"The race velocity's tolerance {loosened:g}x looser, the rest times the factor\n")
    print("| K_f (N/m) | C_f (N s/m) | rpm | phase (deg) | bundled: peak error / RHS | " +
          " | ".join(f"race loosened, x {f:g}" for f in factors) + " |")
    print("| --- | --- | --- | --- | --- | " + " | ".join("---" for _ in factors) + " |")
    for k_f, c_f, rpm, phase in RACE_DROPS:
        problem = load_problem(PROBLEM, {**overrides(k_f, c_f, rpm),
                                         "amb.drop_phase_deg": phase})
        drop = Drop(problem)
        reference = drop.run(REFERENCE_FACTOR, midpoint=True)["peak_contact_force_n"]
        runs = [drop.run(1.0, midpoint=True)] + [
            drop.run(f, midpoint=True, race_velocity_factor=loosened) for f in factors]
        cells = [f"{relative(r['peak_contact_force_n'], reference):.1e} / "
                 f"{r['rhs_evaluations']}" for r in runs]
        print(f"| {k_f:.3g} | {c_f:g} | {rpm:g} | {phase:g} | " + " | ".join(cells) + " |")


def callgrind_total(path):
    """The instructions counted in one callgrind output file."""
    with open(path) as f:
        return next(int(line.split()[1]) for line in f if line.startswith("summary:"))


def numba_instructions(repeats):
    """Under callgrind (started with instrumentation off): after the JIT's warm-up, `repeats`
    drops of each factor, with and without the midpoint evaluation, each group's counts
    dumped to its own file."""
    drop = numba_drop(1.0e6, 2000.0, 20000.0)
    configs = [(f, m) for f in FACTORS for m in (False, True)]
    for factor, midpoint in configs:
        drop.run(factor, midpoint=midpoint)
    pid = str(os.getpid())
    for args in (["-i", "on"], ["-z"]):
        subprocess.run(["callgrind_control", *args, pid], check=True, capture_output=True)
    for factor, midpoint in configs:
        for _ in range(repeats):
            drop.run(factor, midpoint=midpoint)
        # The dump's name begins with a letter: callgrind_control takes one that begins with
        # a digit for a process id.
        subprocess.run(["callgrind_control", "-d", f"x{factor!r}_{int(midpoint)}", pid],
                       check=True, capture_output=True)


def instructions(repeats=3):
    """Instructions per drop of both codes (callgrind: exact counts, whatever the load):
    rotordrop's process less that of a 0.1 ms drop, numba's integration alone."""
    out_dir = tempfile.mkdtemp(prefix="rotordrop-callgrind-")

    def rust(factor, duration=None):
        path = os.path.join(out_dir, f"rotordrop.{factor!r}.{duration!r}")
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={path}",
                        *simulate_args(1.0e6, 2000.0, 20000.0, factor, duration)],
                       check=True, capture_output=True)
        return callgrind_total(path)

    start = rust(1.0, 1e-4)
    rust_counts = {factor: rust(factor) - start for factor in FACTORS}
    numba_out = os.path.join(out_dir, "numba.%p")
    subprocess.run(["valgrind", "--tool=callgrind", "--instr-atstart=no",
                    f"--callgrind-out-file={numba_out}", sys.executable,
                    os.path.abspath(__file__), "numba-instructions", str(repeats)],
                   check=True, capture_output=True)
    counts = {}
    for name in os.listdir(out_dir):
        if name.startswith("numba."):
            with open(os.path.join(out_dir, name)) as f:
                trigger = next(line for line in f if line.startswith("desc: Trigger"))
            if "dump " in trigger:
                factor, midpoint = trigger.split("dump x")[1].strip().split("_")
                counts[(float(factor), midpoint == "1")] = (
                    callgrind_total(os.path.join(out_dir, name)) / repeats)
    shutil.rmtree(out_dir)
    print("K_f 1e6, C_f 2000, 20000 rpm; instructions per drop (callgrind); rotordrop's "
          f"process less that of a 0.1 ms drop ({start / 1e6:.1f} M)\n")
    print("| tolerance x | rotordrop | numba | numba + midpoint | numba / rotordrop | "
          "numba + midpoint / rotordrop |")
    print("| --- | --- | --- | --- | --- | --- |")
    for factor in FACTORS:
        r, n, m = rust_counts[factor], counts[(factor, False)], counts[(factor, True)]
        print(f"| {factor:g} | {r / 1e6:.1f} M | {n / 1e6:.1f} M | {m / 1e6:.1f} M | "
              f"{n / r:.3f} | {m / r:.3f} |")


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "both"
    if what in ("agree", "both"):
        agree()
        print()
    if what in ("work", "both"):
        for rpm in SPEEDS:
            work(rpm=rpm)
            print()
    if what == "instructions":
        instructions()
    if what == "pairs":
        # 10x looser too: near the bundled tolerance's error.
        methods_table(PAIRS, [10.0, *FACTORS])
    if what == "implicit":
        methods_table(IMPLICIT, [10.0, 1.0, 0.1])
    if what == "race":
        race()
    if what == "numba-instructions":
        numba_instructions(int(sys.argv[2]))
