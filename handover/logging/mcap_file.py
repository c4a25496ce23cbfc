"""An MCAP file of JSON rows on named channels: small chunks, JSON schemas, never overwritten.

Rows are JSON objects (nested dicts allowed). Each channel (topic) carries a JSON schema inferred
from its rows. When a row brings a field or type the schema does not describe yet, the widened schema
is registered on a new channel with the same topic, so every message matches its channel's schema;
readers group messages by topic. Floats that are not finite are written as ``null`` (JSON has no NaN).
"""

from __future__ import annotations

import dataclasses
import errno
import json
import math
import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer

CHUNK_SIZE_BYTES = 4096
"""Uncompressed chunk size: a killed writer loses at most one chunk (a few iterations of metrics)."""

JsonSchema = dict[str, Any]


def _to_json_value(value: Any) -> Any:
    """Convert ``value`` to JSON data, NaN kept; numpy/torch scalars and arrays become numbers and lists."""
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, Mapping):
        return {str(key): _to_json_value(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_to_json_value(item) for item in value]
    if hasattr(value, "tolist"):  # numpy / torch, 0-d included
        return _to_json_value(value.tolist())
    raise TypeError(f"cannot log a value of type {type(value).__name__}: {value!r}")


def _null_nonfinite(value: Any) -> Any:
    """Replace NaN and infinities by ``None``: JSON has no such numbers."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: _null_nonfinite(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_null_nonfinite(item) for item in value]
    return value


def _schema_of(value: Any) -> JsonSchema:
    """Infer the JSON schema of one JSON value; floats may later be null (non-finite)."""
    if isinstance(value, dict):
        return {"type": "object", "properties": {key: _schema_of(item) for key, item in value.items()}}
    if isinstance(value, bool):
        return {"type": "boolean"}
    if isinstance(value, int):
        return {"type": "integer"}
    if isinstance(value, float):
        return {"type": ["number", "null"]}
    if isinstance(value, str):
        return {"type": "string"}
    if isinstance(value, list):
        return {"type": "array"}
    return {"type": "null"}


def _types(schema: JsonSchema) -> set[str]:
    kind = schema["type"]
    return set(kind) if isinstance(kind, list) else {kind}


def _merge_schemas(old: JsonSchema, new: JsonSchema) -> JsonSchema:
    """Return the narrowest schema that accepts everything ``old`` and ``new`` accept."""
    if old == new:
        return old
    if old["type"] == "object" and new["type"] == "object":
        properties = dict(old["properties"])
        for key, schema in new["properties"].items():
            properties[key] = _merge_schemas(properties[key], schema) if key in properties else schema
        return {"type": "object", "properties": properties}
    return {"type": sorted(_types(old) | _types(new))}


@dataclasses.dataclass
class _Channel:
    channel_id: int
    schema: JsonSchema
    sequence: int = 0


class McapFile:
    """A new MCAP file that stores rows (JSON objects) on named channels.

    Metadata records (``name -> {key: str}``) and attachments go into the data section as they are
    written, so a reader of an unfinished file sees them. Rows are buffered into zstd chunks of
    ``chunk_size`` bytes; :meth:`flush` ends the chunk in progress (call it after each logical batch,
    e.g. an iteration). :meth:`close` (idempotent, also on leaving a ``with`` block) writes the summary
    and footer, which the ``mcap`` CLI and Foxglove use for seeking.

    Args:
        path: File to create; its parent directories are created.
        metadata: Metadata records written right after the header.
        chunk_size: Uncompressed bytes per chunk.

    Raises:
        FileExistsError: ``path`` exists. The file is opened with ``O_EXCL``, so an existing file is
            never touched.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        metadata: Mapping[str, Mapping[str, str]] | None = None,
        chunk_size: int = CHUNK_SIZE_BYTES,
    ) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._stream = open(self.path, "xb")  # closed in close()
        except FileExistsError:
            raise FileExistsError(
                errno.EEXIST, "refusing to overwrite an existing MCAP file", str(self.path)
            ) from None
        self._writer = Writer(self._stream, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        self._writer.start(library="handover")
        self._channels: dict[str, _Channel] = {}
        self._closed = False
        for name, record in (metadata or {}).items():
            self.add_metadata(name, record)
        self._writer.flush()

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` has run."""
        return self._closed

    def add_metadata(self, name: str, record: Mapping[str, str]) -> None:
        """Write a metadata record ``name -> {key: value}`` (strings only, per the MCAP spec)."""
        self._writer.add_metadata(name, {str(key): str(value) for key, value in record.items()})

    def add_attachment(self, name: str, data: bytes, *, media_type: str = "text/plain") -> None:
        """Store a file (e.g. a git diff) as an MCAP attachment."""
        now = time.time_ns()
        self._writer.add_attachment(
            create_time=now, log_time=now, name=name, media_type=media_type, data=data
        )

    def write_row(self, topic: str, row: Mapping[str, Any], *, log_time_ns: int | None = None) -> None:
        """Write one row as one JSON message on ``topic``.

        Args:
            topic: Channel name, e.g. ``"Loss"`` or ``"episodes"``.
            row: JSON-like values; numpy/torch scalars and arrays are converted.
            log_time_ns: Message time [ns since the Unix epoch]; defaults to now.
        """
        data = _to_json_value(row)
        channel = self._channel_for(topic, _schema_of(data))
        log_time = time.time_ns() if log_time_ns is None else log_time_ns
        self._writer.add_message(
            channel.channel_id,
            log_time=log_time,
            data=json.dumps(_null_nonfinite(data), allow_nan=False).encode(),
            publish_time=log_time,
            sequence=channel.sequence,
        )
        channel.sequence += 1

    def write_rows(self, topic: str, rows: Iterable[Mapping[str, Any]]) -> None:
        """Write rows (e.g. per-episode outcomes of an evaluation) as messages on ``topic``."""
        for row in rows:
            self.write_row(topic, row)

    def flush(self) -> None:
        """End the chunk in progress and flush it to the OS, so a killed process keeps it."""
        self._writer.flush()

    def close(self) -> None:
        """Write the summary and footer and close the file; later calls do nothing."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
        finally:
            self._stream.close()

    def __enter__(self) -> McapFile:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def _channel_for(self, topic: str, row_schema: JsonSchema) -> _Channel:
        """Return the channel of ``topic``, registering a wider schema if the row needs one."""
        current = self._channels.get(topic)
        schema = row_schema if current is None else _merge_schemas(current.schema, row_schema)
        if current is not None and schema == current.schema:
            return current
        schema_id = self._writer.register_schema(
            name=topic,
            encoding=SchemaEncoding.JSONSchema,
            data=json.dumps({"title": topic, **schema}).encode(),
        )
        channel_id = self._writer.register_channel(
            topic=topic, message_encoding=MessageEncoding.JSON, schema_id=schema_id
        )
        channel = _Channel(channel_id, schema, sequence=current.sequence if current else 0)
        self._channels[topic] = channel
        return channel
