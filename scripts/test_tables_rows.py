#!/usr/bin/env python3
"""Checks scripts/tables_rows.py: units saved from a tables folder and restored into an empty one
summarize exactly as the originals (scripts/tables_report.py's summarize_row), the restored
episode lines carry every field the evaluator reads, a seed that exists is not overwritten, and a
row with one seed present gets the other merged into its row.json.
Usage: test_tables_rows.py [JUNIT_XML]"""
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from tables_report import summarize_row  # noqa: E402
from tables_rows import restore, save  # noqa: E402

TASKS = ("reach_red_cube", "push_red_cube_left_of_plate", "place_cube_on_pad")


def make_row(root, name, outcomes):
    row = {"method": "ftncfm", "ratio": 0.05, "samples": 30, "distill_seconds": 10.0,
           "seed_range": "reporting", "episodes_per_task": 3, "seeds": {}}
    for seed, per_task in outcomes.items():
        seed_dir = os.path.join(root, name, f"seed{seed}")
        os.makedirs(seed_dir)
        with open(os.path.join(seed_dir, "episodes.jsonl"), "w") as f:
            for task, successes in per_task.items():
                for i, success in enumerate(successes):
                    f.write(json.dumps({"policy": f"seed{seed}", "policy_id": f"checkpoint:{seed}",
                                        "task": task, "seed": 2000000000 + i, "success": success,
                                        "steps": 10 + i, "wall_s": 0.5}) + "\n")
        report = {"policy": f"seed{seed}", "tasks": {t: {"success_rate": sum(v) / len(v)}
                                                      for t, v in per_task.items()}}
        with open(os.path.join(seed_dir, "evaluation.json"), "w") as f:
            json.dump(report, f)
        row["seeds"][seed] = {"report": report, "train_steps": 500, "train_seconds": 60.0,
                              "stop_reason": "converged", "episodes_jsonl": f"seed{seed}/episodes.jsonl"}
        with open(os.path.join(seed_dir, "result.json"), "w") as f:
            json.dump({"steps": 500}, f)
    with open(os.path.join(root, name, "row.json"), "w") as f:
        json.dump(row, f)


def write_manifest(row_dir, text, mtime=None):
    path = os.path.join(row_dir, "coreset", "manifest.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    if mtime is not None:
        os.utime(path, (mtime, mtime))


def problems():
    found = []
    with tempfile.TemporaryDirectory() as tmp:
        original, kept, fresh = (os.path.join(tmp, d) for d in ("original", "kept", "fresh"))
        make_row(original, "ftncfm_5", {
            "101": {TASKS[0]: [True, False, True], TASKS[1]: [False, False, True], TASKS[2]: [False] * 3},
            "202": {TASKS[0]: [True] * 3, TASKS[1]: [True, False, False], TASKS[2]: [False, True, False]}})
        make_row(original, "random_5", {"101": {TASKS[0]: [True] * 3}})
        if save(original, os.path.join(tmp, "one_row"), only_row="random_5") != 1 or \
                os.listdir(os.path.join(tmp, "one_row")) != ["random_5"]:
            found.append("save --row kept other rows too")
        shutil.rmtree(os.path.join(original, "random_5"))
        if save(original, kept) != 2:
            return found + ["save did not keep 2 units"]
        if restore(kept, fresh) != ["ftncfm_5:101", "ftncfm_5:202"]:
            found.append("restore did not restore both units")
        a, _ = summarize_row("ftncfm_5", os.path.join(original, "ftncfm_5"), {})
        b, _ = summarize_row("ftncfm_5", os.path.join(fresh, "ftncfm_5"), {})
        for key in ("seeds", "families", "tasks", "train_seconds", "stages", "samples", "method"):
            if a[key] != b[key]:
                found.append(f"restored row differs in {key}: {b[key]} against {a[key]}")
        for seed in ("101", "202"):
            if a["per_seed"][seed]["outcomes"] != b["per_seed"][seed]["outcomes"]:
                found.append(f"seed {seed}: restored outcomes differ")
        with open(os.path.join(fresh, "ftncfm_5", "seed101", "episodes.jsonl")) as f:
            line = json.loads(f.readline())
        if set(line) != {"policy", "policy_id", "task", "seed", "success", "steps", "wall_s"} \
                or line["policy_id"] != "checkpoint:101" or line["steps"] != 10:
            found.append(f"a restored episode line: {line}")
        # A seed that exists wins; the missing one is merged into the row that is there.
        partial = os.path.join(tmp, "partial")
        shutil.copytree(os.path.join(original, "ftncfm_5"), os.path.join(partial, "ftncfm_5"))
        shutil.rmtree(os.path.join(partial, "ftncfm_5", "seed202"))
        with open(os.path.join(partial, "ftncfm_5", "row.json")) as f:
            row = json.load(f)
        del row["seeds"]["202"]
        row["seeds"]["101"]["train_steps"] = 777  # marks the seed that ran here
        with open(os.path.join(partial, "ftncfm_5", "row.json"), "w") as f:
            json.dump(row, f)
        if restore(kept, partial) != ["ftncfm_5:202"]:
            found.append("restore into a partial row did not restore exactly seed 202")
        with open(os.path.join(partial, "ftncfm_5", "row.json")) as f:
            row = json.load(f)
        if sorted(row["seeds"]) != ["101", "202"] or row["seeds"]["101"]["train_steps"] != 777:
            found.append(f"partial row after restore: {sorted(row['seeds'])}, "
                         f"seed 101 steps {row['seeds']['101']['train_steps']}")

        # Units are bound to their coreset: one kept from coreset A is not restored into a row
        # whose coreset is B, and a seed trained before its coreset was made again is not kept.
        bound, kept_a, other = (os.path.join(tmp, d) for d in ("bound", "kept_a", "other"))
        make_row(bound, "ftncfm_5", {"101": {TASKS[0]: [True, False, True]}})
        write_manifest(os.path.join(bound, "ftncfm_5"), '{"coreset": "A"}', mtime=1000)
        if save(bound, kept_a) != 1:
            found.append("a unit trained after its coreset was made was not kept")
        os.makedirs(os.path.join(other, "ftncfm_5"))
        write_manifest(os.path.join(other, "ftncfm_5"), '{"coreset": "B"}')
        if restore(kept_a, other) != []:
            found.append("a unit of coreset A was restored into a row with coreset B")
        write_manifest(os.path.join(other, "ftncfm_5"), '{"coreset": "A"}')
        if restore(kept_a, other) != ["ftncfm_5:101"]:
            found.append("a unit of coreset A was not restored into a row with coreset A")
        write_manifest(os.path.join(bound, "ftncfm_5"), '{"coreset": "B"}')  # made again, now
        if save(bound, os.path.join(tmp, "kept_b")) != 0:
            found.append("a unit trained before its coreset was made again was kept")
        if save(other, os.path.join(tmp, "kept_c")) != 0:
            found.append("a restored unit (no result.json) was saved again")
    return found


if __name__ == "__main__":
    sys.exit(report_check("tables_rows", "save_restore", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
