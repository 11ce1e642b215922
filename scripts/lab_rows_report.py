#!/usr/bin/env python3
"""A lab study's coreset rows (scripts/tables.sh with OUT=DIR, usually SEED_RANGE=development)
summarized the way the tables are (scripts/tables_report.py: every figure recomputed from the
per-episode JSONL) with the tables' tests of one row against others, into one JSON for
docs/results/lab/ (docs/lab-log.md cites it).
Usage: lab_rows_report.py --dir DIR --reference ROW[,ROW...] --against ROW[,ROW...] --json OUT
         --what TEXT [--commit SHA] [--against-json LAB.json ...]
--against-json: rows of an earlier lab JSON, for rows whose data/ is gone: their per-seed task
rates, and their episodes where the JSON kept them (per seed "outcomes", kept since session 17),
so McNemar is computed for them too; a JSON without them gives the paired t and the sign test only
(McNemar null).
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tables_report import comparisons, episodes_from_outcomes, summarize_row  # noqa: E402

KEPT = ("method", "ratio", "samples", "seed_range", "episodes_per_task", "distill_status",
        "distill_iterations", "mean", "std", "seeds", "families", "tasks", "train_seconds")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dir", required=True)
    parser.add_argument("--reference", required=True)
    parser.add_argument("--against", required=True)
    parser.add_argument("--json", required=True)
    parser.add_argument("--what", required=True)
    parser.add_argument("--commit")
    parser.add_argument("--against-json", nargs="*", default=[])
    args = parser.parse_args()
    rows, eps = {}, {}
    for name in sorted(os.listdir(args.dir)):
        directory = os.path.join(args.dir, name)
        if os.path.isdir(directory):
            summary, per_seed_eps = summarize_row(name, directory, {})
            if summary:
                rows[name] = summary
                eps[name] = per_seed_eps
    kept_from = {}
    for path in args.against_json:
        with open(path) as f:
            for name, row in json.load(f)["rows"].items():
                if name not in rows:
                    rows[name] = row
                    kept_from[name] = path
                    eps[name] = {seed: episodes_from_outcomes(v["outcomes"])
                                 for seed, v in row["per_seed"].items() if "outcomes" in v}
    others = tuple(args.against.split(","))
    references = args.reference.split(",")
    # One reference: its tests against each other row; several (one study's rows, each against
    # the same others): the tests per reference.
    by_reference = {ref: comparisons(rows, eps, ref, others) for ref in references}
    commit = args.commit or subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True,
                                           text=True).stdout.strip()
    doc = {
        "what": args.what, "command": " ".join(sys.argv), "commit": commit,
        "rows": {n: {k: r[k] for k in KEPT if k in r} | {
            "per_seed": {s: {k: v[k] for k in ("success", "tasks", "train_steps", "stop_reason",
                                                "episodes", "outcomes") if k in v}
                         for s, v in r["per_seed"].items()}}
                 for n, r in rows.items()},
        "rows_from_earlier_json": kept_from,
    }
    if len(references) == 1:
        doc["tests"] = by_reference[references[0]]
    else:
        doc["tests_by_reference"] = by_reference
    with open(args.json + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(args.json + ".tmp", args.json)
    def brief(t):
        return {"t": round(t["t"], 2), "p": round(t["p"], 4),
                "seed_sign": [t["seed_sign"]["wins"], t["seed_sign"]["losses"],
                              round(t["seed_sign"]["p"], 4)],
                "mcnemar": ([t["mcnemar"].get("b"), t["mcnemar"].get("c"), round(t["mcnemar"]["p"], 4)]
                            if t["mcnemar"] else None)}
    print(json.dumps({"rows": {n: [round(v, 3) for v in r["seeds"].values()] for n, r in rows.items()},
                      "tests": {ref: {n: brief(t) for n, t in ref_tests.items()}
                                for ref, ref_tests in by_reference.items()}}))


if __name__ == "__main__":
    main()
