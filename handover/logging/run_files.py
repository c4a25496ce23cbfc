"""Names of the metrics files in a run directory.

A run writes ``metrics.mcap``. A resumed run never reopens it: it writes ``metrics.resume-1.mcap``,
then ``metrics.resume-2.mcap``, and so on, and readers concatenate the files in that order.
"""

from __future__ import annotations

import re
from pathlib import Path

METRICS_FILE_NAME = "metrics.mcap"
_RESUME_FILE = re.compile(r"metrics\.resume-(\d+)\.mcap")


def metrics_files(run_dir: str | Path) -> list[Path]:
    """Return the run's metrics files in writing order: ``metrics.mcap``, then resumes by number."""
    run_dir = Path(run_dir)
    resumes = sorted(
        (int(match.group(1)), path)
        for path in run_dir.glob("metrics.resume-*.mcap")
        if (match := _RESUME_FILE.fullmatch(path.name))
    )
    first = run_dir / METRICS_FILE_NAME
    return ([first] if first.exists() else []) + [path for _, path in resumes]


def next_metrics_file_name(run_dir: str | Path) -> str:
    """Return the file name a (possibly resumed) run writes its metrics to; it does not exist yet."""
    existing = metrics_files(run_dir)
    if not existing:
        return METRICS_FILE_NAME
    last = _RESUME_FILE.fullmatch(existing[-1].name)
    return f"metrics.resume-{int(last.group(1)) + 1 if last else 1}.mcap"
