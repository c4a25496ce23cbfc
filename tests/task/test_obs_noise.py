"""Observation noise (``obs_noise``): the policy values get Gaussian noise of the configured size,
fresh every step and seeded; zero noise leaves them exact; the critic group stays exact. The ``giver``
group's kernel against a NumPy reference, its noise apart from the policy group's."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import torch
import warp as wp
from scipy.spatial.transform import Rotation

from ._helpers import env_cfg

WORLDS = 20_000  # kernel-only: enough draws for 3 % tolerances on a std
STD = {"tool_position": 0.002, "tool_rotation": 0.01, "object_position": 0.005, "object_rotation": 0.05,
       "synergy": 0.02}  # fmt: skip


def _policy_obs(stds: dict, *, seed: int = 7, lengths: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Policy observations of WORLDS random worlds with and without noise ``stds``, from the kernel itself."""
    from handover.kernels import task_frames as fk

    rng = np.random.default_rng(0)
    def random_poses() -> wp.array:
        p, q = rng.uniform(-1, 1, (WORLDS, 3)), Rotation.random(WORLDS, random_state=rng).as_quat()
        return wp.array(np.concatenate([p, q], axis=1).astype(np.float32), dtype=wp.transform)

    frames = SimpleNamespace(tool=random_poses(), grasp=random_poses())
    joints = wp.array(rng.uniform(-0.5, 1.5, WORLDS * 16).astype(np.float32))
    mean = np.zeros((3, 16), dtype=np.float32)
    for s in range(3):
        mean[s, 4 * s : 4 * s + 4] = 0.25
    hand = SimpleNamespace(coords=wp.array(np.arange(16, dtype=np.int32)), synergy_mean=wp.array(mean))
    if lengths is None:
        lengths = np.zeros(WORLDS, dtype=np.int64)
    episode = SimpleNamespace(count=wp.ones(WORLDS, dtype=wp.int32), length=wp.array(lengths, dtype=wp.int64))
    params = fk.TaskParams()
    params.coords_per_world, params.obs_rounding, params.max_episode_length = 16, 0.0, 275
    out = []
    for values in ({}, stds):
        noise = fk.ObservationNoise()
        for name, std in values.items():
            setattr(noise, name, std)
        noise.seed = seed
        obs = wp.zeros((WORLDS, 17), dtype=wp.float32)
        fk.launch_compute_policy_observations(frames=frames, joint_q=joints, hand=hand, episode=episode,
                                              params=params, noise=noise, obs=obs)  # fmt: skip
        out.append(obs.numpy().astype(np.float64))
    return out[0], out[1]


def _giver_obs(stds: dict, force: np.ndarray, reset: np.ndarray, *, seed: int = 7) -> tuple[np.ndarray, np.ndarray]:
    """The giver group of WORLDS random palm poses from the kernel, and those poses (p, q xyzw)."""
    from handover.kernels import task_frames as fk

    rng = np.random.default_rng(0)
    palm = np.concatenate([rng.uniform(-1, 1, (WORLDS, 3)), Rotation.random(WORLDS, random_state=rng).as_quat()], 1)
    episode = SimpleNamespace(count=wp.ones(WORLDS, dtype=wp.int32), length=wp.zeros(WORLDS, dtype=wp.int64))
    params = fk.TaskParams()
    params.max_episode_length, params.giver_release_force = 275, 0.5
    noise = fk.ObservationNoise()
    for name, std in stds.items():
        setattr(noise, name, std)
    noise.seed = seed
    obs = wp.zeros((WORLDS, fk.GIVER_OBS_DIM), dtype=wp.float32)
    fk.launch_compute_giver_observations(
        frames=SimpleNamespace(giver=wp.array(palm.astype(np.float32), dtype=wp.transform)),
        giver_object_force=wp.array(force, dtype=wp.float32), reset_mask=wp.array(reset, dtype=wp.bool),
        episode=episode, params=params, noise=noise, obs=obs,
    )  # fmt: skip
    return obs.numpy().astype(np.float64), palm


def _rotation_vectors(exact: np.ndarray, noisy: np.ndarray) -> np.ndarray:
    """Rotation vectors of noisy * exact^-1 (observation quaternions are (w, x, y, z))."""
    def rot(q):
        return Rotation.from_quat(q[:, [1, 2, 3, 0]])

    return (rot(noisy) * rot(exact).inv()).as_rotvec()


def test_noise_has_the_configured_size_per_value():
    exact, noisy = _policy_obs(STD)
    checks = [(noisy[:, 0:3] - exact[:, 0:3], STD["tool_position"]),
              (_rotation_vectors(exact[:, 3:7], noisy[:, 3:7]), STD["tool_rotation"]),
              (noisy[:, 7:10] - exact[:, 7:10], STD["object_position"]),
              (_rotation_vectors(exact[:, 10:14], noisy[:, 10:14]), STD["object_rotation"]),
              (noisy[:, 14:17] - exact[:, 14:17], STD["synergy"])]  # fmt: skip
    for error, std in checks:
        np.testing.assert_allclose(error.std(axis=0), std, rtol=0.03)
        np.testing.assert_allclose(error.mean(axis=0), 0.0, atol=4 * std / np.sqrt(WORLDS))
        # independent components: the correlation matrix is the identity up to sampling noise
        np.testing.assert_allclose(np.corrcoef(error.T), np.eye(error.shape[1]), atol=0.05)
    for quat in (noisy[:, 3:7], noisy[:, 10:14]):  # still unit, w >= 0
        np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-6)
        assert (quat[:, 0] >= 0).all()


def test_zero_noise_is_exact_and_noise_is_seeded_per_step():
    exact, zero = _policy_obs({name: 0.0 for name in STD})
    np.testing.assert_array_equal(zero, exact)
    _, first = _policy_obs(STD)
    _, again = _policy_obs(STD)
    np.testing.assert_array_equal(first, again)
    _, other_seed = _policy_obs(STD, seed=8)
    _, next_step = _policy_obs(STD, lengths=np.ones(WORLDS, dtype=np.int64))
    for other in (other_seed, next_step):
        assert not np.any(np.all(other[:, :3] == first[:, :3], axis=1))  # no world repeats its draw


def test_giver_group_is_the_palm_pose_and_the_touching_flag():
    """Palm position and (w, x, y, z) quaternion with w >= 0, flag 1 for a force above giver_release_force
    (0.5 here) except on a reset step."""
    rng = np.random.default_rng(3)
    force = rng.choice([0.0, 0.5, 0.5001, 3.0], WORLDS).astype(np.float32)
    reset = rng.random(WORLDS) < 0.25
    obs, palm = _giver_obs({}, force, reset)
    np.testing.assert_allclose(obs[:, :3], palm[:, :3], atol=1e-6)
    wxyz = palm[:, [6, 3, 4, 5]] * np.where(palm[:, 6:] < 0, -1.0, 1.0)
    np.testing.assert_allclose(obs[:, 3:7], wxyz, atol=1e-6)
    np.testing.assert_array_equal(obs[:, 7], ((force > 0.5) & ~reset).astype(np.float64))


def test_giver_noise_is_the_tool_encoders_and_apart_from_the_policy_draws():
    force, reset = np.zeros(WORLDS, dtype=np.float32), np.zeros(WORLDS, dtype=bool)
    (exact, _), (noisy, _) = (_giver_obs(stds, force, reset) for stds in ({}, STD))
    position, rotation = noisy[:, :3] - exact[:, :3], _rotation_vectors(exact[:, 3:7], noisy[:, 3:7])
    for error, std in ((position, STD["tool_position"]), (rotation, STD["tool_rotation"])):
        np.testing.assert_allclose(error.std(axis=0), std, rtol=0.03)
    np.testing.assert_array_equal(noisy[:, 7], 0.0)
    # Same seed and step as the policy group's tool pose: a shared stream would repeat its draws exactly.
    policy_exact, policy_noisy = _policy_obs(STD)
    tool_error = policy_noisy[:, :3] - policy_exact[:, :3]
    correlation = np.corrcoef(np.concatenate([tool_error, position], axis=1).T)[:3, 3:]
    np.testing.assert_allclose(correlation, 0.0, atol=0.05)


@pytest.mark.slow
def test_env_noise_reaches_policy_only():
    """Two envs alike but for obs_noise=sensor: same physics and critic values, noisy policy values; the
    noisy env's exact policy values are the noise-free env's."""
    from handover.sim.config import compose_config
    from handover.task import make_env

    envs = []
    for noise in ("none", "sensor"):
        cfg = compose_config(["sim=cpu", "sim.num_envs=2", "task.bank_size=64", "task.critic_obs=true",
                              f"obs_noise={noise}"])  # fmt: skip
        envs.append(make_env(cfg))
    zero = torch.zeros(2, 9)
    for _ in range(3):
        (exact, *_), (noisy, *_) = (env.step(zero) for env in envs)
        assert torch.equal(exact["critic"], noisy["critic"])
        assert torch.equal(envs[1].exact_policy_observations(), exact["policy"])  # what a teacher sees
        error = (noisy["policy"] - exact["policy"]).abs()
        assert (error[:, :3] > 0).all() and (error[:, :3] < 5 * STD["tool_position"]).all()
        assert (error[:, 7:10] > 0).all() and (error[:, 7:10] < 5 * STD["object_position"]).all()


@pytest.mark.parametrize("key", sorted(STD))
def test_negative_or_nonfinite_std_fails_clearly(key):
    from handover.task.config import env_config

    for bad in (-0.1, float("nan")):
        cfg = env_cfg()
        cfg["obs_noise"] = {"name": "sensor", key: bad}
        with pytest.raises(ValueError, match=f"obs_noise.{key} must be a finite std >= 0"):
            env_config(cfg)
