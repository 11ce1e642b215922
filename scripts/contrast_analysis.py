#!/usr/bin/env python3
"""How far a counterexample moves the guide's gradient score, per task family and template.

Reads a refined records file (ftncfm_contrast's output) and prints, per (family, template): the
elites, the fraction where the original helps more (Score_i > Score_c), the median relative
difference |Score_i - Score_c| / |Score_i|, and the Pearson correlation of Score_i and Score_c
over the elites. With --json, prints the same as JSON (scripts/contrast_validation.sh merges it into
docs/results/contrast_validation.json as "per_family"). A counterexample the guide cannot tell
from its original has a relative difference near 0 and a correlation near 1: then delta, normalized
by its RMS over the elites, is noise of unit size and refinement reweights at random.
"""
import collections
import json
import math
import statistics
import sys

from contrast_stats import family, pearson


def summarize(rows):
    xs = [r["score_i"] for r in rows]
    ys = [r["score_contrast"] for r in rows]
    return {
        "elites": len(rows),
        "fraction_original_more_helpful": sum(a > b for a, b in zip(xs, ys)) / len(rows),
        "median_relative_difference": statistics.median(
            abs(a - b) / abs(a) if a != 0 else math.inf for a, b in zip(xs, ys)),
        "pearson_score_i_score_c": pearson(xs, ys),
    }


def main():
    args = [a for a in sys.argv[1:] if a != "--json"]
    if len(args) != 1:
        print(__doc__)
        print("usage: contrast_analysis.py [--json] REFINED.json")
        return 2
    with open(args[0]) as f:
        doc = json.load(f)
    groups = collections.defaultdict(list)
    for r in doc["records"]:
        if r["elite"] and r["counterexample_template"]:
            groups[(family(r["task"]), r["counterexample_template"])].append(r)
            groups[(family(r["task"]), "all")].append(r)
    out = {}
    for (fam, template), rows in sorted(groups.items()):
        out.setdefault(fam, {})[template] = summarize(rows)
    if "--json" in sys.argv:
        print(json.dumps(out, indent=1, sort_keys=True))
        return 0
    print("| family | template | elites | original more helpful | median rel. diff | Pearson |")
    print("| --- | --- | --- | --- | --- | --- |")
    for fam, templates in out.items():
        for template, s in templates.items():
            print("| %s | %s | %d | %.3f | %.4f | %.3f |" % (
                fam, template, s["elites"], s["fraction_original_more_helpful"],
                s["median_relative_difference"], s["pearson_score_i_score_c"] or float("nan")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
