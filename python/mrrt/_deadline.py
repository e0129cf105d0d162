"""A whole command's wall-clock limit (``--wall-time`` of ``mrrt bench`` and ``mrrt
reproduce``): set once when the command starts, read as its work progresses, and raised in
the main thread by a timer the moment it passes, whatever the command is waiting on."""

from __future__ import annotations

import signal
import threading
import time
from typing import Any


class WallTimeExceeded(Exception):
    """A command passed its wall-clock limit (``--wall-time``)."""

    def __init__(self, seconds: float, where: str) -> None:
        super().__init__(
            f"stopped at its wall-clock limit of {seconds:g} s ({where}); nothing more was "
            "written: raise --wall-time, or give fewer seeds, maps or planners"
        )


#: When this module was first imported: for the ``mrrt`` command, the start of the process
#: but for the interpreter's own few milliseconds (``mrrt`` imports it first).
STARTED = time.monotonic()

_deadline: list[tuple[float, float]] = []
_where = ["starting"]
_previous: list[Any] = []
_origin: list[float] = []


def count_from_process_start() -> None:
    """Count every later limit from the process's start, not from the call that sets it
    (the ``mrrt`` command: its imports are part of the time it is given)."""
    _origin[:] = [STARTED]


def limit_wall_time(seconds: float | None) -> None:
    """From now on (or from the process's start, after :func:`count_from_process_start`),
    :func:`check_wall_time` stops the command once ``seconds`` have passed,
    and so does a timer (``SIGALRM``, when called from the main thread) that raises
    :class:`WallTimeExceeded` there even while it waits on runs under way (``None``: no
    limit, the timer cancelled)."""
    from . import _core

    _deadline.clear()
    _where[0] = "starting"
    left = None
    if seconds is not None:
        now = time.monotonic()
        origin = _origin[0] if _origin else now
        _deadline.append((origin + seconds, seconds))
        left = max(origin + seconds - now, 0.0)
    # The core's calls under way stop at the same moment (as if their time limit had passed).
    _core.set_deadline(left)
    _alarm(left)


def _alarm(seconds: float | None) -> None:
    if threading.current_thread() is not threading.main_thread():
        return
    if not hasattr(signal, "setitimer"):  # no POSIX timers: the checks between runs remain
        return
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    if _previous:
        signal.signal(signal.SIGALRM, _previous.pop())
    if seconds is not None:
        _previous.append(signal.signal(signal.SIGALRM, _on_alarm))
        signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-6))


def _on_alarm(signum: int, frame: Any) -> None:
    if _deadline:
        raise wall_time_exceeded()


def check_wall_time(where: str) -> None:
    """Raise :class:`WallTimeExceeded` when the limit set by :func:`limit_wall_time` passed;
    ``where`` says what the command was doing (and is kept for the timer's message)."""
    _where[0] = where
    if wall_time_passed():
        raise wall_time_exceeded()


def wall_time_passed() -> bool:
    """Whether the limit set by :func:`limit_wall_time` has passed."""
    return bool(_deadline) and time.monotonic() > _deadline[0][0]


def wall_time_exceeded() -> WallTimeExceeded:
    """The error for the limit that passed, saying what the command was last doing."""
    return WallTimeExceeded(_deadline[0][1] if _deadline else 0.0, _where[0])
