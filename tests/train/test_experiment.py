"""The ``experiment`` presets (conf/experiment/): each is the recorded recipe of the run it names, and a
preset composed into an entry point it was not written for is refused by name."""

from __future__ import annotations

import pytest
from hydra.errors import MissingConfigException
from omegaconf import OmegaConf

from handover.imitate import run_imitation
from handover.sim.config import compose_config, refuse_foreign_keys

from ._helpers import REPO_DIR

RESULTS = REPO_DIR / "docs" / "results"
BEST_RUN = RESULTS / "2026-12-22b-h200-per-object" / "seg1" / "ppo_a"
"""The best four-object actor's first training call (docs/benchmarks.md, "NVIDIA H200: a settled flexion")."""
ITS_IMITATION = RESULTS / "2026-12-22b-cpu-per-object" / "imit_po"
CLEAN_RUN = RESULTS / "2026-12-24m-h200-slip-penalty" / "ppo_b"
"""The clean-handover recipe's run (docs/benchmarks.md, "NVIDIA H200: a penalty on the giver slip"); its overrides
are its last call's, go.sh's own defaults first."""


def recorded_overrides(path):
    return list(OmegaConf.load(path))


def composed(overrides, config_name):
    return OmegaConf.to_container(compose_config(overrides, config_name))


def test_four_objects_is_the_recipe_of_the_best_run():
    """experiment=four_objects with the run's own resume and budget composes to what that run was given."""
    recorded = recorded_overrides(BEST_RUN / ".hydra" / "overrides.yaml")
    own = [o for o in recorded if o.split("=")[0] in ("resume", "time_budget_s")]
    assert len(own) == 2 and len(recorded) > 10
    assert composed(["experiment=four_objects", *own], "train") == composed(recorded, "train")
    assert composed(["experiment=four_objects"], "train") != composed([], "train")


def test_four_objects_clean_is_the_recipe_of_the_slip_penalty_run():
    """experiment=four_objects_clean with the run's own starts, budget and git_diff composes to what it was given."""
    recorded = recorded_overrides(CLEAN_RUN / ".hydra" / "overrides.yaml")
    own = [o for o in recorded if o.split("=")[0] in ("resume", "time_budget_s", "git_diff")]
    assert len(own) == 4 and len(recorded) > 20
    assert composed(["experiment=four_objects_clean", *own], "train") == composed(recorded, "train")
    assert composed(["experiment=four_objects_clean"], "train") != composed(["experiment=four_objects"], "train")


def test_four_objects_imitation_is_the_imitation_it_starts_from():
    """experiment=four_objects_imitation composes to what that imitation was given, but its CPU world count."""
    recorded = recorded_overrides(ITS_IMITATION / ".hydra" / "overrides.yaml")
    machine = [o for o in recorded if o.split("=")[0] in ("sim", "num_envs")]
    assert len(machine) == 2
    assert composed(["experiment=four_objects_imitation", *machine], "imitate") == composed(recorded, "imitate")


def test_a_preset_for_another_entry_point_is_refused_before_anything_is_written(tmp_path):
    """The training preset in handover.imitate names the keys it does not have; no file is written."""
    cfg = compose_config(["sim=cpu", "experiment=four_objects"], "imitate")
    keys = "critic_warmup_iterations, expert, fixed_actor_normalizer, save_interval"
    with pytest.raises(ValueError, match=f"{keys}: not keys of conf/imitate.yaml"):
        run_imitation(cfg, tmp_path)
    assert list(tmp_path.iterdir()) == []
    refuse_foreign_keys(compose_config(["experiment=four_objects_imitation"], "train"), "train")  # a subset: fine


def test_an_unknown_experiment_is_refused_with_the_presets():
    with pytest.raises(MissingConfigException, match="four_objects_imitation"):
        compose_config(["experiment=four_object"], "train")
