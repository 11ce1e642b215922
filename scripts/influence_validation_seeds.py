#!/usr/bin/env python3
"""influence_validation's guide-model keys over several guide seeds (issue 16 item 5).

Reads one influence_validation JSON per guide seed (each run trained its own guide with
`--guide-seed S`), writes the default seed's file as it is plus "over_guide_seeds": for every
guide-model key (j50_cosine_cg, seed_spearman and their _repeats4 forms) and for the guide's LiSSA
scale and validation loss, the value per seed, the mean, min and max. The four exact keys come
from small models that do not depend on the guide: they are checked to be equal in every run.

    influence_validation_seeds.py RUN.json... --default-seed 42 --out docs/results/influence_validation.json [--commit SHA]
"""
import argparse
import json
import statistics
import sys

GUIDE_KEYS = ("j50_cosine_cg", "seed_spearman", "j50_cosine_cg_repeats4", "seed_spearman_repeats4")
SMALL_MODEL_KEYS = ("lissa_cosine_exact", "lissa_cosine_exact_hessian_option",
                    "score_pearson_exact", "loo_spearman")


def guide_seed(run):
    guide = run.get("guide_model", {})
    if not guide.get("trained_here"):
        raise ValueError("a run with a given --guide checkpoint has no guide seed of its own")
    return int(guide["seed"])


def spread(values):
    return {"mean": statistics.fmean(values), "min": min(values), "max": max(values)}


def summarize(runs, default_seed, commit=None):
    by_seed = {}
    for run in runs:
        seed = guide_seed(run)
        if seed in by_seed:
            raise ValueError("guide seed %d appears twice" % seed)
        by_seed[seed] = run
    if default_seed not in by_seed:
        raise ValueError("no run has the default guide seed %d (seeds: %s)"
                         % (default_seed, sorted(by_seed)))
    if len(by_seed) < 2:
        raise ValueError("one guide seed gives no spread: pass runs of two or more seeds")
    seeds = sorted(by_seed)
    base = by_seed[default_seed]
    for key in SMALL_MODEL_KEYS:
        values = {s: by_seed[s].get(key) for s in seeds}
        if len(set(values.values())) != 1:
            raise ValueError("%s differs between runs (%s): they were not made alike" % (key, values))
    keys = {}
    for key in GUIDE_KEYS:
        if all(key in by_seed[s] for s in seeds):
            per_seed = {str(s): by_seed[s][key] for s in seeds}
            keys[key] = dict(spread(list(per_seed.values())), per_seed=per_seed)
    guides = {}
    for name, get in (("scale", lambda r: r["provenance"]["j50_cosine_cg"]["scale"]),
                      ("final_val_loss", lambda r: r["guide_model"]["final_val_loss"])):
        per_seed = {str(s): get(by_seed[s]) for s in seeds}
        guides[name] = dict(spread(list(per_seed.values())), per_seed=per_seed)
    out = dict(base)
    out["over_guide_seeds"] = {
        "seeds": seeds,
        "default_seed": default_seed,
        "keys": keys,
        "guide": guides,
        "commit": commit,
        "note": ("each guide trained by its own influence_validation run (--guide-seed S, the same "
                 "data, budget, LiSSA seeds and threads); the top-level keys are the default "
                 "seed's run"),
    }
    return out


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--default-seed", type=int, default=42)
    parser.add_argument("--out", required=True)
    parser.add_argument("--commit", help="the commit whose build made the runs")
    args = parser.parse_args(argv)
    runs = []
    for path in args.runs:
        with open(path) as f:
            runs.append(json.load(f))
    try:
        out = summarize(runs, args.default_seed, args.commit)
    except (ValueError, KeyError) as error:
        sys.exit("influence_validation_seeds: %s" % error)
    with open(args.out, "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")
    for key, entry in out["over_guide_seeds"]["keys"].items():
        print("%s: mean %.4f, range %.4f-%.4f over guide seeds %s"
              % (key, entry["mean"], entry["min"], entry["max"], out["over_guide_seeds"]["seeds"]))


if __name__ == "__main__":
    main(sys.argv[1:])
