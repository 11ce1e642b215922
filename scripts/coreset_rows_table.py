#!/usr/bin/env python3
"""A markdown table of coreset rows (scripts/coreset_row.sh's row.json files): per row and
training seed the closed-loop success overall and per task family (reach, push, pick/place),
the coreset's size, the distillation's wall time and status, the training's steps and stop.

Usage: coreset_rows_table.py ROW_DIR [ROW_DIR ...]
"""
import json
import sys

FAMILIES = ("reach", "push", "pick/place")


def family(task):
    if task.startswith("reach"):
        return "reach"
    if task.startswith("push"):
        return "push"
    return "pick/place"


def rows(directories):
    for directory in directories:
        with open(f"{directory}/row.json") as f:
            row = json.load(f)
        for seed, entry in sorted(row["seeds"].items()):
            report = entry["report"][0]
            per_family = {name: [] for name in FAMILIES}
            for task, result in report["tasks"].items():
                per_family[family(task)].append(result["success_rate"])
            yield {
                "row": directory.rstrip("/").split("/")[-1],
                "method": row["method"],
                "ratio": row["ratio"],
                "seed": seed,
                "samples": row.get("samples"),
                "distill": row.get("distill_seconds"),
                "status": row.get("distill_status"),
                "steps": entry.get("train_steps"),
                "stop": entry.get("stop_reason"),
                "success": report["mean_success_rate"],
                "families": {k: sum(v) / len(v) for k, v in per_family.items() if v},
            }


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    print("| row | method | ratio | seed | samples | distill s (status) | train steps (stop) | "
          "success | reach | push | pick/place |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows(argv[1:]):
        distill = "-" if r["distill"] is None else f"{r['distill']:.0f} ({r['status']})"
        fam = r["families"]
        print(f"| {r['row']} | {r['method']} | {r['ratio']:g} | {r['seed']} | {r['samples']} | "
              f"{distill} | {r['steps']} ({r['stop']}) | **{r['success']:.3f}** | "
              + " | ".join(f"{fam.get(k, float('nan')):.2f}" for k in FAMILIES) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
