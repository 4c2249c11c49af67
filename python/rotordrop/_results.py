"""The results of each run, as Python objects: one drop (:class:`Drop`), a sweep
(:class:`Sweep`), an optimisation (:class:`Optimization`) and an uncertainty run
(:class:`Uncertainty`). Each gives its tables as pandas DataFrames, the rest as the command
line's JSON, and draws itself with ``.plot()`` (matplotlib, imported only then)."""

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Sequence

import numpy as np

from . import _plots

if TYPE_CHECKING:
    from . import Problem

#: A label's scenario values, ``{label: {key: value}}``, as the study lists its scenarios.
ScenarioValues = Mapping[str, Mapping[str, float]]


class Drop:
    """One simulated drop.

    Attributes:
        problem: the :class:`Problem` it was run from.
        metrics: the drop's figures with the keys of ``simulate --json`` (SI units, unit in
            each key's name), e.g. ``peak_contact_force_n``, ``whirl_class``,
            ``max_rotor_radius_m``, ``warnings``; also ``drop["peak_contact_force_n"]``.
        trace: the sampled time history when simulated with ``trace``, else ``None``: one
            numpy array per column of the trace CSV (``t_s``, ``rotor_x_m``, ``rotor_y_m``,
            ..., ``race_force_n``, ``friction_force_n``, ``stick`` (bool), ...); for a
            two-plane rotor each plane's, named ``a_rotor_x_m``, ``b_rotor_x_m``, ... .
            ``metrics["bearings"]`` lists each bearing plane's figures.
    """

    __slots__ = ("problem", "metrics", "trace")

    def __init__(self, problem: "Problem", metrics: Dict[str, Any],
                 trace: Optional[Dict[str, np.ndarray]]) -> None:
        self.problem = problem
        self.metrics = metrics
        self.trace = trace

    def __repr__(self) -> str:
        peak = self.metrics.get("peak_contact_force_n")
        return f"<rotordrop.Drop peak_contact_force_n={peak!r} whirl={self.metrics.get('whirl_class')!r}>"

    def __getitem__(self, key: str) -> Any:
        return self.metrics[key]

    def to_dict(self) -> Dict[str, Any]:
        """The metrics, as ``simulate --json`` prints them."""
        return dict(self.metrics)

    def to_pandas(self) -> Any:
        """The trace as a pandas DataFrame indexed by ``t_s`` (needs pandas, and a drop
        simulated with ``trace``)."""
        import pandas as pd

        return pd.DataFrame(self._trace()).set_index("t_s")

    def plot(self) -> Any:
        """The drop as a matplotlib figure: the orbit of each body inside the AMB air gap, the
        contact forces against time and the whirl (the sleeve's turns about the race, in the
        sense of the spin) against time. Needs a drop simulated with ``trace``."""
        return _plots.drop(self._trace(), self.metrics)

    def _trace(self) -> Dict[str, np.ndarray]:
        if self.trace is None:
            raise ValueError("this drop has no trace: simulate it with trace=True")
        return self.trace


class Sweep(dict):
    """The rows of a sweep's results file in case order: a dict of numpy columns (the axis
    keys, each scenario key, ``scenario``, then ``objective``, ``feasible``, ``failure``,
    ``peak_contact_force_n``, ... ``margin_<constraint>``, ``warnings``).

    A scenario's keys (e.g. ``rotor.speed_rpm``) are columns of their own, holding the value
    each row's scenario sets (NaN in a row whose scenario leaves it alone), so that a table
    pivots on speed without reading the ``scenario`` label.

    Numeric columns are float arrays, with NaN where a drop failed; integer and flag columns
    stay integers and bools where every drop has them; text columns, and columns empty in
    every row (e.g. ``failure`` when no drop failed), are object arrays with ``None`` where
    empty.

    Attributes:
        path: the results file.
        axes: the grid's keys, in the order of ``[[sweep.axis]]``.
        cases: cases in the whole sweep; ``shard_cases`` those of the shard run.
        evaluated: cases simulated by this call; ``skipped`` those found already done.
    """

    def __init__(self, columns: Sequence[str], rows: Sequence[Sequence[Any]],
                 outcome: Mapping[str, Any], axes: Sequence[str],
                 scenarios: ScenarioValues, names: Mapping[str, str]) -> None:
        cells = {name: [row[i] for row in rows] for i, name in enumerate(columns)}
        named = {name: _column(values) for name, values in cells.items() if name in axes}
        named.update(_scenario_columns(cells["scenario"], scenarios, cells))
        named.update((name, _column(values)) for name, values in cells.items()
                     if name not in named)
        super().__init__(named)
        self.path = Path(outcome["path"])
        self.axes: List[str] = list(axes)
        self.cases: int = outcome["cases"]
        self.shard_cases: int = outcome["shard_cases"]
        self.evaluated: int = outcome["evaluated"]
        self.skipped: int = outcome["skipped"]
        self._names = dict(names)

    def to_pandas(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(dict(self))

    def plot(self, value: str = "peak_contact_force_n") -> Any:
        """The sweep as a matplotlib figure: ``value`` (a numeric column) over the grid, worst
        (largest) over the scenarios at each grid point, with the outline of the designs
        feasible under every scenario (``feasible``). A two-axis grid is a map, one axis a
        curve per scenario."""
        return _plots.sweep(self, self.axes, value, self._names)


class Optimization(dict):
    """An optimisation: the ``optimize --json`` object (``best``, ``objective``,
    ``components``, ``constraints``, ``feasible``, ``per_scenario``, ``evaluations``,
    ``history``, ``round_starts``, ``options``, ``log``, ...), as a dict, with its tables as
    DataFrames and its convergence as a figure."""

    def __init__(self, answer: Mapping[str, Any], scenarios: ScenarioValues) -> None:
        super().__init__(answer)
        self._scenarios = dict(scenarios)

    def to_dict(self) -> Dict[str, Any]:
        """The ``optimize --json`` object."""
        return dict(self)

    def history_frame(self) -> Any:
        """The best objective after each evaluation, as a DataFrame: ``evaluation``
        (1-based), ``best_objective`` and ``round`` (of scenario generation, 0 for a study
        without)."""
        import pandas as pd

        best = np.asarray(self["history"], dtype=float)
        evaluation = np.arange(1, len(best) + 1)
        rounds = np.searchsorted(np.asarray(self.get("round_starts", []), dtype=int),
                                 evaluation, side="right")
        return pd.DataFrame({"evaluation": evaluation, "best_objective": best, "round": rounds})

    def per_scenario_frame(self) -> Any:
        """The best design's drop under each scenario, as a DataFrame: ``scenario``, each
        scenario key, the scenario's objective (``objective``, ``feasible``) and every scalar
        metric of ``simulate --json``."""
        import pandas as pd

        entries = self["per_scenario"]
        labels = [entry["scenario"] for entry in entries]
        table: Dict[str, Any] = {"scenario": labels}
        table.update(_scenario_columns(labels, self._scenarios))
        for name in ("objective", "feasible"):
            table[name] = [(entry.get("value") or {}).get(name) for entry in entries]
        scalars = [name for name, v in (entries[0]["metrics"] or {}).items()
                   if not isinstance(v, (list, dict))] if entries else []
        for name in scalars:
            table[name] = [(entry["metrics"] or {}).get(name) for entry in entries]
        return pd.DataFrame(table)

    def evaluations_frame(self) -> Any:
        """Every evaluation of the log, in the order run, as a DataFrame: ``evaluation``
        (1-based), each design key, ``objective``, ``feasible`` and ``failed``."""
        import pandas as pd

        rows = []
        for record in _log_records(Path(self["log"])):
            entry = record.get("record") or {}
            row: Dict[str, Any] = {"evaluation": len(rows) + 1}
            row.update(entry.get("design") or {})
            row["objective"] = record.get("objective")
            row["feasible"] = (entry.get("value") or {}).get("feasible")
            row["failed"] = record.get("failed")
            rows.append(row)
        return pd.DataFrame(rows)

    def plot(self) -> Any:
        """The convergence as a matplotlib figure: the best objective against the
        evaluations, with a line where each later round of scenario generation starts."""
        return _plots.convergence(self.history_frame(), self.get("round_starts", []))


class Uncertainty(dict):
    """One design under the ``[uncertainty]`` distributions: the ``uncertainty --json``
    object (``samples``, ``failure_probability``, ``peak_contact_force_n``, ``sensitivity``,
    ``results``, ...), as a dict, with the drops, the failure probabilities and the Sobol
    indices as DataFrames, and a histogram and Sobol bars as a figure."""

    def __init__(self, answer: Mapping[str, Any], scenarios: ScenarioValues,
                 names: Mapping[str, str]) -> None:
        super().__init__(answer)
        self._scenarios = dict(scenarios)
        self._names = dict(names)

    def to_dict(self) -> Dict[str, Any]:
        """The ``uncertainty --json`` object."""
        return dict(self)

    def samples_frame(self) -> Any:
        """Every drop of the results file (``results``), as a DataFrame: its columns
        (``case_id``, each uncertain key, ``scenario``, ``matrix``, ``row``, ``objective``,
        ``feasible``, the metrics and margins), with each scenario key as a column of its
        own after ``scenario``. The Sobol estimator's matrices are ``A``, ``B`` and ``AB``;
        the probabilities and quantiles are those of matrix ``A``."""
        import pandas as pd

        frame = pd.read_csv(self["results"], comment="#")
        at = list(frame.columns).index("scenario") + 1
        for i, (key, values) in enumerate(_scenario_columns(
                list(frame["scenario"]), self._scenarios, frame.columns).items()):
            frame.insert(at + i, key, values)
        return frame

    def peak_forces(self) -> np.ndarray:
        """Each sample's peak catcher-bearing force (N), worst over the scenarios: the
        values ``peak_contact_force_n``'s quantiles are taken over."""
        frame = self.samples_frame()
        first = frame[frame["matrix"] == "A"]
        return first.groupby("row")["peak_contact_force_n"].max().to_numpy()

    def failure_frame(self) -> Any:
        """The failure probability of each constraint and of ``any``, as a DataFrame indexed
        by constraint: ``estimate``, ``ci_low``, ``ci_high``."""
        import pandas as pd

        return pd.DataFrame(self["failure_probability"]).T

    def sensitivity_frame(self) -> Any:
        """The Sobol indices of each uncertain key, as a DataFrame indexed by key:
        ``first_order``, ``total`` and each one's interval (``first_order_low``, ...)."""
        import pandas as pd

        s = self["sensitivity"]
        table = pd.DataFrame({"first_order": s["first_order"], "total": s["total"]})
        for index in ("first_order", "total"):
            bounds = s.get(f"{index}_interval") or {}
            table[f"{index}_low"] = [bounds.get(k, [np.nan, np.nan])[0] for k in table.index]
            table[f"{index}_high"] = [bounds.get(k, [np.nan, np.nan])[1] for k in table.index]
        return table

    def plot(self) -> Any:
        """The run as a matplotlib figure: the histogram of the samples' peak
        catcher-bearing force, and the first-order and total Sobol indices of each uncertain
        input with their intervals."""
        return _plots.uncertainty(self.peak_forces(), self["peak_contact_force_n"],
                                  self.sensitivity_frame(), self._names)


class Modes(dict):
    """The damped modes of a flexible rotor at one spin speed: the ``modes --json`` object
    (``speed_rpm``; ``modes``, the rotor on its AMBs, and ``system_modes``, with the sleeves
    on their buffers; each mode ``frequency_hz``, ``natural_frequency_hz``,
    ``damping_ratio``, ``whirl`` and ``shape``, the lateral deflection at each node), as a
    dict."""

    def to_dict(self) -> Dict[str, Any]:
        """The ``modes --json`` object."""
        return dict(self)

    def to_pandas(self) -> Any:
        """One row per mode: ``system`` (``"rotor"`` on its AMBs, ``"with sleeves"``),
        ``mode`` (1-based, ascending), ``speed_rpm`` and the mode's figures."""
        import pandas as pd

        rows = [{"system": system, "mode": i + 1, "speed_rpm": self["speed_rpm"], **mode}
                for system, name in (("rotor", "modes"), ("with sleeves", "system_modes"))
                for i, mode in enumerate(self[name])]
        return pd.DataFrame(rows)


class Campbell(list):
    """The modes of a flexible rotor over a range of spin speeds: a list of :class:`Modes`,
    one per speed, drawn as a Campbell diagram."""

    def to_pandas(self) -> Any:
        """Every mode at every speed, one row each (see :meth:`Modes.to_pandas`)."""
        import pandas as pd

        return pd.concat([modes.to_pandas() for modes in self], ignore_index=True)

    def plot(self, system: str = "rotor", max_hz: Optional[float] = None) -> Any:
        """The Campbell diagram of ``system`` (``"rotor"`` or ``"with sleeves"``): each mode's
        damped frequency against spin speed, forward and backward whirl apart, with the
        synchronous (1X) line, where the modes it crosses are the critical speeds; shown up
        to ``max_hz`` (Hz; default three times the fastest spin's frequency)."""
        frame = self.to_pandas()
        return _plots.campbell(frame[frame["system"] == system], system, max_hz)


class Report(type(Path())):  # type: ignore[misc]
    """A written design report: the path of its ``index.html`` (a :class:`pathlib.Path`, as
    ``report`` has always given), with what the report was built from.

    Attributes:
        sweep: the sweep's results file the report read.
        log: the optimisation's evaluation log.
        recommended: the recommended design, key to value (``None`` without one).
        warnings: the report's warnings, as its page lists them.
    """

    def _attach(self, answer: Mapping[str, Any]) -> "Report":
        self._answer = dict(answer)
        self.sweep = Path(answer["sweep"]) if answer.get("sweep") else None
        self.log = Path(answer["log"]) if answer.get("log") else None
        self.recommended: Optional[Dict[str, float]] = answer.get("recommended")
        self.warnings: List[str] = list(answer.get("warnings") or [])
        return self

    def to_dict(self) -> Dict[str, Any]:
        """What ``report`` gave: ``html``, ``sweep``, ``log``, ``recommended``, ``warnings``."""
        return dict(self._answer)


def _scenario_columns(labels: Sequence[str], scenarios: ScenarioValues,
                      present: Iterable[str] = ()) -> Dict[str, np.ndarray]:
    """A float column per scenario key not among the ``present`` columns: the value each row's
    scenario (by its label) sets, NaN where it sets none. A key already a column (an axis, an
    uncertain input) keeps its column, which holds the value each drop was run with."""
    keys: List[str] = []
    present = set(present)
    for values in scenarios.values():
        keys.extend(k for k in values if k not in keys and k not in present)
    return {key: np.array([scenarios.get(label, {}).get(key, np.nan) for label in labels],
                          dtype=np.float64)
            for key in keys}


def _log_records(path: Path) -> List[Dict[str, Any]]:
    """The evaluation records of a log (JSON Lines), in the order written, its header left
    out."""
    with open(path, encoding="utf-8") as f:
        return [record for record in map(json.loads, f) if "seq" in record]


def _column(values: List[Any]) -> np.ndarray:
    """A numpy array of one column's JSON values (``None`` where the file's cell is empty)."""
    present = [v for v in values if v is not None]
    if not present:
        return np.array(values, dtype=object)
    if all(isinstance(v, bool) for v in present):
        return np.array(values, dtype=bool if len(present) == len(values) else object)
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        if len(present) == len(values) and all(isinstance(v, int) for v in values):
            return np.array(values, dtype=np.int64)
        return np.array([np.nan if v is None else v for v in values], dtype=np.float64)
    return np.array(values, dtype=object)


def read_trace(path: str) -> Dict[str, np.ndarray]:
    """The columns of a trace CSV, as written by the library."""
    with open(path, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    columns = {name: table[:, i].copy() for i, name in enumerate(names)}
    # A two-plane rotor's columns are each plane's, named `a_stick`, `b_stick`, ...
    for name in names:
        if name == "stick" or name.endswith("_stick"):
            columns[name] = columns[name].astype(bool)
    return columns
