#!/usr/bin/env python3
"""The tables' finished (row, seed) units kept in git, so a study of many hours resumes on a fresh
checkout: `data/` is not in git and a new machine starts without it.

  tables_rows.py save --tables-dir DIR --into docs/results/tables_rows [--row ROW]
      every evaluated seed of every row in DIR (or of ROW only) -> INTO/<row>/seed<S>.json: the row's settings
      (row.json without its seeds), the seed's training summary, its evaluation report and every
      episode (per task: success as a 0/1 string and steps, over the evaluation seeds in order)
  tables_rows.py restore --from docs/results/tables_rows --tables-dir DIR
      every kept unit that DIR lacks -> DIR/<row>/seed<S>/{episodes.jsonl, evaluation.json} and
      its entry in DIR/<row>/row.json, so scripts/tables.sh counts it done and
      scripts/tables_report.py reads it as if it had just run (the policy checkpoint is not kept:
      a restored seed cannot be evaluated further; remove its file to run it again)

Episode lines restored carry wall_s 0 (not kept). Writes are atomic.

A unit is bound to the coreset it was trained on: save records the SHA-256 of the row's
coreset/manifest.json and does not keep a seed whose training result is older than that manifest
(it was trained on a coreset since made again); restore does not restore a unit into a row whose
coreset/manifest.json is there and differs from the recorded one. A unit restored here (no
result.json) is not saved again: its kept file is its source.
"""
import argparse
import hashlib
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tables_report import load_json, outcomes  # noqa: E402


def write_json(path, doc, indent=1):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    temporary = f"{path}.tmp{os.getpid()}"  # two lanes may save the same unit at once
    with open(temporary, "w") as f:
        json.dump(doc, f, indent=indent, sort_keys=True)
        f.write("\n")
    os.replace(temporary, path)


def read_lines(path):
    """The episodes of a JSONL, the last line of a repeated (task, seed) winning."""
    by_key = {}
    with open(path) as f:
        for line in f:
            if line.strip():
                e = json.loads(line)
                by_key[(e["task"], e["seed"])] = e
    return by_key


def pack(episodes):
    """tables_report's outcomes (the 0/1 strings) plus every episode's steps and the policy."""
    doc = outcomes({key: e["success"] for key, e in episodes.items()})
    if "eval_seeds" in doc:
        raise ValueError(f"evaluation seeds are not {doc['first_eval_seed']}, +1, ... for "
                         f"{sorted(doc['eval_seeds'])}")
    first = doc["first_eval_seed"]
    doc["steps"] = {task: [episodes[(task, first + i)]["steps"] for i in range(len(bits))]
                    for task, bits in doc["by_task"].items()}
    labels = {(e["policy"], e.get("policy_id", "")) for e in episodes.values()}
    if len(labels) != 1:
        raise ValueError(f"episodes of more than one policy: {sorted(labels)}")
    doc["policy"], doc["policy_id"] = labels.pop()
    return doc


def unpack(doc):
    lines = []
    for task, bits in doc["by_task"].items():
        for i, bit in enumerate(bits):
            line = {"policy": doc["policy"], "task": task, "seed": doc["first_eval_seed"] + i,
                    "success": bit == "1", "steps": doc["steps"][task][i], "wall_s": 0.0}
            if doc["policy_id"]:
                line["policy_id"] = doc["policy_id"]
            lines.append(json.dumps(line, sort_keys=True))
    return lines


def manifest_sha256(row_dir):
    """SHA-256 of the row's coreset/manifest.json, None when the row has no coreset here."""
    path = os.path.join(row_dir, "coreset", "manifest.json")
    if not os.path.exists(path):
        return None
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def save(tables_dir, into, only_row=None):
    saved = 0
    for row in sorted(os.listdir(tables_dir)):
        if only_row and row != only_row:
            continue
        row_json = load_json(os.path.join(tables_dir, row, "row.json"))
        if not row_json:
            continue
        settings = {k: v for k, v in row_json.items() if k != "seeds"}
        manifest = os.path.join(tables_dir, row, "coreset", "manifest.json")
        for seed, entry in sorted(row_json["seeds"].items()):
            seed_dir = os.path.join(tables_dir, row, f"seed{seed}")
            jsonl = os.path.join(tables_dir, row, entry.get("episodes_jsonl", f"seed{seed}/episodes.jsonl"))
            report = load_json(os.path.join(seed_dir, "evaluation.json"))
            result = os.path.join(seed_dir, "result.json")
            if report is None or not os.path.exists(jsonl) or not os.path.exists(result):
                continue
            if os.path.exists(manifest) and os.path.getmtime(manifest) > os.path.getmtime(result):
                print(f"tables_rows: {row} seed {seed} was trained before its coreset was made "
                      "again: not kept", file=sys.stderr)
                continue
            doc = {"row": row, "seed": seed, "settings": settings,
                   "entry": {k: v for k, v in entry.items() if k != "report"}, "report": report,
                   "episodes": pack(read_lines(jsonl)),
                   "coreset_manifest_sha256": manifest_sha256(os.path.join(tables_dir, row))}
            write_json(os.path.join(into, row, f"seed{seed}.json"), doc)
            saved += 1
    return saved


def restore(source, tables_dir):
    restored = []
    if not os.path.isdir(source):
        return restored
    for row in sorted(os.listdir(source)):
        for name in sorted(os.listdir(os.path.join(source, row))):
            if not (name.startswith("seed") and name.endswith(".json")):
                continue
            doc = load_json(os.path.join(source, row, name))
            seed = doc["seed"]
            seed_dir = os.path.join(tables_dir, row, f"seed{seed}")
            if os.path.exists(os.path.join(seed_dir, "evaluation.json")):
                continue  # what ran here wins over what was kept
            here = manifest_sha256(os.path.join(tables_dir, row))
            kept = doc.get("coreset_manifest_sha256")
            if here and kept and here != kept:
                print(f"tables_rows: {row} seed {seed} was kept from another coreset (manifest "
                      f"{kept[:12]}, here {here[:12]}): not restored; delete {source}/{row} to "
                      "drop it", file=sys.stderr)
                continue
            os.makedirs(seed_dir, exist_ok=True)
            jsonl = os.path.join(seed_dir, "episodes.jsonl")
            with open(f"{jsonl}.tmp{os.getpid()}", "w") as f:
                f.write("\n".join(unpack(doc["episodes"])) + "\n")
            os.replace(f"{jsonl}.tmp{os.getpid()}", jsonl)
            write_json(os.path.join(seed_dir, "evaluation.json"), doc["report"])
            row_path = os.path.join(tables_dir, row, "row.json")
            row_json = load_json(row_path) or dict(doc["settings"], seeds={})
            row_json["seeds"][seed] = dict(doc["entry"], report=doc["report"],
                                           episodes_jsonl=f"seed{seed}/episodes.jsonl")
            write_json(row_path, row_json)
            restored.append(f"{row}:{seed}")
    return restored


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("command", choices=("save", "restore"))
    parser.add_argument("--tables-dir", required=True)
    parser.add_argument("--into")
    parser.add_argument("--from", dest="source")
    parser.add_argument("--row", help="save: only this row (default: every row of the folder)")
    args = parser.parse_args()
    if args.command == "save":
        if not args.into:
            parser.error("save needs --into")
        print(f"tables_rows: kept {save(args.tables_dir, args.into, args.row)} (row, seed) units in "
              f"{args.into}")
    else:
        if not args.source:
            parser.error("restore needs --from")
        done = restore(args.source, args.tables_dir)
        print(f"tables_rows: restored {len(done)} units from {args.source}" +
              (f": {' '.join(done)}" if done else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
