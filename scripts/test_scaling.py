#!/usr/bin/env python3
"""Checks scripts/scaling.py on made-up runs of 1x / 2x / 4x: a linear stage has slope 1 and an
affine fit through its points, a fixed stage slope 0 and no per-sample cost, a quadratic stage
slope 2 and is named above the goal; the projection divides only the distributed stages by K, takes the
power law where a line would under-project, and names the dominant stage; fewer than two sizes is an error.
Usage: test_scaling.py [JUNIT_XML]"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from scaling import main, summarize  # noqa: E402


def run(n):
    stages = {"ingest": 1e-3 * n, "guide": 100.0, "scoring": 2e-3 * n, "distill": 50 + 1e-3 * n,
              "counterexamples": 1e-8 * n * n}
    return {"coreset": {"real_samples": n}, "stages": stages,
            "peak_rss_mb": {name: 60 + 0.01 * n for name in stages},
            "dataset_id": f"id{n}", "end_to_end_seconds": sum(stages.values()), "commit": "c",
            "command": "make scaling"}


def close(a, b, tolerance=1e-9):
    return a is not None and abs(a - b) <= tolerance * max(1.0, abs(b))


def problems():
    found = []
    runs = [run(4000), run(1000), run(2000)]  # any order
    doc = summarize(runs, [1, 4], 1_000_000)
    s = doc["stages"]
    if doc["sizes"] != [1000, 2000, 4000]:
        found.append(f"sizes {doc['sizes']}")
    for name, slope in (("ingest", 1.0), ("guide", 0.0), ("counterexamples", 2.0)):
        if not close(s[name]["slope"], slope, 1e-6):
            found.append(f"{name} slope {s[name]['slope']}, expected {slope}")
    if not (0 < s["distill"]["slope"] < 1):
        found.append(f"distill (affine) slope {s['distill']['slope']}")
    if not (close(s["distill"]["fit"]["fixed_seconds"], 50.0, 1e-6)
            and close(s["distill"]["fit"]["seconds_per_sample"], 1e-3, 1e-6)):
        found.append(f"distill fit {s['distill']['fit']}")
    if not (close(s["guide"]["fit"]["fixed_seconds"], 100.0)
            and s["guide"]["fit"]["seconds_per_sample"] == 0):
        found.append(f"guide fit {s['guide']['fit']}")
    if s["ingest"]["peak_rss_mb"] != [70.0, 80.0, 100.0]:
        found.append(f"peak RSS {s['ingest']['peak_rss_mb']}")
    if not close(s["ingest"]["projected_peak_rss_mb"], 60 + 0.01 * 1e6, 1e-6):
        found.append(f"projected RSS {s['ingest']['projected_peak_rss_mb']}")
    if doc["goal"]["met"] or doc["goal"]["stages_above"] != ["counterexamples"]:
        found.append(f"goal {doc['goal']}")
    one, four = doc["projection"]["workers"]["1"], doc["projection"]["workers"]["4"]
    if not close(four["stages"]["scoring"], one["stages"]["scoring"] / 4, 1e-6):
        found.append(f"scoring over 4 workers {four['stages']['scoring']} vs {one['stages']['scoring']}")
    if not close(four["stages"]["ingest"], one["stages"]["ingest"]):
        found.append("a stage that is not distributed changed with K")
    if not close(four["stages"]["distill"], 50 + 1e-3 * 1e6 / 4, 1e-6):
        found.append(f"distill over 4 workers {four['stages']['distill']}")
    # The quadratic stage: the power law from 4,000 samples (0.16 s x 250^2), not the line.
    if not close(one["stages"]["counterexamples"], 0.16 * 250 ** 2, 1e-6):
        found.append(f"counterexamples projected {one['stages']['counterexamples']}")
    if one["dominant_stage"] != "counterexamples":
        found.append(f"dominant stage {one['dominant_stage']}")
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for r in runs:
            paths.append(os.path.join(tmp, f"{r['dataset_id']}.json"))
            json.dump(r, open(paths[-1], "w"))
        out = os.path.join(tmp, "scaling.json")
        if main(paths + ["--json", out, "--table", os.path.join(tmp, "s.md")]) != 0:
            found.append("main failed on three sizes")
        elif set(json.load(open(out))) < {"sizes", "stages"}:
            found.append("scaling.json lacks issue 16's keys")
        if main(paths[:1]) == 0:
            found.append("one size was accepted")
    return found


if __name__ == "__main__":
    sys.exit(report_check("scaling", "stage_growth", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
