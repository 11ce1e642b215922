#!/usr/bin/env python3
"""The screens of scripts/screen_coreset.sh under one folder, as one table: every coreset
(DIR/NAME/coreset/manifest.json) by training seed (DIR/NAME/screen<S>/result.json, best
real-validation loss), with its weights-to-p mapping, the mean over the seeds every listed
coreset has, and against a reference coreset the seeds where it is lower.
Usage: screen_report.py DIR [--names A,B,...] [--reference NAME] [--json OUT]
"""
import argparse
import glob
import json
import os
import statistics


def load_screens(directory, names=None):
    """{name: {"weights": manifest weights block, "iterations": int, "losses": {seed: loss}}}."""
    screens = {}
    for manifest_path in sorted(glob.glob(os.path.join(directory, "*", "coreset", "manifest.json"))):
        name = manifest_path.split(os.sep)[-3]
        if names and name not in names:
            continue
        manifest = json.load(open(manifest_path))
        losses = {}
        for result_path in glob.glob(os.path.join(directory, name, "screen*", "result.json")):
            seed = int(os.path.basename(os.path.dirname(result_path))[len("screen"):])
            losses[seed] = json.load(open(result_path))["best_val_loss"]
        screens[name] = {"weights": manifest.get("weights", {}),
                         "iterations": manifest.get("iterations"), "losses": losses}
    return screens


def summarize(screens, reference=None):
    """Adds "mean" over the seeds every coreset has, and "below_reference" (seeds lower than the
    reference coreset's loss, of those common seeds). Returns (common seeds, screens)."""
    common = sorted(set.intersection(*(set(s["losses"]) for s in screens.values()))) if screens else []
    for screen in screens.values():
        screen["mean"] = statistics.mean(screen["losses"][s] for s in common) if common else None
        if reference in screens:
            ref = screens[reference]["losses"]
            screen["below_reference"] = sum(screen["losses"][s] < ref[s] for s in common)
    return common, screens


def mapping_label(weights):
    if not weights.get("path"):
        return "uniform (no weights)"
    mapping = weights.get("mapping") or "clip"
    label = f"{mapping}, gamma {weights.get('gamma')}"
    if mapping == "softmax":
        label += f", T {weights.get('temperature')}"
    return label


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory")
    parser.add_argument("--names", default="")
    parser.add_argument("--reference", default=None)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    names = [n for n in args.names.split(",") if n] or None
    common, screens = summarize(load_screens(args.directory, names), args.reference)
    seeds = sorted(set().union(*(s["losses"] for s in screens.values()))) if screens else []
    order = sorted(screens, key=lambda n: (screens[n]["mean"] is None, screens[n]["mean"] or 0))
    print(f"mean over the seeds every coreset has: {common}")
    print("| coreset | mapping | iterations | " + " | ".join(f"seed {s}" for s in seeds) +
          " | mean |" + (f" below {args.reference} |" if args.reference else ""))
    print("|---" * (4 + len(seeds) + (1 if args.reference else 0)) + "|")
    for name in order:
        s = screens[name]
        cells = " | ".join(f"{s['losses'][seed]:.3f}" if seed in s["losses"] else "-" for seed in seeds)
        mean = "-" if s["mean"] is None else f"{s['mean']:.3f}"
        line = f"| {name} | {mapping_label(s['weights'])} | {s['iterations']} | {cells} | {mean} |"
        if args.reference:
            line += f" {s.get('below_reference', '-')} of {len(common)} |"
        print(line)
    if args.json:
        with open(args.json, "w") as out:
            json.dump({"seeds": common, "reference": args.reference, "screens": screens}, out,
                      indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
