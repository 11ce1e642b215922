#!/usr/bin/env python3
"""Checks scripts/tables_report.py on a tables folder made here: success recomputed from the
per-episode JSONL (a resumed evaluation's repeated episode counted once, the last line winning),
the paired comparison built from the same (seed, task) pairs, the stages a row needs summed,
and the results.md section replaced in place on a second run rather than appended.
Usage: test_tables_report.py [JUNIT_XML]"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from junit import report_check  # noqa: E402

TASKS = ("reach_red_cube", "push_red_cube_left_of_plate", "pick_ball_into_bowl")


def make_row(root, name, method, outcomes):
    """outcomes: {seed: {task: [success, ...]}} -> root/name with row.json and JSONLs."""
    row = {"method": method, "ratio": 0.05, "samples": 9, "distill_seconds": 10.0,
           "seed_range": "reporting", "episodes_per_task": 2, "seeds": {}}
    for seed, per_task in outcomes.items():
        os.makedirs(os.path.join(root, name, f"seed{seed}"))
        with open(os.path.join(root, name, f"seed{seed}", "episodes.jsonl"), "w") as f:
            for task, results in per_task.items():
                for i, success in enumerate(results):
                    f.write(json.dumps({"task": task, "seed": 2000000000 + i, "success": success}) + "\n")
            # A resumed evaluation repeated episode 0 of the first task; the repeat is what counts.
            first = next(iter(per_task))
            f.write(json.dumps({"task": first, "seed": 2000000000, "success": per_task[first][0]}) + "\n")
        row["seeds"][seed] = {"train_seconds": 100.0, "train_steps": 300, "stop_reason": "converged",
                              "episodes_jsonl": f"seed{seed}/episodes.jsonl"}
    with open(os.path.join(root, name, "row.json"), "w") as f:
        json.dump(row, f)


def problems():
    found = []
    with tempfile.TemporaryDirectory() as tmp:
        tables = os.path.join(tmp, "tables")
        make_row(tables, "ftncfm_5", "ftncfm", {
            "101": {TASKS[0]: [True, True], TASKS[1]: [True, False], TASKS[2]: [False, False]},
            "202": {TASKS[0]: [True, True], TASKS[1]: [True, True], TASKS[2]: [True, False]}})
        make_row(tables, "random_5", "random", {
            "101": {TASKS[0]: [True, False], TASKS[1]: [False, False], TASKS[2]: [False, False]},
            "202": {TASKS[0]: [True, True], TASKS[1]: [False, False], TASKS[2]: [False, False]}})
        # A row still running: one of the two reporting seeds done.
        make_row(tables, "ftncfm_1", "ftncfm", {
            "101": {TASKS[0]: [True, False], TASKS[1]: [False, False], TASKS[2]: [False, False]}})
        for name, doc in (("guide/result.json", {"seconds": 600.0}), ("influence.json", {"seconds": 300.0}),
                          ("stage2/bench.json", {"seconds": 500.0}),
                          ("full_data.json", {"mean": 0.8, "std": 0.1, "train_seconds": 3000.0,
                                              "per_seed": {}})):
            os.makedirs(os.path.dirname(os.path.join(tmp, name)), exist_ok=True)
            with open(os.path.join(tmp, name), "w") as f:
                json.dump(doc, f)
        md = os.path.join(tmp, "results.md")
        with open(md, "w") as f:
            f.write("# Results\n\nkept text\n")
        out = os.path.join(tmp, "tables.json")
        cmd = [sys.executable, os.path.join(here, "tables_report.py"), "--tables-dir", tables,
               "--full", os.path.join(tmp, "full_data.json"), "--json", out, "--markdown", md,
               "--images", os.path.join(tmp, "images"), "--commit", "test",
               "--guide-dir", os.path.join(tmp, "guide"), "--influence", os.path.join(tmp, "influence.json"),
               "--stage2-dir", os.path.join(tmp, "stage2")]
        for _ in range(2):
            run = subprocess.run(cmd, capture_output=True, text=True)
            if run.returncode != 0:
                return [f"tables_report.py failed: {run.stderr.strip()[-500:]}"]
        with open(out) as f:
            doc = json.load(f)
        ft, rnd = doc["rows"]["ftncfm_5"], doc["rows"]["random_5"]
        # Seed 101: (1 + 0.5 + 0) / 3 = 0.5; seed 202: (1 + 1 + 0.5) / 3 = 0.8333.
        if abs(ft["seeds"]["101"] - 0.5) > 1e-12 or abs(ft["seeds"]["202"] - 2.5 / 3) > 1e-12:
            found.append(f"ftncfm_5 seeds {ft['seeds']}, expected 0.5 and 0.8333")
        if abs(ft["mean"] - (0.5 + 2.5 / 3) / 2) > 1e-12:
            found.append(f"ftncfm_5 mean {ft['mean']}")
        if ft["end_to_end_seconds"] != 600 + 300 + 500 + 10 + 100:
            found.append(f"ftncfm_5 end to end {ft['end_to_end_seconds']}, expected 1510")
        if rnd["end_to_end_seconds"] != 10 + 100:
            found.append(f"random_5 end to end {rnd['end_to_end_seconds']}, expected 110 (no guide)")
        # The committed per-episode outcomes: seed 101's second task was a success, then a failure.
        kept = ft["per_seed"]["101"].get("outcomes", {})
        if kept.get("first_eval_seed") != 2000000000 or kept.get("by_task", {}).get(TASKS[1]) != "10" \
                or "eval_seeds" in kept:
            found.append(f"ftncfm_5 seed 101 outcomes {kept}, expected {TASKS[1]}: '10' from 2000000000")
        # The partial row says which seeds it lacks, in the JSON, its goal and the markdown.
        if doc["rows"]["ftncfm_1"].get("seeds_missing") != ["202"] or ft.get("seeds_missing") != []:
            found.append(f"seeds_missing: ftncfm_1 {doc['rows']['ftncfm_1'].get('seeds_missing')}, "
                         f"ftncfm_5 {ft.get('seeds_missing')}; expected ['202'] and []")
        if doc["goals"].get("ftncfm_1_vs_full", {}).get("incomplete_rows") != ["ftncfm_1"] or \
                doc["goals"].get("ftncfm_5_vs_full", {}).get("incomplete_rows") != []:
            found.append(f"goals' incomplete_rows: {doc['goals']}")
        with open(md) as f:
            if "101: 0.167; not run yet: 202" not in f.read():
                found.append("results.md: the partial ftncfm_1 row does not name its missing seed")
        test = doc["ttests"].get("random_5")
        if not test or test["pairs"] != 6:
            found.append(f"random_5 comparison {test}, expected 6 pairs")
        elif (test["mcnemar"]["b"], test["mcnemar"]["c"]) != (5, 0):
            found.append(f"McNemar counts {test['mcnemar']}, expected b 5 c 0")
        # distill.launch's stage records as the inputs' seconds (tables.sh PIPELINE_INPUTS).
        stages = os.path.join(tmp, "stages")
        os.makedirs(stages)
        for stage, seconds in (("guide", 180.0), ("influence", 110.0), ("counterexamples", 190.0)):
            with open(os.path.join(stages, f"{stage}.json"), "w") as f:
                json.dump({"stage": stage, "seconds": seconds}, f)
        launch_cmd = list(cmd)
        launch_cmd[launch_cmd.index("--json") + 1] = out + ".launch"
        run = subprocess.run(launch_cmd + ["--stages-dir", stages], capture_output=True, text=True)
        launch = json.load(open(out + ".launch")) if run.returncode == 0 else {}
        if launch.get("rows", {}).get("ftncfm_5", {}).get("end_to_end_seconds") != 180 + 110 + 190 + 10 + 100:
            found.append(f"--stages-dir: exit {run.returncode}, ftncfm_5 end to end "
                         f"{launch.get('rows', {}).get('ftncfm_5', {}).get('end_to_end_seconds')}, expected 590")
        # The rerun check: the same folder as its own rerun is within tolerance; a rerun whose
        # seed 101 lost one more episode (0.5 -> 0.333) is not, and says so with exit 1.
        check = [sys.executable, os.path.join(here, "tables_rerun_check.py"), "--tables", out,
                 "--rerun-dir", tables, "--row", "ftncfm_5", "--seed", "101",
                 "--json", os.path.join(tmp, "rerun.json")]
        run = subprocess.run(check, capture_output=True, text=True)
        if run.returncode != 0 or not json.load(open(os.path.join(tmp, "rerun.json")))["tasks_equal"]:
            found.append(f"rerun check of identical rows: exit {run.returncode} {run.stdout}{run.stderr}")
        worse = os.path.join(tmp, "worse")
        make_row(worse, "ftncfm_5", "ftncfm", {
            "101": {TASKS[0]: [True, False], TASKS[1]: [True, False], TASKS[2]: [False, False]}})
        check[check.index("--rerun-dir") + 1] = worse
        run = subprocess.run(check, capture_output=True, text=True)
        difference = json.load(open(os.path.join(tmp, "rerun.json")))["difference"]
        if run.returncode != 1 or abs(difference + 1 / 6) > 1e-12:
            found.append(f"rerun check 1/6 lower: exit {run.returncode}, difference {difference}")
        # A folder without a row the JSON has: refused, nothing written; written when allowed.
        with open(out) as f:
            before = f.read()
        shutil.rmtree(os.path.join(tables, "random_5"))
        run = subprocess.run(cmd, capture_output=True, text=True)
        with open(out) as f:
            after = f.read()
        if run.returncode == 0 or "has rows random_5 that" not in run.stderr or after != before:
            found.append(f"dropping random_5: exit {run.returncode}, {run.stderr.strip()[-300:]}, "
                         f"json {'unchanged' if after == before else 'rewritten'}")
        run = subprocess.run(cmd + ["--allow-dropping-rows"], capture_output=True, text=True)
        if run.returncode != 0 or "random_5" in json.load(open(out))["rows"]:
            found.append(f"--allow-dropping-rows: exit {run.returncode} {run.stderr.strip()[-300:]}")
        with open(md) as f:
            text = f.read()
        if text.count("tables:begin") != 1 or "kept text" not in text:
            found.append("results.md: the tables section was not replaced in place")
        for png in ("tables_success_by_ratio.png", "tables_end_to_end.png", "tables_beta.png"):
            if not os.path.exists(os.path.join(tmp, "images", png)):
                found.append(f"plot {png} missing")
    return found


if __name__ == "__main__":
    result_path = sys.argv[1] if len(sys.argv) > 1 else None
    sys.exit(report_check("tables_report", "report", problems(), result_path))
