#!/usr/bin/env python3
"""Checks that config/machines.yaml, the example users copy, sets every arg of machines.launch to
its default (machines_args.py --check), and that the check reports a changed, a missing and an
unknown key (so it can fail).

Usage: check_machines_yaml.py [JUNIT_XML]
"""
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "scripts"))
import machines_args  # noqa: E402
from junit import write_result  # noqa: E402


def self_test(defaults):
    """A copy with worker_address changed and threads left out gives two problems, a misspelt key an error."""
    text = "".join("%s: '%s'\n" % (k, "10.9.9.9" if k == "worker_address" else v)
                   for k, v in defaults.items() if k != "threads")
    with tempfile.TemporaryDirectory() as tmp:
        changed = os.path.join(tmp, "changed.yaml")
        with open(changed, "w") as f:
            f.write(text)
        found = machines_args.check(changed, defaults)
        misspelt = os.path.join(tmp, "misspelt.yaml")
        with open(misspelt, "w") as f:
            f.write("worker_adress: 10.9.9.9\n")
        try:
            machines_args.read_machines(misspelt, defaults)
            refused = False
        except ValueError:
            refused = True
    return (len(found) == 2 and any(p.startswith("threads is missing") for p in found)
            and any(p.startswith("worker_address:") for p in found) and refused)


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    defaults = machines_args.launch_defaults(machines_args.LAUNCH)
    problems = machines_args.check(machines_args.EXAMPLE, defaults)
    if not self_test(defaults):
        problems.append("self-test: a made-up difference or a misspelt key was not reported")
    for p in problems:
        print("machines: " + p)
    if not problems:
        print("machines: config/machines.yaml sets the %d args of machines.launch to their defaults"
              % len(defaults))
    if len(argv) > 1:
        write_result(argv[1], "machines", "ftncfm_bringup.machines", "example_yaml_equals_launch_defaults",
                     problems)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
