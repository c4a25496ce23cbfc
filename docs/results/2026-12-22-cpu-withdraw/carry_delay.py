"""The scripted receiver holding still for STEPS more policy steps once it would carry:
``python carry_delay.py STEPS OBJECT [OVERRIDES...]`` (192 worlds, each world's first episode).

The receiver starts carrying when its second finger synergy has settled (``scripted.settled_flexion``), meant
as the observable clock of the giver's release. Here each world keeps closing with the arm still for STEPS
more steps first (a per-world counter: a prototype, not the stateless controller). Also printed: in how many
worlds the giver's hand still touched the object on the step the carry would have begun, and on the step it did.
STEPS 0 is the receiver as is."""

import collections
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover import scripted

delay, object_name, overrides = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
_, env, receiver = expert_env(object_name, overrides, worlds=192)
giver_force = env.scene.torch_views()["giver_object_force"]
steps_settled = torch.zeros(env.num_envs, dtype=torch.int64)
# per world, at its first such step of the run (its first episode, but for worlds whose first ended before)
touching = {name: torch.zeros(env.num_envs, dtype=torch.bool) for name in ("settled", "carry")}
seen = {name: torch.zeros(env.num_envs, dtype=torch.bool) for name in touching}
phase_of = scripted.ScriptedReceiver._phase


def delayed_phase(self, hand_in_grasp, misalignment, synergies):
    phase = phase_of(self, hand_in_grasp, misalignment, synergies)
    settled = phase == scripted.CARRY
    steps_settled.copy_(torch.where(settled, steps_settled + 1, torch.zeros_like(steps_settled)))
    force = giver_force.to(phase.device) > 0
    for name, step in (("settled", 1), ("carry", delay + 1)):
        first = (steps_settled == step) & ~seen[name]
        touching[name][first], seen[name][first] = force[first], True
    phase[settled & (steps_settled <= delay)] = scripted.CLOSE
    return phase


scripted.ScriptedReceiver._phase = delayed_phase
labels = first_episode_labels(env, scripted.ScriptedPolicy(env, receiver))
print(
    sys.argv[1:],
    dict(sorted(collections.Counter(labels).items())),
    {f"giver touching at {k}": f"{int(touching[k].sum())} of {int(seen[k].sum())}" for k in touching},
)
