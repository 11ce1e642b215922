#!/usr/bin/env python3
"""Checks scripts/pipeline_time.py on a made-up pipeline output folder: the budget's stages come
from the stage records (coreset_train = coreset_ingest + train_coreset), s_val is the batched
solve's seconds and scoring the rest of the influence stage, the ratio is end to end over the
full-data training, the load samples are assigned to the stage windows, and a record without
seconds is an error naming the file.
Usage: test_pipeline_time.py [JUNIT_XML]"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from pipeline_time import main, summarize  # noqa: E402

SECONDS = {"ingest": 11.0, "guide": 350.0, "influence": 125.0, "counterexamples": 120.0,
           "distill": 250.0, "coreset_ingest": 1.0, "train_coreset": 800.0, "train_full": 2000.0}


def write(path, doc):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(doc, f)


def made_up(out, with_seconds=True):
    end = 1_000_000.0
    for stage, seconds in SECONDS.items():
        end += seconds
        record = {"stage": stage, "inputs": {}, "settings": {}, "outputs": {}}
        if with_seconds:
            record["seconds"] = seconds
        path = os.path.join(out, "stages", stage + ".json")
        write(path, record)
        os.utime(path, (end, end))
    write(os.path.join(out, "influence.json"),
          {"batch_tasks": True, "scoring_method": "forward", "seconds": 120.0,
           "lissa": {"repeats": 4, "depth": 50},
           "tasks": [{"task": "a", "seconds": 40.0}, {"task": "b", "seconds": 40.0}]})
    training = {"steps": 100, "seconds": 1.0, "stop_reason": "converged", "train_samples": 10,
                "dataset_id": "0123456789abcdef"}
    for name in ("policies/coreset.ckpt", "policies/full_data.ckpt", "guide.ckpt"):
        write(os.path.join(out, name + ".train.json"), training)
    write(os.path.join(out, "coreset", "manifest.json"),
          {"ratio": 0.05, "method": "ftncfm", "sample_count": 2483, "real_samples": 49665,
           "status": "plateau", "iterations": 400})
    # One load sample inside guide's window (1,000,011 .. 1,000,361), one inside train_full's.
    with open(os.path.join(out, "load.txt"), "w") as f:
        f.write("1000100.0 2.5\n1003000.0 1.25\n")


def problems():
    found = []
    with tempfile.TemporaryDirectory() as out:
        made_up(out)
        doc = summarize(out, os.path.join(out, "load.txt"), "make pipeline-time")
        expected = {"ingest": 11.0, "guide": 350.0, "s_val": 40.0, "scoring": 85.0,
                    "counterexamples": 120.0, "distill": 250.0, "coreset_train": 801.0}
        if doc["stages"] != expected:
            found.append(f"stages {doc['stages']}, expected {expected}")
        if list(doc["stages"]) != list(expected):
            found.append(f"stage order {list(doc['stages'])}")
        if doc["full_train_seconds"] != 2000.0:
            found.append(f"full_train_seconds {doc['full_train_seconds']}")
        total = sum(expected.values())
        if abs(doc["end_to_end_seconds"] - total) > 1e-9 or abs(doc["ratio"] - total / 2000) > 1e-12:
            found.append(f"end to end {doc['end_to_end_seconds']}, ratio {doc['ratio']}")
        if doc["goal"]["met"] or doc["largest_stage"] != "coreset_train":
            found.append(f"goal {doc['goal']}, largest {doc['largest_stage']}")
        loads = doc["load_average_1min"]
        if (loads["guide"] or {}).get("median") != 2.5 or (loads["train_full"] or {}).get("max") != 1.25:
            found.append(f"load windows {loads}")
        if loads["distill"] is not None:
            found.append(f"distill got load samples outside its window: {loads['distill']}")
        if doc["coreset"]["synthetic_samples"] != 2483 or doc["command"] != "make pipeline-time":
            found.append(f"provenance {doc['coreset']} {doc['command']}")
        json_path = os.path.join(out, "pipeline_time.json")
        if main([out, "--json", json_path, "--table", os.path.join(out, "t.md")]) != 0:
            found.append("main failed on a complete folder")
        elif set(json.load(open(json_path))) < {"full_train_seconds", "stages",
                                                  "end_to_end_seconds", "ratio"}:
            found.append("the written JSON lacks issue 16's keys")
    with tempfile.TemporaryDirectory() as out:
        made_up(out, with_seconds=False)
        try:
            summarize(out)
            found.append("records without seconds were accepted")
        except ValueError as err:
            if "has no seconds" not in str(err) or "ingest.json" not in str(err):
                found.append(f"unclear error: {err}")
    return found


if __name__ == "__main__":
    sys.exit(report_check("pipeline_time", "stage_accounting", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
