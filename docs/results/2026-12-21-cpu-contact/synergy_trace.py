"""The scripted receiver's phase, second finger synergy and grip every 25 steps of 16 worlds' first episode:
``python synergy_trace.py OBJECT [OVERRIDES...]``, say ``prism object.mass=0.1``. Phases: 0 approach, 1 close
(arm still), 2 carry."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, record_phases

from handover import scripted

phases = record_phases()
_, env, receiver = expert_env(sys.argv[1], sys.argv[2:], worlds=16)
policy, views, bodies = scripted.ScriptedPolicy(env, receiver), env.task_views(), env.scene.torch_views()
obs = env.reset()["policy"]
for step in range(env.max_episode_length):
    actions = policy(obs)
    if step % 25 == 0:
        print(f"step {step}: phase {phases['last'][:6].tolist()}",
              "second synergy", [round(float(v), 2) for v in obs[:6, 15]],
              "target distance", [round(float(v), 3) for v in views["target_distance"][:6, 1]],
              "receiver grip [N]", [round(float(v), 1) for v in bodies["receiver_sensor_force"][:6].sum(-1)],
              "giver force [N]", [round(float(v), 2) for v in bodies["giver_object_force"][:6]])  # fmt: skip
    obs = env.step(actions)[0]["policy"]
