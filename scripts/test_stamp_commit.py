#!/usr/bin/env python3
"""Checks scripts/stamp_commit.py in a scratch git repository: the JSON keeps its keys and gains
the HEAD commit and the command; a tracked file changed since HEAD marks the commit "-dirty",
the results file itself does not;
no temporary is left beside the file.
Usage: test_stamp_commit.py [JUNIT_XML]"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from stamp_commit import stamp  # noqa: E402


def git(repo, *args):
    return subprocess.run(["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@t", *args],
                          check=True, capture_output=True, text=True).stdout.strip()


def problems():
    found = []
    with tempfile.TemporaryDirectory() as repo:
        git(repo, "init", "-q")
        tracked = os.path.join(repo, "source.txt")
        open(tracked, "w").write("a\n")
        git(repo, "add", "source.txt")
        git(repo, "commit", "-q", "-m", "one")
        head = git(repo, "rev-parse", "HEAD")
        results = os.path.join(repo, "bench.json")
        json.dump({"seconds": 1.5}, open(results, "w"))
        stamp(results, "make bench", repo)
        got = json.load(open(results))
        if got != {"seconds": 1.5, "commit": head, "command": "make bench"}:
            found.append(f"clean tree: {got}")
        if os.path.exists(results + ".tmp"):
            found.append("the temporary was left beside the file")
        # A tracked results file rewritten by its bench is not a change of the source tree.
        git(repo, "add", "bench.json")
        git(repo, "commit", "-q", "-m", "results")
        head = git(repo, "rev-parse", "HEAD")
        json.dump({"seconds": 2.5}, open(results, "w"))
        stamp(results, "make bench", repo)
        if json.load(open(results)).get("commit") != head:
            found.append("a rewritten tracked results file marked the commit dirty")
        open(tracked, "w").write("b\n")
        stamp(results, "again", repo)
        got = json.load(open(results))
        if got.get("commit") != head + "-dirty" or got.get("command") != "again":
            found.append(f"changed tracked file: {got}")
    return found


if __name__ == "__main__":
    sys.exit(report_check("speed", "stamp_commit", problems(),
                          sys.argv[1] if len(sys.argv) > 1 else None))
