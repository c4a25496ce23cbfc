"""MCAP logging: training metrics through RSL-RL's log-writer hook, evaluation tables, and readers.

``McapLogWriter`` is loaded on first use: it subclasses RSL-RL's ``LogWriter``, whose import pulls in
torch and tensorboard; the readers and ``McapMetricsWriter`` stay light.
"""

from __future__ import annotations

from typing import Any

from handover.logging.mcap_file import CHUNK_SIZE_BYTES, McapFile
from handover.logging.metrics_writer import McapMetricsWriter, split_tag
from handover.logging.reader import Table, TruncatedMcapWarning, flatten, read_metadata, read_metrics, read_tables
from handover.logging.run_files import METRICS_FILE_NAME, metrics_files, next_metrics_file_name
from handover.logging.run_info import VERSIONED_PACKAGES, git_revision, package_versions, run_metadata
from handover.logging.shutdown import install_sigterm_handler

__all__ = [
    "CHUNK_SIZE_BYTES",
    "METRICS_FILE_NAME",
    "VERSIONED_PACKAGES",
    "McapFile",
    "McapLogWriter",
    "McapMetricsWriter",
    "Table",
    "TruncatedMcapWarning",
    "flatten",
    "git_revision",
    "install_sigterm_handler",
    "metrics_files",
    "next_metrics_file_name",
    "package_versions",
    "read_metadata",
    "read_metrics",
    "read_tables",
    "run_metadata",
    "split_tag",
]


def __getattr__(name: str) -> Any:
    if name == "McapLogWriter":
        from handover.logging.mcap_log_writer import McapLogWriter

        return McapLogWriter
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
