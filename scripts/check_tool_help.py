#!/usr/bin/env python3
"""Checks that every tool the workspace builds answers --help with its usage and changes nothing
(issue 16): exit status 0, a non-empty stdout (the usage), and no file created, changed or
removed in its working directory, TMPDIR or HOME (each a fresh temporary folder; the working
directory holds the docs/results, docs/images and data folders tools write to by default).

Tools are the executables in DEVEL_LIB/<package>/ except tests (test_*), shared libraries and
nodes: nodes (the mains in src/*/src/nodes/, named without "_main", and rospy scripts) take ROS
parameters, not flags.

Usage: check_tool_help.py DEVEL_LIB SRC_DIR [JUNIT_XML]
Prints each problem and exits 1 if there is any, or if no tool was found.
"""
import glob
import hashlib
import os
import re
import stat
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import write_result  # noqa: E402

# Seconds one --help may take (loading LibTorch and MuJoCo takes about one); a tool that instead
# starts its real work is stopped here and reported.
TIMEOUT_S = 60
# Tools known not to comply yet, each with why: reported, not failed; passing again fails, so the
# entry is removed once the tool is fixed.
PENDING = {}


def node_names(src_dir):
    names = set()
    for path in glob.glob(os.path.join(src_dir, "*", "src", "nodes", "*.cpp")):
        name = os.path.splitext(os.path.basename(path))[0]
        names.add(name[:-len("_main")] if name.endswith("_main") else name)
    return names


def is_rospy_script(path):
    """A Python ROS node; catkin's devel space holds a relay that names the source file."""
    try:
        with open(path, "rb") as f:
            head = f.read(4096)
        relay = re.search(rb"^python_script = '([^']+)'$", head, re.MULTILINE)
        if relay:
            with open(relay.group(1).decode(), "rb") as f:
                head = f.read(4096)
    except OSError:
        return False
    return head.startswith(b"#!") and b"import rospy" in head


def find_tools(devel_lib, src_dir):
    nodes = node_names(src_dir)
    tools = []
    for package_dir in sorted(glob.glob(os.path.join(os.path.abspath(devel_lib), "*", ""))):
        for name in sorted(os.listdir(package_dir)):
            path = os.path.join(package_dir, name)
            mode = os.stat(path).st_mode
            if not stat.S_ISREG(mode) or not mode & stat.S_IXUSR:
                continue
            if name.startswith("test_") or ".so" in name or name in nodes:
                continue
            if is_rospy_script(path):
                continue
            tools.append(path)
    return tools


def snapshot(root):
    """Every file and folder under root: relative path -> (kind, size, mtime, content digest)."""
    state = {}
    for folder, dirs, files in os.walk(root):
        for name in dirs + files:
            path = os.path.join(folder, name)
            st = os.lstat(path)
            digest = ""
            if stat.S_ISREG(st.st_mode):
                with open(path, "rb") as f:
                    digest = hashlib.sha1(f.read()).hexdigest()
            state[os.path.relpath(path, root)] = (stat.S_IFMT(st.st_mode), st.st_size,
                                                  st.st_mtime_ns, digest)
    return state


def help_problems(tool):
    """What is wrong with `tool --help`, as lines naming the tool; empty if nothing."""
    name = os.path.basename(tool)
    with tempfile.TemporaryDirectory(prefix="ftncfm_tool_help_") as root:
        work, tmp, home = (os.path.join(root, d) for d in ("work", "tmp", "home"))
        for d in ("docs/results", "docs/images", "data"):
            os.makedirs(os.path.join(work, d))
        os.makedirs(tmp)
        os.makedirs(home)
        with open(os.path.join(work, "docs/results/existing.json"), "w") as f:
            f.write("{}\n")
        before = snapshot(root)
        env = dict(os.environ, TMPDIR=tmp, HOME=home, ROS_HOME=os.path.join(home, ".ros"))
        try:
            run = subprocess.run([tool, "--help"], cwd=work, env=env, stdin=subprocess.DEVNULL,
                                 capture_output=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return [f"{name} --help: still running after {TIMEOUT_S} s (does its real work?)"]
        after = snapshot(root)
    problems = []
    if run.returncode != 0:
        problems.append(f"{name} --help: exit status {run.returncode} (stderr: "
                        f"{run.stderr.decode(errors='replace').strip()[:200]!r})")
    out = run.stdout.decode(errors="replace")
    if not out.strip():
        problems.append(f"{name} --help: nothing on stdout (the usage belongs there)")
    created = sorted(set(after) - set(before))
    removed = sorted(set(before) - set(after))
    changed = sorted(p for p in set(before) & set(after)
                     if before[p] != after[p] and before[p][0] != stat.S_IFDIR)
    for label, paths in (("created", created), ("removed", removed), ("changed", changed)):
        if paths:
            problems.append(f"{name} --help: {label} {', '.join(paths[:5])}")
    return problems


def self_test():
    """The check can fail: a fake tool that writes a file, one that fails and one without usage
    are each reported, and a well-behaved fake passes."""
    fakes = {
        "good": 'echo "usage: good [--x]"',
        "writes": 'echo "usage: writes"; echo 1 > docs/results/existing.json',
        "creates": 'echo "usage: creates"; touch "$TMPDIR/bag"',
        "fails": 'echo "usage: fails"; exit 2',
        "silent": 'echo "running the bench" >&2',
    }
    with tempfile.TemporaryDirectory(prefix="ftncfm_tool_help_self_") as d:
        verdicts = {}
        for name, body in fakes.items():
            path = os.path.join(d, name)
            with open(path, "w") as f:
                f.write("#!/bin/sh\n" + body + "\n")
            os.chmod(path, 0o755)
            verdicts[name] = bool(help_problems(path))
    return verdicts == {"good": False, "writes": True, "creates": True, "fails": True,
                        "silent": True}


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 and argv[1] in ("-h", "--help") else 2
    tools = find_tools(argv[1], argv[2])
    problems = [] if tools else [f"no tool found in {argv[1]} (wrong devel lib folder?)"]
    passed = []
    for tool in tools:
        name = os.path.basename(tool)
        found = help_problems(tool)
        if name in PENDING:
            if found:
                print(f"tool_help: pending, not failed: {found[0]} ({PENDING[name]})")
            else:
                problems.append(f"{name} now passes: remove it from PENDING")
            continue
        problems += found
        if not found:
            passed.append(name)
    if not self_test():
        problems.append("self-test: a made-up misbehaving tool was not reported")
    for p in problems:
        print("tool_help: " + p)
    print(f"tool_help: {len(passed)} of {len(tools)} tools answer --help and change nothing: "
          + " ".join(passed))
    if len(argv) > 3:
        write_result(argv[3], "tool_help", "ftncfm_bringup.tool_help", "every_tool_answers_help",
                     problems)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
