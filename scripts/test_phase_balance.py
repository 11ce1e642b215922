#!/usr/bin/env python3
"""Checks scripts/phase_balance.py on a made-up results file: after balancing, stage 3's p
(p = (1 - gamma) w+ / sum w+ + gamma / n, per task) gives every episode phase its share of the
task's samples, the order of weights within a phase is kept, a phase of non-positive weights
gets a uniform share, and a task without positive weights is left alone.
Usage: test_phase_balance.py [JUNIT_XML]"""
import copy
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from phase_balance import balance, phase_bins  # noqa: E402


def probabilities(weights, gamma):
    positive = sum(max(w, 0.0) for w in weights)
    n = len(weights)
    return [(1 - gamma) * (max(w, 0.0) / positive if positive > 0 else 1.0 / n) + gamma / n
            for w in weights]


def made_up():
    records = []
    # Task "reach": 3 episodes of 10 steps, weights falling with the step (the early skew), the
    # last two steps of every episode negative.
    for episode in range(3):
        for step in range(10):
            w = (10.0 - step) * (1.0 + 0.1 * episode) if step < 8 else -1.0
            records.append({"id": f"reach.bag/{episode}/{step}", "task": "reach", "refined_weight": w})
    # Task "push": episodes of unequal length; task "flat": no positive weight at all.
    for episode, length in ((0, 5), (1, 11)):
        for step in range(length):
            records.append({"id": f"push.bag/{episode}/{step}", "task": "push",
                            "refined_weight": 1.0 / (1 + step)})
    for step in range(4):
        records.append({"id": f"flat.bag/0/{step}", "task": "flat", "refined_weight": -2.0})
    return {"format": "ftncfm_influence_results", "version": 1, "records": records}


def problems():
    found = []
    bins = 5
    doc = made_up()
    original = copy.deepcopy(doc)
    bin_of = phase_bins(doc["records"], bins)
    # Progress step / 9 over a 10-step episode: two steps per bin.
    if bin_of[:10] != [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]:
        found.append(f"phase bins of a 10-step episode: {bin_of[:10]}")
    balance(doc, "refined_weight", bins)
    for task in ("reach", "push"):
        rows = [i for i, r in enumerate(doc["records"]) if r["task"] == task]
        for gamma in (0.0, 0.3):
            p = probabilities([doc["records"][i]["refined_weight"] for i in rows], gamma)
            for b in range(bins):
                members = [k for k, i in enumerate(rows) if bin_of[i] == b]
                mass = sum(p[k] for k in members)
                share = len(members) / len(rows)
                if abs(mass - share) > 1e-12:
                    found.append(f"{task} gamma {gamma} bin {b}: p mass {mass}, sample share {share}")
    # Within a bin the order (and the ratios) of positive weights are kept.
    reach = [r for r in doc["records"] if r["task"] == "reach"]
    before = [r for r in original["records"] if r["task"] == "reach"]
    for i, j in ((0, 1), (0, 10), (2, 13)):
        if bin_of[i] != bin_of[j]:
            found.append(f"test fixture: records {i} and {j} are in different bins")
            continue
        ratio_before = before[i]["refined_weight"] / before[j]["refined_weight"]
        ratio_after = reach[i]["refined_weight"] / reach[j]["refined_weight"]
        if abs(ratio_before - ratio_after) > 1e-12:
            found.append(f"reach records {i}/{j}: ratio {ratio_after}, was {ratio_before}")
    # reach's last phase (steps 8-9: weight -1) gets one uniform weight, positive.
    last = {r["refined_weight"] for r, b in zip(reach, bin_of) if b == bins - 1}
    if len(last) != 1 or min(last) <= 0:
        found.append(f"reach's non-positive last phase got weights {sorted(last)}")
    flat = [r["refined_weight"] for r in doc["records"] if r["task"] == "flat"]
    if flat != [-2.0] * 4:
        found.append(f"a task without positive weights was changed: {flat}")
    if doc.get("phase_balance") != {"field": "refined_weight", "bins": bins}:
        found.append(f"provenance: {doc.get('phase_balance')}")
    # One bin is the identity on positive weights' p.
    one = made_up()
    balance(one, "refined_weight", 1)
    rows = [i for i, r in enumerate(one["records"]) if r["task"] == "push"]
    p_before = probabilities([made_up()["records"][i]["refined_weight"] for i in rows], 0.2)
    p_after = probabilities([one["records"][i]["refined_weight"] for i in rows], 0.2)
    if max(abs(a - b) for a, b in zip(p_before, p_after)) > 1e-12:
        found.append("one bin changed p")
    return found


if __name__ == "__main__":
    sys.exit(report_check("phase_balance", "balanced_phase_mass", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
