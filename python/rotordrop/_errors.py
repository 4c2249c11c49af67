"""The exceptions of rotordrop, raised by the extension module with the library's messages."""

import errno
from typing import Any, Dict, Optional


class RotordropError(Exception):
    """A rotordrop run failed: an optimiser that stopped, or an internal error (which is a
    bug: please report it). The base of every rotordrop error."""


class InputError(RotordropError, ValueError):
    """Bad input: a problem file, key, override or option that is not allowed, or a results
    file or log that the run cannot use. The message is
    the command line's (exit code 2): the file or option, the key, the value and what is
    allowed."""


class SimulationError(RotordropError):
    """A drop could not be carried to its end (the command line's exit code 1).

    Attributes:
        cause: why it stopped, as the library's ``StopCause`` in JSON form: ``cause["kind"]``
            is ``"step_collapsed"``, ``"diverged"``, ``"step_budget"`` or ``"non_finite"``, with
            its numbers (SI units, e.g. ``t`` in s).
        time_s: simulated time after the drop at which it stopped (s).
    """

    def __init__(self, message: str, cause: Optional[Dict[str, Any]] = None,
                 time_s: Optional[float] = None) -> None:
        super().__init__(message)
        self.cause: Dict[str, Any] = dict(cause or {})
        self.time_s: Optional[float] = time_s


class MissingFileError(InputError, FileNotFoundError):
    """A file the run must read does not exist: both an :class:`InputError` and a
    ``FileNotFoundError``, so ``except FileNotFoundError`` catches it as for ``open``.

    Attributes:
        filename: the file, as it was named.
    """

    def __init__(self, message: str, filename: Optional[str] = None) -> None:
        super().__init__(message)
        self.errno = errno.ENOENT
        self.strerror = message
        self.filename = filename

    def __str__(self) -> str:
        return self.strerror
