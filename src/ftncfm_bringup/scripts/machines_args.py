#!/usr/bin/env python3
"""Turns a machines YAML (config/machines.yaml) into the roslaunch args of launch/machines.launch.

  roslaunch ftncfm_bringup machines.launch $(rosrun ftncfm_bringup machines_args.py my_machines.yaml)

Every key must be an arg of machines.launch (a misspelt key is an error, not a silently ignored
setting); values may not hold whitespace, since the shell splits the output into words.

  machines_args.py --check [YAML]

exits 1 unless YAML (default: the example config/machines.yaml) sets every arg of machines.launch
to exactly its default, so the example and the launch cannot drift apart.
"""
import os
import sys
import xml.etree.ElementTree as ElementTree

import yaml



def package_dir():
    """The source folder (scripts/..) or, installed into lib/, the package's share folder."""
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if os.path.isfile(os.path.join(here, "launch", "machines.launch")):
        return here
    import rospkg
    return rospkg.RosPack().get_path("ftncfm_bringup")


PACKAGE_DIR = package_dir()
LAUNCH = os.path.join(PACKAGE_DIR, "launch", "machines.launch")
EXAMPLE = os.path.join(PACKAGE_DIR, "config", "machines.yaml")


def launch_defaults(launch_path):
    """The settable args of the launch (those with a default) and their defaults, in order."""
    root = ElementTree.parse(launch_path).getroot()
    return {a.get("name"): a.get("default") for a in root.findall("arg") if a.get("default") is not None}


def as_launch_text(value):
    if isinstance(value, bool):  # roslaunch reads true / false
        return "true" if value else "false"
    return "" if value is None else str(value)


def read_machines(yaml_path, defaults):
    with open(yaml_path) as f:
        settings = yaml.safe_load(f) or {}
    if not isinstance(settings, dict):
        raise ValueError("%s: expected a mapping of machines.launch args, got %s"
                         % (yaml_path, type(settings).__name__))
    values = {}
    for key, value in settings.items():
        if key not in defaults:
            raise ValueError("%s: '%s' is not an arg of %s (known: %s)"
                             % (yaml_path, key, LAUNCH, ", ".join(defaults)))
        if isinstance(value, (dict, list)):
            raise ValueError("%s: '%s' must be a single value" % (yaml_path, key))
        text = as_launch_text(value)
        if any(c.isspace() for c in text):
            raise ValueError("%s: the value of '%s' holds whitespace: '%s'" % (yaml_path, key, text))
        values[key] = text
    return values


def check(yaml_path, defaults):
    values = read_machines(yaml_path, defaults)
    problems = ["%s is missing from %s" % (k, yaml_path) for k in defaults if k not in values]
    problems += ["%s: %s sets '%s', the launch's default is '%s'" % (k, yaml_path, values[k], defaults[k])
                 for k in values if values[k] != defaults[k]]
    return problems


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    defaults = launch_defaults(LAUNCH)
    try:
        if argv[1] == "--check":
            problems = check(argv[2] if len(argv) > 2 else EXAMPLE, defaults)
            for p in problems:
                print("machines_args.py --check: " + p, file=sys.stderr)
            return 1 if problems else 0
        values = read_machines(argv[1], defaults)
    except (OSError, ValueError, yaml.YAMLError) as e:
        print("machines_args.py: %s" % e, file=sys.stderr)
        return 1
    print(" ".join("%s:=%s" % (k, v) for k, v in values.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
