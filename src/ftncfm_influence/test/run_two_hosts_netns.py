#!/usr/bin/env python3
"""Runs two_hosts_netns.sh as a suite test and writes its JUnit result.

The script needs root, `ip netns` and `unshare --mount`. Where any of them is missing the result
says SKIPPED with the reason (never a silent pass). The script runs under a time limit; whatever
way it ends, its namespaces and veth pair are removed here too (they are named after its PID), and
namespaces left by an earlier run that was killed outright are removed first.

Usage: run_two_hosts_netns.py RESULT_XML DEVEL_DIR [TIMEOUT_SECONDS]
"""
import os
import re
import signal
import subprocess
import sys
import time
import xml.sax.saxutils as xml

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "two_hosts_netns.sh")
NAMESPACE = re.compile(r"^(ftncfm(\d+))[ab]$")
CLASS_NAME = "ftncfm_influence.two_hosts_netns"
CASE_NAME = "worker_in_other_namespace_fetches_over_ros"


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


def remove_stale_namespaces():
    listing = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    # Lines look like "ftncfm123a (id: 4)".
    for line in listing.splitlines():
        match = NAMESPACE.match(line.split(" ")[0]) if line else None
        if match and not pid_alive(int(match.group(2))):
            remove_namespaces(match.group(1))


def skip_reason():
    if os.geteuid() != 0:
        return "needs root (ip netns, mount); running as uid %d" % os.geteuid()
    probe = "ftncfmprobe%d" % os.getpid()
    if not quiet("ip", "netns", "add", probe):
        return "`ip netns add` does not work here (no CAP_SYS_ADMIN or no iproute2)"
    quiet("ip", "netns", "del", probe)
    if not quiet("unshare", "--mount", "--propagation", "private", "true"):
        return "`unshare --mount` does not work here"
    return None


def write_result(path, seconds, status, text):
    body = ""
    if status == "skipped":
        body = '<skipped message=%s/>' % xml.quoteattr(text)
    elif status == "failed":
        body = '<failure message="two_hosts_netns.sh failed">%s</failure>' % xml.escape(text)
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           '<testsuite name="%s" tests="1" failures="%d" errors="0" skipped="%d" time="%.3f">'
           % (CLASS_NAME, status == "failed", status == "skipped", seconds),
           '  <testcase classname="%s" name="%s" time="%.3f">%s</testcase>'
           % (CLASS_NAME, CASE_NAME, seconds, body)]
    if status != "skipped":
        out.append("  <system-out>%s</system-out>" % xml.escape(text))
    out.append("</testsuite>")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def run(devel, timeout):
    # ROS_HOSTNAME (make test sets localhost) would override the namespaces' ROS_IP.
    env = {k: v for k, v in os.environ.items() if k not in ("ROS_HOSTNAME", "ROS_IP")}
    child = subprocess.Popen(["bash", SCRIPT, devel], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, env=env,
                             start_new_session=True)
    try:
        output, _ = child.communicate(timeout=timeout)
        rc = child.returncode
    except subprocess.TimeoutExpired:
        # TERM first: the script's trap stops its nodes and deletes its namespaces.
        os.killpg(child.pid, signal.SIGTERM)
        try:
            output, _ = child.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            output, _ = child.communicate()
        output += "\nTIMEOUT: killed after %d s" % timeout
        rc = 124
    finally:
        remove_namespaces("ftncfm%d" % child.pid)  # the script's TAG is ftncfm$$
    return rc, output


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    result, devel = sys.argv[1], os.path.abspath(sys.argv[2])
    timeout = int(sys.argv[3]) if len(sys.argv) > 3 else 90
    reason = skip_reason()
    if reason:
        print("two_hosts_netns: SKIPPED: " + reason)
        write_result(result, 0.0, "skipped", reason)
        return 0
    remove_stale_namespaces()
    start = time.monotonic()
    rc, output = run(devel, timeout)
    seconds = time.monotonic() - start
    print(output)
    status = "passed" if rc == 0 else "failed"
    write_result(result, seconds, status, output if rc == 0 else "exit %d\n%s" % (rc, output))
    print("two_hosts_netns: %s (%.1f s)" % (status.upper(), seconds))
    return rc


if __name__ == "__main__":
    sys.exit(main())
