"""A training process killed by SIGTERM, Ctrl-C or SIGKILL leaves a readable metrics file."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from handover.logging import TruncatedMcapWarning, read_metrics

ITERATIONS_BEFORE_KILL = 5

# Logs as OnPolicyRunner.learn drives McapLogWriter (whose base class is used, to skip importing
# torch): abort() on any exception, then re-raise. Prints each iteration once all its scalars are
# added, i.e. once the previous iteration is flushed to the file.
WRITER_SCRIPT = textwrap.dedent(
    """
    import signal, sys, time
    from handover.logging import McapMetricsWriter, install_sigterm_handler

    # Ctrl-C as in a terminal, also when pytest itself runs as a background job (which inherits SIGINT
    # ignored, and Python then installs no KeyboardInterrupt handler)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    install_sigterm_handler()
    writer = McapMetricsWriter(sys.argv[1], env_steps_per_iteration=8, run_config="seed: 0")
    try:
        iteration = 0
        while True:
            writer.add_scalar("Loss/value", 1.0 / (iteration + 1), iteration)
            writer.add_scalar("Performance/steps_per_second", 100.0, iteration)
            writer.add_scalar("/reward/dq", 0.5, iteration)
            print(iteration, flush=True)
            time.sleep(0.02)
            iteration += 1
    except BaseException:
        writer.abort()
        raise
    """
)


def _run_and_kill(run_dir: Path, signum: int) -> tuple[int, int]:
    """Start the writer, send ``signum`` after a few iterations; return (last printed, exit code)."""
    script = run_dir.parent / "writer.py"
    script.write_text(WRITER_SCRIPT)
    process = subprocess.Popen(
        [sys.executable, str(script), str(run_dir)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        printed = -1
        while printed < ITERATIONS_BEFORE_KILL:
            line = process.stdout.readline()
            assert line, f"writer died early:\n{process.stderr.read()}"
            printed = int(line)
        process.send_signal(signum)
        process.wait(timeout=60)
        printed = max([printed, *(int(line) for line in process.stdout.read().split())])
    finally:
        process.kill()
        process.wait()
        process.stdout.close()
        process.stderr.close()
    return printed, process.returncode


def _assert_contiguous_iterations(metrics: dict, at_least: int) -> None:
    assert set(metrics) == {"Loss", "Performance", "Episode"}
    for table in metrics.values():
        count = len(table["iteration"])
        assert count >= at_least
        np.testing.assert_array_equal(table["iteration"], np.arange(count))
        np.testing.assert_array_equal(table["env_steps"], 8 * (np.arange(count) + 1))


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "Ctrl-C"])
def test_interrupted_writer_finishes_its_file(tmp_path, signum):
    """Finish the file with summary and footer and keep every iteration logged before the signal."""
    run_dir = tmp_path / "run"
    printed, returncode = _run_and_kill(run_dir, signum)
    assert returncode == (128 + signal.SIGTERM if signum == signal.SIGTERM else -signal.SIGINT)
    path = run_dir / "metrics.mcap"
    with path.open("rb") as stream:
        reader = make_reader(stream)
        assert reader.get_summary() is not None
        topics = {channel.topic for _, channel, _ in reader.iter_messages()}
    assert topics == {"Loss", "Performance", "Episode"}
    with warnings.catch_warnings():
        warnings.simplefilter("error", TruncatedMcapWarning)
        metrics = read_metrics(run_dir)
    _assert_contiguous_iterations(metrics, at_least=printed + 1)


def test_sigkilled_writer_file_reads_up_to_its_last_chunk(tmp_path):
    """Read an unfinished file up to the last flushed iteration and warn that it was torn."""
    run_dir = tmp_path / "run"
    printed, returncode = _run_and_kill(run_dir, signal.SIGKILL)
    assert returncode == -signal.SIGKILL
    with pytest.warns(TruncatedMcapWarning):
        metrics = read_metrics(run_dir)
    # Iteration `printed` was still buffered; every earlier one had been flushed as its own chunk.
    _assert_contiguous_iterations(metrics, at_least=printed)
