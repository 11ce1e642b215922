#!/usr/bin/env python3
"""The tables' reproducibility check (issue 14's acceptance): one row and training seed made again
from nothing (`OUT=DIR ROWS=ROW SEEDS=S REPORT=0 make tables`, on any machine) against the figure
committed in docs/results/tables.json. Success is recomputed from the rerun's per-episode JSONL
as the tables are; the check passes when the overall success is within TOLERANCE (0.03).
Writes OUT_JSON with both figures, per task, the training steps, the coreset's SHA-256 and the
data set id, and exits 1 when the difference is larger.
Usage: tables_rerun_check.py --tables TABLES_JSON --rerun-dir DIR --row ROW --seed S --json OUT
         [--tolerance 0.03] [--note TEXT]
"""
import argparse
import hashlib
import json
import os
import platform
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tables_report import load_json, summarize_row  # noqa: E402


def sha256(path):
    if not os.path.exists(path):
        return None
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    for name in ("--tables", "--rerun-dir", "--row", "--seed", "--json"):
        parser.add_argument(name, required=True)
    parser.add_argument("--tolerance", type=float, default=0.03)
    parser.add_argument("--note", default="")
    args = parser.parse_args()
    committed_doc = load_json(args.tables)
    if not committed_doc or args.row not in committed_doc.get("rows", {}):
        print(f"{args.tables} has no row {args.row}", file=sys.stderr)
        return 2
    committed = committed_doc["rows"][args.row]["per_seed"].get(args.seed)
    if committed is None:
        print(f"{args.tables}: row {args.row} has no seed {args.seed}", file=sys.stderr)
        return 2
    directory = os.path.join(args.rerun_dir, args.row)
    summary, _ = summarize_row(args.row, directory, {})
    if not summary or args.seed not in summary["per_seed"]:
        print(f"{directory} has no evaluated seed {args.seed} (run the rerun first)", file=sys.stderr)
        return 2
    rerun = summary["per_seed"][args.seed]
    difference = rerun["success"] - committed["success"]
    manifest = load_json(os.path.join(directory, "coreset", "manifest.json"), {})
    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    doc = {
        "row": args.row, "seed": args.seed, "tolerance": args.tolerance,
        "committed": {"success": committed["success"], "tasks": committed["tasks"],
                      "train_steps": committed.get("train_steps"),
                      "commit": committed_doc.get("commit")},
        "rerun": {"success": rerun["success"], "tasks": rerun["tasks"],
                  "train_steps": rerun.get("train_steps"), "episodes": rerun.get("episodes"),
                  "outcomes": rerun.get("outcomes"),
                  "coreset_bag_sha256": sha256(os.path.join(directory, "coreset", "coreset.bag")),
                  "dataset_id": manifest.get("dataset", {}).get("id"),
                  "guide_model_id": manifest.get("guide_model", {}).get("id"), "commit": commit,
                  "cpu": cpu_model()},
        "difference": difference,
        "within_tolerance": abs(difference) <= args.tolerance,
        "tasks_equal": rerun["tasks"] == committed["tasks"],
        "note": args.note,
        "command": " ".join(sys.argv),
    }
    with open(args.json + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(args.json + ".tmp", args.json)
    print(json.dumps({"row": args.row, "seed": args.seed, "committed": round(committed["success"], 4),
                      "rerun": round(rerun["success"], 4), "difference": round(difference, 4),
                      "within_tolerance": doc["within_tolerance"], "tasks_equal": doc["tasks_equal"]}))
    return 0 if doc["within_tolerance"] else 1


if __name__ == "__main__":
    sys.exit(main())
