#!/usr/bin/env python3
"""Checks scripts/full_data_results.py on a small study it did not write: the per-seed and per-task
rates count only the first EPISODES evaluation seeds of a task (a rerun line replacing an earlier
one), every counted episode is kept in per_seed.<S>.outcomes in the tables' form, the tables'
full row carries those outcomes, and a task with too few episodes is refused with its name.
Usage: test_full_data_results.py [JUNIT_XML]"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from junit import report_check  # noqa: E402
from tables_report import full_row  # noqa: E402

BASE = 2000000000
TASKS = ("reach_red_cube", "push_red_cube_left_of_plate", "place_cube_on_pad")
# Per label, per task: successes over evaluation seeds BASE + i (the first EPISODES are counted).
STUDY = {
    "seed101": {TASKS[0]: [1, 1, 0, 1], TASKS[1]: [1, 0, 0], TASKS[2]: [0, 0, 0]},
    "seed202": {TASKS[0]: [1, 1, 1], TASKS[1]: [1, 1, 0], TASKS[2]: [0, 1, 0]},
    "seed101+shuffled_instruction": {t: [0, 1] for t in TASKS},
    "seed101+blank_image": {t: [0, 0] for t in TASKS},
    "mean_action_trajectory": {t: [1, 0] for t in TASKS},
    "guide": {t: [0, 0, 1] for t in TASKS},
}
EPISODES = 3


def write_study(root, study):
    with open(os.path.join(root, "episodes.jsonl"), "w") as f:
        for label, per_task in study.items():
            for task, successes in per_task.items():
                for i, success in enumerate(successes):
                    f.write(json.dumps({"policy": label, "task": task, "seed": BASE + i,
                                        "success": bool(success), "steps": 10}) + "\n")
        # A rerun of seed 101's first reach episode: the last line of an episode wins.
        f.write(json.dumps({"policy": "seed101", "task": TASKS[0], "seed": BASE,
                            "success": False, "steps": 12}) + "\n")
    for name in ("seed101", "seed202", "guide"):
        os.makedirs(os.path.join(root, name))
        with open(os.path.join(root, name, "result.json"), "w") as f:
            json.dump({"steps": 100, "seconds": 5.0, "stop_reason": "converged",
                       "best_val_loss": 0.1, "final_val_loss": 0.1, "dataset_id": "d1"}, f)


def run(root, out):
    return subprocess.run(
        [sys.executable, os.path.join(HERE, "full_data_results.py"), "--dir", root,
         "--seeds", "101", "202", "--episodes", str(EPISODES), "--control-episodes", "2",
         "--json", out, "--seed-range", "reporting", "--eval-seed-base", str(BASE),
         "--commit", "c0ffee"], capture_output=True, text=True)


def problems():
    found = []
    with tempfile.TemporaryDirectory() as tmp:
        study, out = os.path.join(tmp, "study"), os.path.join(tmp, "full_data.json")
        os.makedirs(study)
        write_study(study, STUDY)
        done = run(study, out)
        if done.returncode != 0:
            return [f"full_data_results.py failed: {done.stderr.strip()}"]
        with open(out) as f:
            doc = json.load(f)
        want_tasks = {"101": {TASKS[0]: 1 / 3, TASKS[1]: 1 / 3, TASKS[2]: 0.0},
                      "202": {TASKS[0]: 1.0, TASKS[1]: 2 / 3, TASKS[2]: 1 / 3}}
        for seed, tasks in want_tasks.items():
            got = doc["per_seed"][seed]["tasks"]
            if any(abs(got[t] - v) > 1e-12 for t, v in tasks.items()):
                found.append(f"seed {seed} task rates {got}, expected {tasks}")
        want_outcomes = {"101": {TASKS[0]: "010", TASKS[1]: "100", TASKS[2]: "000"},
                         "202": {TASKS[0]: "111", TASKS[1]: "110", TASKS[2]: "010"}}
        for seed, by_task in want_outcomes.items():
            kept = doc["per_seed"][seed].get("outcomes")
            if kept != {"first_eval_seed": BASE, "by_task": by_task}:
                found.append(f"seed {seed} outcomes {kept}, expected {by_task} from {BASE}")
        # The outcomes reproduce the rates the JSON states.
        for seed, v in doc["per_seed"].items():
            kept = v.get("outcomes", {}).get("by_task", {})
            rates = {t: s.count("1") / len(s) for t, s in kept.items()}
            if rates != v["tasks"]:
                found.append(f"seed {seed}: outcomes give {rates}, the JSON says {v['tasks']}")
        row = full_row(out)
        if row["per_seed"] != {s: {"outcomes": doc["per_seed"][s]["outcomes"]} for s in ("101", "202")}:
            found.append(f"the tables' full row kept {row.get('per_seed')}")

        short = os.path.join(tmp, "short")
        os.makedirs(short)
        cut = json.loads(json.dumps(STUDY))
        cut["seed202"][TASKS[2]] = [0, 1]
        write_study(short, cut)
        done = run(short, os.path.join(tmp, "short.json"))
        if done.returncode == 0 or f"seed202: task {TASKS[2]} has 2 of 3 episodes" not in done.stderr:
            found.append(f"a task with 2 of 3 episodes: rc {done.returncode}, {done.stderr.strip()!r}")
    return found


if __name__ == "__main__":
    sys.exit(report_check("full_data_results", "outcomes", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
