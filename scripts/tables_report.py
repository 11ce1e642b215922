#!/usr/bin/env python3
"""The tables of issue 14 from what scripts/tables.sh ran: docs/results/tables.json, the tables
in docs/results.md (the paper's Tables 1-4 in our benchmark's terms, between the markers below)
and the plots in docs/images/. Every success figure is recomputed here from the per-episode
JSONL each evaluation wrote (DIR/<row>/seed<S>/episodes.jsonl), so a reader can do the same; the
full-data row is the figure of record of docs/results/full_data.json (make baseline).

Usage: tables_report.py --tables-dir DIR --full FULL_JSON --json OUT --markdown RESULTS_MD
         --images DIR --commit SHA --guide-dir DIR --influence JSON --stage2-dir DIR
         [--stages-dir DIR]
--stages-dir: the stage records of a distill.launch run (DIR/{guide,influence,counterexamples}.json,
each with "seconds"), when its guide and stages 1-2 are the rows' inputs (tables.sh
PIPELINE_INPUTS); otherwise the seconds come from the tables' own inputs.
"""
import argparse
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from coreset_rows_table import FAMILIES, family  # noqa: E402
from table_stats import mcnemar_exact, paired_t_test, sign_test  # noqa: E402

BEGIN = "<!-- tables:begin (scripts/tables_report.py writes this part) -->"
END = "<!-- tables:end -->"
# The order rows appear in; the label says what each is, in the paper's words.
ROW_LABELS = {
    "random_1": "Random subset", "random_5": "Random subset", "random_10": "Random subset",
    "topk_5": "Influence top-k (Score_base)",
    "ftncfm_1": "FT-NCFM", "ftncfm_5": "FT-NCFM", "ftncfm_10": "FT-NCFM",
    "no_contrast_5": "w/o contrastive verification (Score_base weights)",
    "random_weights_5": "w/o FT engine (NCFM, weights permuted)",
    "uniform_ncfm_5": "NCFM, uniform weights",
}
BETAS = ("0.1", "0.5", "1.0", "1.5", "2.0")
# Which stages a row's coreset needs before its training (the rest are not run for it).
STAGES = ("guide", "influence", "counterexamples", "distillation", "coreset_train")
NEEDS = {
    "random": ("distillation", "coreset_train"),
    "topk": ("guide", "influence", "distillation", "coreset_train"),
    "uniform_ncfm": ("guide", "distillation", "coreset_train"),
    "no_contrast": ("guide", "influence", "distillation", "coreset_train"),
}
COMPARED = ("random_5", "topk_5", "no_contrast_5", "random_weights_5", "uniform_ncfm_5")


def load_json(path, default=None):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return default


def episodes(path):
    """{(task, evaluation seed): success} from an evaluation JSONL; a resumed evaluation may
    repeat an episode, the last line wins."""
    result = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line:
                e = json.loads(line)
                result[(e["task"], e["seed"])] = bool(e["success"])
    return result


def outcomes(eps):
    """Every episode's success in a form small enough to commit: per task a string of 0/1 over
    the evaluation seeds in order, from `first_eval_seed` on (the evaluator runs seeds
    base + i for i < episodes per task); seeds that are not contiguous are listed."""
    per_task = {}
    for (task, seed), success in eps.items():
        per_task.setdefault(task, {})[seed] = success
    first = min(seed for (_, seed) in eps)
    doc = {"first_eval_seed": first, "by_task": {}}
    for task, by_seed in sorted(per_task.items()):
        seeds = sorted(by_seed)
        doc["by_task"][task] = "".join("1" if by_seed[s] else "0" for s in seeds)
        if seeds != list(range(first, first + len(seeds))):
            doc.setdefault("eval_seeds", {})[task] = seeds
    return doc


def episodes_from_outcomes(doc):
    """The inverse of outcomes(): {(task, evaluation seed): success} from the committed form."""
    result = {}
    for task, bits in doc["by_task"].items():
        seeds = doc.get("eval_seeds", {}).get(task) or range(doc["first_eval_seed"],
                                                             doc["first_eval_seed"] + len(bits))
        for seed, bit in zip(seeds, bits):
            result[(task, seed)] = bit == "1"
    return result


def spread(values):
    values = list(values)
    return {"mean": statistics.fmean(values), "std": statistics.pstdev(values)} if values else None


def task_rates(eps):
    per_task = {}
    for (task, _), success in eps.items():
        per_task.setdefault(task, []).append(success)
    return {t: sum(v) / len(v) for t, v in sorted(per_task.items())}


def family_rates(rates):
    per = {}
    for task, rate in rates.items():
        per.setdefault(family(task), []).append(rate)
    return {f: statistics.fmean(v) for f, v in per.items()}


def row_kind(name):
    return "no_contrast" if name.startswith("no_contrast") else name.rsplit("_", 1)[0] \
        if not name.startswith("beta_") else "ftncfm"


def summarize_row(name, directory, stage_seconds):
    row = load_json(os.path.join(directory, "row.json"))
    if not row:
        return None, {}
    seeds, per_seed_eps = {}, {}
    for seed, entry in sorted(row["seeds"].items()):
        path = os.path.join(directory, entry.get("episodes_jsonl", f"seed{seed}/episodes.jsonl"))
        if not os.path.exists(path):
            continue
        eps = episodes(path)
        rates = task_rates(eps)
        seeds[seed] = {"success": statistics.fmean(rates.values()), "tasks": rates,
                       "families": family_rates(rates), "train_steps": entry.get("train_steps"),
                       "train_seconds": entry.get("train_seconds"),
                       "stop_reason": entry.get("stop_reason"), "episodes": len(eps),
                       "outcomes": outcomes(eps)}
        per_seed_eps[seed] = eps
    if not seeds:
        return None, {}
    kind = row_kind(name)
    needs = NEEDS.get(kind, STAGES)
    train_seconds = statistics.fmean(s["train_seconds"] for s in seeds.values() if s["train_seconds"])
    stages = {}
    for stage in needs:
        if stage == "distillation":
            stages[stage] = row.get("distill_seconds")
        elif stage == "coreset_train":
            stages[stage] = train_seconds
        else:
            stages[stage] = stage_seconds.get(stage)
    tasks = sorted(next(iter(seeds.values()))["tasks"])
    summary = {
        "method": row.get("method"), "ratio": row.get("ratio"), "samples": row.get("samples"),
        "seed_range": row.get("seed_range"), "episodes_per_task": row.get("episodes_per_task"),
        "distill_status": row.get("distill_status"),
        "distill_iterations": row.get("distill_iterations"),
        **spread(s["success"] for s in seeds.values()),
        "seeds": {s: v["success"] for s, v in seeds.items()},
        "per_seed": seeds,
        "families": {f: spread(s["families"][f] for s in seeds.values()) for f in FAMILIES
                     if all(f in s["families"] for s in seeds.values())},
        "tasks": {t: spread(s["tasks"][t] for s in seeds.values()) for t in tasks},
        "train_seconds": train_seconds,
        "stages": stages,
        "end_to_end_seconds": (sum(v for v in stages.values())
                               if all(v is not None for v in stages.values()) else None),
        "episodes_jsonl": {s: os.path.join(directory, f"seed{s}/episodes.jsonl") for s in seeds},
    }
    return summary, per_seed_eps


def comparisons(rows, eps, reference="ftncfm_5", others=COMPARED):
    """The paired t-test over (training seed, task) success rates, McNemar's test over the paired
    evaluation episodes and the sign test over the per-seed successes of `reference` against each
    of `others`, on their common seeds."""
    tests = {}
    if reference not in rows:
        return tests
    for other in others:
        if other not in rows:
            continue
        common = sorted(set(rows[reference]["per_seed"]) & set(rows[other]["per_seed"]))
        a, b, pairs = [], [], []
        for seed in common:
            ra, rb = rows[reference]["per_seed"][seed]["tasks"], rows[other]["per_seed"][seed]["tasks"]
            for task in sorted(set(ra) & set(rb)):
                a.append(ra[task])
                b.append(rb[task])
            # A row kept without its episodes (a lab JSON of an earlier machine) has no pairs.
            ea, eb = eps.get(reference, {}).get(seed, {}), eps.get(other, {}).get(seed, {})
            pairs += [(ea[k], eb[k]) for k in sorted(set(ea) & set(eb))]
        if len(a) < 2:
            continue
        test = paired_t_test(a, b)
        # Per training seed: does the reference row win more seeds than it loses?
        seed_sign = sign_test([rows[reference]["per_seed"][s]["success"] for s in common],
                              [rows[other]["per_seed"][s]["success"] for s in common])
        test.update({"against": reference, "seeds": common, "seed_sign": seed_sign,
                     "mcnemar": mcnemar_exact(pairs) if pairs else None})
        tests[other] = test
    return tests


def full_row(path):
    full = load_json(path)
    if not full:
        return None
    per_seed = full.get("per_seed", {})
    return {
        "mean": full["mean"], "std": full["std"],
        "seeds": {s: v["success"] for s, v in per_seed.items()},
        "families": {f: spread(family_rates(v["tasks"])[f] for v in per_seed.values())
                     for f in FAMILIES} if per_seed else {},
        "train_seconds": full.get("train_seconds"),
        "train_steps": full.get("train_steps"),
        "episodes_per_task": full.get("episodes_per_task"),
        "dataset_id": full.get("dataset_id"), "commit": full.get("commit"),
        "source": "docs/results/full_data.json (make baseline, reporting range)",
        # Every episode, where the baseline's summary kept them (older ones did not).
        "per_seed": {s: {"outcomes": v["outcomes"]} for s, v in per_seed.items() if "outcomes" in v},
    }


def goals(full, rows, tests):
    out = {}
    if not full:
        return out

    def add(name, target, value, met, used):
        # incomplete_rows: rows of the goal that still lack reporting seeds (make tables resumes).
        out[name] = {"target": target, "value": value, "met": met,
                     "incomplete_rows": [r for r in used if rows[r].get("seeds_missing")]}

    if "ftncfm_5" in rows:
        v = rows["ftncfm_5"]["mean"] / full["mean"]
        add("ftncfm_5_vs_full", ">= 0.90", v, v >= 0.90, ["ftncfm_5"])
    if "ftncfm_1" in rows:
        v = rows["ftncfm_1"]["mean"] / full["mean"]
        add("ftncfm_1_vs_full", ">= 0.65", v, v >= 0.65, ["ftncfm_1"])
    for other in ("random_5", "topk_5"):
        if other in tests:
            margin = rows["ftncfm_5"]["mean"] - rows[other]["mean"]
            seed_std = max(rows["ftncfm_5"]["std"], rows[other]["std"])
            add(f"ftncfm_5_above_{other}", "difference > seed std and p < 0.05",
                {"difference": margin, "seed_std": seed_std, "p": tests[other]["p"]},
                margin > seed_std and tests[other]["p"] < 0.05, ["ftncfm_5", other])
    if "ftncfm_5" in rows and rows["ftncfm_5"]["end_to_end_seconds"] and full.get("train_seconds"):
        v = rows["ftncfm_5"]["end_to_end_seconds"] / full["train_seconds"]
        add("ftncfm_5_end_to_end_vs_full_train", "<= 0.20", v, v <= 0.20, ["ftncfm_5"])
    return out


def fmt(spread_value, digits=2):
    if not spread_value:
        return "-"
    return f"{spread_value['mean']:.{digits}f} ± {spread_value['std']:.{digits}f}"


def markdown(doc):
    rows, full, tests = doc["rows"], doc["full"], doc["ttests"]
    lines = [BEGIN, "", "## The tables (issue 14): does the coreset train a policy as well as all the data?", "",
             "Made by `make tables` (scripts/tables.sh; `PHASE=2` for the second phase), summarized by "
             "scripts/tables_report.py from the per-episode JSONL of every evaluation; the numbers are "
             "docs/results/tables.json. Reporting range: training seeds "
             f"{', '.join(doc['reporting_seeds'])}, evaluation seeds 2,000,000,000 + i, "
             f"{doc['episodes_per_task']} episodes per task; mean ± std over training seeds of the "
             "closed-loop success. Rows not yet run say so. The investigation of misses, with every "
             "attempt's numbers, is in docs/lab-log.md.", ""]
    lines += ["### Table 1: success by data ratio (paper Tables 1-3)", "",
              "| method | data ratio | reach | push | pick/place | overall | per seed |",
              "|---|---|---|---|---|---|---|"]
    if full:
        seeds = ", ".join(f"{v:.3f}" for v in full["seeds"].values())
        lines.append("| Full data (baseline of record) | 100 % | " +
                     " | ".join(fmt(full["families"].get(f)) for f in FAMILIES) +
                     f" | **{full['mean']:.3f} ± {full['std']:.3f}** | {seeds} |")
    for name in ("random_1", "random_5", "random_10", "topk_5", "ftncfm_1", "ftncfm_5", "ftncfm_10"):
        lines.append(row_line(name, rows.get(name)))
    lines += ["", "### Table 2: against the other data-centric choices, with total time (paper Table 4)", "",
              "Total time = every stage the row needs (guide, stage 1, stage 2, distillation or "
              "selection) plus the coreset training, wall seconds on this machine; full data = its "
              "training alone. " + doc["timing_conditions"], "",
              "| method | data ratio | total time (s) | of full training | success |", "|---|---|---|---|---|"]
    if full:
        lines.append(f"| Full data | 100 % | {full['train_seconds']:.0f} | 1.00 | {full['mean']:.3f} ± {full['std']:.3f} |")
    for name in ("random_5", "topk_5", "ftncfm_1", "ftncfm_5", "ftncfm_10"):
        r = rows.get(name)
        if not r:
            lines.append(f"| {ROW_LABELS[name]} (`{name}`) | {ratio_text(name)} | not run yet | | |")
            continue
        e2e = r["end_to_end_seconds"]
        frac = f"{e2e / full['train_seconds']:.2f}" if e2e and full else "-"
        lines.append(f"| {ROW_LABELS[name]} (`{name}`) | {ratio_text(name)} | "
                     f"{e2e:.0f} | {frac} | {r['mean']:.3f} ± {r['std']:.3f} |" if e2e else
                     f"| {ROW_LABELS[name]} (`{name}`) | {ratio_text(name)} | - | - | {r['mean']:.3f} ± {r['std']:.3f} |")
    lines += ["", "### Table 3: cost of each stage (paper Table 5), seconds", "",
              "| stage | 1 % | 5 % | 10 % |", "|---|---|---|---|"]
    for stage in STAGES:
        cells = []
        for name in ("ftncfm_1", "ftncfm_5", "ftncfm_10"):
            v = rows.get(name, {}).get("stages", {}).get(stage)
            cells.append(f"{v:.0f}" if v is not None else "-")
        lines.append(f"| {stage} | " + " | ".join(cells) + " |")
    cells = []
    for name in ("ftncfm_1", "ftncfm_5", "ftncfm_10"):
        v = rows.get(name, {}).get("end_to_end_seconds")
        cells.append(f"**{v:.0f}**" if v else "-")
    lines.append("| **total** | " + " | ".join(cells) + " |")
    if full:
        lines.append(f"| full-data training (for comparison) | {full['train_seconds']:.0f} | | |")
    lines += ["", "### Table 4: ablation at 5 % (paper Table 6)", "",
              "| variant | reach | push | pick/place | overall | per seed |", "|---|---|---|---|---|---|"]
    for name in ("ftncfm_5", "no_contrast_5", "random_weights_5", "uniform_ncfm_5"):
        lines.append(row_line(name, rows.get(name), with_ratio=False))
    lines += ["", "### The test fixed before any run: FT-NCFM 5 % against each other 5 % row", "",
              "Paired t-test over the (training seed, task) success rates; McNemar's exact test over the "
              "paired evaluation episodes (same training seed, task and evaluation seed). b: episodes "
              "only FT-NCFM solved, c: only the other.", "",
              "| against | pairs | mean difference | t | p | McNemar b / c | McNemar p |",
              "|---|---|---|---|---|---|---|"]
    for name in COMPARED:
        t = tests.get(name)
        if t:
            m = t["mcnemar"]
            lines.append(f"| `{name}` | {t['pairs']} | {t['mean_difference']:+.3f} | {t['t']:.2f} | "
                         f"{t['p']:.3g} | {m['b']} / {m['c']} | {m['p']:.3g} |")
        else:
            lines.append(f"| `{name}` | not run yet | | | | | |")
    lines += ["", "### The beta sweep (development seed 42, evaluation seeds 1,000,000,000 + i)", "",
              "| beta | overall | reach | push | pick/place |", "|---|---|---|---|---|"]
    for beta in BETAS:
        r = rows.get(f"beta_{beta}_5")
        if r:
            lines.append(f"| {beta} | {r['mean']:.3f} | " +
                         " | ".join(f"{r['families'][f]['mean']:.2f}" if f in r["families"] else "-"
                                    for f in FAMILIES) + " |")
        else:
            lines.append(f"| {beta} | not run yet | | | |")
    lines += ["", "### Goals", "", "| goal | target | measured | met |", "|---|---|---|---|"]
    for name, g in doc["goals"].items():
        value = g["value"]
        shown = (", ".join(f"{k} {v:.3g}" for k, v in value.items()) if isinstance(value, dict)
                 else f"{value:.3f}")
        met = "yes" if g["met"] else "**no**"
        if g.get("incomplete_rows"):
            met += f" (so far: {', '.join(g['incomplete_rows'])} not complete)"
        lines.append(f"| {name} | {g['target']} | {shown} | {met} |")
    images = doc.get("synthetic_images")
    if images:
        lines += ["", "### The synthetic images of `ftncfm_5`", "",
                  "![montage](images/coreset_montage_ftncfm_5.png)", "",
                  "Per family, over every coreset sample (`ftncfm_coreset_montage`): the mean absolute "
                  "pixel difference from the real sample it was initialised from, and the mean absolute "
                  "Laplacian (high-frequency content) of the synthetic images and of those real inits, "
                  "as fractions of the full intensity range (255 = 1).", "",
                  "| family | samples | drift from init | Laplacian, synthetic | Laplacian, real init | median nearest distance |",
                  "|---|---|---|---|---|---|"]
        for fam, f in images.get("families", {}).items():
            lines.append(f"| {fam} | {f['samples']} | {f.get('mean_abs_difference_from_init', 0):.3f} | "
                         f"{f.get('mean_abs_laplacian_synthetic', 0):.3f} | {f.get('mean_abs_laplacian_init', 0):.3f} | "
                         f"{f['median_nearest_distance']:.3f} |")
    lines += ["", "Plots (made by the same command): ![success by ratio](images/tables_success_by_ratio.png) "
              "![end-to-end time](images/tables_end_to_end.png) ![beta](images/tables_beta.png)", "", END]
    return "\n".join(lines) + "\n"


def ratio_text(name):
    return f"{int(name.rsplit('_', 1)[1])} %"


def row_line(name, r, with_ratio=True):
    label = f"{ROW_LABELS.get(name, name)} (`{name}`)"
    ratio = f" {ratio_text(name)} |" if with_ratio else ""
    if not r:
        return f"| {label} |{ratio} not run yet |" + " |" * 4
    seeds = ", ".join(f"{s}: {v:.3f}" for s, v in r["seeds"].items())
    if r.get("seeds_missing"):
        seeds += f"; not run yet: {', '.join(r['seeds_missing'])}"
    return (f"| {label} |{ratio} " + " | ".join(fmt(r["families"].get(f)) for f in FAMILIES) +
            f" | **{r['mean']:.3f} ± {r['std']:.3f}** | {seeds} |")


def write_markdown(path, text):
    try:
        with open(path) as f:
            current = f.read()
    except OSError:
        current = ""
    if BEGIN in current and END in current:
        head, rest = current.split(BEGIN, 1)
        tail = rest.split(END, 1)[1]
        updated = head + text.rstrip("\n") + tail
    else:
        updated = current.rstrip("\n") + "\n\n" + text
    with open(path, "w") as f:
        f.write(updated)


def plots(doc, images):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(images, exist_ok=True)
    rows, full = doc["rows"], doc["full"]

    fig, ax = plt.subplots(figsize=(6, 4))
    for method, label, marker in (("random", "random subset", "o"), ("ftncfm", "FT-NCFM", "s"),
                                  ("topk", "influence top-k", "^")):
        pts = sorted((rows[n]["ratio"] * 100, rows[n]["mean"], rows[n]["std"]) for n in rows
                     if rows[n]["method"] == method and not n.startswith(("beta_", "no_contrast")))
        if pts:
            x, y, e = zip(*pts)
            ax.errorbar(x, y, yerr=e, marker=marker, capsize=3, label=label)
    if full:
        ax.axhline(full["mean"], color="k", ls="--", label=f"full data {full['mean']:.2f}")
        ax.axhspan(full["mean"] - full["std"], full["mean"] + full["std"], color="k", alpha=0.08)
    ax.set_xscale("log")
    ax.set_xticks([1, 5, 10])
    ax.set_xticklabels(["1 %", "5 %", "10 %"])
    ax.set_xlabel("data ratio")
    ax.set_ylabel("closed-loop success (mean ± std over seeds)")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=8)
    ax.set_title("Success against data ratio (reporting range)")
    fig.tight_layout()
    fig.savefig(os.path.join(images, "tables_success_by_ratio.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    names = [n for n in ("random_5", "topk_5", "no_contrast_5", "ftncfm_1", "ftncfm_5", "ftncfm_10")
             if n in rows and rows[n]["end_to_end_seconds"]]
    labels = (["full data"] if full else []) + names
    bottoms = [0.0] * len(labels)
    if full:
        ax.bar(0, full["train_seconds"], color="0.5", label="full-data training")
    for stage in STAGES:
        heights = ([0.0] if full else []) + [rows[n]["stages"].get(stage) or 0.0 for n in names]
        ax.bar(range(len(labels)), heights, bottom=bottoms, label=stage)
        bottoms = [b + h for b, h in zip(bottoms, heights)]
    if full:
        ax.axhline(0.2 * full["train_seconds"], color="r", ls=":", label="20 % of full training")
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=20, fontsize=8)
    ax.set_ylabel("wall seconds")
    ax.set_title("End-to-end time by stage")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(images, "tables_end_to_end.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    pts = [(float(b), rows[f"beta_{b}_5"]["mean"]) for b in BETAS if f"beta_{b}_5" in rows]
    if pts:
        x, y = zip(*pts)
        ax.plot(x, y, marker="o")
    ax.set_xlabel("beta (refinement sharpness)")
    ax.set_ylabel("success (development seed 42)")
    ax.set_ylim(0, 1)
    ax.set_title("FT-NCFM 5 %: the beta sweep" + ("" if pts else " (not run yet)"))
    fig.tight_layout()
    fig.savefig(os.path.join(images, "tables_beta.png"), dpi=110)
    plt.close(fig)


def stage_seconds_of(args):
    """The wall seconds of the shared inputs: a distill.launch run's stage records, or the tables'
    own guide, stage 1 and stage 2 (scripts/pipeline_inputs.sh)."""
    if args.stages_dir:
        return {stage: (load_json(os.path.join(args.stages_dir, f"{stage}.json"), {}) or {}).get("seconds")
                for stage in ("guide", "influence", "counterexamples")}
    return {
        "guide": (load_json(os.path.join(args.guide_dir, "result.json"), {}) or {}).get("seconds"),
        "influence": (load_json(args.influence, {}) or {}).get("seconds"),
        "counterexamples": (load_json(os.path.join(args.stage2_dir, "bench.json"), {}) or {}).get("seconds"),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    for name in ("--tables-dir", "--full", "--json", "--markdown", "--images", "--commit",
                 "--guide-dir", "--influence", "--stage2-dir"):
        parser.add_argument(name, required=True)
    parser.add_argument("--stages-dir", help="stage records of the distill.launch run whose guide "
                        "and stages 1-2 the rows used (their seconds)")
    parser.add_argument("--allow-dropping-rows", action="store_true",
                        help="write even when rows of the existing --json have no units here")
    args = parser.parse_args()

    stage_seconds = stage_seconds_of(args)
    rows, eps = {}, {}
    order = list(ROW_LABELS) + [f"beta_{b}_5" for b in BETAS]
    present = sorted(os.listdir(args.tables_dir)) if os.path.isdir(args.tables_dir) else []
    for name in order + [n for n in present if n not in order]:
        directory = os.path.join(args.tables_dir, name)
        if os.path.isdir(directory):
            summary, per_seed_eps = summarize_row(name, directory, stage_seconds)
            if summary:
                rows[name] = summary
                eps[name] = per_seed_eps
    # A tables folder that lacks rows the existing JSON has (another machine made them, their
    # per-episode files are not here) would silently drop them from the tables of record.
    previous = (load_json(args.json, {}) or {}).get("rows", {})
    dropped = sorted(set(previous) - set(rows))
    if dropped and not args.allow_dropping_rows:
        sys.exit(f"tables_report: {args.json} has rows {', '.join(dropped)} that {args.tables_dir} "
                 "has no units of (their per-episode files are not on this machine): nothing "
                 "written. Run those rows here (make tables PHASE=...), or pass "
                 "--allow-dropping-rows to write the tables without them.")
    full = full_row(args.full)
    tests = comparisons(rows, eps)
    reporting = sorted({s for r in rows.values() if r["seed_range"] == "reporting" for s in r["seeds"]})
    # A row still running (make tables resumes it) is reported with the seeds it has, and says
    # which it lacks, so a partial mean is never read as the row's.
    for r in rows.values():
        r["seeds_missing"] = ([s for s in reporting if s not in r["seeds"]]
                              if r["seed_range"] == "reporting" else [])
    doc = {
        "full": full, "rows": rows, "ttests": tests,
        "goals": goals(full, rows, tests),
        "stage_seconds": stage_seconds,
        "reporting_seeds": reporting or ["101", "202", "303"],
        "episodes_per_task": next((r["episodes_per_task"] for r in rows.values()
                                   if r["seed_range"] == "reporting"), 30),
        "timing_conditions": ("Coreset trainings ran two at a time on the 2-core machine (one torch "
                              "thread each), the full-data trainings of record three at a time; guide "
                              "and stages 1-2 ran once " +
                              ("in distill.launch, as its defaults run them, " if args.stages_dir
                               else "with 2 threads ") +
                              "and are shared by every row "
                              "that needs them (their seconds are counted in each such row)."),
        "inputs": {"guide": args.guide_dir, "influence": args.influence, "stage2": args.stage2_dir,
                   "stages": args.stages_dir,
                   "dataset_id": (load_json(args.influence, {}) or {}).get("dataset_id")},
        "synthetic_images": load_json(os.path.join(args.tables_dir, "ftncfm_5", "montage.json")),
        "command": "make tables (scripts/tables.sh)",
        "commit": args.commit,
    }
    os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
    with open(args.json + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(args.json + ".tmp", args.json)
    write_markdown(args.markdown, markdown(doc))
    plots(doc, args.images)
    print(json.dumps({"json": args.json, "rows": {n: round(r["mean"], 3) for n, r in rows.items()},
                      "ttests": {n: round(t["p"], 4) for n, t in tests.items()}}))


if __name__ == "__main__":
    main()
