"""A whole command's wall-clock limit (``--wall-time`` of ``mrrt bench`` and ``mrrt
reproduce``): set once when the command starts, read as its work progresses."""

from __future__ import annotations

import time


class WallTimeExceeded(Exception):
    """A command passed its wall-clock limit (``--wall-time``)."""

    def __init__(self, seconds: float, where: str) -> None:
        super().__init__(
            f"stopped at its wall-clock limit of {seconds:g} s ({where}); nothing more was "
            "written: raise --wall-time, or give fewer seeds, maps or planners"
        )


_deadline: list[tuple[float, float]] = []


def limit_wall_time(seconds: float | None) -> None:
    """From now on, :func:`check_wall_time` stops the command once ``seconds`` have passed
    (``None``: no limit)."""
    from . import _core

    _deadline.clear()
    if seconds is not None:
        _deadline.append((time.monotonic() + seconds, seconds))
    # The core's calls under way stop at the same moment (as if their time limit had passed).
    _core.set_deadline(seconds)


def check_wall_time(where: str) -> None:
    """Raise :class:`WallTimeExceeded` when the limit set by :func:`limit_wall_time` passed."""
    if _deadline and time.monotonic() > _deadline[0][0]:
        raise WallTimeExceeded(_deadline[0][1], where)
