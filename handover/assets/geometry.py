"""Geometry helpers shared by the robot and object writers."""

from __future__ import annotations

import mujoco
import numpy as np


def mesh_hull(m: mujoco.MjModel, mesh: int) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo's collision hull of ``mesh``: (vertices (V, 3) [m] in the mesh frame, triangles (F, 3)).

    Read from ``mesh_graph`` (numvert, numface, vert_edgeadr, vert_globalid, edge_localid,
    face_globalid), i.e. exactly the hull MuJoCo collides with (``maxhullvert`` applied).
    """
    adr = m.mesh_graphadr[mesh]
    if adr < 0:
        raise ValueError(f"mesh {m.mesh(mesh).name} has no collision hull")
    graph = m.mesh_graph
    nv, nf = graph[adr], graph[adr + 1]
    global_id = graph[adr + 2 + nv : adr + 2 + 2 * nv]
    faces = graph[adr + 2 + 3 * nv + 3 * nf : adr + 2 + 3 * nv + 6 * nf].reshape(nf, 3)
    local = {int(g): i for i, g in enumerate(global_id)}
    verts = m.mesh_vert[m.mesh_vertadr[mesh] + global_id].astype(np.float64)
    return verts, np.vectorize(local.__getitem__)(faces)


def box_inertia(mass: float, size) -> np.ndarray:
    """Principal inertia [kg m^2] of a solid box of full extents ``size`` [m]."""
    x, y, z = np.square(np.asarray(size, dtype=np.float64))
    return mass / 12.0 * np.array([y + z, x + z, x + y])


def cylinder_inertia(mass: float, radius: float, length: float) -> np.ndarray:
    """Principal inertia [kg m^2] of a solid cylinder along z (radius, length [m])."""
    side = mass * (3.0 * radius**2 + length**2) / 12.0
    return np.array([side, side, 0.5 * mass * radius**2])
