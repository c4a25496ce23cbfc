"""Times ScriptedReceiver.act on 2,048 random observations, the scipy version of commit 59ab3ad against the
torch one of the working tree, and checks they agree (docs/benchmarks.md, "The scripted receiver beside PPO").

    git show 59ab3ad:handover/scripted.py > /tmp/scripted_old.py
    python docs/results/2026-12-21-cpu-expert/time_scripted_act.py /tmp/scripted_old.py
"""

import importlib.util
import math
import sys
import time

import numpy as np
import torch
from scipy.spatial.transform import Rotation

from handover.scripted import ScriptedReceiver

spec = importlib.util.spec_from_file_location("scripted_old", sys.argv[1])
old = importlib.util.module_from_spec(spec)
sys.modules["scripted_old"] = old
spec.loader.exec_module(old)
torch.set_num_threads(1)
n = 2048
rng = np.random.default_rng(0)
wxyz = [3, 0, 1, 2]
obs = np.concatenate([rng.normal(0, 0.3, (n, 3)), Rotation.random(n, random_state=0).as_quat()[:, wxyz],
                      rng.normal(0, 0.3, (n, 3)), Rotation.random(n, random_state=1).as_quat()[:, wxyz],
                      rng.uniform(0.7, 1.6, (n, 3))], axis=1)  # fmt: skip
obs = torch.tensor(obs, dtype=torch.float32)
hand_in_tool = torch.tensor([0.01, 0.0, 0.05, 0.0, 0.0, 0.0, 1.0], dtype=torch.float64)
target = np.concatenate([rng.normal(0, 0.3, (n, 3)), Rotation.random(n, random_state=3).as_quat()], axis=1)
target = torch.tensor(target, dtype=torch.float32)
steps = {"translation_step": 0.02, "rotation_step": math.radians(8.5)}
actions = {}
receivers = {"scipy": old.ScriptedReceiver(grasp_shift=0.02), "torch": ScriptedReceiver(grasp_shift=0.02)}
for name, receiver in receivers.items():
    for _ in range(3):
        receiver.act(obs, hand_in_tool, target, **steps)
    start = time.perf_counter()
    for _ in range(20):
        actions[name] = receiver.act(obs, hand_in_tool, target, **steps)
    print(f"{name}: {(time.perf_counter() - start) / 20 * 1e3:.2f} ms per call, {n} worlds, one thread")
print(f"largest difference: {(actions['scipy'] - actions['torch']).abs().max():.1e}")
