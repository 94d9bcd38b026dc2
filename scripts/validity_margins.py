#!/usr/bin/env python3
"""How far runs stay from the physical-validity monitors (doc/model.md
"Physical validity"), recomputed from their traces with numpy alone.

Usage: validity_margins.py STEWART_RUN SPEC.yaml... [--set KEY=VALUE]... [--doc]
Runs each spec into a temporary folder and prints, as a Markdown table, per
run: the least
distance of the true and estimated θy from ±π/2 (rad), the least height of a
platform joint or the origin above the base plane (m) and the least
σ_min/σ_max of the true B(q). The geometry is read from each run's resolved
spec (the trace's `spec` attribute), so any platform is measured; extra
`--set` arguments apply to every spec. With --doc the table is also written
into doc/cli.md, between its `validity` markers (scripts/doc_tables.py).
Runs under /usr/bin/python3 (h5py,
numpy); tests/cli/validity_test.py imports its geometry.
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402


def rotation(theta):
    """R = Rz(θz) Ry(θy) Rx(θx), for an (N, 3) array of angles: (N, 3, 3)."""
    a, b, g = theta[:, 0], theta[:, 1], theta[:, 2]
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    return np.stack([np.stack([cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa], -1),
                     np.stack([sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa], -1),
                     np.stack([-sb, cb * sa, cb * ca], -1)], -2)


def platform_of(spec_text):
    """Base and platform joints (6, 3) from the resolved spec's platform keys."""
    def value(key):
        m = re.search(r"^  %s: (.+)$" % key, spec_text, re.M)
        return m.group(1)
    rb, rp = float(value("base_radius")), float(value("platform_radius"))
    ab = np.radians([float(x) for x in value("base_angles_deg").strip("[]").split(",")])
    ap = np.radians([float(x) for x in value("platform_angles_deg").strip("[]").split(",")])
    base = np.stack([rb * np.cos(ab), rb * np.sin(ab), 0 * ab], 1)
    plat = np.stack([rp * np.cos(ap), rp * np.sin(ap), 0 * ap], 1)
    return base, plat


def margins(q, x_hat, base, plat):
    R = rotation(q[:, 3:])
    Rp = np.einsum("nij,kj->nki", R, plat)                  # (N, 6, 3): R p_i
    heights = np.concatenate([q[:, 2:3], q[:, 2:3] + Rp[:, :, 2]], 1)  # origin, joints
    S = q[:, None, :3] + Rp - base[None]                    # leg vectors
    s = S / np.linalg.norm(S, axis=2, keepdims=True)
    B = np.concatenate([s, np.cross(Rp, s)], 2)             # rows: legs (Bᵀ)
    sv = np.linalg.svd(B, compute_uv=False)
    chart = lambda th: np.abs(np.mod(th, np.pi) - np.pi / 2)  # distance to the nearest π/2 + kπ
    return {"chart_true": chart(q[:, 4]).min(), "chart_estimate": chart(x_hat[:, 4]).min(),
            "joint_height": heights.min(), "conditioning": (sv[:, -1] / sv[:, 0]).min()}


def main(argv):
    binary, rest = argv[1], [a for a in argv[2:] if a != "--doc"]
    specs = [a for i, a in enumerate(rest) if a != "--set" and (i == 0 or rest[i - 1] != "--set")]
    extra = [a for i, a in enumerate(rest) if a == "--set" or (i > 0 and rest[i - 1] == "--set")]
    lines = ["| run | least θy distance from ±π/2 (true / estimate) | least joint height | "
             "least σ_min/σ_max of B(q) | status |", "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as d:
        for spec in specs:
            out = os.path.join(d, os.path.basename(spec) + ".h5")
            p = subprocess.run([binary, spec, "-o", out, "-q"] + extra, capture_output=True,
                               text=True)
            if p.returncode not in (0, 3):
                sys.exit(p.stderr)
            with h5py.File(out) as f:
                for name, g in f["/"].items():  # spec order
                    if not isinstance(g, h5py.Group) or "q" not in g:
                        continue
                    base, plat = platform_of(g.attrs["spec"])
                    m = margins(g["q"][()], g["x_hat"][()], base, plat)
                    lines.append("| %s | %.3f / %.3f rad | %.4f m | %.3g | %s |" % (
                        os.path.basename(spec) + ": " + name, m["chart_true"],
                        m["chart_estimate"], m["joint_height"], m["conditioning"],
                        g.attrs["status"]))
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if "--doc" in argv:
        doc_tables.write("doc/cli.md", "validity", text)


if __name__ == "__main__":
    main(sys.argv)
