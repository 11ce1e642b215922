#!/usr/bin/env python3
"""Importance weights for training a coreset on the real distribution (docs/models.md).

usage: importance_weights.py [--task-balanced] MANIFEST OUT_JSON

MANIFEST is a coreset manifest (docs/distill.md: samples[].id, .task, .probability; tasks,
budgets, real_samples). OUT_JSON gets {"sample id": w} with w = 1 / (n_task p), normalized to
mean 1 over the coreset, for `ftncfm_train --sample-weights`: a coreset drawn with probabilities
p and trained with these weights has a loss that estimates the real data's without bias.

The manifest records the real sample count only in total (real_samples); a task's count n_task
is that total split over the tasks in proportion to their budgets (stage 3 gives every task the
share ratio x n_task). The common factor cancels in the normalization, so what decides the
weights is 1 / (budget_task p), the exact coreset estimator over the pooled real samples.

--task-balanced writes w = 1 / (coreset samples of the task) instead, normalized to mean 1: every
task weighs the same in the training loss whatever its budget (stage 3 gives short-episode tasks
such as reach a smaller one), and within a task every sample weighs the same.
"""
import json
import math
import os
import sys


def importance_weights(manifest):
    """{sample id: weight} from a parsed manifest; raises ValueError naming what is wrong."""
    tasks = manifest["tasks"]
    budgets = manifest["budgets"]
    real = manifest["real_samples"]
    if len(tasks) != len(budgets) or sum(budgets) <= 0 or real <= 0:
        raise ValueError(f"tasks {len(tasks)}, budgets {budgets}, real_samples {real}")
    n_task = {t: real * b / sum(budgets) for t, b in zip(tasks, budgets)}
    raw = {}
    for sample in manifest["samples"]:
        sample_id, task, p = sample["id"], sample["task"], sample["probability"]
        if task not in n_task or n_task[task] <= 0:
            raise ValueError(f"sample {sample_id}: task {task!r} has no real samples")
        if not (isinstance(p, (int, float)) and math.isfinite(p) and p > 0):
            raise ValueError(f"sample {sample_id}: probability {p!r} is not finite and > 0")
        if sample_id in raw:
            raise ValueError(f"sample {sample_id} appears twice")
        raw[sample_id] = 1.0 / (n_task[task] * p)
    if not raw:
        raise ValueError("the manifest has no samples")
    mean = sum(raw.values()) / len(raw)
    return {sample_id: w / mean for sample_id, w in raw.items()}


def task_balanced_weights(manifest):
    """{sample id: weight}, 1 / (the task's coreset samples), mean 1; raises ValueError."""
    counts = {}
    for sample in manifest["samples"]:
        counts[sample["task"]] = counts.get(sample["task"], 0) + 1
    raw = {}
    for sample in manifest["samples"]:
        if sample["id"] in raw:
            raise ValueError(f"sample {sample['id']} appears twice")
        raw[sample["id"]] = 1.0 / counts[sample["task"]]
    if not raw:
        raise ValueError("the manifest has no samples")
    mean = sum(raw.values()) / len(raw)
    return {sample_id: w / mean for sample_id, w in raw.items()}


def main(argv):
    args = argv[1:]
    make = importance_weights
    if args[:1] == ["--task-balanced"]:
        make, args = task_balanced_weights, args[1:]
    if len(args) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    manifest_path, out_path = args
    try:
        with open(manifest_path) as f:
            weights = make(json.load(f))
    except (OSError, ValueError, KeyError, TypeError) as error:
        print(f"importance_weights: {manifest_path}: {error!r}", file=sys.stderr)
        return 2
    tmp = f"{out_path}.partial{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(weights, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, out_path)
    print(f"importance_weights: {len(weights)} weights, min {min(weights.values()):.4g}, "
          f"max {max(weights.values()):.4g} -> {out_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
