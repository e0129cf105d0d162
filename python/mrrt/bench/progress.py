"""What a long command shows while it works, on stderr: a bar for the runs of a phase (on a
terminal only) and, for a command of several phases, one line as each phase begins."""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from typing import Any

from .._deadline import check_wall_time


class Silent:
    """A stream that drops everything (``-q``)."""

    def write(self, _: str) -> None:
        pass

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False


class Progress:
    """A one-line progress bar on stderr, drawn only when stderr is a terminal."""

    def __init__(self, total: int, label: str, stream: Any = None) -> None:
        self.total, self.label, self.done = max(total, 1), label, 0
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.t0 = time.monotonic()
        self._draw()

    def update(self, n: int = 1) -> None:
        self.done += n
        self._draw()
        check_wall_time(f"{self.label or 'runs'}: {self.done} of {self.total} done")

    def _draw(self) -> None:
        if not self.enabled:
            return
        frac = min(1.0, self.done / self.total)
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        elapsed = time.monotonic() - self.t0
        self.stream.write(f"\r{self.label} [{bar}] {self.done}/{self.total} {elapsed:5.1f} s")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


class Phases:
    """The phases of one command (``names``, in order): :meth:`begin` writes
    ``"<command>: [2/5] <name>: <detail> (12.3 s so far)"`` as each begins, whether or not
    stderr is a terminal; ``quiet`` writes nothing."""

    def __init__(
        self, command: str, names: Sequence[str], *, quiet: bool = False, stream: Any = None
    ) -> None:
        self.command, self.names = command, list(names)
        self.stream = Silent() if quiet else (sys.stderr if stream is None else stream)
        self.t0 = time.monotonic()

    def begin(self, name: str, detail: str = "") -> None:
        """Announce the phase ``name`` (one of ``names``)."""
        k = self.names.index(name) + 1
        check_wall_time(f"before {name}")
        so_far = time.monotonic() - self.t0
        text = f"{self.command}: [{k}/{len(self.names)}] {name}"
        text += f": {detail}" if detail else ""
        self.stream.write(f"{text} ({so_far:.1f} s so far)\n")
        self.stream.flush()

    def bar(self, total: int, label: str) -> Progress:
        """A bar for ``total`` steps of the current phase (drawn on a terminal only)."""
        return Progress(total, label, stream=self.stream)
