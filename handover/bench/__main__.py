"""``python -m handover.bench {kernels,scene,env,train}``: speed and memory benchmarks (docs/benchmarks.md)."""

from __future__ import annotations

import argparse

from handover.bench import env, kernels, scene, train

BENCHES = {
    "kernels": (kernels.add_arguments, kernels.run_kernels_bench, "reward kernels vs PyTorch"),
    "scene": (scene.add_arguments, scene.run_scene_bench, "bare scene env-steps/s"),
    "env": (env.add_arguments, env.run_env_bench, "HandoverEnv steps/s (random actions or an actor)"),
    "train": (train.add_arguments, train.run_train_bench, "PPO training env-steps/s (rollout + update)"),
}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m handover.bench", description=__doc__)
    sub = parser.add_subparsers(dest="bench", required=True)
    for name, (add_arguments, _, help_text) in BENCHES.items():
        add_arguments(sub.add_parser(name, help=help_text))
    args = parser.parse_args(argv)
    BENCHES[args.bench][1](args)


if __name__ == "__main__":
    main()
