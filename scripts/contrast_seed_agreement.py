#!/usr/bin/env python3
"""Is stage 2's delta a property of the sample or of the counterexample drawn for it?

Compares two refined records files of the same stage-1 result made with different --seed (other
placements and substitutes for the same elites): per (family, template of the first file), the
elites, the Pearson and Spearman correlation of delta between the runs, and how often its sign
agrees. Correlation near 0 and sign agreement near 0.5 mean delta is the noise of the draw.
  python3 scripts/contrast_seed_agreement.py A/refined.json B/refined.json [--json]
"""
import collections
import json
import sys

from contrast_stats import family, pearson


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    for rank, i in enumerate(order):
        r[i] = float(rank)
    return r


def main():
    args = [a for a in sys.argv[1:] if a != "--json"]
    if len(args) != 2:
        print(__doc__)
        return 2
    a, b = (json.load(open(p)) for p in args)
    rb = {r["id"]: r for r in b["records"]}
    groups = collections.defaultdict(list)
    for r in a["records"]:
        s = rb.get(r["id"])
        if not (r["elite"] and r["counterexample_template"] and s and s["counterexample_template"]):
            continue
        for key in ((family(r["task"]), r["counterexample_template"]), (family(r["task"]), "all"), ("all", "all")):
            groups[key].append((r["delta"], s["delta"]))
    out = {}
    for (fam, template), pairs in sorted(groups.items()):
        x = [p[0] for p in pairs]
        y = [p[1] for p in pairs]
        out.setdefault(fam, {})[template] = {
            "elites": len(pairs),
            "pearson_delta": pearson(x, y),
            "spearman_delta": pearson(ranks(x), ranks(y)),
            "sign_agreement": sum((p > 0) == (q > 0) for p, q in pairs) / len(pairs),
        }
    if "--json" in sys.argv:
        print(json.dumps(out, indent=1, sort_keys=True))
        return 0
    print("| family | template | elites | Pearson delta | Spearman delta | sign agreement |")
    print("| --- | --- | --- | --- | --- | --- |")
    for fam, templates in out.items():
        for template, s in templates.items():
            nan = float("nan")
            print("| %s | %s | %d | %.3f | %.3f | %.3f |" % (
                fam, template, s["elites"], s["pearson_delta"] if s["pearson_delta"] is not None else nan,
                s["spearman_delta"] if s["spearman_delta"] is not None else nan, s["sign_agreement"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
