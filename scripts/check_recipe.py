#!/usr/bin/env python3
"""Checks that the training node's YAML defaults equal the recipe of record (issue 10): every
training parameter in docs/results/full_data.json "recipe" that config/train.yaml sets must have
the same value there, so a coreset trained through the node uses the baseline's recipe. The
scripts' recipe (scripts/train_recipe.sh, the flags the baseline, the coreset rows and the lab's
screens train with) must equal it too, flag by flag.

Usage: check_recipe.py FULL_DATA_JSON TRAIN_YAML [JUNIT_XML]
Prints each difference and exits 1 if there is any (or if the results file has no recipe).
"""
import json
import os
import subprocess
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import write_result  # noqa: E402

# Run settings of the study, not of the recipe: the node's own (threads) may differ.
NOT_RECIPE = {"threads", "budget_steps"}


def differences(recipe, node_defaults):
    problems = []
    if not recipe:
        return ["the results file has no recipe (rerun make baseline)"]
    for name, value in sorted(recipe.items()):
        if name in NOT_RECIPE or name == "model":
            continue
        if name not in node_defaults:
            problems.append(f"{name}: in the recipe ({value}) but not set in train.yaml")
        elif float(node_defaults[name]) != float(value):
            problems.append(f"{name}: train.yaml says {node_defaults[name]}, the recipe {value}")
    for name, value in sorted(recipe.get("model", {}).items()):
        # Model fields the YAML leaves unset are ModelConfig's defaults; only set ones compare.
        if name in node_defaults and node_defaults[name] != value:
            problems.append(f"model {name}: train.yaml says {node_defaults[name]}, the recipe {value}")
    return problems


def script_recipe():
    """{parameter: value} of scripts/train_recipe.sh's flags with no variable overriding them."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "train_recipe.sh")
    flags = subprocess.run(
        ["bash", "-c", f'source "{script}" && recipe_args && printf "%s\\n" "${{RECIPE_ARGS[@]}}"'],
        env={"PATH": os.environ.get("PATH", "/usr/bin:/bin")}, capture_output=True, text=True,
        check=True).stdout.split()
    return {flags[i].lstrip("-").replace("-", "_"): flags[i + 1] for i in range(0, len(flags), 2)}


def script_differences(recipe, script):
    if not recipe:
        return []
    return [f"{name}: scripts/train_recipe.sh says {value}, the recipe {recipe.get(name)}"
            for name, value in sorted(script.items())
            if name not in recipe or float(value) != float(recipe[name])]


def self_test():
    """The check can fail: a changed learning rate and a missing parameter are reported."""
    recipe = {"lr": 5e-4, "patience": 20, "threads": 1, "model": {"d_model": 64}}
    found = differences(recipe, {"lr": 1e-4, "d_model": 32})
    scripted = script_differences(recipe, {"lr": "5e-4", "patience": "25", "batch": "64"})
    return (len(found) == 3 and found[0].startswith("lr:") and found[1].startswith("patience:")
            and found[2].startswith("model d_model:") and not differences(recipe, {
                "lr": 0.0005, "patience": 20}) and len(scripted) == 2
            and scripted[0].startswith("batch:") and scripted[1].startswith("patience:"))


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 and argv[1] in ("-h", "--help") else 2
    with open(argv[1]) as f:
        recipe = json.load(f).get("recipe")
    with open(argv[2]) as f:
        node_defaults = yaml.safe_load(f)
    problems = differences(recipe, node_defaults)
    script = script_recipe()
    problems += script_differences(recipe, script)
    if not self_test():
        problems.append("self-test: a made-up difference was not reported")
    for p in problems:
        print("recipe: " + p)
    if not problems:
        compared = [n for n in recipe if n not in NOT_RECIPE and n != "model"]
        print(f"recipe: train.yaml sets the {len(compared)} training parameters of the recipe "
              f"of record alike; scripts/train_recipe.sh its {len(script)} flags")
    if len(argv) > 3:
        write_result(argv[3], "recipe", "ftncfm_bringup.recipe", "node_defaults_equal_recipe",
                     problems)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
