"""How the scripted receiver's first episodes end (192 worlds, the four-object imitation's expert) with another
MuJoCo contact dimension and torsional/rolling friction on the object's shapes, which no config sets (every
converted geom keeps MuJoCo's condim 3): ``python object_contact.py CONDIM TORSIONAL ROLLING OBJECT [OVERRIDES...]``,
say ``6 0.05 0.01 cylinder``. A contact takes the larger condim and friction of its two geoms (MuJoCo's rule)."""

import collections
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover.scripted import ScriptedPolicy
from handover.sim import scene

condim, torsional, rolling = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
build_world = scene.HandoverScene._build_world


def build_world_with_object_contact(self):
    world, spans = build_world(self)
    attribute = world.custom_attributes["mujoco:condim"]  # SolverMuJoCo.register_custom_attributes made it
    attribute.values = attribute.values or {}
    for s in range(world.shape_count):
        if spans["object"][0] <= world.shape_body[s] < spans["object"][1]:
            attribute.values[s] = condim
            world.shape_material_mu_torsional[s] = torsional
            world.shape_material_mu_rolling[s] = rolling
    return world, spans


scene.HandoverScene._build_world = build_world_with_object_contact
_, env, receiver = expert_env(sys.argv[4], sys.argv[5:], worlds=192)
labels = first_episode_labels(env, ScriptedPolicy(env, receiver))
print(sys.argv[1:], dict(sorted(collections.Counter(labels).items())))
