#!/usr/bin/env python3
"""Re-apply stage 2's refinement with another beta (the tables' beta sweep, issue 14).

SPEC: w_i = Score_base(d_i) * (1 + tanh(beta * delta_i)) for elites, w_i = Score_base otherwise.
The deltas stay those stage 2 measured, so only the weights change and stage 3 re-distills
(ftncfm_distill --weights OUT --weight-field refined_weight computes p from them).
  reweight_beta.py REFINED_JSON BETA OUT_JSON
"""
import json
import math
import os
import sys


def reweight(doc, beta):
    for record in doc["records"]:
        if record.get("elite"):
            record["refined_weight"] = record["base_score"] * (1.0 + math.tanh(beta * record["delta"]))
        else:
            record["refined_weight"] = record["base_score"]
        # p is recomputed by stage 3 from the weights; the stored one would be stale.
        record.pop("sampling_probability", None)
    doc.setdefault("contrast", {})["beta"] = beta
    return doc


def main(argv):
    if len(argv) != 4 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2
    with open(argv[1]) as f:
        doc = json.load(f)
    reweight(doc, float(argv[2]))
    with open(argv[3] + ".tmp", "w") as f:
        json.dump(doc, f)
    os.replace(argv[3] + ".tmp", argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
