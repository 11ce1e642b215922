#!/usr/bin/env python3
"""Checks scripts/lab_rows_report.py: a lab JSON keeps every seed's episodes (outcomes), so a row
whose data/ is gone, passed back with --against-json, is tested as if it were there (the same
paired t and the same McNemar counts); a JSON without outcomes (older ones) still gives the
paired t, with McNemar null.
Usage: test_lab_rows_report.py [JUNIT_XML]"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from junit import report_check  # noqa: E402
from test_tables_report import TASKS, make_row  # noqa: E402


def report(lab, out, *extra, reference="phrased_5"):
    cmd = [sys.executable, os.path.join(here, "lab_rows_report.py"), "--dir", lab, "--reference",
           reference, "--against", "init_5", "--json", out, "--what", "test", "--commit", "test",
           *extra]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"lab_rows_report.py failed: {run.stderr.strip()[-500:]}")
    with open(out) as f:
        return json.load(f)


def problems():
    found = []
    with tempfile.TemporaryDirectory() as tmp:
        lab = os.path.join(tmp, "lab")
        make_row(lab, "phrased_5", "ftncfm", {
            "5": {TASKS[0]: [True, True], TASKS[1]: [True, False], TASKS[2]: [False, False]},
            "17": {TASKS[0]: [True, True], TASKS[1]: [True, True], TASKS[2]: [True, False]}})
        make_row(lab, "init_5", "ftncfm", {
            "5": {TASKS[0]: [True, False], TASKS[1]: [False, False], TASKS[2]: [False, True]},
            "17": {TASKS[0]: [True, True], TASKS[1]: [False, False], TASKS[2]: [False, False]}})
        first = report(lab, os.path.join(tmp, "first.json"))
        kept = first["rows"]["init_5"]["per_seed"]["5"].get("outcomes", {})
        if kept.get("by_task", {}).get(TASKS[2]) != "01" or kept.get("first_eval_seed") != 2000000000:
            found.append(f"init_5 seed 5 outcomes not kept as expected: {kept}")
        test = first["tests"].get("init_5", {})
        # Discordant episodes: phrased wins 5 (seed 5: reach 1, push 1; seed 17: push 2, pick 1),
        # init wins 1 (seed 5's pick, second episode).
        counts = (test.get("mcnemar") or {}).get("b"), (test.get("mcnemar") or {}).get("c")
        if counts != (5, 1):
            found.append(f"McNemar counts with both rows here {counts}, expected (5, 1)")

        # Two references (one study's two rows), each against the same row: the tests per
        # reference, the first one's equal to its test alone.
        make_row(lab, "labels_5", "ftncfm", {
            "5": {TASKS[0]: [False, False], TASKS[1]: [False, False], TASKS[2]: [False, True]},
            "17": {TASKS[0]: [True, True], TASKS[1]: [False, False], TASKS[2]: [False, False]}})
        both = report(lab, os.path.join(tmp, "both.json"), reference="phrased_5,labels_5")
        by_ref = both.get("tests_by_reference", {})
        labels = by_ref.get("labels_5", {}).get("init_5", {}).get("mcnemar") or {}
        if by_ref.get("phrased_5", {}).get("init_5") != test or "tests" in both:
            found.append(f"two references: phrased_5's tests {by_ref.get('phrased_5')} differ from "
                         f"its own {test}, or a single 'tests' was written")
        elif (labels.get("b"), labels.get("c")) != (0, 1):
            # labels_5 loses seed 5's reach episode 0 where init_5 won it.
            found.append(f"labels_5 against init_5 McNemar {labels}, expected b 0 c 1")
        shutil.rmtree(os.path.join(lab, "labels_5"))

        # init_5's data/ is gone: the same tests from the first JSON's kept rows.
        shutil.rmtree(os.path.join(lab, "init_5"))
        again = report(lab, os.path.join(tmp, "again.json"), "--against-json",
                       os.path.join(tmp, "first.json"))
        if again.get("rows_from_earlier_json", {}).get("init_5") is None:
            found.append("init_5 not read from the earlier JSON")
        back = again["tests"].get("init_5", {})
        for key in ("t", "p", "pairs"):
            if back.get(key) != test.get(key):
                found.append(f"{key} from the kept row {back.get(key)}, with the data {test.get(key)}")
        if back.get("mcnemar") != test.get("mcnemar"):
            found.append(f"McNemar from the kept row {back.get('mcnemar')}, with the data "
                         f"{test.get('mcnemar')}")

        # An older JSON without outcomes: the paired t still, McNemar null.
        for seed in first["rows"]["init_5"]["per_seed"].values():
            seed.pop("outcomes", None)
        with open(os.path.join(tmp, "older.json"), "w") as f:
            json.dump(first, f)
        older = report(lab, os.path.join(tmp, "older_out.json"), "--against-json",
                       os.path.join(tmp, "older.json"))
        old = older["tests"].get("init_5", {})
        if old.get("p") != test.get("p") or old.get("mcnemar") is not None:
            found.append(f"older JSON: p {old.get('p')} (expected {test.get('p')}), McNemar "
                         f"{old.get('mcnemar')} (expected null)")
    return found


if __name__ == "__main__":
    result_path = sys.argv[1] if len(sys.argv) > 1 else None
    sys.exit(report_check("lab_rows_report", "report", problems(), result_path))
