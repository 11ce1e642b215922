#!/usr/bin/env python3
"""Python side of influence_bench: the same batched directional derivative (double-backward trick,
fixed chunks) on the weights and data influence_bench wrote. Prints one last line:
"<samples_per_second> <max relative difference to the C++ scores>"."""
import json
import os
import sys
import time

import numpy as np
import torch


def load(work_dir, name, shape, dtype=np.float32):
    return torch.from_numpy(np.fromfile(os.path.join(work_dir, name), dtype=dtype).reshape(shape))


def main(work_dir):
    meta = json.load(open(os.path.join(work_dir, "meta.json")))
    torch.set_num_threads(meta["threads"])
    widths, n, chunk = meta["widths"], meta["samples"], meta["chunk_size"]
    params = []
    for layer in range(len(widths) - 1):
        shape_w, shape_b = (widths[layer + 1], widths[layer]), (widths[layer + 1],)
        params.append(load(work_dir, "param%d.f32" % (2 * layer), shape_w).requires_grad_())
        params.append(load(work_dir, "param%d.f32" % (2 * layer + 1), shape_b).requires_grad_())
    x = load(work_dir, "inputs.f32", (n, widths[0]))
    y = load(work_dir, "targets.f32", (n, widths[-1]))
    s_val = load(work_dir, "s_val.f32", (-1,))
    cpp = load(work_dir, "cpp_scores.f64", (-1,), np.float64)
    s_parts = list(torch.split(s_val, [p.numel() for p in params]))
    s_parts = [s.view(p.shape) for s, p in zip(s_parts, params)]

    def predict(xb):
        h = xb
        for i in range(0, len(params), 2):
            h = torch.nn.functional.linear(h, params[i], params[i + 1])
            if i + 2 < len(params):
                h = torch.tanh(h)
        return h

    def score_all():
        out = []
        for begin in range(0, n, chunk):
            xb, yb = x[begin:begin + chunk], y[begin:begin + chunk]
            f = predict(xb)
            w = torch.zeros_like(f, requires_grad=True)
            vjp = torch.autograd.grad(f, params, w, create_graph=True)
            inner = sum((g * s).sum() for g, s in zip(vjp, s_parts))
            jv = torch.autograd.grad(inner, w)[0]
            out.append(((f.detach() - yb) * jv).sum(1) * (2.0 / f.shape[1]))
        return torch.cat(out).double()

    times = []
    for _ in range(meta["repeats"]):
        start = time.perf_counter()
        scores = score_all()
        times.append(time.perf_counter() - start)
    rate = n / min(times)  # fastest run, as the C++ side
    diff = ((scores - cpp).abs().max() / cpp.abs().max()).item()
    print("%.6g %.3g" % (rate, diff))


if __name__ == "__main__":
    main(sys.argv[1])
