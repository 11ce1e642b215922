#!/usr/bin/env python3
"""Checks scripts/screen_report.py on a folder of screens it makes itself: every coreset's losses
by seed, the mean over the seeds all coresets share, the count of seeds below a reference.
Usage: test_screen_report.py [JUNIT_XML]"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from screen_report import load_screens, mapping_label, summarize  # noqa: E402


def write(path, doc):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as out:
        json.dump(doc, out)


def problems():
    found = []
    with tempfile.TemporaryDirectory() as directory:
        coresets = {
            "uniform": ({"path": "w.json", "gamma": 1.0, "mapping": "clip"}, {42: 0.40, 777: 0.24}),
            "soft": ({"path": "w.json", "gamma": 0.05, "mapping": "softmax", "temperature": 4.0},
                     {42: 0.38, 777: 0.30, 5: 0.5}),
        }
        for name, (weights, losses) in coresets.items():
            write(f"{directory}/{name}/coreset/manifest.json", {"weights": weights, "iterations": 1})
            for seed, loss in losses.items():
                write(f"{directory}/{name}/screen{seed}/result.json", {"best_val_loss": loss})
        os.makedirs(f"{directory}/not_a_coreset")  # no manifest: not listed
        common, screens = summarize(load_screens(directory), reference="uniform")
        if sorted(screens) != ["soft", "uniform"]:
            found.append(f"coresets {sorted(screens)}, expected soft and uniform")
        if common != [42, 777]:
            found.append(f"common seeds {common}, expected [42, 777]")
        if abs(screens["soft"]["mean"] - 0.34) > 1e-12 or abs(screens["uniform"]["mean"] - 0.32) > 1e-12:
            found.append(f"means {screens['soft']['mean']}, {screens['uniform']['mean']}, expected 0.34, 0.32")
        if screens["soft"]["below_reference"] != 1 or screens["uniform"]["below_reference"] != 0:
            found.append(f"below reference {screens['soft']['below_reference']}, expected 1 (seed 42)")
        if mapping_label(screens["soft"]["weights"]) != "softmax, gamma 0.05, T 4.0":
            found.append(f"label {mapping_label(screens['soft']['weights'])}")
        if mapping_label({"path": ""}) != "uniform (no weights)":
            found.append("a coreset without weights is not labelled uniform")
        only = load_screens(directory, names=["soft"])
        if list(only) != ["soft"]:
            found.append(f"--names soft listed {list(only)}")
    return found


if __name__ == "__main__":
    result_path = sys.argv[1] if len(sys.argv) > 1 else None
    sys.exit(report_check("screen_report", "screens", problems(), result_path))
