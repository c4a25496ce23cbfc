"""Metrics of a training run in one MCAP file: one channel per tag group, one message per iteration.

Tags become channels by their first path component: ``Loss/surrogate`` is field ``surrogate`` of
channel ``Loss``; ``Episode/reward/dq`` is field ``reward.dq`` (nested JSON) of channel ``Episode``.
RSL-RL logs an env's ``extras["log"]["/reward/dq"]`` under the tag ``/reward/dq``; a leading ``/``
maps to channel ``Episode`` too, so everything the env reports lands in ``Episode``. A tag without
``/`` goes to channel ``Other``. All scalars of one iteration form one message per channel::

    {"iteration": 3, "env_steps": 98304, "surrogate": -0.01, "value": 0.5, "entropy": 2.8}

with ``env_steps`` the env steps collected by the end of that iteration (0-based, as RSL-RL counts):
:func:`env_steps_by`, i.e. ``(iteration + 1) * env_steps_per_iteration`` for a fresh run, and counted
on from the checkpoint's own count for a resumed one, whose world count may differ. Callers that
count steps themselves use :meth:`McapMetricsWriter.log_iteration` with ``env_steps=``.

This module does not import RSL-RL (nor torch); :class:`~handover.logging.McapLogWriter` adds the
RSL-RL ``LogWriter`` base class on top.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

from handover.logging.mcap_file import CHUNK_SIZE_BYTES, McapFile
from handover.logging.run_files import METRICS_FILE_NAME
from handover.logging.run_info import run_metadata

ENV_LOG_CHANNEL = "Episode"
"""Channel of the env's ``extras["log"]`` values (RSL-RL tags them ``/<key>`` or ``Episode/<key>``)."""

UNGROUPED_CHANNEL = "Other"
"""Channel of tags that have no ``/``."""

RESERVED_FIELDS = ("iteration", "env_steps")


def env_steps_by(
    iteration: int, *, env_steps_per_iteration: int, resumed_iteration: int = -1, resumed_env_steps: int = 0
) -> int:
    """Env steps collected by the end of ``iteration``: those of the checkpoint the run resumed from
    (its last iteration ``resumed_iteration``; -1 and 0 for a fresh run) plus the iterations since."""
    return resumed_env_steps + (iteration - resumed_iteration) * env_steps_per_iteration


def split_tag(tag: str) -> tuple[str, str]:
    """Return ``(channel, field path)`` of an RSL-RL tag, e.g. ``("Loss", "surrogate")``."""
    if tag.startswith("/"):
        return ENV_LOG_CHANNEL, tag[1:]
    channel, _, field = tag.partition("/")
    return (channel, field) if field else (UNGROUPED_CHANNEL, channel)


def _nest(fields: Mapping[str, float], channel: str) -> dict[str, Any]:
    """Turn ``{"reward/dq": 1.0}`` into ``{"reward": {"dq": 1.0}}``; refuse leaf/group clashes."""
    nested: dict[str, Any] = {}
    for path, value in fields.items():
        *parents, leaf = path.split("/")
        node = nested
        for part in parents:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ValueError(f"{channel}/{path}: {part!r} is already a scalar field of {channel}")
        if isinstance(node.get(leaf), dict):
            raise ValueError(f"{channel}/{path} is already a group of fields of {channel}")
        node[leaf] = value
    clash = set(RESERVED_FIELDS) & nested.keys()
    if clash:
        raise ValueError(f"channel {channel}: field names {sorted(clash)} are reserved")
    return nested


def _config_data(config: Any) -> Any:
    """Return a config (dict, dataclass, or object with ``to_dict``) as JSON-ready data."""
    if dataclasses.is_dataclass(config) and not isinstance(config, type):
        return dataclasses.asdict(config)
    if hasattr(config, "to_dict"):
        return config.to_dict()
    return config


class McapMetricsWriter:
    """Writer of a run's metrics file, with the methods of RSL-RL's ``LogWriter`` (see module docstring).

    The file starts with the metadata records ``versions`` (:func:`package_versions`), ``git``
    (revision and dirty flag) and ``config`` (``{"yaml": run_config}``); :meth:`store_config` adds
    ``rsl_rl_config`` (``train_cfg`` and ``env_cfg`` as JSON). Scalars are buffered until the
    iteration is complete, i.e. until a scalar of another iteration, a checkpoint (:meth:`save_model`)
    or :meth:`stop` arrives; then each channel gets one message and the chunk is flushed to the OS.
    RSL-RL calls :meth:`abort` on any exception, KeyboardInterrupt included, and :meth:`stop` on
    success; both finish the file. Use :func:`install_sigterm_handler` so SIGTERM does the same.

    Args:
        log_dir: Run directory (RSL-RL passes it).
        env_steps_per_iteration: Env steps collected per iteration over all processes:
            ``num_envs * num_steps_per_env * world_size``.
        resumed_iteration: Last iteration of the checkpoint a resumed run started from; -1 if fresh.
        resumed_env_steps: Env steps that checkpoint had collected; 0 if fresh.
        file_name: File to create in ``log_dir``; it must not exist (see :func:`next_metrics_file_name`).
        run_config: The resolved app config as YAML text (``OmegaConf.to_yaml(cfg, resolve=True)``).
        chunk_size: Uncompressed bytes per MCAP chunk.

    Raises:
        FileExistsError: ``log_dir/file_name`` exists; it is left untouched.
    """

    def __init__(
        self,
        log_dir: str | Path,
        *,
        env_steps_per_iteration: int,
        resumed_iteration: int = -1,
        resumed_env_steps: int = 0,
        file_name: str = METRICS_FILE_NAME,
        run_config: str | None = None,
        chunk_size: int = CHUNK_SIZE_BYTES,
    ) -> None:
        self.log_dir = Path(log_dir)
        self.env_steps_per_iteration = env_steps_per_iteration
        self.resumed_iteration = resumed_iteration
        self.resumed_env_steps = resumed_env_steps
        metadata = run_metadata()
        if run_config is not None:
            metadata["config"] = {"yaml": run_config}
        self.file = McapFile(self.log_dir / file_name, metadata=metadata, chunk_size=chunk_size)
        self._pending_iteration: int | None = None
        self._pending: dict[str, float] = {}

    def env_steps_at(self, iteration: int) -> int:
        """Env steps collected by the end of ``iteration`` (:func:`env_steps_by`)."""
        return env_steps_by(
            iteration,
            env_steps_per_iteration=self.env_steps_per_iteration,
            resumed_iteration=self.resumed_iteration,
            resumed_env_steps=self.resumed_env_steps,
        )

    @property
    def path(self) -> Path:
        """The MCAP file being written."""
        return self.file.path

    def log_iteration(
        self, iteration: int, scalars: Mapping[str, float], *, env_steps: int | None = None
    ) -> None:
        """Write the scalars of one iteration, one message per channel, and flush them.

        Args:
            iteration: Learning iteration (0-based).
            scalars: ``{tag: value}``; tags map to channels as the module docstring says.
            env_steps: Env steps collected by the end of this iteration; defaults to
                :meth:`env_steps_at`.
        """
        if env_steps is None:
            env_steps = self.env_steps_at(iteration)
        by_channel: dict[str, dict[str, float]] = {}
        for tag, value in scalars.items():
            channel, field = split_tag(tag)
            by_channel.setdefault(channel, {})[field] = float(value)
        for channel, fields in by_channel.items():
            row = {"iteration": int(iteration), "env_steps": int(env_steps), **_nest(fields, channel)}
            self.file.write_row(channel, row)
        self.file.flush()

    def add_scalar(self, tag: str, scalar_value: float, global_step: int) -> None:
        """Buffer one scalar of iteration ``global_step``; a new iteration writes the previous one."""
        if self._pending_iteration is not None and global_step != self._pending_iteration:
            self._write_pending()
        self._pending_iteration = global_step
        self._pending[tag] = float(scalar_value)

    def store_config(self, env_cfg: dict | object, train_cfg: dict) -> None:
        """Record the configs RSL-RL was given as metadata ``rsl_rl_config`` (JSON)."""
        train_cfg = dict(train_cfg)
        if isinstance(train_cfg.get("logger"), dict):  # run_config is already the "config" record
            train_cfg["logger"] = {k: v for k, v in train_cfg["logger"].items() if k != "run_config"}
        self.file.add_metadata(
            "rsl_rl_config",
            {
                "train_cfg": json.dumps(train_cfg, default=str, sort_keys=True),
                "env_cfg": json.dumps(_config_data(env_cfg), default=str, sort_keys=True),
            },
        )

    def save_file(self, path: str) -> None:
        """Attach a file RSL-RL stores with the run (the git diffs under ``git/``)."""
        file = Path(path)
        name = file.relative_to(self.log_dir).as_posix() if file.is_relative_to(self.log_dir) else file.name
        media_type = "text/x-diff" if file.suffix == ".diff" else "application/octet-stream"
        self.file.add_attachment(name, file.read_bytes(), media_type=media_type)

    def save_model(self, model_path: str, it: int) -> None:
        """Write the pending iteration: RSL-RL saves checkpoints after logging an iteration."""
        self._write_pending()

    def stop(self) -> None:
        """Write the pending iteration and finish the file; later calls do nothing."""
        try:
            if not self.file.closed:
                self._write_pending()
        finally:
            self.file.close()

    def abort(self) -> None:
        """Finish the file after an interruption, as :meth:`stop` does: it keeps what was logged."""
        self.stop()

    def __enter__(self) -> McapMetricsWriter:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.stop()

    def _write_pending(self) -> None:
        if self._pending_iteration is not None and self._pending:
            self.log_iteration(self._pending_iteration, self._pending)
        self._pending_iteration = None
        self._pending = {}
