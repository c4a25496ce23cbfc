"""Random inputs and Warp array helpers shared by the kernel tests."""

from __future__ import annotations

import numpy as np
import warp as wp
from scipy.spatial.transform import Rotation

BATCH = 1024
"""Worlds per randomised batch."""

ALLEGRO_LAYOUT = ["proximal", "medial", "fingertip"] * 3 + ["thumb"] * 4 + ["palm"] + ["other"] * 3
"""A representative receiver-hand sensor layout (S = 17): proximal, medial and tip of index, middle
and ring; four thumb links; the palm; the three finger bases."""


def as_f32(x: np.ndarray) -> np.ndarray:
    """Round to float32 and back, so the float64 reference sees exactly the kernel's inputs."""
    return np.asarray(x, dtype=np.float32).astype(np.float64)


def random_quats(rng: np.random.Generator, n: int = BATCH, *, flip_signs: bool = True) -> np.ndarray:
    """Uniform unit quaternions (x, y, z, w), with random overall sign (both covers) if asked."""
    q = Rotation.random(n, random_state=rng).as_quat()
    if flip_signs:
        q *= rng.choice([-1.0, 1.0], size=(n, 1))
    return as_f32(q)


def random_positions(rng: np.random.Generator, n: int = BATCH, scale: float = 1.0) -> np.ndarray:
    """Positions uniform in [-scale, scale]^3 [m]."""
    return as_f32(rng.uniform(-scale, scale, size=(n, 3)))


def random_poses(rng: np.random.Generator, n: int = BATCH) -> tuple[np.ndarray, np.ndarray]:
    return random_positions(rng, n), random_quats(rng, n)


def transforms(t: np.ndarray, q: np.ndarray, device: str) -> wp.array:
    """(N, 3) positions and (N, 4) xyzw quaternions as a ``wp.transform`` array."""
    return wp.array(np.concatenate([t, q], axis=1).astype(np.float32), dtype=wp.transform, device=device)


def rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(q).apply(v)
