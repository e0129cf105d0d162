"""Threads and child processes of a benchmark that stop at once: on Ctrl-C or at the
wall-clock limit, the runs not yet started are cancelled, the child processes killed, and the
caller does not wait for the runs under way (the core's calls among them stop at the same
moment; :func:`mrrt.cli.console` then exits without joining their threads)."""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import subprocess
import threading
from collections.abc import Iterator, Sequence

_children: set[subprocess.Popen[bytes]] = set()
_lock = threading.Lock()


@contextlib.contextmanager
def threads(jobs: int) -> Iterator[cf.ThreadPoolExecutor]:
    """A thread pool that, left by an exception, neither waits for its running tasks nor
    starts its queued ones, and kills the child processes :func:`run_child` started."""
    pool = cf.ThreadPoolExecutor(jobs)
    try:
        yield pool
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        kill_children()
        raise
    pool.shutdown(wait=True)


def run_child(args: Sequence[str], data: bytes) -> tuple[int, bytes, bytes]:
    """Run ``args`` with ``data`` on its stdin; its exit status, stdout and stderr. The
    process is known to :func:`kill_children` while it runs."""
    proc = subprocess.Popen(
        list(args), stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    with _lock:
        _children.add(proc)
    try:
        out, err = proc.communicate(data)
    finally:
        with _lock:
            _children.discard(proc)
    return proc.returncode, out, err


def kill_children() -> None:
    """Kill every child process still running."""
    with _lock:
        running = list(_children)
    for proc in running:
        with contextlib.suppress(OSError):
            proc.kill()
