#!/usr/bin/env python3
"""Checks scripts/influence_validation_seeds.py on made-up runs of three guide seeds: the mean, min
and max of each guide key and of the scale, the default seed's file kept as the top level, and the
refusals (one seed, a missing default seed, a seed twice, a given --guide, small-model keys that
differ between runs). Usage: test_influence_validation_seeds.py [JUNIT_XML]"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from influence_validation_seeds import summarize, main  # noqa: E402


def run(seed, j50, spearman, scale):
    return {"lissa_cosine_exact": 0.99999, "lissa_cosine_exact_hessian_option": 0.9999,
            "score_pearson_exact": 0.998, "loo_spearman": 0.98,
            "j50_cosine_cg": j50, "seed_spearman": spearman,
            "j50_cosine_cg_repeats4": j50 + 0.01, "seed_spearman_repeats4": spearman + 0.1,
            "provenance": {"j50_cosine_cg": {"scale": scale}},
            "guide_model": {"trained_here": True, "seed": seed, "final_val_loss": scale / 1000},
            "run": {"command": "influence_validation --guide-seed %d" % seed}}


def refused(runs, default_seed=42):
    try:
        summarize(runs, default_seed)
    except (ValueError, KeyError):
        return True
    return False


def problems():
    found = []
    runs = [run(123, 0.90, 0.80, 120.0), run(42, 0.95, 0.83, 114.0), run(1024, 0.85, 0.70, 130.0)]
    doc = summarize(runs, 42)
    over = doc["over_guide_seeds"]
    if over["seeds"] != [42, 123, 1024]:
        found.append("seeds %s" % over["seeds"])
    j50 = over["keys"]["j50_cosine_cg"]
    if abs(j50["mean"] - 0.90) > 1e-12 or j50["min"] != 0.85 or j50["max"] != 0.95:
        found.append("j50_cosine_cg spread %s" % j50)
    if j50["per_seed"] != {"42": 0.95, "123": 0.90, "1024": 0.85}:
        found.append("per seed %s" % j50["per_seed"])
    if abs(over["keys"]["seed_spearman_repeats4"]["max"] - 0.93) > 1e-12:
        found.append("repeats4 key %s" % over["keys"]["seed_spearman_repeats4"])
    scale = over["guide"]["scale"]
    if scale["min"] != 114.0 or scale["max"] != 130.0:
        found.append("scale %s" % scale)
    if doc["j50_cosine_cg"] != 0.95 or doc["run"]["command"].split()[-1] != "42":
        found.append("the top level is not the default seed's run")
    if not refused(runs[:1]):
        found.append("one seed was accepted")
    if not refused(runs, default_seed=7):
        found.append("a missing default seed was accepted")
    if not refused(runs + [run(42, 0.9, 0.8, 1.0)]):
        found.append("a seed twice was accepted")
    given = run(5, 0.9, 0.8, 1.0)
    given["guide_model"] = {"trained_here": False, "checkpoint": "g.ckpt"}
    if not refused(runs + [given]):
        found.append("a run of a given --guide was accepted")
    odd = run(5, 0.9, 0.8, 1.0)
    odd["loo_spearman"] = 0.5
    if not refused(runs + [odd]):
        found.append("runs with different small-model keys were accepted")
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for r in runs:
            paths.append(os.path.join(tmp, "seed%d.json" % r["guide_model"]["seed"]))
            json.dump(r, open(paths[-1], "w"))
        out = os.path.join(tmp, "out.json")
        main(paths + ["--out", out, "--commit", "abc1234"])
        written = json.load(open(out))["over_guide_seeds"]
        if written["default_seed"] != 42 or written["commit"] != "abc1234":
            found.append("main did not write the summary with its commit")
    return found


if __name__ == "__main__":
    sys.exit(report_check("speed", "influence_validation_seeds", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
