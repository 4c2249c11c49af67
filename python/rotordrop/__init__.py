"""rotordrop from Python: rotor drops onto catcher bearings with an elastic buffer, and the
design study of that buffer.

The same engine as the ``rotordrop`` command line, one call per command::

    import rotordrop
    problem = rotordrop.load("problems/paper.toml")
    drop = problem.simulate(kf=1e6, cf=2000, rpm=20000, trace=True)
    drop.metrics["peak_contact_force_n"]      # simulate --json
    problem.sweep()                            # sweep
    problem.optimize(seed=1)                   # optimize --json
    problem.report("results/report")           # report

Every number comes from the Rust library; SI units throughout, each in the key's name
(``_n`` newtons, ``_m`` metres, ``_s`` seconds, ``_rpm`` revolutions per minute, ...).
Each run releases the GIL and uses all cores, as the command line does. Ctrl-C stops a sweep
or optimisation cleanly: the rows and evaluations already finished are in its results file,
and running it again resumes. See docs/python.md for a walk-through.
"""

import json
import os
import tempfile
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._errors import InputError, MissingFileError, RotordropError, SimulationError

__all__ = [
    "load",
    "merge",
    "Problem",
    "Drop",
    "Sweep",
    "RotordropError",
    "InputError",
    "MissingFileError",
    "SimulationError",
    "__version__",
]

__version__: str = _core.__version__

PathLike = Union[str, os.PathLike]
#: A progress callback: takes one event dict, ``{"kind": "cases", "done": int, "total": int}``,
#: ``{"kind": "evaluations", "requested": int, "budget": int, "best": float, "round": int}``,
#: ``{"kind": "stage", "name": str}`` or ``{"kind": "finished"}``. Called from worker threads.
Progress = Union[bool, None, Callable[[Dict[str, Any]], Any]]


def load(path: PathLike, **overrides: Any) -> "Problem":
    """Reads a problem file (TOML, with the files it ``extends``) and applies overrides.

    Args:
        path: the problem file, e.g. ``"problems/paper.toml"``.
        **overrides: dotted problem keys, as the command line's ``--set section.key=value``,
            each with its unit in its name: ``load(path, **{"rotor.speed_rpm": 25000})``.
            Values are numbers, bools, strings, lists or dicts (a dict is a TOML table, so
            ``"sweep.axis"`` takes a list of dicts ``{"key", "min", "max", "points", "scale"}``).

    The machine sections are checked at once; the study sections (objective, design,
    scenarios, sweep, optimise, report) when a run reads them.

    Raises:
        InputError: the file cannot be read, a key or value is not allowed (the command
            line's message: file or option, key, value and what is allowed).
    """
    return Problem(_core.Doc.load(os.fspath(path)), {})._changed(overrides)


def merge(files: Sequence[PathLike], out: PathLike,
          problem: Optional["Problem"] = None) -> Dict[str, Any]:
    """Joins sweep shard files into ``out``, every row checked: the command line's ``merge``.

    Args:
        files: the shard files.
        out: the merged file (CSV).
        problem: the :class:`Problem` the shards belong to: checks them against it, and
            raises :class:`InputError` listing the cases no shard holds (``--problem``).

    Returns:
        ``out``, ``rows`` (rows written), ``duplicates`` (rows dropped as repeated) and
        ``cut_short`` (inputs whose last row was cut short and left out).
    """
    doc = None if problem is None else problem._doc
    return json.loads(_core.merge([os.fspath(f) for f in files], os.fspath(out), doc))


class Problem:
    """A problem file with overrides: the machine, the drop and the design study.

    Immutable: :meth:`with_` gives a changed copy. Made by :func:`load`.
    """

    __slots__ = ("_doc", "_overrides")

    def __init__(self, doc: "_core.Doc", overrides: Mapping[str, Any]) -> None:
        self._doc = doc
        self._overrides = dict(overrides)

    @property
    def origin(self) -> str:
        """The problem file, as given to :func:`load`."""
        return self._doc.origin

    @property
    def overrides(self) -> Dict[str, Any]:
        """The overrides applied to the file, dotted key to value, in order."""
        return dict(self._overrides)

    def __repr__(self) -> str:
        changed = "".join(f", {k!r}: {v!r}" for k, v in self._overrides.items())
        return f"rotordrop.load({self.origin!r}{', **{' + changed[2:] + '}' if changed else ''})"

    def with_(self, **overrides: Any) -> "Problem":
        """A copy with more overrides (dotted keys, as in :func:`load`); a key given again
        takes its new value: ``problem.with_(**{"buffer.damping_n_s_per_m": 3000})``.

        Raises:
            InputError: a key or value is not allowed.
        """
        return self._changed(overrides)

    def _changed(self, overrides: Mapping[str, Any]) -> "Problem":
        if not overrides:
            return self
        doc = self._doc.overridden(list(overrides.items()))
        merged = {k: v for k, v in self._overrides.items() if k not in overrides}
        merged.update(overrides)
        return Problem(doc, merged)

    def simulate(
        self,
        kf: Optional[float] = None,
        cf: Optional[float] = None,
        rpm: Optional[float] = None,
        duration: Optional[float] = None,
        trace: Union[bool, PathLike] = False,
    ) -> "Drop":
        """Simulates one drop: the command line's ``simulate``.

        Args:
            kf: buffer stiffness K_f (N/m); overrides ``buffer.stiffness_n_per_m``.
            cf: buffer damping C_f (N s/m); overrides ``buffer.damping_n_s_per_m``.
            rpm: initial spin speed (rpm); overrides ``rotor.speed_rpm``.
            duration: simulated time after the drop (s); overrides ``simulation.duration_s``.
            trace: ``True`` to keep the sampled time history in :attr:`Drop.trace`; a path to
                also write it there as CSV (``simulate --trace FILE.csv``).

        A number given for a key that an override of :func:`load` or :meth:`with_` already
        sets is refused (:class:`InputError`), as ``simulate --set KEY=V --kf ...`` is: one
        value per key, never one of two silently.

        Returns:
            the :class:`Drop`, whose ``metrics`` are those of ``simulate --json``.

        Raises:
            InputError: a value is not allowed, or an override is a study key (one drop
                reads only the machine sections).
            SimulationError: the drop could not be carried to its end (``.cause``,
                ``.time_s``).
        """
        options = [(name, float(value)) for name, value in
                   (("kf", kf), ("cf", cf), ("rpm", rpm), ("duration", duration))
                   if value is not None]
        if not trace:
            return Drop(self, json.loads(_core.simulate(self._doc, options, None)), None)
        if trace is True:
            with tempfile.TemporaryDirectory(prefix="rotordrop-") as scratch:
                return self._traced(options, os.path.join(scratch, "trace.csv"))
        return self._traced(options, os.fspath(trace))

    def _traced(self, options: List[Tuple[str, float]], path: str) -> "Drop":
        metrics = json.loads(_core.simulate(self._doc, options, path))
        return Drop(self, metrics, _read_trace(path))

    def modes(self, rpm: Optional[float] = None) -> Dict[str, Any]:
        """A flexible rotor's (``model.rotor = "flexible"``) natural frequencies: the command
        line's ``modes --json``.

        Args:
            rpm: spin speed (rpm); overrides ``rotor.speed_rpm``.

        Returns:
            ``speed_rpm``, ``modes`` (on the AMBs) and ``system_modes`` (with the sleeves on
            their buffers), each a list of ``{frequency_hz, natural_frequency_hz,
            damping_ratio, whirl}`` ascending.

        Raises:
            InputError: the rotor is not flexible, or an override is of a section ``modes``
                never reads.
        """
        options = [] if rpm is None else [("rpm", float(rpm))]
        return json.loads(_core.modes(self._doc, options))

    def sweep(
        self,
        out: Optional[PathLike] = None,
        progress: Progress = True,
        *,
        results: PathLike = "results",
        shard: Optional[str] = None,
        shard_count: Optional[int] = None,
    ) -> "Sweep":
        """Evaluates the ``[sweep]`` grid under every scenario, in parallel: the command
        line's ``sweep``. Each row is appended to the results file as its case completes, and
        an existing file of the same problem is resumed, so an interrupted sweep loses nothing.

        Args:
            out: the results file (CSV); default ``<results>/<problem>-<hash>.sweep.csv``.
            progress: ``True`` for a tqdm bar (when tqdm is installed), ``False`` for none, or
                a callable taking each event dict (see :data:`Progress`).
            results: directory of results files not named explicitly (``--results``).
            shard: ``"I/N"`` to run only shard I of N (``--shard``); default from the
                batch system's environment, as on the command line (docs/cluster.md).
            shard_count: the number of shards when the index comes from the environment
                (``--shard-count``).

        Returns:
            the file's rows in case order as a :class:`Sweep`: a dict of numpy columns (the
            axis keys, ``scenario``, then the file's columns).

        Raises:
            InputError: bad problem or option; no ``[sweep]`` section.
            KeyboardInterrupt: on Ctrl-C, once the drops under way have been stored.
        """
        with _progress(progress) as relay:
            answer = json.loads(_core.sweep(
                self._doc, os.fspath(results), _path(out), shard, shard_count, relay))
        return Sweep(answer["columns"], answer["rows"], answer["outcome"])

    def optimize(
        self,
        method: Optional[str] = None,
        seed: Optional[int] = None,
        max_evals: Optional[int] = None,
        *,
        log: Optional[PathLike] = None,
        results: PathLike = "results",
        progress: Progress = True,
    ) -> Dict[str, Any]:
        """Searches the ``[design]`` space for the best buffer over the ``[scenarios]``: the
        command line's ``optimize``. Every evaluation is logged as it completes, and an
        existing log of the same problem is replayed, so an interrupted run resumes.

        Args:
            method: ``"pso"``, ``"nelder-mead"`` or ``"global-local"`` (default: the
                problem's ``[optimise]`` method).
            seed: random seed of the swarm.
            max_evals: most designs to evaluate.
            log: the evaluation log (JSON Lines); default
                ``<results>/<problem>-<hash>.evals.jsonl``.
            results: directory of results files not named explicitly (``--results``).
            progress: as for :meth:`sweep`.

        Returns:
            the ``optimize --json`` object: ``best`` (key to value), ``objective``,
            ``components``, ``constraints`` (margins), ``feasible``, ``per_scenario``,
            ``evaluations``, ``simulations``, ``fresh_evaluations``, ``history``,
            ``options`` and ``log``.

        Raises:
            InputError: bad problem or option.
            RotordropError: the optimiser stopped for a reason of its own.
            KeyboardInterrupt: on Ctrl-C, once the evaluations under way have been logged.
        """
        with _progress(progress) as relay:
            return json.loads(_core.optimize(
                self._doc, os.fspath(results), method, seed, max_evals, _path(log), relay))

    def uncertainty(
        self,
        kf: Optional[float] = None,
        cf: Optional[float] = None,
        samples: Optional[int] = None,
        *,
        out: Optional[PathLike] = None,
        results: PathLike = "results",
        shard: Optional[str] = None,
        shard_count: Optional[int] = None,
        progress: Progress = True,
    ) -> Dict[str, Any]:
        """Runs one buffer design under the ``[uncertainty]`` distributions: the command
        line's ``uncertainty``. Every drop is appended to a CSV as it completes, so an
        interrupted run resumes.

        Args:
            kf: buffer stiffness K_f (N/m) of the design; default the problem's.
            cf: buffer damping C_f (N s/m) of the design; default the problem's.
            samples: Sobol samples (default ``uncertainty.samples``).
            out: the samples' CSV; default ``<results>/<problem>-<hash>.uncertainty.csv``.
            results: directory of results files not named explicitly (``--results``).
            shard, shard_count: one shard of the drops, as for :meth:`sweep`.
            progress: as for :meth:`sweep`.

        Returns:
            while drops of other shards are missing from ``out``, the shard's progress:
            ``results``, ``drops``, ``shard``, ``shard_drops``, ``simulated``, ``skipped``;
            once all are in, the ``uncertainty --json`` object: ``samples``, ``failure_probability`` (per
            constraint and ``any``, each ``{estimate, ci_low, ci_high}``),
            ``peak_contact_force_n`` (``{mean, p50, p95, p99, max}`` in N), ``sensitivity``
            (``{first_order, total}`` by key), ``results``, ``drops`` and ``simulated``.

        Raises:
            InputError: bad problem, distribution or option.
            KeyboardInterrupt: on Ctrl-C, leaving a resumable CSV.
        """
        with _progress(progress) as relay:
            return json.loads(_core.uncertainty(
                self._doc, os.fspath(results), kf, cf, samples, _path(out), shard,
                shard_count, relay))

    def report(
        self,
        out: PathLike,
        *,
        results: PathLike = "results",
        progress: Progress = True,
    ) -> Path:
        """Writes the design report (``index.html``, ``report.md`` and ``figures/``) into
        ``out``: the command line's ``report``. Reuses the sweep and optimisation results
        under ``results`` and runs only what is missing.

        Returns:
            the path of ``index.html``.

        Raises:
            InputError: bad problem or option.
            KeyboardInterrupt: on Ctrl-C, leaving resumable results.
        """
        with _progress(progress) as relay:
            answer = json.loads(_core.report(
                self._doc, os.fspath(results), os.fspath(out), relay))
        return Path(answer["html"])


class Drop:
    """One simulated drop.

    Attributes:
        problem: the :class:`Problem` it was run from.
        metrics: the drop's figures with the keys of ``simulate --json`` (SI units, unit in
            each key's name), e.g. ``peak_contact_force_n``, ``whirl_class``,
            ``max_rotor_radius_m``, ``warnings``.
        trace: the sampled time history when simulated with ``trace``, else ``None``: one
            numpy array per column of the trace CSV (``t_s``, ``rotor_x_m``, ``rotor_y_m``,
            ..., ``race_force_n``, ``friction_force_n``, ``stick`` (bool), ...); for a
            two-plane rotor each plane's, named ``a_rotor_x_m``, ``b_rotor_x_m``, ... .
            ``metrics["bearings"]`` lists each bearing plane's figures.
    """

    __slots__ = ("problem", "metrics", "trace")

    def __init__(self, problem: Problem, metrics: Dict[str, Any],
                 trace: Optional[Dict[str, np.ndarray]]) -> None:
        self.problem = problem
        self.metrics = metrics
        self.trace = trace

    def __repr__(self) -> str:
        peak = self.metrics.get("peak_contact_force_n")
        return f"<rotordrop.Drop peak_contact_force_n={peak!r} whirl={self.metrics.get('whirl_class')!r}>"

    def to_pandas(self) -> Any:
        """The trace as a pandas DataFrame indexed by ``t_s`` (needs pandas, and a drop
        simulated with ``trace``)."""
        if self.trace is None:
            raise ValueError("this drop has no trace: simulate it with trace=True")
        import pandas as pd

        return pd.DataFrame(self.trace).set_index("t_s")


class Sweep(dict):
    """The rows of a sweep's results file in case order: a dict of numpy columns (the axis
    keys, ``scenario``, then ``objective``, ``feasible``, ``failure``,
    ``peak_contact_force_n``, ... ``margin_<constraint>``, ``warnings``).

    Numeric columns are float arrays, with NaN where a drop failed; integer and flag columns
    stay integers and bools where every drop has them; text columns, and columns empty in
    every row (e.g. ``failure`` when no drop failed), are object arrays with ``None`` where
    empty.

    Attributes:
        path: the results file.
        cases: cases in the whole sweep; ``shard_cases`` those of the shard run.
        evaluated: cases simulated by this call; ``skipped`` those found already done.
    """

    def __init__(self, columns: Sequence[str], rows: Sequence[Sequence[Any]],
                 outcome: Mapping[str, Any]) -> None:
        super().__init__((name, _column([row[i] for row in rows]))
                         for i, name in enumerate(columns))
        self.path = Path(outcome["path"])
        self.cases: int = outcome["cases"]
        self.shard_cases: int = outcome["shard_cases"]
        self.evaluated: int = outcome["evaluated"]
        self.skipped: int = outcome["skipped"]

    def to_pandas(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(dict(self))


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


def _read_trace(path: str) -> Dict[str, np.ndarray]:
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


def _path(path: Optional[PathLike]) -> Optional[str]:
    return None if path is None else os.fspath(path)


class _progress:
    """The callback a run tells its progress to: the caller's, a tqdm bar, or none."""

    def __init__(self, progress: Progress) -> None:
        self._bar: Any = None
        self._tqdm: Any = None
        if callable(progress):
            self.callback: Optional[Callable[[Dict[str, Any]], Any]] = progress
        elif progress:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                self.callback = None
            else:
                self._tqdm = tqdm
                self.callback = self._show
        else:
            self.callback = None

    def __enter__(self) -> Optional[Callable[[Dict[str, Any]], Any]]:
        return self.callback

    def __exit__(self, *exc: Any) -> None:
        self._close()

    def _show(self, event: Dict[str, Any]) -> None:
        kind = event["kind"]
        if kind == "stage":
            self._tqdm.write(f"rotordrop: {event['name']}")
        elif kind == "cases":
            self._update(event["done"], event["total"], "cases", None)
        elif kind == "evaluations":
            self._update(event["requested"], event["budget"], "evaluations",
                         f"best {event['best']:.6e}")
        elif kind == "finished":
            self._close()

    def _update(self, position: int, total: int, unit: str, message: Optional[str]) -> None:
        if self._bar is None:
            self._bar = self._tqdm(total=total, unit=f" {unit}", unit_scale=False)
        self._bar.n = min(position, total)
        if message is not None:
            self._bar.set_postfix_str(message, refresh=False)
        self._bar.refresh()

    def _close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
