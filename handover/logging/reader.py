"""Read the MCAP files that :mod:`handover.logging` writes, unfinished ones included.

Files are read with mcap's non-seeking :class:`~mcap.stream_reader.StreamReader`, record by record
from the start, so no summary or footer is needed. A file whose writer was killed ends in a torn
record; reading stops at the last complete record (so at most the last chunk is lost), chunks are
checked against their CRC, and a :class:`TruncatedMcapWarning` says the file was unfinished.

Tables are ``{column: numpy array}`` with one row per message. Nested JSON fields are flattened with
``/`` (``{"reward": {"dq": 1.0}}`` becomes column ``reward/dq``). A column is ``int64`` or ``bool``
when every row has an integer or boolean, ``float64`` when its values are numbers (missing values and
``null`` read as NaN), and ``object`` otherwise (missing values read as ``None``).
"""

from __future__ import annotations

import json
import struct
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
import zstandard
from mcap.exceptions import EndOfFile, InvalidMagic, McapError
from mcap.records import Channel, Chunk, McapRecord, Message, Metadata
from mcap.stream_reader import CRCValidationError, StreamReader, breakup_chunk

from handover.logging.run_files import metrics_files

Table = dict[str, np.ndarray]
"""Columns of equal length, keyed by column name."""

_TORN_TAIL_ERRORS = (McapError, CRCValidationError, zstandard.ZstdError, struct.error, UnicodeDecodeError)


class TruncatedMcapWarning(UserWarning):
    """An MCAP file ends without its footer (its writer was killed); it was read up to the tear."""


class _ExactReads:
    """File wrapper whose short reads raise: mcap would otherwise parse a torn record's partial bytes."""

    def __init__(self, stream: BinaryIO) -> None:
        self._stream = stream

    def read(self, size: int) -> bytes:
        data = self._stream.read(size)
        if len(data) < size:
            raise EndOfFile()
        return data


def _iter_records(path: Path) -> Iterator[McapRecord]:
    """Yield the records of ``path`` in file order, chunks unpacked, stopping quietly at a torn tail."""
    with path.open("rb") as stream:
        records = StreamReader(_ExactReads(stream), emit_chunks=True).records
        started = False
        try:
            for record in records:
                started = True
                if isinstance(record, Chunk):
                    yield from breakup_chunk(record, validate_crc=True)
                else:
                    yield record
        except InvalidMagic:
            if not started:
                raise
            _warn_truncated(path)
        except _TORN_TAIL_ERRORS:
            _warn_truncated(path)


def _warn_truncated(path: Path) -> None:
    warnings.warn(
        f"{path} has no footer (its writer was killed?); read up to the last complete chunk",
        TruncatedMcapWarning,
        stacklevel=5,  # the caller of read_*()
    )


def flatten(row: dict[str, Any], separator: str = "/", prefix: str = "") -> dict[str, Any]:
    """A nested dict's values by their joined keys (``{"a": {"b": 1}}`` -> ``{"a/b": 1}``; lists are values)."""
    flat: dict[str, Any] = {}
    for key, value in row.items():
        if isinstance(value, dict):
            flat.update(flatten(value, separator, f"{prefix}{key}{separator}"))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _read_file(path: Path) -> tuple[dict[str, list[dict[str, Any]]], dict[str, dict[str, str]]]:
    """Return ``({topic: flattened rows}, {metadata name: record})`` of one file."""
    topics: dict[int, str] = {}
    rows: dict[str, list[dict[str, Any]]] = {}
    metadata: dict[str, dict[str, str]] = {}
    for record in _iter_records(path):
        if isinstance(record, Channel):
            topics[record.id] = record.topic
            rows.setdefault(record.topic, [])
        elif isinstance(record, Message):
            rows[topics[record.channel_id]].append(flatten(json.loads(record.data)))
        elif isinstance(record, Metadata):
            metadata[record.name] = dict(record.metadata)
    return rows, metadata


def _column(values: list[Any]) -> np.ndarray:
    present = [value for value in values if value is not None]
    complete = len(present) == len(values)
    if complete and all(isinstance(value, bool) for value in present):
        return np.array(values, dtype=bool)
    if complete and all(isinstance(value, int) and not isinstance(value, bool) for value in present):
        return np.array(values, dtype=np.int64)
    if all(isinstance(value, int | float) and not isinstance(value, bool) for value in present):
        return np.array([np.nan if value is None else value for value in values], dtype=np.float64)
    column = np.empty(len(values), dtype=object)
    for index, value in enumerate(values):  # element-wise: lists must stay single cells
        column[index] = value
    return column


def _to_table(rows: list[dict[str, Any]]) -> Table:
    names = dict.fromkeys(name for row in rows for name in row)
    return {name: _column([row.get(name) for row in rows]) for name in names}


def read_tables(path: str | Path) -> dict[str, Table]:
    """Return every topic of an MCAP file (e.g. ``eval.mcap``) as a table, rows in writing order."""
    rows, _ = _read_file(Path(path))
    return {topic: _to_table(topic_rows) for topic, topic_rows in rows.items()}


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    """Return the metadata records of an MCAP file: ``{name: {key: value}}``, e.g. ``versions``."""
    _, metadata = _read_file(Path(path))
    return metadata


def read_metrics(path_or_run_dir: str | Path) -> dict[str, Table]:
    """Return the training metrics per channel (``Loss``, ``Episode``, ...), rows sorted by iteration.

    Args:
        path_or_run_dir: A metrics file, or a run directory whose ``metrics.mcap`` and
            ``metrics.resume-<k>.mcap`` files are read in that order and concatenated. An iteration
            logged in several files (a run resumed from an earlier checkpoint) keeps one row, whose
            fields come from the latest file that has them.

    Returns:
        ``{channel: table}``; every table has ``iteration`` and ``env_steps`` columns.

    Raises:
        FileNotFoundError: The run directory holds no metrics file.
    """
    path = Path(path_or_run_dir)
    files = metrics_files(path) if path.is_dir() else [path]
    if not files:
        raise FileNotFoundError(f"no metrics*.mcap file in {path}")
    by_topic: dict[str, dict[int, dict[str, Any]]] = {}
    for file in files:
        rows, _ = _read_file(file)
        for topic, topic_rows in rows.items():
            by_iteration = by_topic.setdefault(topic, {})
            for row in topic_rows:
                if "iteration" not in row:
                    raise ValueError(f"{file}: a {topic!r} message has no 'iteration'; use read_tables()")
                by_iteration.setdefault(row["iteration"], {}).update(row)
    return {
        topic: _to_table([by_iteration[it] for it in sorted(by_iteration)])
        for topic, by_iteration in by_topic.items()
    }
