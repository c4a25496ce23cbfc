"""The giver hand's release pose, a prototype (not an option): ``python release_pose.py VARIANT OBJECT [OVERRIDES]``.

Once the env sees the grasp the giver's hand targets move at ``task.giver_release_speed`` to an open pose: every
joint 0 but the thumb's rotation (``scene.receiver_hand_open_q``, the receiver's open start pose). VARIANT
replaces that pose, per joint, by a mix of the object's giver grasp targets (``object.giver_hand_target``) and it:

- ``open``: as the env does;
- ``half``: halfway between the grasp and the open pose;
- ``thumb``: only the thumb opens, the fingers hold their grasp targets;
- ``fingers``: only the fingers open, the thumb holds;
- ``curl``: the fingers' proximal joints (j1) open, their outer joints (j2, j3) and the thumb hold.

The scripted receiver's first episode in each of 192 worlds, the draws of
``2026-12-21-cpu-inset/scripted_endings.py``."""

import collections
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover.assets import HAND_JOINTS
from handover.scripted import ScriptedPolicy

VARIANTS = {  # per joint name: the share of the way from the grasp target to the open pose
    "open": lambda name: 1.0,
    "half": lambda name: 0.5,
    "thumb": lambda name: 1.0 if name.startswith("th") else 0.0,
    "fingers": lambda name: 0.0 if name.startswith("th") else 1.0,
    "curl": lambda name: 1.0 if name[:2] != "th" and name.endswith("j1") else 0.0,
}
variant, object_name, overrides = sys.argv[1], sys.argv[2], sys.argv[3:]
cfg, env, receiver = expert_env(object_name, overrides, worlds=192)
open_q = env._giver_open_q.numpy()
grasp_q = np.array([cfg.object.giver_hand_target[name] for name in HAND_JOINTS], dtype=np.float32)
share = np.array([VARIANTS[variant](name) for name in HAND_JOINTS], dtype=np.float32)
env._giver_open_q.assign(grasp_q + share * (open_q - grasp_q))
labels = first_episode_labels(env, ScriptedPolicy(env, receiver))
print(variant, object_name, overrides, dict(sorted(collections.Counter(labels).items())))
