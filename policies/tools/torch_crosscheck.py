#!/usr/bin/python3
"""Cross-checks the C++ student network against the same architecture built in PyTorch.

Runs the C++ helper (tests/policies/crosscheck_dump.cpp) to write a weight file and one batch,
reads the weight file format of policies/weights.hpp, rebuilds the network in torch (float64),
loads the same parameters and compares the outputs and dL/dparams of L = sum(R * outputs).
Exit code 0 on agreement, 1 on disagreement, 77 when torch (or numpy / yaml) is missing.
"""
import argparse
import struct
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import torch
    import torch.nn.functional as F
    import yaml
except ImportError as e:  # the ctest reports SKIP
    print(f"SKIP: {e}; install python3-torch, python3-numpy and python3-yaml", file=sys.stderr)
    sys.exit(77)

IMU = 18


def read_weights(path):
    b = open(path, "rb").read()
    assert b[:8] == b"SWSTUDNT", "bad magic"
    (version,) = struct.unpack_from("<I", b, 8)
    assert version in (1, 2), f"version {version}"
    at = 12
    (n,) = struct.unpack_from("<Q", b, at)
    at += 8
    cfg = yaml.safe_load(b[at:at + n].decode())
    at += n
    # Bearing features are computed from the boxes in C++ (BoxFeatures); this check feeds raw boxes.
    assert cfg.get("det_features", "box") == "box", "only det_features: box students are cross-checked"
    if version == 2:  # the training cameras' YAML, not needed to rebuild the network
        (n,) = struct.unpack_from("<Q", b, at)
        at += 8 + n
    (v_max,) = struct.unpack_from("<d", b, at)
    at += 8
    stats = np.frombuffer(b, "<f4", 2 * 4 + 2 + 2 * IMU, at).astype(np.float64)
    at += 4 * len(stats)
    (n,) = struct.unpack_from("<Q", b, at)
    at += 8
    params = np.frombuffer(b, "<f4", n, at).astype(np.float64)
    return cfg, v_max, stats, params


class Params:
    """Hands out the flat parameter vector in nn::Network's allocation order."""

    def __init__(self, flat):
        self.flat = torch.tensor(flat, dtype=torch.float64, requires_grad=True)
        self.at = 0

    def take(self, n):
        t = self.flat[self.at:self.at + n]
        self.at += n
        return t

    def linear(self, i, o):  # W (o x i) column-major, then b
        w = self.take(i * o).reshape(i, o).t()
        return w, self.take(o)

    def conv2d(self, i, o, k):  # W (o x k*k*i), column (ky*k + kx)*i + c
        w = self.take(o * k * k * i).reshape(k, k, i, o).permute(3, 2, 0, 1)
        return w, self.take(o)

    def depthwise(self, c, k):  # W (c x k*k), column ky*k + kx
        w = self.take(c * k * k).reshape(k, k, c).permute(2, 0, 1).unsqueeze(1)
        return w, self.take(c)

    def conv1d(self, i, o, k):  # W (o x k*i), tap j in columns [j*i, (j+1)*i)
        w = self.take(o * k * i).reshape(k, i, o).permute(2, 1, 0)
        return w, self.take(o)


def student_forward(cfg, v_max, stats, P, det, counts, depth, imu):
    """det (S,T,K,4), counts (S,T), depth (S,T,h,w), imu (S,T,18) raw -> actions (S,T,3)."""
    S, T = counts.shape
    slope = cfg["leaky_slope"]
    leaky = lambda x: F.leaky_relu(x, slope)
    box_mean, box_std = stats[0:4], stats[4:8]
    depth_mean, depth_std = stats[8], stats[9]
    imu_mean, imu_std = stats[10:10 + IMU], stats[10 + IMU:]
    # Columns in the C++ order: column = tick * S + sequence.
    # Normalised in float32, as the C++ input code does, then evaluated in float64.
    f32 = lambda a: np.asarray(a, np.float32)
    det = (f32(det) - f32(box_mean)) / f32(box_std)
    depth = (f32(depth) - np.float32(depth_mean)) / np.float32(depth_std)
    imu = (f32(imu) - f32(imu_mean)) / f32(imu_std)
    det = torch.tensor(det).permute(1, 0, 2, 3).reshape(T * S, -1, 4).double()
    counts = torch.tensor(counts).t().reshape(-1)
    depth = torch.tensor(depth).permute(1, 0, 2, 3).reshape(T * S, 1, cfg["depth_height"], cfg["depth_width"]).double()
    imu = torch.tensor(imu).permute(1, 0, 2).reshape(T * S, IMU).double()
    N = T * S

    # Detections: shared layers per valid box, pooled over the frame's boxes (0 when none).
    layers, i = [], 4
    for o in cfg["det_layers"]:
        layers.append(P.linear(i, o))
        i = o
    det_fc = P.linear(i, cfg["det_fc"])
    pool = {"mean": lambda x: x.mean(0), "sum": lambda x: x.sum(0), "max": lambda x: x.max(0).values}[cfg["det_pool"]]
    pooled = []
    for c in range(N):
        x = det[c, :counts[c]]
        for w, b in layers:
            x = leaky(x @ w.t() + b)
        pooled.append(pool(x) if counts[c] > 0 else torch.zeros(i, dtype=torch.float64))
    f_det = leaky(torch.stack(pooled) @ det_fc[0].t() + det_fc[1])

    # Depth: stem, depthwise-separable blocks, 1-D conv along the width, FC.
    w, b = P.conv2d(1, cfg["depth_stem"], 3)
    x = leaky(F.conv2d(depth, w, b, stride=2, padding=1))
    c = cfg["depth_stem"]
    for o in cfg["depth_blocks"]:
        w, b = P.depthwise(c, 3)
        x = leaky(F.conv2d(x, w, b, stride=2, padding=1, groups=c))
        w, b = P.linear(c, o)
        x = leaky(torch.einsum("nchw,oc->nohw", x, w) + b[None, :, None, None])
        c = o
    _, c, h, wd = x.shape
    x = x.permute(0, 2, 1, 3).reshape(N, h * c, wd)  # feature = row * channels + channel
    ch, k = h * c, cfg["depth_conv1d_kernel"]
    for o in cfg["depth_conv1d"]:
        w, b = P.conv1d(ch, o, k)
        x = leaky(F.conv1d(F.pad(x, ((k - 1) // 2, k - 1 - (k - 1) // 2)), w, b))
        ch = o
    x = x.permute(0, 2, 1).reshape(N, wd * ch)  # feature = position * channels + channel
    w, b = P.linear(wd * ch, cfg["depth_fc"])
    f_depth = leaky(x @ w.t() + b)

    # IMU.
    x, i = imu, IMU
    for o in cfg["imu_layers"]:
        w, b = P.linear(i, o)
        x = leaky(x @ w.t() + b)
        i = o
    w, b = P.linear(i, cfg["imu_fc"])
    f_imu = leaky(x @ w.t() + b)

    # TCN over each sequence: (S, C, T).
    feat = torch.cat([f_det, f_depth, f_imu], 1).reshape(T, S, -1).permute(1, 2, 0)
    x, i, k = feat, feat.shape[1], cfg["tcn_kernel"]
    C = cfg["tcn_channels"]
    for d in cfg["tcn_dilations"]:
        w, b = P.conv1d(i, C, k)
        z = F.conv1d(F.pad(x, ((k - 1) * d, 0)), w, b, dilation=d)
        g, beta = P.take(C), P.take(C)
        y = F.layer_norm(z.transpose(1, 2), (C,), g, beta, eps=1e-5).transpose(1, 2)
        y = F.relu(y)
        if i != C:
            w, b = P.linear(i, C)
            res = torch.einsum("sit,oi->sot", x, w) + b[None, :, None]
        else:
            res = x
        x, i = y + res, C

    # Head.
    x = x.permute(0, 2, 1)  # (S, T, C)
    for o in cfg["head_layers"]:
        w, b = P.linear(i, o)
        x = leaky(x @ w.t() + b)
        i = o
    w, b = P.linear(i, 3)
    assert P.at == P.flat.numel(), f"used {P.at} of {P.flat.numel()} parameters"
    return torch.tanh(x @ w.t() + b) * v_max


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dump", required=True, help="path of the crosscheck_dump executable")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.dump, tmp], check=True)
        cfg, v_max, stats, params = read_weights(f"{tmp}/weights.bin")
        raw = open(f"{tmp}/case.bin", "rb").read()
    S, T, K, h, w = struct.unpack_from("<5i", raw, 0)
    at = 20

    def take(dtype, n):
        nonlocal at
        a = np.frombuffer(raw, dtype, n, at)
        at += a.nbytes
        return a

    det = take("<f4", S * T * K * 4).reshape(S, T, K, 4)
    counts = take("<i4", S * T).reshape(S, T)
    depth = take("<f4", S * T * h * w).reshape(S, T, h, w)
    imu = take("<f4", S * T * IMU).reshape(S, T, IMU)
    out_d = take("<f8", T * S * 3).reshape(T, S, 3)
    out_f = take("<f4", T * S * 3).reshape(T, S, 3)
    R = take("<f8", T * S * 3).reshape(T, S, 3)
    grad = take("<f8", len(params))
    assert at == len(raw)

    P = Params(params)
    out = student_forward(cfg, v_max, stats, P, det, counts, depth, imu)  # (S, T, 3)
    (out * torch.tensor(R).permute(1, 0, 2)).sum().backward()
    ref = out.detach().permute(1, 0, 2).numpy()
    g = P.flat.grad.numpy()

    err_out = np.abs(ref - out_d).max() / np.abs(ref).max()
    err_float = np.abs(ref - out_f).max() / np.abs(ref).max()
    err_grad = np.abs(g - grad).max() / np.abs(g).max()
    print(f"parameters {len(params)}, outputs {ref.size}")
    print(f"outputs  C++ double vs torch: max rel err {err_out:.3e}")
    print(f"outputs  C++ float  vs torch: max rel err {err_float:.3e}")
    print(f"gradient C++ double vs torch: max rel err {err_grad:.3e}")
    ok = err_out < 1e-10 and err_float < 1e-4 and err_grad < 1e-9
    print("AGREE" if ok else "DISAGREE")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
