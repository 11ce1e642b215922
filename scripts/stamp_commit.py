#!/usr/bin/env python3
"""Adds what produced a results JSON to it: the source tree's commit and the command.

A C++ bench knows its sizes and settings, not the checkout it was built from. Usage:
    stamp_commit.py RESULTS.json "COMMAND" [REPO_DIR]
Rewrites the file atomically (a temporary beside it, then rename)."""
import json
import os
import subprocess
import sys


def stamp(path, command, repo="."):
    commit = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], check=True,
                            capture_output=True, text=True).stdout.strip()
    # The results file itself is not the source tree: rewriting a tracked one must not mark the
    # commit dirty.
    results = os.path.relpath(os.path.abspath(path), os.path.abspath(repo))
    dirty = subprocess.run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no",
                            "--", ".", ":(exclude)" + results],
                           check=True, capture_output=True, text=True).stdout.strip()
    with open(path) as f:
        result = json.load(f)
    result["commit"] = commit + ("-dirty" if dirty else "")
    result["command"] = command
    with open(path + ".tmp", "w") as f:
        json.dump(result, f, indent=2)
    os.replace(path + ".tmp", path)
    return result["commit"]


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit("usage: stamp_commit.py RESULTS.json COMMAND [REPO_DIR]")
    stamp(*sys.argv[1:])
