#!/usr/bin/env python3
"""Checks the workspace's package layering: every ftncfm package depends only on packages above it
in LAYERS (docs/architecture.md), so the graph has no cycle and no edge points up.

Usage: check_package_layers.py SRC_DIR [JUNIT_XML]
Reads every SRC_DIR/*/package.xml (depend, build_depend, build_export_depend, exec_depend,
test_depend). Prints each violation and exits 1 if there is any; writes a JUnit result if asked.
"""
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import write_result  # noqa: E402

LAYERS = [
    "ftncfm_msgs",
    "ftncfm_core",
    "ftncfm_ros",
    "ftncfm_ingest",
    "ftncfm_models",
    "ftncfm_influence",
    "ftncfm_sim",
    "ftncfm_contrast",
    "ftncfm_distill",
    "ftncfm_bringup",
]
DEPEND_TAGS = ("depend", "build_depend", "build_export_depend", "exec_depend", "test_depend")


def package_dependencies(package_xml):
    root = ET.parse(package_xml).getroot()
    name = root.findtext("name").strip()
    deps = {e.text.strip() for tag in DEPEND_TAGS for e in root.findall(tag) if e.text}
    return name, deps


def violations(src_dir):
    problems = []
    found = {}
    for entry in sorted(os.listdir(src_dir)):
        path = os.path.join(src_dir, entry, "package.xml")
        if os.path.isfile(path):
            name, deps = package_dependencies(path)
            found[name] = deps
    for name in found:
        if name.startswith("ftncfm_") and name not in LAYERS:
            problems.append(f"{name}: not in the layer list (scripts/check_package_layers.py)")
    for name, deps in sorted(found.items()):
        if name not in LAYERS:
            continue
        level = LAYERS.index(name)
        for dep in sorted(deps):
            if not dep.startswith("ftncfm_"):
                continue
            if dep not in LAYERS:
                problems.append(f"{name} -> {dep}: unknown ftncfm package")
            elif LAYERS.index(dep) >= level:
                problems.append(f"{name} -> {dep}: points up or sideways ({dep} is layer "
                                f"{LAYERS.index(dep)}, {name} is layer {level})")
    missing = [p for p in LAYERS if p not in found]
    for name in missing:
        problems.append(f"{name}: listed as a layer but has no package.xml under {src_dir}")
    return found, problems


def self_test():
    """The check itself can fail: a made-up tree with an upward edge and a cycle is caught."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        for name, deps in (("ftncfm_core", ["ftncfm_models"]), ("ftncfm_models", ["ftncfm_core"])):
            os.makedirs(os.path.join(tmp, name))
            with open(os.path.join(tmp, name, "package.xml"), "w") as out:
                out.write("<package format=\"3\"><name>%s</name>%s</package>" % (
                    name, "".join("<depend>%s</depend>" % d for d in deps)))
        _, problems = violations(tmp)
    return [p for p in problems if "points up" in p] == [
        "ftncfm_core -> ftncfm_models: points up or sideways (ftncfm_models is layer 4, "
        "ftncfm_core is layer 1)"]


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    found, problems = violations(argv[1])
    if not self_test():
        problems.append("self-test: an upward edge in a made-up tree was not reported")
    for p in problems:
        print("layering: " + p)
    if not problems:
        print(f"layering: {len(found)} packages, every ftncfm dependency points down")
    if len(argv) > 2:
        write_result(argv[2], "package_layers", "ftncfm_bringup.package_layers", "no_upward_edges",
                     problems)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
