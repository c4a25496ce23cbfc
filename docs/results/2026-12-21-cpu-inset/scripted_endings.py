"""How the scripted receiver's first episodes end (192 worlds, the four-object imitation's expert):
``python scripted_endings.py OBJECT [OVERRIDES...]``, say ``short_cylinder object.grasp_offset=-0.125``."""

import collections
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover.scripted import ScriptedPolicy

_, env, receiver = expert_env(sys.argv[1], sys.argv[2:], worlds=192)
labels = first_episode_labels(env, ScriptedPolicy(env, receiver))
print(sys.argv[1:], dict(sorted(collections.Counter(labels).items())))
