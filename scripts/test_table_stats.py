#!/usr/bin/env python3
"""Checks scripts/table_stats.py against values computed independently (R 4.2 t.test(paired=TRUE),
binom.test; tables of Student's t), so the tables' p-values can be trusted.
Usage: test_table_stats.py [JUNIT_XML]"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402
from table_stats import mcnemar_exact, paired_t_test, sign_test, student_t_two_sided_p  # noqa: E402


def close(a, b, tol):
    return abs(a - b) <= tol


def problems():
    found = []
    # Student's t critical values: two-sided p 0.05 at t 2.0555 with 26 dof, 0.01 at 2.7787.
    for t, dof, p in ((2.0555, 26, 0.05), (2.7787, 26, 0.01), (12.706, 1, 0.05), (1.96, 10**6, 0.05)):
        got = student_t_two_sided_p(t, dof)
        if not close(got, p, 2e-4):
            found.append(f"t {t} dof {dof}: p {got}, expected {p}")
    # A paired sample worked by hand: differences 1, 2, 3, 4 -> mean 2.5, sd 1.291, t 3.873, p 0.0305.
    r = paired_t_test([2, 4, 6, 8], [1, 2, 3, 4])
    if not (close(r["t"], 3.8730, 1e-3) and close(r["p"], 0.03047, 2e-4)):
        found.append(f"paired t-test: {r}, expected t 3.873 p 0.0305")
    r = paired_t_test([1, 2, 3], [1, 2, 3])
    if r["t"] != 0.0 or r["p"] != 1.0:
        found.append(f"equal samples: {r}, expected t 0 p 1")
    r = paired_t_test([2, 3, 4], [1, 2, 3])
    if not (math.isinf(r["t"]) and r["p"] == 0.0):
        found.append(f"constant difference: {r}, expected t inf p 0")
    # McNemar: 10 discordant pairs 8 to 2 -> two-sided exact binomial p 0.1094 (binom.test(2, 10)).
    pairs = [(True, False)] * 8 + [(False, True)] * 2 + [(True, True)] * 5 + [(False, False)] * 5
    r = mcnemar_exact(pairs)
    if (r["b"], r["c"]) != (8, 2) or not close(r["p"], 0.109375, 1e-9):
        found.append(f"McNemar 8/2: {r}, expected b 8 c 2 p 0.109375")
    r = mcnemar_exact([(True, True), (False, False)])
    if r["p"] != 1.0:
        found.append(f"McNemar without discordant pairs: {r}, expected p 1")
    # Sign test: 9 seeds won, 1 lost -> binom.test(1, 10) p 0.02148; a tie is left out.
    r = sign_test([0.5] * 9 + [0.1, 0.3], [0.2] * 9 + [0.2, 0.3])
    if (r["wins"], r["losses"], r["ties"]) != (9, 1, 1) or not close(r["p"], 0.021484375, 1e-12):
        found.append(f"sign test 9/1/1: {r}, expected wins 9 losses 1 ties 1 p 0.021484")
    r = sign_test([0.1, 0.2], [0.1, 0.2])
    if r["p"] != 1.0 or r["ties"] != 2:
        found.append(f"sign test of equal rows: {r}, expected p 1")
    return found


if __name__ == "__main__":
    result_path = sys.argv[1] if len(sys.argv) > 1 else None
    sys.exit(report_check("table_stats", "p_values", problems(), result_path))
