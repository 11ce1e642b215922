#!/usr/bin/env bash
# Runs the whole suite (gtest and rostest) and prints one true closing line counted from the
# JUnit XML files; exits non-zero on any failure or error, or when no test ran.
set -eo pipefail
build_dir="$1"
shift
rm -rf "$build_dir/test_results"
# The suite talks only to itself: name this host "localhost" unless told otherwise, so rostest works
# where the machine's own hostname does not resolve (containers, chroots, fresh VMs).
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
# catkin_make run_tests exits 0 even when tests fail: its status is not the verdict.
catkin_make "$@" run_tests || echo "[test] catkin_make run_tests returned $?"
exec /usr/bin/python3 scripts/count_test_results.py "$build_dir/test_results"
