"""The MCAP metrics writer as an RSL-RL 6.1.0 ``LogWriter``, selected through ``train_cfg["logger"]``.

RSL-RL's ``Logger.init_logging_writer`` (called at the start of ``OnPolicyRunner.learn``) resolves
``train_cfg["logger"]["class_name"]`` and calls the class with ``log_dir=<run dir>`` plus the other
keys; it then calls ``store_config``, ``save_file`` for the git diffs, ``add_scalar`` per tag and
iteration, ``save_model`` per checkpoint, and ``stop`` (or ``abort`` on any exception). The training
app sets::

    train_cfg["logger"] = {
        "class_name": "handover.logging:McapLogWriter",
        "env_steps_per_iteration": env.num_envs * train_cfg["num_steps_per_env"],
        "resumed_iteration": -1,  # a resume sets these two from the checkpoint
        "resumed_env_steps": 0,
        "run_config": OmegaConf.to_yaml(cfg, resolve=True),
        "file_name": next_metrics_file_name(log_dir),  # metrics.mcap; metrics.resume-<k>.mcap on resume
    }
"""

from __future__ import annotations

from rsl_rl.utils.log_writer import LogWriter

from handover.logging.metrics_writer import McapMetricsWriter


class McapLogWriter(McapMetricsWriter, LogWriter):
    """:class:`McapMetricsWriter` registered as an RSL-RL log writer (its methods take precedence).

    RSL-RL only calls ``store_config``, ``save_file``, ``save_model``, ``stop`` and ``abort`` on
    instances of ``LogWriter``; images and videos are not logged (``LogWriter``'s no-ops).
    """
