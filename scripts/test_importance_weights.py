#!/usr/bin/env python3
"""Checks scripts/importance_weights.py on made-up manifests: uniform p gives weight 1 for every
sample, weights are 1 / (n_task p) normalized to mean 1 (n_task: real_samples split by the
budgets), a probability of 0 is refused, task-balanced weights give every task the same total,
and the command writes the JSON ftncfm_train reads in both modes.
Usage: test_importance_weights.py [JUNIT_XML]"""
import json
import math
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from importance_weights import importance_weights, task_balanced_weights  # noqa: E402
from junit import report_check  # noqa: E402


def manifest(samples, tasks, budgets, real):
    return {"tasks": tasks, "budgets": budgets, "real_samples": real,
            "samples": [{"id": f"coreset/{k}/0", "task": t, "probability": p}
                        for k, (t, p) in enumerate(samples)]}


def main():
    # Two tasks, 100 and 50 real samples, 10 % budgets, uniform p: every weight 1.
    uniform = manifest([("a", 1 / 100)] * 10 + [("b", 1 / 50)] * 5, ["a", "b"], [10, 5], 150)
    weights = importance_weights(uniform)
    assert all(math.isclose(w, 1.0) for w in weights.values()), weights

    # Tilted p: w proportional to 1 / (n_task p), mean 1.
    tilted = manifest([("a", 0.02), ("a", 0.005), ("b", 0.04), ("b", 0.01)], ["a", "b"],
                      [2, 2], 150)  # n_a = n_b = 75
    weights = importance_weights(tilted)
    raw = [1 / (75 * 0.02), 1 / (75 * 0.005), 1 / (75 * 0.04), 1 / (75 * 0.01)]
    mean = sum(raw) / len(raw)
    for k, r in enumerate(raw):
        assert math.isclose(weights[f"coreset/{k}/0"], r / mean), (k, weights)
    assert math.isclose(sum(weights.values()) / len(weights), 1.0)

    for bad in (0.0, -0.1, float("nan")):
        try:
            importance_weights(manifest([("a", bad)], ["a"], [1], 10))
        except ValueError as error:
            assert "coreset/0/0" in str(error), error
        else:
            raise AssertionError(f"probability {bad} accepted")

    # Task-balanced: 3 samples of a, 1 of b; each task's total is the same, mean 1.
    unequal = manifest([("a", 0.1)] * 3 + [("b", 0.9)], ["a", "b"], [3, 1], 40)
    balanced = task_balanced_weights(unequal)
    assert math.isclose(sum(balanced.values()) / len(balanced), 1.0), balanced
    total_a = sum(balanced[f"coreset/{k}/0"] for k in range(3))
    assert math.isclose(total_a, balanced["coreset/3/0"]), balanced
    assert math.isclose(balanced["coreset/3/0"], 2.0), balanced  # raw 1 against mean 0.5

    with tempfile.TemporaryDirectory() as tmp:
        path, out = os.path.join(tmp, "manifest.json"), os.path.join(tmp, "weights.json")
        with open(path, "w") as f:
            json.dump(tilted, f)
        subprocess.run([sys.executable, os.path.join(here, "importance_weights.py"), path, out],
                       check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            assert json.load(f) == weights
        with open(path, "w") as f:
            json.dump(unequal, f)
        subprocess.run([sys.executable, os.path.join(here, "importance_weights.py"),
                        "--task-balanced", path, out], check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            assert json.load(f) == balanced
    print("test_importance_weights: all checks passed")
    return 0


if __name__ == "__main__":
    try:
        main()
        found = []
    except AssertionError as error:  # each check is an assert; the first that fails is reported
        found = [f"a check failed: {error!r}"]
    sys.exit(report_check("importance_weights", "weights", found,
                          sys.argv[1] if len(sys.argv) > 1 else None))
