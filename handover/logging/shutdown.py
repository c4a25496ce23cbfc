"""Turn SIGTERM into a clean shutdown, so the MCAP files of a killed run get their summary."""

from __future__ import annotations

import signal
from collections.abc import Callable
from types import FrameType


def _raise_system_exit(signum: int, frame: FrameType | None) -> None:
    # A second SIGTERM (e.g. from a job scheduler) must not interrupt the cleanup of the first.
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise SystemExit(128 + signum)


def install_sigterm_handler() -> Callable[[int, FrameType | None], object] | int | None:
    """Make SIGTERM raise ``SystemExit(143)`` in the main thread, as Ctrl-C raises KeyboardInterrupt.

    Python's default SIGTERM action kills the process without running ``finally`` blocks, so an MCAP
    file would miss its summary and the chunk in progress. With this handler, ``docker stop``, Slurm
    and ``kill`` unwind the stack: RSL-RL's ``OnPolicyRunner.learn`` catches the exception, calls
    :meth:`McapLogWriter.abort`, which finishes the file, and re-raises. Further SIGTERMs are ignored
    while shutting down. The training entry point (``handover.train``) calls this once at start-up.

    Must be called from the main thread (a restriction of :func:`signal.signal`).

    Returns:
        The previous SIGTERM handler, to restore it if needed.
    """
    return signal.signal(signal.SIGTERM, _raise_system_exit)
