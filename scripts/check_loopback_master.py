#!/usr/bin/env python3
"""Issue 15 item 7: a ROS master started through the workspace's entry (scripts/with-ros.sh, which
every make target uses) listens on loopback only unless ROS_IP or ROS_HOSTNAME says otherwise;
the control, the same master started without it and with neither variable set, listens on every
address (so the check can fail). Reads the listening sockets from /proc/net/tcp{,6}.
Usage: check_loopback_master.py WORKSPACE_ROOT [JUNIT_XML]"""
import os
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402

LISTEN = "0A"


def listening_addresses(port):
    """The local addresses ("127.0.0.1", "0.0.0.0", "::", ...) with a socket listening on port."""
    found = []
    for path, family in (("/proc/net/tcp", socket.AF_INET), ("/proc/net/tcp6", socket.AF_INET6)):
        try:
            lines = open(path).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            address, port_hex = fields[1].split(":")
            if fields[3] != LISTEN or int(port_hex, 16) != port:
                continue
            raw = bytes.fromhex(address)
            # /proc writes each 32-bit word in host (little-endian) order.
            raw = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
            found.append(socket.inet_ntop(family, raw))
    return found


def master_addresses(command, env, port, timeout=30.0):
    process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            addresses = listening_addresses(port)
            if addresses:
                return addresses
            if process.poll() is not None:
                return None
            time.sleep(0.1)
        return None
    finally:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def problems(root):
    found = []
    env = {k: v for k, v in os.environ.items() if k not in ("ROS_IP", "ROS_HOSTNAME")}
    env["ROS_LOG_DIR"] = env.get("ROS_LOG_DIR", "/tmp/ftncfm_check_loopback_logs")
    with_ros = os.path.join(root, "scripts", "with-ros.sh")
    port = free_port()
    ours = master_addresses(["bash", with_ros, "rosmaster", "--core", "-p", str(port)], env, port)
    if ours is None:
        found.append(f"the master started through with-ros.sh never listened on port {port}")
    elif any(a not in ("127.0.0.1", "::1") for a in ours):
        found.append(f"the master started through with-ros.sh listens on {ours}, not loopback only")
    port = free_port()
    control = master_addresses(["rosmaster", "--core", "-p", str(port)], env, port)
    if control is None:
        found.append(f"the control master never listened on port {port}")
    elif all(a in ("127.0.0.1", "::1") for a in control):
        found.append(f"control: a bare master listens on {control}: this check could not fail")
    return found


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sys.exit(report_check("network", "master_binds_loopback", problems(sys.argv[1]),
                          sys.argv[2] if len(sys.argv) > 2 else None))
