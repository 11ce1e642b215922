#!/usr/bin/env python3
"""Copies train_bench's measured training throughput (samples_per_second_median of
docs/results/train_bench.json) into docs/results/ingest_bench.json as train_samples_per_second, so
the two throughputs sit side by side. Leaves ingest_bench.json alone when either file is missing."""
import json
import os
import sys

results = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "results")
train_path = os.path.join(results, "train_bench.json")
ingest_path = os.path.join(results, "ingest_bench.json")
if not (os.path.exists(train_path) and os.path.exists(ingest_path)):
    sys.exit(f"merge_train_bench: {train_path} or {ingest_path} missing; nothing merged")
with open(train_path) as f:
    train = json.load(f)
with open(ingest_path) as f:
    ingest = json.load(f)
ingest["train_samples_per_second"] = train["samples_per_second_median"]
ingest["train_samples_per_second_command"] = train.get("command", "train_bench")
with open(ingest_path, "w") as f:
    json.dump(ingest, f, indent=2)
    f.write("\n")
print(f"ingest_bench.json: train_samples_per_second = {ingest['train_samples_per_second']}")
