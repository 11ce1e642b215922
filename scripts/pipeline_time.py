#!/usr/bin/env python3
"""The end-to-end time budget of issue 16 from one distill.launch run (scripts/pipeline_time.sh):
every stage's wall seconds as pipeline_node recorded them in OUTPUT_DIR/stages/<stage>.json, s_val
and scoring split by stage 1's own timing in influence.json, and the full-data training of the
same run (trained last, after every coreset stage, so nothing of ours ran beside it).

  pipeline_time.py OUTPUT_DIR [--load LOAD_LOG] [--rss RSS_LOG] [--json PATH] [--table PATH]
                   [--command TEXT] [--commit SHA]

LOAD_LOG: lines "unix_time load_average_1min" sampled during the run; each stage gets the median
and maximum of the samples inside its window (record mtime - seconds .. record mtime).
RSS_LOG: lines "unix_time node_name rss_kb"; a stage's peak_rss_mb is the largest sum over its
nodes (STAGE_NODES) of one sampling instant inside its window.
A run without the full-data training (FULL_DATA=false, the scaling runs) has
full_train_seconds and ratio null.
Writes the JSON (keys of issue 16: full_train_seconds, stages, end_to_end_seconds, ratio) and a
markdown table; exits 1 naming what is missing when a stage has no measured seconds."""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

import yaml

# The budget's stages (issue 16) and the pipeline stages each is made of; s_val and scoring
# share pipeline stage "influence" and are split by influence.json.
BUDGET = ("ingest", "guide", "s_val", "scoring", "counterexamples", "distill", "coreset_train")
PIPELINE_STAGES = {"ingest": ["ingest"], "guide": ["guide"], "counterexamples": ["counterexamples"],
                   "distill": ["distill"], "coreset_train": ["coreset_ingest", "train_coreset"]}
GOAL_RATIO = 0.20
# The nodes that do each pipeline stage's work (distill.launch's names); the influence workers
# are every node whose name starts with influence_worker.
STAGE_NODES = {"ingest": ["ingest"], "guide": ["train_node"],
               "influence": ["influence_coordinator", "influence_worker*"],
               "counterexamples": ["contrast_node"], "distill": ["distill_node", "distill_worker*"],
               "coreset_ingest": ["ingest"], "train_coreset": ["train_node"],
               "train_full": ["train_node"]}
# The pipeline stage whose window (load, memory) stands for each budget stage: its last part.
BUDGET_WINDOW = {name: parts[-1] for name, parts in
                 {**PIPELINE_STAGES, "s_val": ["influence"], "scoring": ["influence"]}.items()}


def read_json(path):
    with open(path) as f:
        return json.load(f)


def stage_window(out_dir, stage):
    """(seconds, end unix time) of a pipeline stage's record; raises naming what is missing."""
    path = os.path.join(out_dir, "stages", stage + ".json")
    if not os.path.exists(path):
        raise ValueError(f"no stage record {path}: the stage did not run")
    record = read_json(path)
    if "seconds" not in record:
        raise ValueError(f"{path} has no seconds (written by a pipeline_node before they were "
                         "recorded, or the stage was skipped as current): rerun into an empty "
                         "output_dir")
    return float(record["seconds"]), os.path.getmtime(path)


def influence_split(out_dir, influence_seconds):
    """s_val seconds (all tasks; batched: one shared solve) and scoring seconds (the rest of the
    influence stage: loading, scoring every sample, the records)."""
    doc = read_json(os.path.join(out_dir, "influence.json"))
    task_seconds = [float(t["seconds"]) for t in doc["tasks"]]
    s_val = max(task_seconds) if doc.get("batch_tasks") else sum(task_seconds)
    return s_val, influence_seconds - s_val, doc


def load_samples(path):
    samples = []
    if path and os.path.exists(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2:
                    samples.append((float(parts[0]), float(parts[1])))
    return samples


def rss_samples(path):
    """{instant: {node: rss_kb}} from the sampler's log."""
    instants = {}
    if path and os.path.exists(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) == 3 and parts[2].isdigit():
                    instants.setdefault(float(parts[0]), {})[parts[1]] = int(parts[2])
    return instants


def node_matches(name, patterns):
    name = name.lstrip("/")
    return any(name.startswith(p[:-1]) if p.endswith("*") else name == p for p in patterns)


def distill_workers_seen(instants):
    """Distill workers among the sampled nodes; None without memory samples (not known)."""
    if not instants:
        return None
    return len({n for nodes in instants.values() for n in nodes if node_matches(n, ["distill_worker*"])})


def peak_rss_mb(instants, stage, begin, end):
    """The largest summed resident memory of the stage's nodes at one instant of its window."""
    peaks = [sum(kb for node, kb in nodes.items() if node_matches(node, STAGE_NODES[stage]))
             for t, nodes in instants.items() if begin <= t <= end]
    peaks = [kb for kb in peaks if kb > 0]
    return max(peaks) / 1024.0 if peaks else None


def load_in(samples, begin, end):
    inside = [load for t, load in samples if begin <= t <= end]
    if not inside:
        return None
    return {"median": statistics.median(inside), "max": max(inside), "samples": len(inside)}


def yaml_number(path, key):
    """A top-level number of one of the workspace's YAMLs (None when absent)."""
    try:
        with open(path) as f:
            value = (yaml.safe_load(f) or {}).get(key)
    except (OSError, yaml.YAMLError):
        return None
    return float(value) if isinstance(value, (int, float)) else None


def launch_default(path, arg):
    """The default of one <arg> of a launch file (None when absent)."""
    try:
        found = re.search(rf'<arg name="{arg}" default="([^"]*)"', open(path).read())
    except OSError:
        return None
    return found.group(1) if found else None


def conditions(root, influence, with_full, distill_workers):
    """What the stages ran with: threads per node (distill.launch's `threads`), the influence
    workers that scored (from the shards), the step caps (pipeline.yaml's downstream cap, 0 = the
    training node's max_steps), the machine's cores."""
    bringup = os.path.join(root, "src", "ftncfm_bringup")
    node_cap = yaml_number(os.path.join(root, "src", "ftncfm_models", "config", "train.yaml"),
                           "max_steps")
    downstream_cap = yaml_number(os.path.join(bringup, "config", "pipeline.yaml"),
                                 "downstream_max_steps")
    threads = launch_default(os.path.join(bringup, "launch", "distill.launch"), "threads")
    return {
        "torch_threads_per_node": int(threads) if threads and threads.isdigit() else threads,
        "influence_workers": sorted({s["scored_by"] for s in influence.get("shards", [])}),
        "distill_workers": distill_workers,
        "coreset_step_cap": int(downstream_cap or node_cap or 0),
        "full_step_cap": int(node_cap or 0),
        "cores": os.cpu_count(),
        "note": "one distill.launch run, stages one after another" + (
            "; the full-data training ran last, after every coreset stage, with nothing else of "
            "ours on the machine" if with_full else "; no full-data training"),
    }


def commit_of(root):
    try:
        return subprocess.run(["git", "-C", root, "rev-parse", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def summarize(out_dir, load_log=None, command="", commit=None, rss_log=None):
    """The pipeline_time.json document of the run in out_dir."""
    samples = load_samples(load_log)
    instants = rss_samples(rss_log)
    windows = {}
    for stage in ["ingest", "guide", "influence", "counterexamples", "distill", "coreset_ingest",
                  "train_coreset"]:
        windows[stage] = stage_window(out_dir, stage)
    full_policy = os.path.join(out_dir, "policies", "full_data.ckpt.train.json")
    if os.path.exists(os.path.join(out_dir, "stages", "train_full.json")):
        windows["train_full"] = stage_window(out_dir, "train_full")
    s_val, scoring, influence = influence_split(out_dir, windows["influence"][0])
    stages = {name: sum(windows[s][0] for s in parts) for name, parts in PIPELINE_STAGES.items()}
    stages["s_val"] = s_val
    stages["scoring"] = scoring
    stages = {name: stages[name] for name in BUDGET}
    end_to_end = sum(stages.values())
    full = windows["train_full"][0] if "train_full" in windows else None
    ratio = end_to_end / full if full else None
    coreset_training = read_json(os.path.join(out_dir, "policies", "coreset.ckpt.train.json"))
    full_training = read_json(full_policy) if full else None
    guide_training = read_json(os.path.join(out_dir, "guide.ckpt.train.json"))
    manifest = read_json(os.path.join(out_dir, "coreset", "manifest.json"))
    loads = {stage: load_in(samples, end - seconds, end) for stage, (seconds, end) in windows.items()}
    largest = max(stages, key=stages.get)
    rss = {stage: peak_rss_mb(instants, stage, end - seconds, end)
           for stage, (seconds, end) in windows.items()}
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    return {
        "full_train_seconds": full,
        "stages": stages,
        "end_to_end_seconds": end_to_end,
        "ratio": ratio,
        "goal": {"ratio_at_most": GOAL_RATIO, "met": ratio is not None and ratio <= GOAL_RATIO},
        "largest_stage": largest,
        "largest_stage_fraction_of_full": stages[largest] / full if full else None,
        "peak_rss_mb": {name: rss[BUDGET_WINDOW[name]] for name in BUDGET},
        "pipeline_stage_peak_rss_mb": rss,
        "pipeline_stage_seconds": {stage: seconds for stage, (seconds, _) in windows.items()},
        "trainings": {
            "guide": {k: guide_training[k] for k in ("steps", "seconds", "stop_reason")},
            "coreset": {k: coreset_training[k] for k in ("steps", "seconds", "stop_reason",
                                                          "train_samples")},
            "full_data": ({k: full_training[k] for k in ("steps", "seconds", "stop_reason",
                                                         "train_samples")}
                          if full_training else None),
        },
        "influence": {"scoring_method": influence.get("scoring_method"),
                      "batch_tasks": influence.get("batch_tasks"),
                      "tasks": len(influence["tasks"]),
                      "repeats": influence.get("lissa", {}).get("repeats"),
                      "depth": influence.get("lissa", {}).get("depth"),
                      "seconds": influence.get("seconds")},
        "coreset": {"ratio": manifest["ratio"], "method": manifest["method"],
                    "synthetic_samples": manifest["sample_count"],
                    "real_samples": manifest["real_samples"], "status": manifest["status"],
                    "iterations": manifest["iterations"]},
        "conditions": conditions(root, influence, full is not None,
                                 distill_workers_seen(instants)),
        "load_average_1min": loads,
        "dataset_id": influence.get("dataset_id"),
        "output_dir": os.path.abspath(out_dir),
        "command": command,
        "commit": commit or commit_of(root),
    }


def table(doc):
    full = doc["full_train_seconds"]

    def fraction(seconds):
        return f"{seconds / full:.3f}" if full else "-"

    def load_text(window):
        load = doc["load_average_1min"].get(window)
        return f"{load['median']:.1f}, {load['max']:.1f}" if load else "-"

    def rss_text(value):
        return f"{value:.0f}" if value is not None else "-"

    lines = ["| stage | seconds | fraction of full-data training | peak RSS MB | load (median, max) |",
             "| --- | ---: | ---: | ---: | --- |"]
    for name, seconds in doc["stages"].items():
        lines.append(f"| {name} | {seconds:.1f} | {fraction(seconds)} | "
                     f"{rss_text(doc['peak_rss_mb'][name])} | {load_text(BUDGET_WINDOW[name])} |")
    lines.append(f"| **end to end** | **{doc['end_to_end_seconds']:.1f}** | "
                 f"**{fraction(doc['end_to_end_seconds'])}** | | |")
    if full:
        lines.append(f"| full-data training (alone) | {full:.1f} | 1.000 | "
                     f"{rss_text(doc['pipeline_stage_peak_rss_mb'].get('train_full'))} | "
                     f"{load_text('train_full')} |")
    t = doc["trainings"]
    lines.append("")
    c = doc["conditions"]
    full_text = (f"full data: {t['full_data']['steps']} steps ({t['full_data']['stop_reason']}) on "
                 f"{t['full_data']['train_samples']}" if t["full_data"] else "no full-data training")
    goal_text = (f"Goal ratio <= {GOAL_RATIO}: {'met' if doc['goal']['met'] else 'missed'}; "
                 if full else "")
    lines.append(f"Coreset training: {t['coreset']['steps']} steps ({t['coreset']['stop_reason']}, "
                 f"cap {c['coreset_step_cap']}) on {t['coreset']['train_samples']} samples; "
                 f"{full_text}; {c['torch_threads_per_node']} torch thread per node, "
                 f"{len(c['influence_workers'])} influence workers, {c['cores']} cores. "
                 f"{goal_text}largest stage {doc['largest_stage']}. Data set {doc['dataset_id']}, "
                 f"commit {doc['commit'][:7]}.")
    return "\n".join(lines) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("output_dir")
    parser.add_argument("--load", help="load-average log of the run")
    parser.add_argument("--rss", help="resident-memory log of the run's nodes")
    parser.add_argument("--json", help="write the JSON here (default: print it)")
    parser.add_argument("--table", help="write the markdown table here")
    parser.add_argument("--command", default="", help="the command that made the run (recorded)")
    parser.add_argument("--commit", help="the commit the run was made at (default: HEAD now)")
    args = parser.parse_args(argv)
    try:
        doc = summarize(args.output_dir, args.load, args.command, args.commit, args.rss)
    except (ValueError, OSError, KeyError) as err:
        print(f"pipeline_time: {err}", file=sys.stderr)
        return 1
    text = json.dumps(doc, indent=2, sort_keys=False) + "\n"
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            f.write(text)
        os.replace(args.json + ".tmp", args.json)
    else:
        sys.stdout.write(text)
    if args.table:
        with open(args.table, "w") as f:
            f.write(table(doc))
    print(table(doc), file=sys.stderr if not args.json else sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
