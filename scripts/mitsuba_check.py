#!/usr/bin/env python3
"""Checks caustic's path tracer against Mitsuba 3 on a scene, within their noise.

Renders the scene twice with each renderer (independent seeds), then compares:
  - the noise of each renderer: relMSE between its own two images (2 sigma^2 / (r^2+0.01));
  - the cross error: relMSE between caustic and Mitsuba images. Without bias it equals the
    mean of the two noise figures; `ratio` = cross / expected, about 1 when they agree;
  - the mean image value of each, and their difference in units of its standard error (z).

Needs `pip install mitsuba numpy` and the shared mitsuba_reference.py tool, run through
scripts/mitsuba_render.py. Usage:
    python3 scripts/mitsuba_check.py scenes/cornell.toml --spp 2048 [--out /tmp/check]
"""
import argparse, os, subprocess, sys
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# The shared tool, with meshes whose OBJ has no normals shaded flat as caustic shades them.
MITSUBA_TOOL = os.path.join(HERE, "mitsuba_render.py")


def read_exr(path):
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    return np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]


def rel_mse(x, r):
    e = ((x - r) ** 2 / (r ** 2 + 0.01)).mean(axis=2).ravel()
    keep = len(e) - int(len(e) * 0.001)
    return float(np.sort(e)[:keep].mean())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("--spp", type=int, default=2048)
    ap.add_argument("--out", default="/tmp/caustic-mitsuba-check")
    ap.add_argument("--caustic", default=os.path.join(ROOT, "target", "release", "caustic"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    name = os.path.splitext(os.path.basename(a.scene))[0]
    c = [os.path.join(a.out, f"{name}_caustic{k}.exr") for k in (1, 2)]
    m = [os.path.join(a.out, f"{name}_mitsuba{k}.exr") for k in (1, 2)]
    for k in range(2):
        if not os.path.exists(m[k]):
            subprocess.run([sys.executable, MITSUBA_TOOL, a.scene, m[k], "--spp", str(a.spp), "--seed", str(101 + k)], check=True)
        if not os.path.exists(c[k]):
            subprocess.run([a.caustic, "render", a.scene, "-o", c[k], "--spp", str(a.spp), "--seed", str(11 + k), "--integrator", "path"], check=True)
    C = [read_exr(p) for p in c]
    M = [read_exr(p) for p in m]
    noise_c = rel_mse(C[0], C[1])
    noise_m = rel_mse(M[0], M[1])
    cross = np.mean([rel_mse(C[i], M[j]) for i in range(2) for j in range(2)])
    expected = 0.5 * (noise_c + noise_m)
    ca, ma = (C[0] + C[1]) / 2, (M[0] + M[1]) / 2
    d = (C[0] - M[0]).mean(axis=2).ravel()
    z = float((ca.mean() - ma.mean()) / (d.std() / np.sqrt(len(d)) / np.sqrt(2)))
    print(f"{name}: {a.spp} spp x 2 seeds each")
    print(f"  noise relMSE   caustic {noise_c:.4e}   mitsuba {noise_m:.4e}")
    print(f"  cross relMSE   {cross:.4e}   expected without bias {expected:.4e}   ratio {cross / expected:.3f}")
    print(f"  mean value     caustic {ca.mean():.5f}   mitsuba {ma.mean():.5f}   diff {100 * (ca.mean() / ma.mean() - 1):+.3f}%   z {z:+.2f}")


if __name__ == "__main__":
    main()
