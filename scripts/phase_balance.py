#!/usr/bin/env python3
"""Phase-balanced weights: stage 3's probabilities with the mass of every episode phase fixed.

Why (docs/lab-log.md, entries 4-5): the influence weights favour the first steps of episodes
(top-k takes 34 % of its samples from the first 5 steps, FT-NCFM's p 26 %, random 14 %), and a
policy trained mostly on reaching motions never sees a grasp. This keeps what the weights say
*within* a phase and removes what they say *between* phases: per task, the training samples are
binned by their progress through their episode (step / (episode length - 1), BINS equal bins), and
each bin's positive weights are scaled so that the bin holds the share of the task's positive
weight mass that it holds of the task's samples. Stage 3 maps weights to p per task as
p = (1 - gamma) w+ / sum(w+) + gamma / n, so every bin then gets exactly its sample share of p.
A bin whose weights are all <= 0 gets a uniform weight that gives it the same share.
  phase_balance.py WEIGHTS_JSON FIELD BINS OUT_JSON     (FIELD: base_score or refined_weight)
Writes OUT_JSON (same format, FIELD replaced) and prints a summary (per-bin p mass before/after).
"""
import json
import os
import sys
from collections import defaultdict


def parse_id(sample_id):
    bag, episode, step = sample_id.rsplit("/", 2)
    return (bag, episode), int(step)


def phase_bins(records, bins):
    """The phase bin of every record (index-aligned), from the largest step seen per episode."""
    last = defaultdict(int)
    parsed = [parse_id(r["id"]) for r in records]
    for episode, step in parsed:
        last[episode] = max(last[episode], step)
    out = []
    for episode, step in parsed:
        progress = step / last[episode] if last[episode] > 0 else 0.0
        out.append(min(int(progress * bins), bins - 1))
    return out


def bin_mass(records, field, bin_of, bins):
    """Per task, the share of positive weight mass in each bin."""
    mass = defaultdict(lambda: [0.0] * bins)
    for record, b in zip(records, bin_of):
        mass[record["task"]][b] += max(record[field], 0.0)
    shares = {}
    for task, m in mass.items():
        total = sum(m)
        shares[task] = [x / total if total > 0 else 0.0 for x in m]
    return shares


def balance(doc, field, bins):
    records = doc["records"]
    bin_of = phase_bins(records, bins)
    count = defaultdict(lambda: [0] * bins)
    positive = defaultdict(lambda: [0.0] * bins)
    for record, b in zip(records, bin_of):
        count[record["task"]][b] += 1
        positive[record["task"]][b] += max(record[field], 0.0)
    before = bin_mass(records, field, bin_of, bins)
    scale = {}
    for task in count:
        n = sum(count[task])
        total = sum(positive[task])
        if total <= 0:  # no positive weight anywhere: stage 3 goes uniform, which is balanced already
            scale[task] = None
            continue
        scale[task] = []
        for b in range(bins):
            target = total * count[task][b] / n
            scale[task].append(target / positive[task][b] if positive[task][b] > 0 else None)
    for record, b in zip(records, bin_of):
        task = record["task"]
        if scale[task] is None:
            continue
        factor = scale[task][b]
        if factor is None:  # a bin of non-positive weights: a uniform share of its target
            record[field] = sum(positive[task]) / sum(count[task])
        else:
            record[field] = max(record[field], 0.0) * factor
        # p is recomputed by stage 3 from the weights; the stored one would be stale.
        record.pop("sampling_probability", None)
    after = bin_mass(records, field, bin_of, bins)
    doc.setdefault("phase_balance", {}).update({"field": field, "bins": bins})
    return {"bins": bins, "field": field,
            "sample_share": {t: [c / sum(v) for c in v] for t, v in count.items()},
            "mass_before": before, "mass_after": after}


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(argv) != 5:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    weights_path, field, bins, out_path = argv[1], argv[2], int(argv[3]), argv[4]
    if field not in ("base_score", "refined_weight"):
        print(f"FIELD must be base_score or refined_weight, got {field}", file=sys.stderr)
        return 2
    if bins < 1:
        print(f"BINS must be at least 1, got {bins}", file=sys.stderr)
        return 2
    with open(weights_path) as f:
        doc = json.load(f)
    summary = balance(doc, field, bins)
    with open(out_path + ".tmp", "w") as f:
        json.dump(doc, f)
    os.replace(out_path + ".tmp", out_path)
    json.dump(summary, sys.stdout, indent=1, sort_keys=True)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
