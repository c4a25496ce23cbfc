"""The evaluation while training (the train config with the recipe's overrides) against ``handover.evaluate`` (its
own config) of the same checkpoint on the CPU, 16 cylinder episodes: each episode's outcome bits and length.

    python docs/results/2026-12-23-h100-eval-while-training/same_episodes_cpu.py EVAL_DIR   (from the repo root)
"""

import sys
from pathlib import Path

from handover.evaluate import run_evaluation
from handover.evaluation import run_episodes
from handover.runner import acting_runner, settle_sim
from handover.sim.config import compose_config
from handover.train import held_out_evaluation

CHECKPOINT = "docs/results/2026-12-23-h100-eval-while-training/seg3/ppo_a/model_183.pt"
EPISODES = 16
RECIPE = ["task.success_counts_as_timeout=true", "reward.manipulation_needs_hold=true", "scripted.grasp_shift=0.02",
          "expert.coef=0.1", "+scripted.by_object.cylinder.settled_flexion=1.20"]  # fmt: skip
SAME = ["sim=cpu", "object=cylinder", "task.grasp_end_inset=0.05"]

cfg = compose_config([*SAME, *RECIPE, f"eval.episodes={EPISODES}", f"eval.max_worlds={EPISODES}"], "train")
settle_sim(cfg)
evaluation = held_out_evaluation(cfg)
env = evaluation.envs["cylinder"]
runner = acting_runner(cfg.agent, env, "cpu")
runner.load(CHECKPOINT)
records = run_episodes(env, runner.get_inference_policy("cpu"), EPISODES, evaluation.thresholds, evaluation.gamma)
in_training = [(r.world, r.episode, r.outcome_bits, r.length) for r in records]

evaluate_cfg = compose_config([*SAME, f"episodes={EPISODES}", f"max_worlds={EPISODES}", f"checkpoint={CHECKPOINT}"],
                              "evaluate")  # fmt: skip
summary = run_evaluation(evaluate_cfg, Path(sys.argv[1]))
evaluated = [(r["world"], r["episode"], r["outcome_bits"], r["length"]) for r in summary["episode_records"]]
print("in-training:", in_training)
print("evaluate:   ", evaluated)
print("EQUAL" if in_training == evaluated else "DIFFERENT")
