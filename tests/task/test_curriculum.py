"""The giver-box curriculum: resets draw the bank entries nearest the box centre first, the level
grows only on enough successful episodes, and it survives a state_dict round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from ._helpers import env_cfg

WORLDS = 8


def _curriculum_env(**curriculum):
    from handover.task import make_env

    cfg = env_cfg(num_envs=WORLDS)
    cfg["curriculum"] = {"name": "giver_box", "start_level": 0.1, "step": 0.2, "success_threshold": 0.5,
                         "min_episodes": 4, **curriculum}  # fmt: skip
    return make_env(cfg)


def _saved(level: float) -> dict:
    """The env state a giver_box run saves at ``level``."""
    return {"curriculum": "giver_box", "curriculum_level": level}


def _drawn_distances(env, resets: int = 6) -> np.ndarray:
    """Box distances of the bank entries drawn by ``resets`` full resets."""
    drawn = []
    for _ in range(resets):
        env.reset()
        drawn += env.task_views()["bank_index"].tolist()
    return env.bank.box_distance[drawn]


@pytest.fixture(scope="module")
def env():
    return _curriculum_env()


def test_box_distance_is_the_rms_of_the_offsets_over_the_half_widths(env):
    task = env.cfg.task
    half_widths = np.array([*task.giver_position_range, *task.giver_rotation_range])
    offsets = env.bank.offset.numpy()
    np.testing.assert_allclose(env.bank.box_distance, np.sqrt(np.mean((offsets / half_widths) ** 2, axis=1)),
                               rtol=1e-5)  # fmt: skip
    assert (env.bank.box_distance <= 1.0).all()


def test_level_limits_the_draws_to_the_nearest_entries_and_grows_on_success(env):
    distances = np.sort(env.bank.box_distance)
    env.load_state_dict(_saved(0.1))
    nearest = distances[math.ceil(0.1 * len(distances)) - 1]
    assert (_drawn_distances(env) <= nearest).all()

    env._advance_curriculum(success_rate=0.9, episodes=3)  # too few episodes
    env._advance_curriculum(success_rate=0.4, episodes=100)  # too little success
    assert env.curriculum_level == pytest.approx(0.1)
    env._advance_curriculum(success_rate=0.5, episodes=4)
    assert env.curriculum_level == pytest.approx(0.3)
    wider = _drawn_distances(env, resets=20)
    assert (wider <= distances[math.ceil(0.3 * len(distances)) - 1]).all() and wider.max() > nearest
    for _ in range(10):
        env._advance_curriculum(success_rate=1.0, episodes=100)
    assert env.curriculum_level == 1.0 and env.state_dict() == _saved(1.0)
    assert _drawn_distances(env, resets=20).max() > distances[len(distances) // 2]


def test_small_reads_add_up_to_a_window(env):
    """With few worlds an iteration ends fewer than min_episodes (4 here) episodes: the level is judged on the
    sum of several reads, and a window that fails starts the next one afresh."""
    env.load_state_dict(_saved(0.1))
    env._advance_curriculum(success_rate=1.0, episodes=2)
    assert env.curriculum_level == pytest.approx(0.1)
    env._advance_curriculum(success_rate=0.0, episodes=3)  # window of 5: success 0.4
    env._advance_curriculum(success_rate=1.0, episodes=2)  # a new window of 2
    assert env.curriculum_level == pytest.approx(0.1)
    env._advance_curriculum(success_rate=0.5, episodes=2)  # window of 4: success 0.75
    assert env.curriculum_level == pytest.approx(0.3)


def test_log_reports_the_level(env):
    env.load_state_dict(_saved(0.5))
    _, _, _, extras = env.step(torch.zeros(WORLDS, 9))
    assert extras["log"]["/curriculum/level"] == 0.5


def test_without_curriculum_draws_cover_the_bank_in_bank_order():
    from handover.task import make_env

    env = make_env(env_cfg(num_envs=WORLDS))
    entries = env.bank.arm_q.shape[0]
    assert env._bank_draw_order.numpy().tolist() == list(range(entries))
    assert env._bank_draw_count.numpy().tolist() == [entries] and env.curriculum_level == 1.0
    env.reset()
    assert "/curriculum/level" not in env.step(torch.zeros(WORLDS, 9))[3]["log"]
    assert env.state_dict() == {}
    env.load_state_dict(_saved(0.3))  # a curriculum run resumed without one draws from the whole bank
    assert env._bank_draw_count.numpy().tolist() == [entries] and env.curriculum_level == 1.0


def test_a_level_is_restored_only_into_the_curriculum_that_reached_it(env, caplog):
    """PPO from ``handover.imitate``'s checkpoint (no curriculum: level 1) with ``curriculum=giver_box`` must not
    take over that level, the whole box."""
    env.load_state_dict(_saved(0.5))
    with caplog.at_level("INFO", logger="handover.task.env"):
        env.load_state_dict({"curriculum_level": 1.0})  # a checkpoint that does not name its curriculum
        env.load_state_dict({"curriculum": "other", "curriculum_level": 1.0})
    assert env.curriculum_level == pytest.approx(0.5)
    assert "level 1.00 is a checkpoint's without the curriculum's name, not curriculum=giver_box's" in caplog.text
    assert "level 1.00 is curriculum=other's, not curriculum=giver_box's; starting at 0.50" in caplog.text


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        ({"name": "box"}, "curriculum.name='box'; allowed: none, giver_box, failure_weighted"),
        ({"start_level": 0.0}, r"curriculum.start_level must be in \(0, 1\]"),
        ({"step": -0.1}, r"curriculum.step must be in \[0, 1\]"),
        ({"success_threshold": 1.5}, r"curriculum.success_threshold must be in \[0, 1\]"),
        ({"min_episodes": 0}, "curriculum.min_episodes must be a positive integer"),
        ({"floor": 0.0}, r"curriculum.floor must be > 0 \(every start stays drawn\), got 0.0"),
        ({"prior_episodes": -1.0}, "curriculum.prior_episodes must be > 0, got -1.0"),
        ({"prior_failure": 1.5}, r"curriculum.prior_failure must be in \[0, 1\], got 1.5"),
        ({"decay": 0.0}, r"curriculum.decay must be in \(0, 1\], got 0.0"),
        ({"level": 0.3}, r"unknown CurriculumConfig keys \['level'\]"),
    ],
)
def test_bad_curriculum_fails_clearly(edit, message):
    from handover.task.config import env_config

    cfg = env_cfg()
    cfg["curriculum"] = {"name": "giver_box", **edit}
    with pytest.raises(ValueError, match=message):
        env_config(cfg)


def test_a_multi_object_state_gives_this_object_its_own_level(env):
    env.load_state_dict({"prism": _saved(0.3), "cylinder": _saved(0.7)})
    assert env.curriculum_level == pytest.approx(0.3)
    env.load_state_dict({"cylinder": _saved(0.7)})  # a run that did not train on the prism
    assert env.curriculum_level == pytest.approx(0.3)


def test_acting_with_a_checkpoint_keeps_the_configured_level(env, tmp_path):
    """Evaluation loads through the acting runner: it draws from the whole box, whatever the run reached."""
    from handover.runner import acting_runner
    from handover.sim.config import compose_config

    agent = compose_config([]).agent
    env.load_state_dict(_saved(0.4))
    acting_runner(agent, env, "cpu").save(str(tmp_path / "model.pt"))
    env.load_state_dict(_saved(1.0))
    acting_runner(agent, env, "cpu").load(str(tmp_path / "model.pt"))
    assert env.curriculum_level == 1.0


# ---------------------------------------------------------------- failure_weighted


def _weighted_env(**curriculum):
    from handover.task import make_env

    cfg = env_cfg(num_envs=WORLDS, episode_length=3)  # every episode times out on its third step: a failure
    cfg["curriculum"] = {"name": "failure_weighted", **curriculum}
    return make_env(cfg)


@pytest.fixture(scope="module")
def weighted_env():
    return _weighted_env(floor=0.2, prior_episodes=2.0, prior_failure=0.25, decay=0.5)


def test_failure_weighted_counts_each_ended_episode_on_the_entry_it_started_from(weighted_env):
    env = weighted_env
    env.reset()
    entries = env.bank.arm_q.shape[0]
    env._draw_by_failures(np.zeros((entries, 2)))  # counting afresh
    started = env.task_views()["bank_index"].tolist()
    for _ in range(2):
        env.step(torch.zeros(WORLDS, 9))
    # the third step times every episode out: counted on its entry before the reset draws the next ones, and
    # the log read after it redraws the weights and halves the counts (decay 0.5)
    log = env.step(torch.zeros(WORLDS, 9))[3]["log"]
    expected = np.zeros((entries, 2))
    np.add.at(expected, started, 0.5)
    np.testing.assert_allclose(env._bank_endings.numpy(), expected)
    # the weights the log read drew from: (failures + 0.25 * 2) / (episodes + 2), plus the floor of 0.2
    rate = (2 * expected[:, 1] + 0.5) / (2 * expected[:, 0] + 2.0)
    np.testing.assert_allclose(np.diff(env._bank_draw_cdf.numpy(), prepend=0.0), 0.2 + rate, rtol=1e-5)
    assert log["/curriculum/failure_rate"] == pytest.approx(rate.mean())
    weight = 0.2 + rate
    assert log["/curriculum/drawn_failure_rate"] == pytest.approx(weight @ rate / weight.sum())
    assert log["/curriculum/drawn_failure_rate"] > log["/curriculum/failure_rate"] and log["/curriculum/level"] == 1


def test_failure_weighted_draws_each_entry_in_proportion_to_its_weight(weighted_env):
    env = weighted_env
    entries = env.bank.arm_q.shape[0]
    cdf = np.zeros(entries, dtype=np.float32)
    cdf[3:] = 1.0  # entry 3 weight 1, entry 10 weight 3, every other entry 0
    cdf[10:] = 4.0
    env._bank_draw_cdf.assign(cdf)
    drawn = []
    for _ in range(40):
        env.reset()
        drawn += env.task_views()["bank_index"].tolist()
    counts = np.bincount(drawn, minlength=entries)
    assert counts.sum() == counts[3] + counts[10] == 40 * WORLDS
    # 320 draws: entry 3's share 1/4, binomial standard deviation 0.024
    assert 0.25 - 0.1 < counts[3] / counts.sum() < 0.25 + 0.1


def test_failure_weighted_counts_survive_a_checkpoint_round_trip(weighted_env, caplog):
    env = weighted_env
    entries = env.bank.arm_q.shape[0]
    endings = np.random.default_rng(0).uniform(0.0, 3.0, (entries, 2))
    env._draw_by_failures(endings)
    state = env.state_dict()
    assert state["curriculum"] == "failure_weighted" and state["bank_endings"].shape == (entries, 2)
    restored = _weighted_env()
    restored.load_state_dict(state)
    np.testing.assert_allclose(restored._bank_endings.numpy(), endings, rtol=1e-6)
    # the restored env's own prior and floor (the defaults) weigh the saved counts
    c = restored.cfg.curriculum
    rate = (endings[:, 1] + c.prior_failure * c.prior_episodes) / (endings[:, 0] + c.prior_episodes)
    np.testing.assert_allclose(np.diff(restored._bank_draw_cdf.numpy(), prepend=0.0), c.floor + rate, rtol=1e-4)
    # counts of another bank are not taken
    with caplog.at_level("INFO", logger="handover.task.env"):
        restored.load_state_dict({**state, "bank_endings": state["bank_endings"][:-1]})
    assert f"the saved counts cover {entries - 1} bank entries, this bank has {entries}" in caplog.text
    np.testing.assert_allclose(restored._bank_endings.numpy(), endings, rtol=1e-6)


UNIFORM_FIRST_DRAWS = [40, 42, 6, 52, 3, 25, 69, 37]
"""The bank entries the constructor's reset of 8 worlds drew (seed 0, the 128-entry test bank) before
``failure_weighted`` existed, read from that code."""


def test_the_uniform_draw_is_unchanged_beside_the_weighted_one():
    """Without failure_weighted the reset draws are those of before it existed: held-out evaluations keep their
    episodes, and earlier evaluations stay comparable episode by episode."""
    from handover.task import make_env

    env = make_env(env_cfg(num_envs=WORLDS))
    assert env._bank_draw_cdf.shape == (0,) and env._bank_endings is None
    assert env.task_views()["bank_index"].tolist() == UNIFORM_FIRST_DRAWS
