#!/usr/bin/env python3
"""Equal-time efficiency of caustic's integrators against Mitsuba 3's path tracer (llvm_ad_rgb).

For each scene:
  1. a reference: two independent Mitsuba renders at --reference-spp (the "twins"), made
     once and kept in --out/refs (keyed by the scene file's hash); their mean is the
     reference and half their relMSE against each other estimates its own noise, which is
     subtracted from every error below (--no-twin-correction to keep it);
  2. caustic renders for --seconds of wall time (`caustic render --time`), with each of
     --integrators (default path);
  3. Mitsuba renders at a sample count calibrated in this run to the same wall time
     (two short runs fit its fixed cost of loading and compiling plus a cost per sample),
     in passes of at most --mitsuba-pass-spp samples (not with --no-mitsuba);
  4. prints, for each of --seconds, relMSE (mean over pixels of (x - r)^2 / (r^2 + 0.01), the worst 0.1% of
     pixels left out), seconds, samples per pixel, efficiency caustic / Mitsuba (relMSE x
     seconds of Mitsuba over caustic's; higher is better), the same by each process's CPU
     time (steadier than wall time on a shared machine), and the image means with the
     reference's, and each integrator's relMSE over caustic's path tracer's;
  5. with --rounds 2 or more, caustic's own noise estimate also over half the relMSE
     between its first two rounds' images (seeds 11 and 12): the error that differs
     between seeds, what the estimate claims to measure, with no reference's noise in it.

Needs `pip install mitsuba==3.9.1 numpy` and `apt-get install libllvm19` (with only LLVM 14 and 15
present drjit aborted on this machine; see ../shared/tools/mitsuba_reference.py).
Usage:
    python3 scripts/equal_time.py scenes/box_glass_mirror.toml [...] --seconds 30
        [--reference-spp 4096] [--rounds 1] [--threads 2] [--out /tmp/caustic-equal-time]
        [--integrators path,photon,sppm,path@uniform] [--no-mitsuba]
    An integrator NAME@uniform renders with adaptive sampling off (`--adaptive off`), beside the
    default; the table's last column is caustic's own noise estimate over the measured relMSE.
    With several budgets (--seconds 8,30,240) it also writes --out/SCENE_error_vs_time.csv and
    its log-log plot, SCENE_error_vs_time.png (`caustic bench plot`).
"""
import argparse, hashlib, os, re, resource, subprocess, sys, time
import numpy as np

# The EXR reader, the relMSE metric and the tool's paths are mitsuba_check.py's.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mitsuba_check import MITSUBA_TOOL, ROOT, read_exr, rel_mse  # noqa: E402


def child_cpu():
    """CPU seconds (user + system) of every finished child process so far."""
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def mitsuba(scene, out, spp, seed, pass_spp):
    """Renders with Mitsuba; returns its own render wall time (load excluded, JIT included)
    and the samples per pixel it rendered; `mitsuba.cpu` is the whole process's CPU time."""
    passes = max(1, -(-spp // pass_spp))
    per = max(1, round(spp / passes))
    c0 = child_cpu()
    r = subprocess.run([sys.executable, MITSUBA_TOOL, scene, out, "--spp", str(per), "--passes", str(passes),
                        "--seed", str(seed)], check=True, capture_output=True, text=True)
    mitsuba.cpu = child_cpu() - c0
    m = re.search(r"([0-9.]+) s\s*$", r.stdout.strip())
    return float(m.group(1)), per * passes


def caustic(binary, scene, out, seconds, seed, threads, integrator):
    """Renders with caustic's `integrator` for `seconds` (`NAME@uniform`: with adaptive
    sampling off); returns (whole-process seconds, spp); `caustic.cpu` is the process's CPU
    time and `caustic.estimate` the relMSE it estimated of its own image (NaN if none)."""
    name, _, variant = integrator.partition("@")
    extra = ["--adaptive", "off"] if variant == "uniform" else []
    t0, c0 = time.perf_counter(), child_cpu()
    r = subprocess.run([binary, "render", scene, "-o", out, "--time", str(seconds), "--seed", str(seed),
                        "--integrator", name, "--threads", str(threads)] + extra, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    caustic.cpu = child_cpu() - c0
    e = re.search(r"noise estimate: relMSE ([0-9.eE+-]+)", r.stdout)
    caustic.estimate = float(e.group(1)) if e else float("nan")
    m = re.search(r"(\d+) spp", r.stdout + r.stderr)
    return wall, int(m.group(1)) if m else -1


def scene_key(path):
    """The scene file's hash; with a tag when a mesh is shaded flat (references made before
    mitsuba_render.py shaded such meshes smooth and must not be reused)."""
    import tomllib
    from mitsuba_render import flat_meshes
    data = open(path, "rb").read()
    if flat_meshes(tomllib.loads(data.decode()), os.path.dirname(os.path.abspath(path))):
        data += b"\0flat meshes"
    return hashlib.sha256(data).hexdigest()[:10]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--seconds", default="30", help="wall-time budgets, comma-separated (several: a CSV and a log-log plot per scene)")
    ap.add_argument("--reference-spp", type=int, default=4096)
    ap.add_argument("--rounds", type=int, default=1, help="renders per renderer (medians reported)")
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--mitsuba-pass-spp", type=int, default=256)
    ap.add_argument("--no-twin-correction", action="store_true")
    ap.add_argument("--out", default="/tmp/caustic-equal-time")
    ap.add_argument("--caustic", default=os.path.join(ROOT, "target", "release", "caustic"))
    ap.add_argument("--integrators", default="path",
                    help="caustic integrators to render, comma-separated (each against Mitsuba's path tracer)")
    ap.add_argument("--no-mitsuba", action="store_true", help="only caustic's integrators (the reference is still Mitsuba's)")
    ap.add_argument("--no-reference", action="store_true",
                    help="no Mitsuba at all (a scene Mitsuba cannot convert): with --rounds 2, only the noise "
                         "estimate over the seeds' difference")
    a = ap.parse_args()
    a.no_mitsuba |= a.no_reference
    times = [float(t) for t in a.seconds.split(",")]
    os.makedirs(os.path.join(a.out, "refs"), exist_ok=True)
    rows = []
    between = {}  # (scene, seconds, integrator): half the relMSE between rounds 0 and 1
    for scene in a.scenes:
        name = os.path.splitext(os.path.basename(scene))[0]
        key = scene_key(scene)
        refs = []
        for k in (() if a.no_reference else (1, 2)):
            p = os.path.join(a.out, "refs", f"{name}_{key}_{a.reference_spp}spp_twin{k}.exr")
            if not os.path.exists(p):
                t, _ = mitsuba(scene, p, a.reference_spp, 1000 + k, a.mitsuba_pass_spp)
                print(f"  reference {p}: {t:.1f} s", file=sys.stderr)
            refs.append(read_exr(p))
        if a.no_reference:
            ref, ref_noise = None, 0.0
        else:
            ref = 0.5 * (refs[0] + refs[1])
            # relMSE(r1, r2) ~ 2 e; the mean of the twins carries e / 2.
            ref_noise = 0.0 if a.no_twin_correction else 0.25 * rel_mse(refs[0], refs[1])
        # Without a reference every error against it is NaN (shown as "-").
        error = (lambda img: max(rel_mse(img, ref) - ref_noise, 0.0)) if ref is not None else (lambda img: float("nan"))
        ref_mean = ref.mean() if ref is not None else float("nan")

        integrators = a.integrators.split(",")
        fixed = rate = None
        if not a.no_mitsuba:
            # Mitsuba's cost model in this run: fixed + spp / rate.
            probe = os.path.join(a.out, f"{name}_mitsuba_probe.exr")
            t_lo, s_lo = mitsuba(scene, probe, 16, 7, a.mitsuba_pass_spp)
            t_hi, s_hi = mitsuba(scene, probe, 128, 8, a.mitsuba_pass_spp)
            rate = (s_hi - s_lo) / max(t_hi - t_lo, 1e-3)
            fixed = max(t_lo - s_lo / rate, 0.0)
        for seconds in times:
            res = {i: [] for i in integrators}
            if not a.no_mitsuba:
                m_spp = max(1, int((seconds - fixed) * rate))
                res["mitsuba"] = []
            tag = f"{seconds:g}s"
            for r in range(a.rounds):
                for integ in integrators:
                    cpath = os.path.join(a.out, f"{name}_{integ}_{tag}_{r}.exr")
                    t, spp = caustic(a.caustic, scene, cpath, seconds, 11 + r, a.threads, integ)
                    img = read_exr(cpath)
                    res[integ].append((error(img), t, spp, img.mean(), caustic.cpu,
                                       caustic.estimate))
                    if r == 1:
                        first = read_exr(os.path.join(a.out, f"{name}_{integ}_{tag}_0.exr"))
                        between[(name, seconds, integ)] = 0.5 * rel_mse(first, img)
                if not a.no_mitsuba:
                    mpath = os.path.join(a.out, f"{name}_mitsuba_{tag}_{r}.exr")
                    t, spp = mitsuba(scene, mpath, m_spp, 101 + r, a.mitsuba_pass_spp)
                    img = read_exr(mpath)
                    res["mitsuba"].append((error(img), t, spp, img.mean(), mitsuba.cpu,
                                           float("nan")))
            med = {k: tuple(float(np.median([x[i] for x in v])) for i in range(6)) for k, v in res.items()}
            rows.append((name, seconds, med, ref_mean))
            for k, c in med.items():
                print(f"{name} {k} {tag}: relMSE {c[0]:.4g} in {c[1]:.1f} s ({c[2]:.0f} spp, mean {c[3]:.5f}, CPU {c[4]:.1f} s); "
                      f"reference mean {ref_mean:.5f} (its noise {ref_noise:.2g})", file=sys.stderr, flush=True)
        if len(times) > 1 and not a.no_reference:
            plot(a, name, [row for row in rows if row[0] == name])

    for seconds in times:
        reference = "none" if a.no_reference else f"Mitsuba 2 x {a.reference_spp} spp" + (
            "" if a.no_twin_correction else " (its noise subtracted)")
        print(f"\n{seconds:g} s each, {a.threads} threads, {a.rounds} round(s), reference: {reference}\n")
        print("| scene | renderer | relMSE | s | spp | relMSE / caustic path's | efficiency / Mitsuba's | by CPU time "
              "| mean / reference's | its estimate / relMSE | its estimate / seeds' difference |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for name, sec, med, ref_mean in rows:
            if sec != seconds:
                continue
            m, p = med.get("mitsuba"), med.get("path")
            for k, c in med.items():
                eff = f"{(m[0] * m[1]) / (c[0] * c[1]):.2f}" if m and c[0] > 0 else "-"
                eff_cpu = f"{(m[0] * m[4]) / (c[0] * c[4]):.2f}" if m and c[0] > 0 else "-"
                vs_path = f"{c[0] / p[0]:.2f}" if p and p[0] > 0 else "-"
                label = "Mitsuba 3 path" if k == "mitsuba" else f"caustic {k}"
                est = f"{c[5] / c[0]:.2f}" if c[5] == c[5] and c[0] > 0 else "-"
                b = between.get((name, sec, k), 0.0)
                est_seeds = f"{c[5] / b:.2f}" if c[5] == c[5] and b > 0 else "-"
                print(f"| {name} | {label} | {c[0]:.4g} | {c[1]:.1f} | {c[2]:.0f} | {vs_path} | {eff} | {eff_cpu} "
                      f"| {c[3] / ref_mean:.4f} | {est} | {est_seeds} |")


def plot(a, name, rows):
    """Writes --out/NAME_error_vs_time.csv (every renderer's median at every budget) and its
    log-log plot, drawn by `caustic bench plot`."""
    csv = os.path.join(a.out, f"{name}_error_vs_time.csv")
    with open(csv, "w") as f:
        f.write("renderer,budget,seconds,spp,relMSE,mean_over_reference,cpu_seconds\n")
        for _, sec, med, ref_mean in rows:
            for k, c in med.items():
                label = "Mitsuba 3 path" if k == "mitsuba" else f"caustic {k}"
                f.write(f"{label},{sec:g},{c[1]:.3f},{c[2]:.0f},{c[0]:.6e},{c[3] / ref_mean:.5f},{c[4]:.2f}\n")
    png = os.path.join(a.out, f"{name}_error_vs_time.png")
    subprocess.run([a.caustic, "bench", "plot", csv, "-o", png, "--title", f"{name}: relMSE against time, {a.threads} threads",
                    "--y-label", "relMSE less the reference's noise" if not a.no_twin_correction else "relMSE"],
                   check=True)


if __name__ == "__main__":
    main()
