#!/usr/bin/env python3
"""Reference implementation of influence-weighted NCFM (docs/algorithm.md, Stage 3) on Debian's python3-torch.

Written from the formulas, independently of the C++ library, so the two can be compared:
  * the characteristic-function loss: features L2-normalized, CF(t) = E[exp(i t^T h)], the real
    side weighted by p (or a minibatch drawn by p, then averaged), the synthetic side a plain mean;
    per frequency amp = (|CF_r| - |CF_s|)^2, pha = 2(|CF_r||CF_s| - Re_r Re_s - Im_r Im_s) clamped
    at 1e-12; loss = mean_k sqrt(alpha amp + beta pha);
  * the sampling network psi: 3 x (Linear(D, D), LayerNorm or BatchNorm), LeakyReLU(0.2) after the
    first two, Tanh at the end; Gaussian noise in, frequencies out;
  * the minmax loop on features that are the states themselves (h = s, the C++ StateFeatures):
    per iteration one AdamW descent step on the synthetic minibatch's rows (each synthetic sample
    its own AdamW parameter, stepped when it is in the minibatch) and one SGD-with-momentum ascent
    step on psi, each with its own schedule; the random draws come from generators seeded by
    splitmix64(seed, stream, index), the same derivation as the C++ seed_stream.

Commands (each writes one JSON object, to --output or stdout):
  loss  --input FILE   the loss terms and gradients on given features (the parity test)
  loop  --input FILE   a few iterations of the loop from given real data (the parity test)
  bench --real N --synthetic M --dim D --frequencies K [--threads T] [--runs R]
        median seconds of one iteration and of the loss alone (with and without psi)
"""

import argparse
import json
import math
import resource
import statistics
import sys
import time

import torch

MASK64 = (1 << 64) - 1
STREAM_ITERATION = 1
STREAM_INIT = 2
STREAM_PSI_INIT = 3


def splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & MASK64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & MASK64
    return x ^ (x >> 31)


def derive_seed(seed, stream, index):
    x = splitmix64(seed & MASK64)
    x = splitmix64(x ^ stream)
    x = splitmix64(x ^ index)
    return x >> 1


def generator(seed):
    g = torch.Generator()
    g.manual_seed(seed)
    return g


# ---------------------------------------------------------------------------------------------
# The loss
# ---------------------------------------------------------------------------------------------

def normalize(h):
    return h / h.norm(dim=1, keepdim=True).clamp_min(1e-12)


def characteristic_function(h, t, weights=None):
    """(Re, Im) of sum_i w_i exp(i t_k^T h_i) per frequency k (w = 1/n when weights is None)."""
    projection = h @ t.T
    cosine, sine = projection.cos(), projection.sin()
    if weights is None:
        return cosine.mean(0), sine.mean(0)
    weights = weights.to(h.dtype)
    return weights @ cosine, weights @ sine


def cf_terms(real, synthetic):
    (re_r, im_r), (re_s, im_s) = real, synthetic
    norm_r = (re_r * re_r + im_r * im_r).sqrt()
    norm_s = (re_s * re_s + im_s * im_s).sqrt()
    amp = (norm_r - norm_s) ** 2
    pha = 2 * (norm_r * norm_s - re_r * re_s - im_r * im_s)
    return amp, pha


def cf_loss(real, synthetic, alpha=0.5, beta=0.5, clamp=1e-12):
    amp, pha = cf_terms(real, synthetic)
    return (alpha * amp + beta * pha.clamp_min(clamp)).sqrt().mean()


def normalize_probabilities(p):
    return p / p.sum()


def weighted_loss(real, p, synthetic, t, **loss):
    return cf_loss(characteristic_function(normalize(real), t, normalize_probabilities(p)),
                   characteristic_function(normalize(synthetic), t), **loss)


def plain_loss(real, synthetic, t, **loss):
    return cf_loss(characteristic_function(normalize(real), t),
                   characteristic_function(normalize(synthetic), t), **loss)


def sample_by_probability(p, count, g):
    return torch.multinomial(p.double(), count, replacement=True, generator=g)


def sampled_loss(real, p, synthetic, t, real_batch, g, **loss):
    rows = sample_by_probability(p, real_batch, g)
    return plain_loss(real[rows], synthetic, t, **loss)


# ---------------------------------------------------------------------------------------------
# psi and the loop
# ---------------------------------------------------------------------------------------------

class SampleNet(torch.nn.Module):
    def __init__(self, dim, norm="layer_norm", init_seed=0):
        super().__init__()
        layers = []
        g = generator(init_seed)
        bound = 1.0 / math.sqrt(dim)
        for layer in range(3):
            linear = torch.nn.Linear(dim, dim)
            with torch.no_grad():
                linear.weight.uniform_(-bound, bound, generator=g)
                linear.bias.uniform_(-bound, bound, generator=g)
            layers.append(linear)
            layers.append(torch.nn.LayerNorm(dim) if norm == "layer_norm"
                          else torch.nn.BatchNorm1d(dim))
            layers.append(torch.nn.LeakyReLU(0.2) if layer < 2 else torch.nn.Tanh())
        self.net = torch.nn.Sequential(*layers)
        self.dim = dim

    def forward(self, noise):
        return self.net(noise)

    def frequencies(self, count, scale, g):
        t = self.forward(torch.randn(count, self.dim, generator=g))
        return t if scale == 1.0 else t * scale


def task_budgets(counts, ratio):
    total_samples = sum(counts)
    budgets = [0] * len(counts)
    if total_samples == 0:
        return budgets
    total = int(math.floor(ratio * total_samples + 0.5))
    remainders = []
    for t, n in enumerate(counts):
        quota = ratio * n
        budgets[t] = min(n, int(math.floor(quota)))
        remainders.append(quota - budgets[t])
    assigned = sum(budgets)
    order = sorted(range(len(counts)), key=lambda t: -remainders[t])  # stable: ties by index
    for t in order:
        if assigned >= total:
            break
        if budgets[t] < counts[t]:
            budgets[t] += 1
            assigned += 1
    return [max(1, b) if n > 0 else 0 for b, n in zip(budgets, counts)]


def scheduled_lr(schedule, base, iteration, max_iterations):
    kind = schedule["kind"]
    if kind == "constant":
        return base
    if kind == "cosine":
        progress = min(max(iteration / max_iterations, 0.0), 1.0) if max_iterations > 0 else 0.0
        f = schedule["min_lr_fraction"]
        return base * (f + (1.0 - f) * 0.5 * (1.0 + math.cos(math.pi * progress)))
    if kind == "step":
        return base * schedule["gamma"] ** (iteration // schedule["step_size"])
    raise ValueError("unknown schedule " + kind)


class RowAdamW:
    """AdamW per row (synthetic sample), stepped only when the row is in the minibatch; with every
    row in every minibatch it is torch.optim.AdamW."""

    def __init__(self, param):
        self.param = param
        self.exp_avg = torch.zeros_like(param)
        self.exp_avg_sq = torch.zeros_like(param)
        self.steps = [0] * param.shape[0]

    @torch.no_grad()
    def step(self, rows, grad, lr, beta1, beta2, weight_decay, eps=1e-8, lr_scale=None):
        step_size, bias2_sqrt = [], []
        for r in rows.tolist():
            self.steps[r] += 1
            s = self.steps[r]
            step_size.append(-lr / (1 - beta1 ** s))
            bias2_sqrt.append(math.sqrt(1 - beta2 ** s))
        shape = [len(step_size)] + [1] * (self.param.dim() - 1)

        def as_rows(values):
            return torch.tensor(values, dtype=torch.float64).to(self.param.dtype).view(shape)

        p, m, v = self.param[rows], self.exp_avg[rows], self.exp_avg_sq[rows]
        if weight_decay != 0:
            p.mul_(1 - lr * weight_decay)
        m.mul_(beta1).add_(grad, alpha=1 - beta1)
        v.mul_(beta2).addcmul_(grad, grad, value=1 - beta2)
        denom = (v.sqrt() / as_rows(bias2_sqrt)).add_(eps)
        if lr_scale is None:
            p.addcdiv_(m * as_rows(step_size), denom)
        else:
            p.addcdiv_(m * as_rows(step_size) * lr_scale.to(self.param.dtype), denom)
        self.param[rows] = p
        self.exp_avg[rows] = m
        self.exp_avg_sq[rows] = v


class StateFeatureLoop:
    """The minmax loop with h = states (what the C++ Distiller does with StateFeatures)."""

    def __init__(self, real_states, probabilities, params):
        self.params = params
        self.real = [normalize(s.float()) for s in real_states]
        self.p = [normalize_probabilities(p.double()) for p in probabilities]
        dim = self.real[0].shape[1]
        self.budgets = task_budgets([s.shape[0] for s in real_states], params["ratio"])
        self.synthetic = []
        for k, (states, p, budget) in enumerate(zip(real_states, probabilities, self.budgets)):
            g = generator(derive_seed(params["seed"], STREAM_INIT, k))
            if params["init"] != "real_by_p":
                raise NotImplementedError("the reference loop starts from real samples only")
            positive = int((p > 0).sum())
            rows = torch.multinomial(p.double(), budget, replacement=budget > positive,
                                     generator=g)
            values = states[rows].float()
            self.synthetic.append(values.clone().contiguous())
        self.psi = SampleNet(dim, params["psi"]["norm"],
                             derive_seed(params["seed"], STREAM_PSI_INIT, 0))
        self.psi.train()
        self.synthetic_optimizers = [RowAdamW(s) for s in self.synthetic]
        # standardized_lr: each state dimension steps in units of its spread over the real task
        # (population std in double, then float32).
        self.lr_scales = [s.double().std(0, unbiased=False).float() if params.get("standardized_lr")
                          else None for s in real_states]
        self.psi_optimizer = torch.optim.SGD(
            self.psi.parameters(), lr=params["psi_lr"], momentum=params["psi_momentum"],
            weight_decay=params["psi_weight_decay"])
        self.iteration = 0

    def step(self):
        params = self.params
        synthetic_lr = scheduled_lr(params["synthetic_schedule"], params["synthetic_lr"],
                                    self.iteration, params["max_iterations"])
        for group in self.psi_optimizer.param_groups:
            group["lr"] = scheduled_lr(params["psi_schedule"], params["psi_lr"],
                                       self.iteration, params["max_iterations"])
        loss_params = dict(alpha=params["loss"]["alpha"], beta=params["loss"]["beta"],
                           clamp=params["loss"]["phase_clamp"])
        g = generator(derive_seed(params["seed"], STREAM_ITERATION, self.iteration))
        frequencies = self.psi.frequencies(params["psi"]["frequencies"],
                                           params["psi"]["frequency_scale"], g)
        t = frequencies.detach().requires_grad_(True)
        total = 0.0
        batches = []
        for k in range(len(self.real)):
            if params["real_side"] == "weighted":
                real_cf = characteristic_function(self.real[k], t, self.p[k].float())
            else:
                rows = sample_by_probability(self.p[k], params["real_batch"], g)
                real_cf = characteristic_function(self.real[k][rows], t)
            count = self.synthetic[k].shape[0]
            if count > params["synthetic_batch"]:
                rows = torch.randperm(count, generator=g)[:params["synthetic_batch"]]
            else:
                rows = torch.arange(count)
            synthetic = self.synthetic[k][rows].requires_grad_(True)
            loss = cf_loss(real_cf, characteristic_function(normalize(synthetic), t),
                           **loss_params) / len(self.real)
            loss.backward()
            total += loss.item()
            batches.append((rows, synthetic.grad))
        frequencies.backward(-t.grad)
        for optimizer, (rows, grad), scale in zip(self.synthetic_optimizers, batches,
                                                  self.lr_scales):
            optimizer.step(rows, grad, synthetic_lr, params["synthetic_beta1"],
                           params["synthetic_beta2"], params["synthetic_weight_decay"],
                           lr_scale=scale)
        self.psi_optimizer.step()
        self.psi_optimizer.zero_grad(set_to_none=True)
        self.iteration += 1
        return total


# ---------------------------------------------------------------------------------------------
# Commands
# ---------------------------------------------------------------------------------------------

def tensor(values, dtype):
    return torch.tensor(values, dtype=dtype)


def command_loss(args):
    with open(args.input) as f:
        data = json.load(f)
    out = {}
    for name, dtype in (("float64", torch.float64), ("float32", torch.float32)):
        real = tensor(data["real"], dtype)
        p = tensor(data["p"], dtype)
        synthetic = tensor(data["synthetic"], dtype).requires_grad_(True)
        t = tensor(data["t"], dtype).requires_grad_(True)
        loss = weighted_loss(real, p, synthetic, t)
        loss.backward()
        amp, pha = cf_terms(characteristic_function(normalize(real), t.detach(),
                                                    normalize_probabilities(p)),
                            characteristic_function(normalize(synthetic.detach()), t.detach()))
        sampled = sampled_loss(real, p, synthetic.detach(), t.detach(), data["real_batch"],
                               generator(data["sample_seed"]))
        out[name] = {
            "weighted": loss.item(),
            "plain": plain_loss(real, synthetic.detach(), t.detach()).item(),
            "sampled": sampled.item(),
            "amp": amp.tolist(),
            "pha": pha.tolist(),
            "grad_synthetic": synthetic.grad.tolist(),
            "grad_t": t.grad.tolist(),
        }
    return out


def command_loop(args):
    with open(args.input) as f:
        data = json.load(f)
    params = data["params"]
    loop = StateFeatureLoop([tensor(s, torch.float32) for s in data["real_states"]],
                            [tensor(p, torch.float64) for p in data["p"]], params)
    losses = [loop.step() for _ in range(data["iterations"])]
    return {
        "budgets": loop.budgets,
        "losses": losses,
        "synthetic_states": [s.detach().tolist() for s in loop.synthetic],
        "psi": [p.detach().tolist() for p in loop.psi.parameters()],
    }


def median_seconds(function, runs, warmup):
    for _ in range(warmup):
        function()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def command_bench(args):
    torch.set_num_threads(args.threads)
    g = generator(args.seed)
    reals, ps = [], []
    for _ in range(args.tasks):  # the C++ bench's draws, in its order
        reals.append(torch.randn(args.real, args.dim, generator=g))
        ps.append(torch.rand(args.real, generator=g, dtype=torch.float64) + 0.05)
    real, p = reals[0], ps[0]
    params = {
        "ratio": args.ratio if args.ratio > 0 else args.synthetic / args.real, "seed": args.seed, "max_iterations": 1000000,
        "synthetic_batch": args.synthetic, "real_side": args.real_side,
        "real_batch": args.real_batch, "init": "real_by_p",
        "loss": {"alpha": 0.5, "beta": 0.5, "phase_clamp": 1e-12},
        "psi": {"norm": args.psi_norm, "frequencies": args.frequencies, "frequency_scale": 1.0},
        "synthetic_lr": 0.001, "standardized_lr": True, "synthetic_beta1": 0.9, "synthetic_beta2": 0.999,
        "synthetic_weight_decay": 0.0,
        "synthetic_schedule": {"kind": "cosine", "min_lr_fraction": 0.1, "step_size": 500,
                               "gamma": 0.5},
        "psi_lr": 0.01, "psi_momentum": 0.9, "psi_weight_decay": 0.0,
        "psi_schedule": {"kind": "cosine", "min_lr_fraction": 0.1, "step_size": 500,
                         "gamma": 0.5},
    }
    loop = StateFeatureLoop(reals, ps, params)
    iteration = median_seconds(loop.step, args.runs, args.warmup)

    synthetic = loop.synthetic[0].detach()
    t = torch.randn(args.frequencies, args.dim, generator=g)

    def loss_at(frequencies):  # the real side as in the iteration
        if args.real_side == "weighted":
            return weighted_loss(real, p, synthetic, frequencies)
        return sampled_loss(real, p, synthetic, frequencies, args.real_batch, g)

    with torch.no_grad():
        loss = median_seconds(lambda: loss_at(t), args.runs, args.warmup)
        loss_psi = median_seconds(
            lambda: loss_at(loop.psi.frequencies(args.frequencies, 1.0, g)), args.runs,
            args.warmup)
    return {
        "iteration_seconds": iteration,
        "loss_seconds": loss,
        "loss_psi_seconds": loss_psi,
        "threads": torch.get_num_threads(),
        "torch_version": torch.__version__,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "sizes": {"real": args.real, "synthetic": args.synthetic, "dim": args.dim,
                  "frequencies": args.frequencies, "tasks": args.tasks},
    }


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("loss", "loop"):
        command = sub.add_parser(name)
        command.add_argument("--input", required=True)
        command.add_argument("--output")
    bench = sub.add_parser("bench")
    bench.add_argument("--real", type=int, default=5000)
    bench.add_argument("--synthetic", type=int, default=32)
    bench.add_argument("--ratio", type=float, default=0.0)
    bench.add_argument("--dim", type=int, default=128)
    bench.add_argument("--frequencies", type=int, default=1024)
    bench.add_argument("--tasks", type=int, default=1)
    bench.add_argument("--threads", type=int, default=1)
    bench.add_argument("--runs", type=int, default=7)
    bench.add_argument("--warmup", type=int, default=2)
    bench.add_argument("--real-side", choices=("weighted", "sampled"), default="weighted")
    bench.add_argument("--real-batch", type=int, default=256)
    bench.add_argument("--psi-norm", choices=("layer_norm", "batch_norm"), default="layer_norm")
    bench.add_argument("--seed", type=int, default=42)
    bench.add_argument("--output")
    args = parser.parse_args(argv)
    commands = {"loss": command_loss, "loop": command_loop, "bench": command_bench}
    result = commands[args.command](args)
    text = json.dumps(result)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        print(text)


if __name__ == "__main__":
    main(sys.argv[1:])
