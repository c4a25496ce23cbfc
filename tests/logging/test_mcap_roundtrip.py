"""Write and read MCAP metrics and tables: channels, batching, metadata, no overwrite, torn files."""

from __future__ import annotations

import json
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.records import Chunk, Message
from mcap.stream_reader import StreamReader, breakup_chunk

from handover.logging import (
    VERSIONED_PACKAGES,
    McapFile,
    McapLogWriter,
    TruncatedMcapWarning,
    metrics_files,
    next_metrics_file_name,
    read_metadata,
    read_metrics,
    read_tables,
)

ENV_STEPS_PER_ITERATION = 4 * 24


def _scalars(iteration: int) -> dict[str, float]:
    """Tags as RSL-RL 6.1.0 logs them for one iteration."""
    return {
        "/reward/dq": 0.1 * iteration,
        "Episode/success_rate": 0.5,
        "Loss/value": 1.0 / (iteration + 1),
        "Loss/surrogate": -0.01 * iteration,
        "Performance/steps_per_second": 1000 + iteration,
        "Training/mean_reward": float(iteration),
    }


def _write_run(run_dir: Path, iterations: range, **kwargs) -> Path:
    with McapLogWriter(run_dir, env_steps_per_iteration=ENV_STEPS_PER_ITERATION, **kwargs) as writer:
        for iteration in iterations:
            for tag, value in _scalars(iteration).items():
                writer.add_scalar(tag, value, iteration)
    return writer.path


def test_round_trip_groups_tags_into_channels(tmp_path):
    """Map each tag group to one channel with monotone iterations and env steps."""
    path = _write_run(tmp_path, range(5), run_config="seed: 0\n")
    assert path == tmp_path / "metrics.mcap"
    metrics = read_metrics(tmp_path)
    assert set(metrics) == {"Episode", "Loss", "Performance", "Training"}
    for table in metrics.values():
        np.testing.assert_array_equal(table["iteration"], np.arange(5))
        np.testing.assert_array_equal(table["env_steps"], (np.arange(5) + 1) * ENV_STEPS_PER_ITERATION)
    assert set(metrics["Episode"]) == {"iteration", "env_steps", "reward/dq", "success_rate"}
    np.testing.assert_allclose(metrics["Episode"]["reward/dq"], 0.1 * np.arange(5))
    np.testing.assert_allclose(metrics["Loss"]["value"], 1.0 / (np.arange(5) + 1))
    assert metrics["Performance"]["steps_per_second"].dtype == np.float64


def test_one_message_per_channel_per_iteration_and_finished_file(tmp_path):
    """Batch an iteration's scalars into one message per channel; a closed file has a summary."""
    path = _write_run(tmp_path, range(3))
    with path.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        assert summary.statistics.message_count == 3 * 4
        messages = [
            (channel.topic, json.loads(message.data)) for _, channel, message in reader.iter_messages()
        ]
        schemas = {schema.name: json.loads(schema.data) for schema in summary.schemas.values()}
    with path.open("rb") as stream:  # chunk CRCs and the footer's magic are valid
        assert any(True for _ in StreamReader(stream, validate_crcs=True).records)
    assert ("Loss", {"iteration": 0, "env_steps": 96, "value": 1.0, "surrogate": -0.0}) in messages
    assert schemas["Episode"]["properties"]["reward"]["properties"]["dq"]["type"] == ["number", "null"]
    assert schemas["Loss"]["properties"]["iteration"] == {"type": "integer"}


def test_metadata_holds_config_versions_and_git(tmp_path):
    """Record the resolved config, package versions, git revision and the RSL-RL configs."""
    with McapLogWriter(tmp_path, env_steps_per_iteration=1, run_config="reward: dq\nseed: 3\n") as writer:
        writer.store_config({"num_envs": 4}, {"num_steps_per_env": 24, "logger": {"run_config": "dup"}})
    metadata = read_metadata(writer.path)
    assert metadata["config"] == {"yaml": "reward: dq\nseed: 3\n"}
    assert set(metadata["versions"]) == {*VERSIONED_PACKAGES, "python"}
    assert metadata["versions"]["mcap"] == "1.6.0"
    assert metadata["git"]["dirty"] in {"true", "false", "unknown"}
    assert metadata["git"]["revision"]
    train_cfg = json.loads(metadata["rsl_rl_config"]["train_cfg"])
    assert train_cfg == {"num_steps_per_env": 24, "logger": {}}
    assert json.loads(metadata["rsl_rl_config"]["env_cfg"]) == {"num_envs": 4}


def test_existing_file_is_never_overwritten(tmp_path):
    """Raise FileExistsError naming the path and leave the file's bytes untouched."""
    path = _write_run(tmp_path, range(2))
    original = path.read_bytes()
    with pytest.raises(FileExistsError, match=re.escape(str(path))):
        McapLogWriter(tmp_path, env_steps_per_iteration=1)
    with pytest.raises(FileExistsError, match=re.escape(str(path))):
        McapFile(path)
    assert path.read_bytes() == original


def test_resumed_run_writes_a_new_file_and_reads_concatenated(tmp_path):
    """Resume into metrics.resume-<k>.mcap; a re-logged iteration takes the later file's values."""
    assert next_metrics_file_name(tmp_path) == "metrics.mcap"
    _write_run(tmp_path, range(4))
    assert next_metrics_file_name(tmp_path) == "metrics.resume-1.mcap"
    _write_run(tmp_path, range(3, 6), file_name=next_metrics_file_name(tmp_path))
    _write_run(tmp_path, range(6, 8), file_name=next_metrics_file_name(tmp_path))
    assert [path.name for path in metrics_files(tmp_path)] == [
        "metrics.mcap",
        "metrics.resume-1.mcap",
        "metrics.resume-2.mcap",
    ]
    loss = read_metrics(tmp_path)["Loss"]
    np.testing.assert_array_equal(loss["iteration"], np.arange(8))
    assert len(read_metrics(tmp_path / "metrics.resume-1.mcap")["Loss"]["iteration"]) == 3


def test_late_fields_widen_the_schema(tmp_path):
    """Describe a field that first appears in a later iteration; earlier rows read as NaN."""
    with McapLogWriter(tmp_path, env_steps_per_iteration=1) as writer:
        writer.log_iteration(0, {"Training/mean_reward": 1.0}, env_steps=7)
        writer.log_iteration(
            1, {"Training/mean_reward": 2.0, "Training/mean_episode_length": 9.0}, env_steps=11
        )
    training = read_metrics(writer.path)["Training"]
    np.testing.assert_array_equal(training["env_steps"], [7, 11])
    np.testing.assert_array_equal(training["mean_episode_length"], [np.nan, 9.0])
    with writer.path.open("rb") as stream:
        channels = make_reader(stream).get_summary().channels.values()
    assert [channel.topic for channel in channels] == ["Training", "Training"]


def test_clashing_tags_are_refused(tmp_path):
    """Refuse a tag that is both a field and a group of fields, and reserved field names."""
    with McapLogWriter(tmp_path, env_steps_per_iteration=1) as writer:
        with pytest.raises(ValueError, match="group"):
            writer.log_iteration(0, {"Episode/reward/dq": 1.0, "/reward": 2.0})
        with pytest.raises(ValueError, match="reserved"):
            writer.log_iteration(0, {"Loss/iteration": 1.0})


def test_eval_tables_round_trip(tmp_path):
    """Write per-episode rows of mixed types with write_rows and read them back in order."""
    rows = [
        {"episode": 0, "success": True, "object": "cube", "distance": {"pos": 0.01, "rot": np.float32(0.2)}},
        {"episode": 1, "success": False, "object": "ball", "distance": {"pos": float("nan"), "rot": 0.3}},
    ]
    with McapFile(tmp_path / "eval.mcap", metadata={"policy": {"checkpoint": "model_9.pt"}}) as file:
        file.write_rows("episodes", rows)
        file.write_row("steps", {"episode": 0, "step": 0, "palm_to_object": [0.1, 0.2]})
    tables = read_tables(tmp_path / "eval.mcap")
    episodes = tables["episodes"]
    np.testing.assert_array_equal(episodes["episode"], [0, 1])
    np.testing.assert_array_equal(episodes["success"], [True, False])
    assert list(episodes["object"]) == ["cube", "ball"]
    np.testing.assert_allclose(episodes["distance/pos"], [0.01, np.nan])
    np.testing.assert_allclose(episodes["distance/rot"], [0.2, 0.3], rtol=1e-6)
    assert tables["steps"]["palm_to_object"][0] == [0.1, 0.2]
    assert read_metadata(tmp_path / "eval.mcap")["policy"] == {"checkpoint": "model_9.pt"}


def test_saved_files_become_attachments(tmp_path):
    """Attach the files RSL-RL hands over (git diffs) under their run-relative name."""
    diff = tmp_path / "git" / "handover.diff"
    diff.parent.mkdir()
    diff.write_text("--- git diff ---\n")
    with McapLogWriter(tmp_path, env_steps_per_iteration=1) as writer:
        writer.save_file(str(diff))
    with writer.path.open("rb") as stream:
        attachments = list(make_reader(stream).iter_attachments())
    assert [(a.name, a.media_type, a.data) for a in attachments] == [
        ("git/handover.diff", "text/x-diff", b"--- git diff ---\n")
    ]


def _messages_per_chunk_end(path: Path) -> list[tuple[int, int]]:
    """Return ``(end offset, messages)`` of each chunk of a finished file, from its chunk index."""
    with path.open("rb") as stream:
        chunk_indexes = make_reader(stream).get_summary().chunk_indexes
        ends = []
        for index in chunk_indexes:
            stream.seek(index.chunk_start_offset)
            chunk = next(iter(StreamReader(stream, skip_magic=True, emit_chunks=True).records))
            assert isinstance(chunk, Chunk)
            count = sum(isinstance(record, Message) for record in breakup_chunk(chunk))
            ends.append((index.chunk_start_offset + index.chunk_length, count))
    return ends


def test_torn_file_reads_every_complete_chunk(tmp_path):
    """Cut a finished file anywhere: reading yields exactly the messages of the complete chunks."""
    path = _write_run(tmp_path / "full", range(12))
    data = path.read_bytes()
    chunk_ends = _messages_per_chunk_end(path)
    full = read_tables(path)
    offsets = sorted({*np.linspace(0, len(data), 150, dtype=int).tolist(), *(end for end, _ in chunk_ends)})
    for offset in offsets:
        torn = tmp_path / f"torn-{offset}.mcap"
        torn.write_bytes(data[:offset])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            tables = read_tables(torn)
        assert offset == len(data) or any(w.category is TruncatedMcapWarning for w in caught)
        read = sum(len(table["iteration"]) for table in tables.values())
        assert read == sum(count for end, count in chunk_ends if end <= offset), offset
        for topic, table in tables.items():
            n = len(table["iteration"])
            np.testing.assert_array_equal(table["iteration"], full[topic]["iteration"][:n])
