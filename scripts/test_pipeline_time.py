#!/usr/bin/env python3
"""Checks scripts/pipeline_time.py on a made-up pipeline output folder: the budget's stages come
from the stage records (coreset_train = coreset_ingest + train_coreset), s_val is the batched
solve's seconds and scoring the rest of the influence stage, the ratio is end to end over the
full-data training, the load and memory samples are assigned to the stage windows (peak RSS: the
stage's nodes summed at one instant), a run without the full-data training has no ratio, and a
record without seconds is an error naming the file.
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


def made_up(out, with_seconds=True, with_full=True):
    end = 1_000_000.0
    for stage, seconds in SECONDS.items():
        if stage == "train_full" and not with_full:
            continue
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
    for name in ("policies/coreset.ckpt", "guide.ckpt") + (("policies/full_data.ckpt",)
                                                            if with_full else ()):
        write(os.path.join(out, name + ".train.json"), training)
    write(os.path.join(out, "coreset", "manifest.json"),
          {"ratio": 0.05, "method": "ftncfm", "sample_count": 2483, "real_samples": 49665,
           "status": "plateau", "iterations": 400})
    # One load sample inside guide's window (1,000,011 .. 1,000,361), one inside train_full's.
    with open(os.path.join(out, "load.txt"), "w") as f:
        f.write("1000100.0 2.5\n1003000.0 1.25\n")
    # Resident memory: inside influence's window (1,000,361 .. 1,000,486) the coordinator and two
    # workers at two instants (peak: the sum of one instant); train_node in guide's window; a
    # node of no stage (rosout) ignored.
    with open(os.path.join(out, "rss.txt"), "w") as f:
        f.write("1000400.0 influence_coordinator 102400\n1000400.0 influence_worker_1 204800\n"
                "1000400.0 influence_worker_2 204800\n1000450.0 influence_coordinator 409600\n"
                "1000450.0 influence_worker_1 10240\n1000100.0 train_node 307200\n"
                "1000100.0 rosout 999999\n")


def problems():
    found = []
    with tempfile.TemporaryDirectory() as out:
        made_up(out)
        doc = summarize(out, os.path.join(out, "load.txt"), "make pipeline-time",
                        rss_log=os.path.join(out, "rss.txt"))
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
        rss = doc["peak_rss_mb"]
        if rss["s_val"] != 500.0 or rss["scoring"] != 500.0 or rss["guide"] != 300.0:
            found.append(f"peak RSS per stage {rss}")
        if rss["distill"] is not None:
            found.append(f"distill got memory samples outside its window: {rss['distill']}")
        if doc["coreset"]["synthetic_samples"] != 2483 or doc["command"] != "make pipeline-time":
            found.append(f"provenance {doc['coreset']} {doc['command']}")
        json_path = os.path.join(out, "pipeline_time.json")
        if main([out, "--json", json_path, "--table", os.path.join(out, "t.md")]) != 0:
            found.append("main failed on a complete folder")
        elif set(json.load(open(json_path))) < {"full_train_seconds", "stages",
                                                  "end_to_end_seconds", "ratio"}:
            found.append("the written JSON lacks issue 16's keys")
    with tempfile.TemporaryDirectory() as out:
        made_up(out, with_full=False)
        doc = summarize(out)
        if doc["full_train_seconds"] is not None or doc["ratio"] is not None or doc["goal"]["met"]:
            found.append(f"a run without full data: full {doc['full_train_seconds']}, "
                         f"ratio {doc['ratio']}, goal {doc['goal']}")
        if doc["end_to_end_seconds"] != sum(v for k, v in SECONDS.items() if k != "train_full"):
            found.append(f"a run without full data: end to end {doc['end_to_end_seconds']}")
        if main([out, "--json", os.path.join(out, "p.json"), "--table", os.path.join(out, "t.md")]):
            found.append("main failed on a run without full data")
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
