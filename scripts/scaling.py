#!/usr/bin/env python3
"""How each stage's cost grows with the data (issue 16 item 7), from the pipeline_time.json of
runs on 1x, 2x, 4x ... the benchmark set (scripts/scaling.sh):

  scaling.py RUN.json [RUN.json ...] [--json PATH] [--table PATH] [--workers K ...]
             [--project-to N]

sizes: each run's training-split samples (what stage 1 scores and stage 3 matches). Per stage:
its seconds and peak RSS at each size, the least-squares slope of log seconds on log size (the
goal: <= 1.1, no stage worse than linear), and an affine fit seconds = fixed + per_sample x N
(non-negative; a fixed-step stage such as the guide is mostly fixed, scoring mostly per sample).
The projection to --project-to samples (default 1,000,000) takes per stage the larger of the affine
fit and the power law (slope) from the largest run (a line under-projects a stage that grows
faster than linearly), with scoring and distillation spread over K workers instead of the runs' own
(the stages the coordinators spread; the others run on one node), and names the stage that then dominates."""
import argparse
import json
import math
import os
import sys

SLOPE_GOAL = 1.1
# Stages whose per-sample work the coordinators spread over K workers.
DISTRIBUTED = ("scoring", "distill")


def fit_slope(sizes, values):
    """Least-squares slope of log(values) on log(sizes); None with fewer than two usable points."""
    points = [(math.log(n), math.log(v)) for n, v in zip(sizes, values) if v and v > 0]
    if len(points) < 2:
        return None
    mx = sum(x for x, _ in points) / len(points)
    my = sum(y for _, y in points) / len(points)
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx > 0 else None


def fit_affine(sizes, values):
    """(fixed, per_sample) >= 0 minimizing the squared error of fixed + per_sample x N."""
    points = [(float(n), float(v)) for n, v in zip(sizes, values) if v is not None]
    if not points:
        return None
    if len(points) == 1:
        n, v = points[0]
        return 0.0, v / n
    mx = sum(n for n, _ in points) / len(points)
    my = sum(v for _, v in points) / len(points)
    sxx = sum((n - mx) ** 2 for n, _ in points)
    b = sum((n - mx) * (v - my) for n, v in points) / sxx if sxx > 0 else 0.0
    a = my - b * mx
    if b < 0:  # cost does not grow: all fixed
        return my, 0.0
    if a < 0:  # through the origin
        return 0.0, sum(n * v for n, v in points) / sum(n * n for n, _ in points)
    return a, b


def summarize(runs, workers, project_to):
    runs = sorted(runs, key=lambda r: r["coreset"]["real_samples"])
    sizes = [r["coreset"]["real_samples"] for r in runs]
    stage_names = list(runs[0]["stages"])
    stages = {}
    for name in stage_names:
        seconds = [r["stages"][name] for r in runs]
        rss = [r.get("peak_rss_mb", {}).get(name) for r in runs]
        fixed, per_sample = fit_affine(sizes, seconds)
        rss_fit = fit_affine(sizes, rss) if all(v is not None for v in rss) else None
        stages[name] = {
            "seconds": seconds,
            "slope": fit_slope(sizes, seconds),
            "peak_rss_mb": rss,
            "rss_slope": fit_slope(sizes, rss) if rss_fit else None,
            "fit": {"fixed_seconds": fixed, "seconds_per_sample": per_sample},
            "projected_peak_rss_mb": (rss_fit[0] + rss_fit[1] * project_to) if rss_fit else None,
        }
    # The runs' own workers: their per-sample cost is already spread over these.
    conditions = runs[-1].get("conditions", {})
    measured_workers = {"scoring": max(1, len(conditions.get("influence_workers", []))),
                        "distill": max(1, int(conditions.get("distill_workers", 1)))}
    projection = {}
    for k in workers:
        seconds = {}
        for name, stage in stages.items():
            fit = stage["fit"]
            share = measured_workers.get(name, 1) / k if name in DISTRIBUTED else 1.0
            affine = fit["fixed_seconds"] + fit["seconds_per_sample"] * project_to * share
            # A stage that grows faster than linearly is under-projected by a line: the power law
            # from the largest run, if larger, is taken instead.
            power = (stage["seconds"][-1] * (project_to / sizes[-1]) ** stage["slope"] * share
                     if stage["slope"] is not None else 0.0)
            seconds[name] = max(affine, power)
        total = sum(seconds.values())
        dominant = max(seconds, key=seconds.get)
        projection[str(k)] = {"stages": seconds, "end_to_end_seconds": total,
                              "dominant_stage": dominant,
                              "dominant_fraction": seconds[dominant] / total}
    slopes = {n: s["slope"] for n, s in stages.items() if s["slope"] is not None}
    worse = sorted(n for n, s in slopes.items() if s > SLOPE_GOAL)
    return {
        "sizes": sizes,
        "stages": stages,
        "goal": {"slope_at_most": SLOPE_GOAL, "met": not worse and len(slopes) == len(stages),
                 "stages_above": worse},
        "projection": {"samples": project_to, "distributed_stages": list(DISTRIBUTED),
                       "measured_workers": measured_workers, "workers": projection},
        "runs": [{"dataset_id": r["dataset_id"], "samples": r["coreset"]["real_samples"],
                  "end_to_end_seconds": r["end_to_end_seconds"], "commit": r["commit"],
                  "command": r["command"], "output_dir": r.get("output_dir")} for r in runs],
    }


def table(doc):
    sizes = doc["sizes"]
    head = " | ".join(f"{n:,} s" for n in sizes)
    rss_head = " | ".join(f"{n:,} MB" for n in sizes)
    lines = [f"| stage | {head} | slope | {rss_head} | fixed s | ms per sample |",
             "| --- |" + " ---: |" * (2 * len(sizes) + 3)]
    for name, s in doc["stages"].items():
        seconds = " | ".join(f"{v:.1f}" for v in s["seconds"])
        rss = " | ".join("-" if v is None else f"{v:.0f}" for v in s["peak_rss_mb"])
        slope = "-" if s["slope"] is None else f"{s['slope']:.2f}"
        lines.append(f"| {name} | {seconds} | {slope} | {rss} | {s['fit']['fixed_seconds']:.1f} | "
                     f"{1000 * s['fit']['seconds_per_sample']:.3f} |")
    p = doc["projection"]
    lines += ["", f"Projected to {p['samples']:,} samples (per stage the larger of the affine fit and the "
              f"power law; {', '.join(p['distributed_stages'])} over K workers):", "",
              "| K | " + " | ".join(doc["stages"]) + " | end to end (h) | dominant |",
              "| --- |" + " ---: |" * (len(doc["stages"]) + 1) + " --- |"]
    for k, row in p["workers"].items():
        cells = " | ".join(f"{v / 3600:.2f} h" for v in row["stages"].values())
        lines.append(f"| {k} | {cells} | {row['end_to_end_seconds'] / 3600:.2f} | "
                     f"{row['dominant_stage']} ({100 * row['dominant_fraction']:.0f} %) |")
    goal = doc["goal"]
    lines += ["", f"Goal (every slope <= {goal['slope_at_most']}): "
              + ("met" if goal["met"] else f"missed ({', '.join(goal['stages_above']) or 'slopes missing'})")
              + "."]
    return "\n".join(lines) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("runs", nargs="+", help="pipeline_time.json of each size")
    parser.add_argument("--json")
    parser.add_argument("--table")
    parser.add_argument("--workers", nargs="+", type=int, default=[1, 2, 8, 32])
    parser.add_argument("--project-to", type=int, default=1_000_000)
    args = parser.parse_args(argv)
    try:
        runs = [json.load(open(path)) for path in args.runs]
    except (OSError, ValueError) as err:
        print(f"scaling: {err}", file=sys.stderr)
        return 1
    if len({r["coreset"]["real_samples"] for r in runs}) < 2:
        print("scaling: need runs of at least two sizes", file=sys.stderr)
        return 1
    doc = summarize(runs, args.workers, args.project_to)
    text = json.dumps(doc, indent=2) + "\n"
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            f.write(text)
        os.replace(args.json + ".tmp", args.json)
    if args.table:
        with open(args.table, "w") as f:
            f.write(table(doc))
    print(table(doc))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
