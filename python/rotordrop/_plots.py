"""The figures of the results (``.plot()``): each draws only what it is handed, with its axes
taken from the data. matplotlib is imported here, when a figure is asked for, so that it stays
an optional dependency (the extra ``plot``)."""

from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

#: Micrometres per metre: orbits are drawn in µm.
UM = 1e6


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError("plotting needs matplotlib: pip install 'rotordrop[plot]'") from e
    return plt


def _planes(trace: Mapping[str, np.ndarray]) -> List[str]:
    """The column prefix of each bearing plane: ``""`` for a planar rotor, ``"a_"``, ``"b_"``
    for a two-plane one."""
    if "rotor_x_m" in trace:
        return [""]
    return sorted({name[:2] for name in trace if name.endswith("_rotor_x_m")})


def drop(trace: Mapping[str, np.ndarray], metrics: Mapping[str, Any]) -> Any:
    """Orbit, contact forces and whirl of one traced drop."""
    plt = _pyplot()
    fig, (orbit, force, whirl) = plt.subplots(1, 3, figsize=(13, 4.2))
    t_ms = trace["t_s"] * 1e3
    for plane in _planes(trace):
        name = f"plane {plane[0].upper()} " if plane else ""
        orbit.plot(trace[f"{plane}rotor_x_m"] * UM, trace[f"{plane}rotor_y_m"] * UM, lw=0.6,
                   label=f"{name}rotor")
        orbit.plot(trace[f"{plane}sleeve_x_m"] * UM, trace[f"{plane}sleeve_y_m"] * UM, lw=0.6,
                   label=f"{name}sleeve")
        force.plot(t_ms, trace[f"{plane}race_force_n"], lw=0.7,
                   label=f"{name}sleeve-race $F_n$")
        if np.any(trace[f"{plane}rotor_sleeve_force_n"] > 0):
            force.plot(t_ms, trace[f"{plane}rotor_sleeve_force_n"], lw=0.7,
                       label=f"{name}rotor-sleeve")
        whirl.plot(t_ms, _whirl_revolutions(trace, plane), lw=0.8, label=f"{name}sleeve")
    ratio = metrics.get("rotor_radius_over_air_gap")
    if ratio:
        gap = metrics["max_rotor_radius_m"] / ratio * UM
        angle = np.linspace(0.0, 2.0 * np.pi, 361)
        orbit.plot(gap * np.cos(angle), gap * np.sin(angle), "k--", lw=0.6, label="AMB air gap")
    orbit.set(xlabel="x (µm)", ylabel="y (µm)", aspect="equal", title="orbit")
    orbit.legend(fontsize="small", loc="upper right")
    force.set(xlabel="t (ms)", ylabel="contact force (N)", title="contact forces")
    force.legend(fontsize="small")
    whirl.set(xlabel="t (ms)", ylabel="whirl (revolutions, + with the spin)",
              title=f"whirl: {metrics.get('whirl_class', '')}")
    whirl.axhline(0.0, color="0.6", lw=0.5)
    fig.tight_layout()
    return fig


def _whirl_revolutions(trace: Mapping[str, np.ndarray], plane: str) -> np.ndarray:
    """Turns of the sleeve's centre about the race's since the drop, counted in the sense of
    the spin: the angle the whirl metrics count, unwrapped."""
    dx = trace[f"{plane}sleeve_x_m"] - trace[f"{plane}race_x_m"]
    dy = trace[f"{plane}sleeve_y_m"] - trace[f"{plane}race_y_m"]
    spin = np.sign(trace[f"{plane}rotor_spin_rad_per_s"][0]) or 1.0
    angle = np.unwrap(np.arctan2(dy, dx))
    return spin * (angle - angle[0]) / (2.0 * np.pi)


def sweep(columns: Mapping[str, np.ndarray], axes: Sequence[str], value: str,
          names: Mapping[str, str]) -> Any:
    """A sweep's `value`, worst over the scenarios, over its one or two axes (labelled by
    `names`, key to engineering name)."""
    plt = _pyplot()
    if len(axes) not in (1, 2):
        raise ValueError(f"a sweep of {len(axes)} axes has no map: plot one of 1 or 2 axes")
    if value not in columns:
        raise KeyError(f"{value!r}: not a column of the sweep")
    grid = [np.unique(columns[axis]) for axis in axes]
    index = [np.searchsorted(g, columns[axis]) for g, axis in zip(grid, axes)]
    shape = [len(g) for g in grid]
    worst = np.full(shape, -np.inf)
    feasible = np.ones(shape, dtype=bool)
    values = np.asarray(columns[value], dtype=float)
    for cell, v, ok in zip(zip(*index), values, columns["feasible"]):
        worst[cell] = max(worst[cell], v) if np.isfinite(v) else np.nan
        feasible[cell] &= bool(ok)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    if len(axes) == 1:
        for label in dict.fromkeys(columns["scenario"]):
            rows = columns["scenario"] == label
            ax.plot(columns[axes[0]][rows], values[rows], "o-", label=label)
        ax.plot(grid[0][feasible], worst[feasible], "k.", ms=10, label="feasible")
        ax.set(xlabel=names.get(axes[0], axes[0]), ylabel=value, xscale=_scale(grid[0]))
        ax.legend(fontsize="small")
    else:
        x, y = np.meshgrid(grid[0], grid[1], indexing="ij")
        mesh = ax.pcolormesh(x, y, worst, shading="nearest")
        fig.colorbar(mesh, ax=ax, label=f"{value}, worst over the scenarios")
        if feasible.any() and not feasible.all():
            ax.contour(x, y, feasible.astype(float), levels=[0.5], colors="white",
                       linewidths=1.5)
        ax.plot(x[feasible], y[feasible], "w.", ms=6, label="feasible")
        ax.plot(x[~feasible], y[~feasible], "rx", ms=6, label="infeasible")
        ax.set(xlabel=names.get(axes[0], axes[0]), ylabel=names.get(axes[1], axes[1]),
               xscale=_scale(grid[0]), yscale=_scale(grid[1]))
        ax.legend(fontsize="small", loc="upper right")
    ax.set_title(f"sweep: {value}")
    fig.tight_layout()
    return fig


def _scale(points: np.ndarray) -> str:
    """`log` for a grid spaced evenly in the logarithm, else `linear`."""
    if len(points) > 2 and np.all(points > 0):
        ratios = points[1:] / points[:-1]
        if not np.allclose(ratios, ratios[0]):
            return "linear"
        return "log" if not np.allclose(np.diff(points), points[1] - points[0]) else "linear"
    return "linear"


def convergence(history: Any, round_starts: Sequence[int]) -> Any:
    """The best objective after each evaluation."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.step(history["evaluation"], history["best_objective"], where="post", label="best so far")
    for i, start in enumerate(round_starts):
        ax.axvline(start, color="0.5", ls="--", lw=0.8,
                   label="new round of scenarios" if i == 0 else None)
    ax.set(xlabel="evaluation", ylabel="objective (best so far)", title="convergence")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def uncertainty(peaks: np.ndarray, quantiles: Mapping[str, float], sobol: Any,
                names: Mapping[str, str]) -> Any:
    """The histogram of the samples' peak force and the Sobol indices of each input."""
    plt = _pyplot()
    fig, (hist, bars) = plt.subplots(1, 2, figsize=(12, 4.2))
    hist.hist(peaks, bins=max(5, min(30, len(peaks) // 2)), color="C0", edgecolor="white")
    for name, style in (("p95", "--"), ("max", ":")):
        hist.axvline(quantiles[name], color="k", ls=style, lw=0.8,
                     label=f"{name} {quantiles[name]:.0f} N")
    hist.set(xlabel="peak catcher-bearing force (N)", ylabel="samples",
             title=f"{len(peaks)} samples, worst over the scenarios")
    hist.legend(fontsize="small")
    keys = list(sobol.index)
    at = np.arange(len(keys))
    width = 0.38
    for shift, index, label in ((-width / 2, "first_order", "first order $S_i$"),
                                (width / 2, "total", "total $S_{Ti}$")):
        middle = sobol[index].to_numpy()
        low = np.clip(middle - sobol[f"{index}_low"].to_numpy(), 0.0, None)
        high = np.clip(sobol[f"{index}_high"].to_numpy() - middle, 0.0, None)
        bars.bar(at + shift, middle, width, yerr=np.vstack([low, high]), capsize=3,
                 label=label)
    bars.set_xticks(at, [names.get(k, k) for k in keys], rotation=15, ha="right")
    # An index is a share of the variance, 0 to 1; an interval far beyond says the rows were
    # too few, and is cut at the frame's edge rather than squash the bars.
    highest = np.nanmax(sobol[["first_order_high", "total_high"]].to_numpy(), initial=1.0)
    lowest = np.nanmin(sobol[["first_order_low", "total_low"]].to_numpy(), initial=0.0)
    bars.set_ylim(max(-1.0, min(-0.1, lowest)), min(2.0, max(1.1, highest)))
    bars.set(xlabel="uncertain input", ylabel="Sobol index of the peak force",
             title="sensitivity (95 % bootstrap intervals)")
    bars.axhline(0.0, color="0.6", lw=0.5)
    bars.legend(fontsize="small")
    fig.tight_layout()
    return fig


def campbell(modes: Any, system: str, max_hz: Optional[float]) -> Any:
    """Each mode's frequency against spin speed, with the 1X line, up to `max_hz` (default
    three times the fastest spin's frequency: the range where a drop's whirl and the
    critical speeds lie; every mode stays in the figure's data)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8.0, 4.8))
    for whirl, marker in (("forward", "^"), ("backward", "v")):
        rows = modes[modes["whirl"] == whirl]
        ax.plot(rows["speed_rpm"], rows["frequency_hz"], marker, ls="none", label=f"{whirl} whirl")
    rest = modes[~modes["whirl"].isin(["forward", "backward"])]
    if len(rest):
        ax.plot(rest["speed_rpm"], rest["frequency_hz"], "o", ls="none",
                label="linear or mixed whirl")
    speeds = np.unique(modes["speed_rpm"])
    ax.plot(speeds, speeds / 60.0, "k--", lw=0.8, label="1X (spin)")
    top = max_hz if max_hz is not None else 3.0 * speeds.max() / 60.0
    ax.set_ylim(0.0, top if top > 0 else modes["frequency_hz"].max() * 1.05)
    ax.set(xlabel="spin speed (rpm)", ylabel="damped natural frequency (Hz)",
           title="Campbell diagram: " + {"rotor": "the rotor on its AMBs",
                                         "with sleeves": "with the sleeves on their buffers"
                                         }.get(system, system))
    # Beside the axes, not on them: the modes fill the whole frequency range.
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    return fig
