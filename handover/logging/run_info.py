"""What a run was made with: package versions and the git revision of the code."""

from __future__ import annotations

import os
import platform
import subprocess
from importlib import metadata
from pathlib import Path

VERSIONED_PACKAGES = (
    "torch",
    "warp-lang",
    "newton",
    "mujoco",
    "mujoco-warp",
    "rsl-rl-lib",
    "hydra-core",
    "mcap",
)
"""Distributions whose versions every run records (the ones whose APIs or numerics drift)."""

GIT_REVISION_ENV = "HANDOVER_GIT_REVISION"
"""Fallback revision where the code is no git checkout (the Docker image, which has no ``.git``)."""

_REPO_DIR = Path(__file__).resolve().parents[2]


def package_versions() -> dict[str, str]:
    """Return ``{distribution: version}`` for :data:`VERSIONED_PACKAGES`, plus ``python``."""
    versions = {}
    for name in VERSIONED_PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    versions["python"] = platform.python_version()
    return versions


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", "-C", str(_REPO_DIR), *args], capture_output=True, text=True, check=True, timeout=30
    ).stdout.strip()


def git_revision() -> dict[str, str]:
    """Return ``{"revision": sha, "dirty": "true"|"false"|"unknown"}`` of the handover checkout.

    Dirty means ``git status`` lists any change, untracked files included. Outside a checkout the
    revision comes from ``$HANDOVER_GIT_REVISION`` (or is ``"unknown"``) and dirty is ``"unknown"``.
    """
    try:
        revision = _git("rev-parse", "HEAD")
        dirty = "true" if _git("status", "--porcelain") else "false"
    except (OSError, subprocess.SubprocessError):
        return {"revision": os.environ.get(GIT_REVISION_ENV, "unknown"), "dirty": "unknown"}
    return {"revision": revision, "dirty": dirty}


def run_metadata() -> dict[str, dict[str, str]]:
    """Return the metadata records every MCAP file of a run starts with: ``versions`` and ``git``."""
    return {"versions": package_versions(), "git": git_revision()}
