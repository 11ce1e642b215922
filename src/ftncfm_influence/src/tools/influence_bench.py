#!/usr/bin/env python3
"""Python side of influence_bench: the same batched directional derivative (double-backward trick,
the same chunks) on the policy network ported to Python (policy_net.py), with the weights, inputs
and s_val influence_bench exported. Checks forward parity first (fails at >= 1e-5). Prints one
last line, JSON: samples_per_second (fastest run), run_seconds, max_relative_score_difference,
forward_max_abs_difference.
Usage: influence_bench.py WORK_DIR   (WORK_DIR/bench.json: threads, repeats, chunk_size)"""
import json
import os
import sys
import time

import numpy as np
import torch

_here = os.path.dirname(os.path.abspath(__file__))
# policy_net.py belongs to ftncfm_models: beside this file's package in the source tree, or in the
# sibling package's lib folder once installed.
for _dir in (os.path.join(_here, '..', '..', '..', 'ftncfm_models', 'src', 'tools'),
             os.path.join(_here, '..', 'ftncfm_models')):
    sys.path.insert(0, os.path.normpath(_dir))
from policy_net import Export  # noqa: E402


def main(work_dir):
    bench = json.load(open(os.path.join(work_dir, "bench.json")))
    torch.set_num_threads(bench["threads"])
    export = Export(work_dir)
    forward_diff = export.check_parity()
    params = export.params
    s_val = torch.from_numpy(np.fromfile(os.path.join(work_dir, "s_val.f32"), dtype=np.float32))
    cpp = torch.from_numpy(np.fromfile(os.path.join(work_dir, "cpp_scores.f64"), dtype=np.float64))
    s_parts = [s.view(p.shape) for s, p in zip(torch.split(s_val, [p.numel() for p in params]),
                                               params)]
    n, chunk = export.samples, bench["chunk_size"]

    def score_all():
        out = []
        for begin in range(0, n, chunk):
            end = min(begin + chunk, n)
            f = export.forward(begin, end)
            w = torch.zeros_like(f, requires_grad=True)
            vjp = torch.autograd.grad(f, params, w, create_graph=True, allow_unused=True)
            inner = sum((g * s).sum() for g, s in zip(vjp, s_parts) if g is not None)
            jv = torch.autograd.grad(inner, w)[0]
            out.append(((f.detach() - export.targets[begin:end]) * jv).sum(1) * (2.0 / f.shape[1]))
        return torch.cat(out).double()

    times = []
    for _ in range(bench["repeats"]):
        start = time.perf_counter()
        scores = score_all()
        times.append(time.perf_counter() - start)
    rate = n / min(times)  # fastest run, as the C++ side
    score_diff = ((scores - cpp).abs().max() / cpp.abs().max()).item()
    print(json.dumps({"samples_per_second": rate, "run_seconds": times,
                      "max_relative_score_difference": score_diff,
                      "forward_max_abs_difference": forward_diff,
                      "image_encoder": export.config["image_encoder"], "samples": n}))


if __name__ == "__main__":
    main(sys.argv[1])
