"""rotordrop from Python: rotor drops onto catcher bearings with an elastic buffer, and the
design study of that buffer.

The same engine as the ``rotordrop`` command line, one call per command::

    import rotordrop
    problem = rotordrop.examples.paper()       # or rotordrop.load("problems/paper.toml")
    problem["contact.friction_dynamic"] = 0.25  # --set contact.friction_dynamic=0.25
    drop = problem.simulate(kf=1e6, cf=2000, rpm=30000, trace=True)
    drop["peak_contact_force_n"]               # simulate --json
    drop.plot()                                # orbit, forces, whirl
    problem.sweep().to_pandas()                # sweep
    problem.optimize(seed=1).plot()            # optimize --json, and its convergence
    problem.report("results/report")           # report

Each result gives its tables as DataFrames and its figure by ``.plot()`` (pandas and
matplotlib are optional, imported only when asked for).

Every number comes from the Rust library; SI units throughout, each in the key's name
(``_n`` newtons, ``_m`` metres, ``_s`` seconds, ``_rpm`` revolutions per minute, ...).
Each run releases the GIL and uses all cores, as the command line does. Ctrl-C stops a sweep
or optimisation cleanly: the rows and evaluations already finished are in its results file,
and running it again resumes. See docs/python.md for a walk-through.
"""

import json
import os
import tempfile
from typing import (Any, Callable, Dict, List, Mapping, NamedTuple, Optional, Sequence, Tuple,
                    Union)

import numpy as np

from . import _core
from ._errors import InputError, MissingFileError, RotordropError, SimulationError
from ._results import (Campbell, Drop, Modes, Optimization, Report, Sweep, Uncertainty,
                       read_trace)

__all__ = [
    "load",
    "merge",
    "MissingFileError",
    "Problem",
    "Key",
    "Keys",
    "Drop",
    "Sweep",
    "Optimization",
    "Uncertainty",
    "Report",
    "Modes",
    "Campbell",
    "examples",
    "RotordropError",
    "InputError",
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


class Key(NamedTuple):
    """One numeric key of a problem's machine, as :meth:`Problem.keys` lists it."""

    #: The dotted key, e.g. ``"rotor.speed_rpm"``.
    key: str
    #: Its value in the problem (in ``unit``).
    value: float
    #: The unit of the value (``"N/m"``, ``"rpm"``; ``""`` for a pure number).
    unit: str
    #: The quantity's symbol (the paper's where it has one, e.g. ``"K_f"``), or ``""``.
    symbol: str
    #: A short name, e.g. ``"buffer stiffness"``.
    name: str
    #: What the problem's validation allows, e.g. ``"must be a finite number in (0, 1e12]
    #: (N/m)"``; ``None`` where it names no range of its own.
    allowed: Optional[str]


class Keys(list):
    """The keys of a problem, a list of :class:`Key`; prints as a table."""

    def __str__(self) -> str:
        width = max((len(k.key) for k in self), default=0)
        return "\n".join(f"{k.key:<{width}}  {k.value:<12.6g} {k.unit:<10} {k.allowed or ''}"
                         for k in self)

    def to_pandas(self) -> Any:
        """The keys as a DataFrame indexed by key (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self, columns=Key._fields).set_index("key")


class Problem:
    """A problem file with overrides: the machine, the drop and the design study. Made by
    :func:`load` or :mod:`rotordrop.examples`.

    Keys read and change as items, by the dotted keys of the command line's ``--set``:
    ``problem["rotor.mass_kg"]`` is the value (a default the file leaves out included), and
    ``problem["rotor.speed_rpm"] = 30000`` changes this problem, checked as ``--set`` is. The
    machine's sections read as attributes too: ``problem.rotor.speed_rpm``,
    ``problem.buffer.damping_n_s_per_m = 3000`` (the study's by item, ``problem["sweep.axis"]``,
    as ``sweep``, ``report`` and ``uncertainty`` are methods). :meth:`keys` lists every machine
    key with its unit and allowed range; :meth:`with_` gives a changed copy and leaves this one
    as it is. As on the command line, a run refuses an override of a study section it does not
    read (a ``sweep.axis`` set here makes :meth:`optimize` raise :class:`InputError`): set such
    keys on a copy, ``problem.with_({"sweep.axis": [...]}).sweep()``.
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

    def __getitem__(self, key: str) -> Any:
        """The value of ``key`` (``section.key``; a section gives its table as a dict).

        Raises:
            KeyError: the problem holds no such key.
        """
        text = _core.value(self._doc, key) if isinstance(key, str) else None
        if text is None:
            raise KeyError(f"{key!r}: not a key of {self.origin}")
        return json.loads(text)

    def __setitem__(self, key: str, value: Any) -> None:
        """Sets ``key`` to ``value`` in this problem, as ``--set key=value`` does.

        Raises:
            InputError: the key or value is not allowed (the problem stays as it was).
        """
        changed = self._changed({key: value})
        self._doc, self._overrides = changed._doc, changed._overrides

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and _core.value(self._doc, key) is not None

    def __getattr__(self, name: str) -> "Section":
        if not name.startswith("_") and isinstance(self.get(name), dict):
            return Section(self, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def get(self, key: str, default: Any = None) -> Any:
        """The value of ``key``, or ``default`` where the problem holds none."""
        try:
            return self[key]
        except KeyError:
            return default

    def keys(self) -> "Keys":
        """Every numeric key of the machine sections, as :class:`Key` tuples (key, value,
        unit, symbol, name, allowed), in the order of the sections. Units and ranges are the
        library's: the schema's unit and what validation allows."""
        return Keys(Key(**entry) for entry in json.loads(_core.keys(self._doc)))

    def with_(self, overrides: Optional[Mapping[str, Any]] = None, /,
              **keywords: Any) -> "Problem":
        """A copy with more overrides, as a mapping of dotted keys or as keywords (for keys
        that are Python names, e.g. none of the dotted ones); a key given again takes its new
        value: ``problem.with_({"buffer.damping_n_s_per_m": 3000})``.

        Raises:
            InputError: a key or value is not allowed.
        """
        return self._changed({**(overrides or {}), **keywords})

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
        options = _shorthands(kf=kf, cf=cf, rpm=rpm, duration=duration)
        if not trace:
            return Drop(self, json.loads(_core.simulate(self._doc, options, None)), None)
        if trace is True:
            with tempfile.TemporaryDirectory(prefix="rotordrop-") as scratch:
                return self._traced(options, os.path.join(scratch, "trace.csv"))
        return self._traced(options, os.fspath(trace))

    def modes(self, rpm: Optional[float] = None) -> Modes:
        """The damped modes of a flexible rotor (``model.rotor = "flexible"``): the command
        line's ``modes``.

        Args:
            rpm: spin speed (rpm); default ``rotor.speed_rpm``.

        Raises:
            InputError: the rotor is not flexible, or an override is one modes never reads.
        """
        return Modes(json.loads(_core.modes(self._doc, _shorthands(rpm=rpm))))

    def campbell(self, speeds_rpm: Any) -> Campbell:
        """The modes at each of ``speeds_rpm`` (rpm), for a Campbell diagram
        (:meth:`Campbell.plot`)."""
        return Campbell(self.modes(rpm=rpm) for rpm in speeds_rpm)

    def _names(self) -> Dict[str, str]:
        """Each machine key's name for a figure: ``"buffer stiffness K_f (N/m)"``."""
        return {k.key: " ".join(p for p in (k.name, k.symbol, f"({k.unit})" if k.unit else "")
                                if p) for k in self.keys()}

    def _scenarios(self) -> Dict[str, Dict[str, float]]:
        """The study's scenarios, label to the values it sets."""
        return json.loads(_core.scenarios(self._doc))

    def _traced(self, options: List[Tuple[str, float]], path: str) -> "Drop":
        metrics = json.loads(_core.simulate(self._doc, options, path))
        return Drop(self, metrics, read_trace(path))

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
            axis keys, each scenario key, ``scenario``, then the file's columns).

        Raises:
            InputError: bad problem or option; no ``[sweep]`` section.
            KeyboardInterrupt: on Ctrl-C, once the drops under way have been stored.
        """
        with _progress(progress) as relay:
            answer = json.loads(_core.sweep(
                self._doc, os.fspath(results), _path(out), shard, shard_count, relay))
        axes = answer["columns"][:answer["columns"].index("scenario")]
        return Sweep(answer["columns"], answer["rows"], answer["outcome"], axes,
                     self._scenarios(), self._names())

    def optimize(
        self,
        method: Optional[str] = None,
        seed: Optional[int] = None,
        max_evals: Optional[int] = None,
        *,
        log: Optional[PathLike] = None,
        results: PathLike = "results",
        progress: Progress = True,
    ) -> Optimization:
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
            the :class:`Optimization`: the ``optimize --json`` object as a dict (``best``
            (key to value), ``objective``, ``components``, ``constraints`` (margins),
            ``feasible``, ``per_scenario``, ``evaluations``, ``simulations``,
            ``fresh_evaluations``, ``history``, ``options`` and ``log``), with its tables as
            DataFrames and its convergence as a figure.

        Raises:
            InputError: bad problem or option.
            RotordropError: the optimiser stopped for a reason of its own.
            KeyboardInterrupt: on Ctrl-C, once the evaluations under way have been logged.
        """
        with _progress(progress) as relay:
            answer = json.loads(_core.optimize(
                self._doc, os.fspath(results), method, seed, max_evals, _path(log), relay))
        return Optimization(answer, self._scenarios())

    def uncertainty(
        self,
        kf: Optional[float] = None,
        cf: Optional[float] = None,
        samples: Optional[int] = None,
        *,
        rpm: Optional[float] = None,
        duration: Optional[float] = None,
        out: Optional[PathLike] = None,
        results: PathLike = "results",
        shard: Optional[str] = None,
        shard_count: Optional[int] = None,
        progress: Progress = True,
    ) -> Uncertainty:
        """Runs one buffer design under the ``[uncertainty]`` distributions: the command
        line's ``uncertainty``. Every drop is appended to a CSV as it completes, so an
        interrupted run resumes.

        Args:
            kf: buffer stiffness K_f (N/m) of the design; default the problem's.
            cf: buffer damping C_f (N s/m) of the design; default the problem's.
            samples: Sobol samples (default ``uncertainty.samples``).
            rpm: initial spin speed (rpm); overrides ``rotor.speed_rpm``.
            duration: simulated time after the drop (s); overrides ``simulation.duration_s``.
            out: the samples' CSV; default ``<results>/<problem>-<hash>.uncertainty.csv``.
            results: directory of results files not named explicitly (``--results``).
            shard, shard_count: one shard of the drops, as for :meth:`sweep`.
            progress: as for :meth:`sweep`.

        Returns:
            while drops of other shards are missing from ``out``, the shard's progress as a
            dict (``results``, ``drops``, ``shard``, ``shard_drops``, ``simulated``,
            ``skipped``); once all are in, the :class:`Uncertainty`: the ``uncertainty --json`` object as a dict (``samples``, ``failure_probability`` (per
            constraint and ``any``, each ``{estimate, ci_low, ci_high}``),
            ``peak_contact_force_n`` (``{mean, p50, p95, p99, max}`` in N), ``sensitivity``
            (``{first_order, total}`` by key), ``results``, ``drops`` and ``simulated``), with
            its drops, probabilities and indices as DataFrames and their figure.

        Raises:
            InputError: bad problem, distribution or option.
            KeyboardInterrupt: on Ctrl-C, leaving a resumable CSV.
        """
        options = _shorthands(kf=kf, cf=cf, rpm=rpm, duration=duration)
        with _progress(progress) as relay:
            answer = json.loads(_core.uncertainty(
                self._doc, os.fspath(results), options, samples, _path(out), shard,
                shard_count, relay))
        return Uncertainty(answer, self._scenarios(), self._names())

    def report(
        self,
        out: PathLike,
        *,
        results: PathLike = "results",
        progress: Progress = True,
    ) -> Report:
        """Writes the design report (``index.html``, ``report.md`` and ``figures/``) into
        ``out``: the command line's ``report``. Reuses the sweep and optimisation results
        under ``results`` and runs only what is missing.

        Returns:
            the path of ``index.html``, a :class:`Report` (a :class:`pathlib.Path`) that also
            names the results it read and the recommended design.

        Raises:
            InputError: bad problem or option.
            KeyboardInterrupt: on Ctrl-C, leaving resumable results.
        """
        with _progress(progress) as relay:
            answer = json.loads(_core.report(
                self._doc, os.fspath(results), os.fspath(out), relay))
        return Report(answer["html"])._attach(answer)


class Section:
    """A section of a problem read and changed by attribute: ``problem.rotor.speed_rpm``."""

    __slots__ = ("_problem", "_name")

    def __init__(self, problem: Problem, name: str) -> None:
        object.__setattr__(self, "_problem", problem)
        object.__setattr__(self, "_name", name)

    def __getattr__(self, name: str) -> Any:
        key = f"{self._name}.{name}"
        value = self._problem.get(key)
        if value is None:
            raise AttributeError(f"{key!r}: not a key of {self._problem.origin}")
        return Section(self._problem, key) if isinstance(value, dict) else value

    def __setattr__(self, name: str, value: Any) -> None:
        self._problem[f"{self._name}.{name}"] = value

    def __dir__(self) -> List[str]:
        return sorted(self._problem[self._name])

    def __repr__(self) -> str:
        return f"<rotordrop section {self._name}: {self._problem[self._name]!r}>"


def _path(path: Optional[PathLike]) -> Optional[str]:
    return None if path is None else os.fspath(path)


def _shorthands(**values: Optional[float]) -> List[Tuple[str, float]]:
    """The shorthand options given (``kf``, ``cf``, ``rpm``, ``duration``) as the
    (keyword, value) pairs the extension takes."""
    return [(name, float(value)) for name, value in values.items() if value is not None]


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


# Last: the examples make `Problem`s.
from . import examples  # noqa: E402
