"""Types of the extension module `rotordrop._core` (src/python.rs): the library's command
functions, taking a parsed problem and giving their results as the JSON the command line
prints. Use the `rotordrop` package rather than this module."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

__version__: str

class Doc:
    """A problem file as written, with its overrides; immutable."""

    @staticmethod
    def load(path: str) -> "Doc":
        """Reads a problem file and the files it extends; raises InputError."""
    def overridden(self, assignments: Sequence[Tuple[str, Any]]) -> "Doc":
        """A copy with `--set key=value` overrides applied in order, the machine checked."""
    @property
    def origin(self) -> str:
        """The file the problem came from."""

def simulate(doc: Doc, options: List[Tuple[str, float]], trace: Optional[str] = None) -> str:
    """One drop (`simulate`); `options` are ("kf" | "cf" | "rpm" | "duration", value) pairs in
    N/m, N s/m, rpm and s; writes the trace CSV to `trace`; gives the metrics as JSON."""

def sweep(doc: Doc, results: str, out: Optional[str] = None, shard: Optional[str] = None,
          shard_count: Optional[int] = None,
          progress: Optional[Callable[[Dict[str, Any]], Any]] = None) -> str:
    """The sweep (`sweep`); gives `{"outcome", "columns", "rows"}` as JSON."""

def optimize(doc: Doc, results: str, method: Optional[str] = None, seed: Optional[int] = None,
             max_evals: Optional[int] = None, log: Optional[str] = None,
             progress: Optional[Callable[[Dict[str, Any]], Any]] = None) -> str:
    """The optimisation (`optimize`); gives the `optimize --json` object as JSON."""

def uncertainty(doc: Doc, results: str, options: List[Tuple[str, float]],
                samples: Optional[int] = None, out: Optional[str] = None,
                shard: Optional[str] = None, shard_count: Optional[int] = None,
                progress: Optional[Callable[[Dict[str, Any]], Any]] = None) -> str:
    """One design under `[uncertainty]` (`uncertainty`); `options` as for `simulate`; gives the `uncertainty --json`
    object as JSON, or the shard's progress while other shards' drops are missing."""

def merge(files: List[str], out: str, doc: Optional[Doc] = None) -> str:
    """Joins sweep shard files (`merge`); gives `{"out", "rows", "duplicates", "cut_short"}`
    as JSON."""

def modes(doc: Doc, options: List[Tuple[str, float]]) -> str:
    """A flexible rotor's modes (`modes`); `options` are ("rpm", value) pairs; gives the
    `modes --json` object as JSON."""

def report(doc: Doc, results: str, out: str,
           progress: Optional[Callable[[Dict[str, Any]], Any]] = None) -> str:
    """The report (`report`); gives `{"html", "sweep", "log", "recommended", "warnings"}` as
    JSON."""

def value(doc: Doc, key: str) -> Optional[str]:
    """The value of `key` as JSON (as written, else as the machine resolves it); None for a
    key the problem does not hold."""

def keys(doc: Doc) -> str:
    """Every numeric machine key as JSON: `[{"key", "value", "symbol", "name", "unit",
    "allowed"}]`."""

def scenarios(doc: Doc) -> str:
    """The study's listed scenarios as JSON, `{label: {key: value}}`."""

def example_names() -> List[str]:
    """The bundled problem files, e.g. "paper.toml"."""

def example(name: str) -> Doc:
    """The bundled problem file `name`; raises KeyError for another name."""
