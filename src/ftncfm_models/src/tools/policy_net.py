#!/usr/bin/env python3
"""Python port of ftncfm_core's PolicyNet forward (src/ftncfm_core/src/policy_net.cpp), for
influence_bench's side-by-side run in Debian's python3-torch, on the files exportPolicyForPython
writes (src/ftncfm_models/include/ftncfm_models/policy_export.h).

The modules carry the C++ parameter names, so the exported weights load with strict name and shape
checks; an image encoder this port does not implement is refused by name. The parity check
(`policy_net.py --parity DIR...`) compares this forward with the C++ forward on the exported batch and
exits non-zero when they differ by 1e-5 or more: run by influence_bench and by test_python_port.
"""
import json
import os
import sys

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

PORTED_ENCODERS = ("cnn_patches", "cnn_keypoints", "film_keypoints")
PARITY_TOLERANCE = 1e-5


def halved(size):
    return (size + 1) // 2


class ImageEncoder(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.type = c["image_encoder"]
        if self.type not in PORTED_ENCODERS:
            raise ValueError("image encoder '%s' (the C++ ModelConfig) is not ported to Python: "
                             "port it in %s (ported: %s)"
                             % (self.type, __file__, ", ".join(PORTED_ENCODERS)))
        self.coordinate_channels = c["coordinate_channels"]
        strides = c["cnn_strides"]  # resolved by the exporter (ModelConfig::cnnStride)
        if len(strides) != len(c["cnn_channels"]):
            raise ValueError("cnn_strides %s does not match cnn_channels %s"
                             % (strides, c["cnn_channels"]))
        channels = 5 if self.coordinate_channels else 3
        height, width = c["image_height"], c["image_width"]
        layers = []
        self.film = nn.ModuleList() if self.type == "film_keypoints" else None
        for i, out in enumerate(c["cnn_channels"]):
            layers += [nn.Conv2d(channels, out, 3, stride=strides[i], padding=1), nn.ReLU()]
            if self.film is not None and i > 0:
                self.film.append(nn.Linear(c["d_model"], 2 * out))
            channels = out
            if strides[i] == 2:
                height, width = halved(height), halved(width)
        self.convs = nn.Sequential(*layers)
        if self.type == "cnn_patches":
            tokens = height * width
            self.project = nn.Linear(channels, c["d_model"])
        else:
            tokens = c["keypoints"]
            self.keypoint_maps = nn.Conv2d(channels, c["keypoints"], 1)
            self.project = nn.Linear(2, c["d_model"])
        self.position = nn.Parameter(torch.zeros(tokens, 1, c["d_model"]))

    def forward(self, images, condition=None):
        x = (images - 0.5) / 0.25
        n, _, height, width = x.shape
        if self.coordinate_channels:
            ys = torch.linspace(-1.0, 1.0, height).view(1, 1, height, 1).expand(n, 1, height, width)
            xs = torch.linspace(-1.0, 1.0, width).view(1, 1, 1, width).expand(n, 1, height, width)
            x = torch.cat([x, xs, ys], 1)
        convs = [m for m in self.convs if isinstance(m, nn.Conv2d)]
        for i, conv in enumerate(convs):
            x = conv(x)
            if self.film is not None and i > 0:
                scale, shift = self.film[i - 1](condition).unsqueeze(2).unsqueeze(3).chunk(2, 1)
                x = x * (scale + 1.0) + shift
            x = torch.relu(x)
        if self.type == "cnn_patches":
            return self.project(x.flatten(2).permute(2, 0, 1)) + self.position
        maps = self.keypoint_maps(x)
        h, w = maps.shape[2], maps.shape[3]
        attention = torch.softmax(maps.flatten(2), 2)
        grid_y = torch.linspace(-1.0, 1.0, h).view(h, 1).expand(h, w).reshape(h * w)
        grid_x = torch.linspace(-1.0, 1.0, w).view(1, w).expand(h, w).reshape(h * w)
        points = torch.stack([(attention * grid_x).sum(2), (attention * grid_y).sum(2)], 2)
        return self.project(points.permute(1, 0, 2)) + self.position


class PolicyNet(nn.Module):
    def __init__(self, c):
        super().__init__()
        self.c = c
        d = c["d_model"]
        self.image = ImageEncoder(c)
        self.word_embedding = nn.Embedding(c["vocabulary_size"], d)
        self.word_position = nn.Parameter(torch.zeros(c["max_instruction_tokens"], 1, d))
        if c["state_dim"] > 0:
            self.state_mlp = nn.Sequential(nn.Linear(c["state_dim"], d), nn.ReLU(),
                                           nn.Linear(d, d))
        else:
            self.state_mlp = None
        self.cls = nn.Parameter(torch.zeros(1, 1, d))
        layer = nn.TransformerEncoderLayer(d, c["heads"], dim_feedforward=c["feedforward"],
                                           dropout=c["dropout"])
        # No nested-tensor fast path: the same dense computation as LibTorch's C++ module.
        self.transformer = nn.TransformerEncoder(layer, c["layers"], enable_nested_tensor=False)
        self.head = nn.Sequential(nn.Linear(d, c["action_hidden"]), nn.ReLU(),
                                  nn.Linear(c["action_hidden"], c["action_dim"]))
        if c.get("film_condition", "mean") not in ("mean", "ordered"):
            raise ValueError("film_condition %r is not ported" % c["film_condition"])
        self.ordered_condition = None
        if c["image_encoder"] == "film_keypoints" and c.get("film_condition", "mean") == "ordered":
            self.ordered_condition = nn.Linear(c["max_instruction_tokens"] * d, d)

    def forward(self, images, tokens, padding_mask, state):
        n = images.shape[0]
        d = self.c["d_model"]
        words = self.word_embedding(tokens)
        condition = None
        if self.image.film is not None:
            real = padding_mask.logical_not().unsqueeze(2).to(words.dtype)
            if self.ordered_condition is None:
                condition = (words * real).sum(1) / real.sum(1).clamp_min(1.0)
            else:  # the word slots in order, padding zeroed, padded to max_instruction_tokens
                slots = words * real
                missing = self.c["max_instruction_tokens"] - slots.shape[1]
                if missing > 0:
                    slots = torch.nn.functional.pad(slots, (0, 0, 0, missing))
                condition = self.ordered_condition(slots.flatten(1))
        image_tokens = self.image(images, condition)
        sequence = [self.cls.expand(1, n, d)]
        leading = 1
        if self.state_mlp is not None:
            sequence.append(self.state_mlp(state).unsqueeze(0))
            leading += 1
        sequence.append(words.transpose(0, 1) + self.word_position)
        sequence.append(image_tokens)
        mask = torch.cat([torch.zeros(n, leading, dtype=torch.bool), padding_mask,
                          torch.zeros(n, image_tokens.shape[0], dtype=torch.bool)], 1)
        e = self.transformer(torch.cat(sequence, 0), src_key_padding_mask=mask)[0]
        return self.head(e)


def _raw(directory, name, dtype, shape):
    data = np.fromfile(os.path.join(directory, name), dtype=dtype)
    if data.size != int(np.prod(shape)):
        raise ValueError("%s/%s holds %d values, expected %s" % (directory, name, data.size, shape))
    return torch.from_numpy(data.reshape(shape))


class Export:
    """The network with the exported weights and the exported, already encoded batch."""

    def __init__(self, directory):
        meta = json.load(open(os.path.join(directory, "model.json")))
        c = meta["config"]
        self.config = c
        self.net = PolicyNet(c)
        self.net.eval()
        names = [p["name"] for p in meta["parameters"]]
        ours = [name for name, _ in self.net.named_parameters()]
        if sorted(names) != sorted(ours):
            raise ValueError("parameter names differ from the C++ PolicyNet (encoder %s): only in "
                             "C++ %s, only in Python %s" % (c["image_encoder"],
                                                            sorted(set(names) - set(ours)),
                                                            sorted(set(ours) - set(names))))
        flat = _raw(directory, "params.f32", np.float32, (meta["parameter_count"],))
        state, offset = {}, 0
        for p in meta["parameters"]:
            size = int(np.prod(p["shape"]))
            state[p["name"]] = flat[offset:offset + size].view(p["shape"]).clone()
            offset += size
        self.net.load_state_dict(state, strict=True)
        # Flat vectors (s_val) follow the C++ registration order, not necessarily Python's.
        by_name = dict(self.net.named_parameters())
        self.params = [by_name[name] for name in names]
        n, t = meta["samples"], c["max_instruction_tokens"]
        self.samples = n
        self.images = _raw(directory, "images.f32", np.float32,
                           (n, 3, c["image_height"], c["image_width"]))
        self.tokens = _raw(directory, "tokens.i64", np.int64, (n, t))
        self.padding = _raw(directory, "padding.u8", np.uint8, (n, t)).bool()
        self.state = _raw(directory, "state.f32", np.float32, (n, c["state_dim"]))
        self.targets = _raw(directory, "targets.f32", np.float32, (n, c["action_dim"]))
        self.cpp_outputs = _raw(directory, "outputs.f32", np.float32, (n, c["action_dim"]))

    def forward(self, begin, end):
        return self.net(self.images[begin:end], self.tokens[begin:end], self.padding[begin:end],
                        self.state[begin:end])

    def max_forward_difference(self, chunk=256):
        # With gradients enabled, as in scoring (torch's inference fast paths stay off).
        with torch.enable_grad():
            outputs = torch.cat([self.forward(b, min(b + chunk, self.samples)).detach()
                                 for b in range(0, self.samples, chunk)])
        return (outputs - self.cpp_outputs).abs().max().item()

    def check_parity(self):
        diff = self.max_forward_difference()
        if not diff < PARITY_TOLERANCE:  # also catches NaN
            raise SystemExit("PARITY FAILED: Python forward differs from the C++ forward by %g "
                             "(>= %g) on %d samples, encoder %s: the port in %s no longer matches "
                             "src/ftncfm_core/src/policy_net.cpp"
                             % (diff, PARITY_TOLERANCE, self.samples,
                                self.config["image_encoder"], __file__))
        return diff


def main(argv):
    if len(argv) < 3 or argv[1] != "--parity":
        sys.exit("usage: policy_net.py --parity EXPORT_DIR [EXPORT_DIR ...]")
    for directory in argv[2:]:
        export = Export(directory)
        diff = export.check_parity()
        print("parity ok: encoder %s, %d samples, max abs difference %.3g"
              % (export.config["image_encoder"], export.samples, diff))


if __name__ == "__main__":
    main(sys.argv)
