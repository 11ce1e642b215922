#!/usr/bin/env python3
"""Runs a network-namespace test script (ftncfm_influence/test/two_hosts_netns.sh,
ftncfm_bringup/test/machines_netns.sh) as a suite test and writes its JUnit result.

Such a script needs root, `ip netns` and `unshare --mount`, names its namespaces TAG<pid>a and
TAG<pid>b and its veth pair TAG<pid>va / vb, where <pid> is its shell's PID. Where root, netns,
mount namespaces or a required program (--needs, e.g. /usr/sbin/sshd) are missing, the result
says SKIPPED with the reason (never a silent pass). The script runs under a time limit; whatever
way it ends, its namespaces are removed here too, and those of earlier runs whose process is gone
(killed outright) are removed first.

Usage: run_netns_test.py --script SH --tag TAG --name SUITE.CASE [--needs PROGRAM]...
                         RESULT_XML DEVEL_DIR [TIMEOUT_SECONDS]
"""
import argparse
import os
import re
import signal
import subprocess
import time
import xml.sax.saxutils as xml


def quiet(*cmd):
    try:
        return subprocess.run(cmd, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL).returncode == 0
    except FileNotFoundError:  # no iproute2 / util-linux
        return False


def pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_namespaces(tag):
    for ns in (tag + "a", tag + "b"):
        quiet("ip", "netns", "del", ns)
    quiet("ip", "link", "del", tag + "va")  # only left in the root namespace by a very early death


def remove_stale_namespaces(tag):
    pattern = re.compile(r"^(%s(\d+))[ab]$" % re.escape(tag))
    listing = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    for line in listing.splitlines():  # lines look like "ftmach123a (id: 4)"
        match = pattern.match(line.split(" ")[0]) if line else None
        if match and not pid_alive(int(match.group(2))):
            remove_namespaces(match.group(1))


def skip_reason(needs):
    if os.geteuid() != 0:
        return "needs root (ip netns, mount); running as uid %d" % os.geteuid()
    probe = "ftncfmprobe%d" % os.getpid()
    if not quiet("ip", "netns", "add", probe):
        return "`ip netns add` does not work here (no CAP_SYS_ADMIN or no iproute2)"
    quiet("ip", "netns", "del", probe)
    if not quiet("unshare", "--mount", "--propagation", "private", "true"):
        return "`unshare --mount` does not work here"
    for program in needs:
        if not os.access(program, os.X_OK):
            return "%s is not installed (scripts/debian-packages.txt; make setup)" % program
    return None


def write_result(path, suite, case, seconds, status, text):
    body = ""
    if status == "skipped":
        body = '<skipped message=%s/>' % xml.quoteattr(text)
    elif status == "failed":
        body = '<failure message="%s failed">%s</failure>' % (case, xml.escape(text))
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           '<testsuite name="%s" tests="1" failures="%d" errors="0" skipped="%d" time="%.3f">'
           % (suite, status == "failed", status == "skipped", seconds),
           '  <testcase classname="%s" name="%s" time="%.3f">%s</testcase>'
           % (suite, case, seconds, body)]
    if status != "skipped":
        out.append("  <system-out>%s</system-out>" % xml.escape(text))
    out.append("</testsuite>")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def run(script, tag, devel, timeout):
    # ROS_HOSTNAME (make test sets localhost) would override the namespaces' ROS_IP.
    env = {k: v for k, v in os.environ.items() if k not in ("ROS_HOSTNAME", "ROS_IP")}
    child = subprocess.Popen(["bash", script, devel], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, env=env,
                             start_new_session=True)
    try:
        output, _ = child.communicate(timeout=timeout)
        rc = child.returncode
    except subprocess.TimeoutExpired:
        # TERM first: the script's trap stops its nodes and deletes its namespaces.
        os.killpg(child.pid, signal.SIGTERM)
        try:
            output, _ = child.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            output, _ = child.communicate()
        output += "\nTIMEOUT: killed after %d s" % timeout
        rc = 124
    finally:
        remove_namespaces("%s%d" % (tag, child.pid))  # the script's TAG is TAG$$
    return rc, output


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--script", required=True)
    parser.add_argument("--tag", required=True, help="namespace prefix the script puts before its PID")
    parser.add_argument("--name", required=True, help="SUITE.CASE of the JUnit result")
    parser.add_argument("--needs", action="append", default=[], help="a program the script runs")
    parser.add_argument("result")
    parser.add_argument("devel")
    parser.add_argument("timeout", nargs="?", type=int, default=120)
    args = parser.parse_args()
    suite, _, case = args.name.rpartition(".")
    if not suite or not case:
        parser.error("--name must be SUITE.CASE, got '%s'" % args.name)
    reason = skip_reason(args.needs)
    if reason:
        print("%s: SKIPPED: %s" % (case, reason))
        write_result(args.result, suite, case, 0.0, "skipped", reason)
        return 0
    remove_stale_namespaces(args.tag)
    start = time.monotonic()
    rc, output = run(os.path.abspath(args.script), args.tag, os.path.abspath(args.devel), args.timeout)
    seconds = time.monotonic() - start
    print(output)
    status = "passed" if rc == 0 else "failed"
    write_result(args.result, suite, case, seconds, status,
                 output if rc == 0 else "exit %d\n%s" % (rc, output))
    print("%s: %s (%.1f s)" % (case, status.upper(), seconds))
    return rc


if __name__ == "__main__":
    raise SystemExit(main())
