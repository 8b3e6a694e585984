#!/usr/bin/python3
"""Settled inflation V/V0 of the pressurized icosphere on the native and Bullet backends.

How far Bullet's settled zero-gravity inflation departs from native's as the
pressure rises to V/V0 ~ 3, and whether one constant scale factor on Bullet's pressure (kPR),
found by a calibration run at setup, would close the gap. Standard library only.

For each icosphere level it
  1. measures K = k * sum(L0^2) with one native run (uniform scaling: s(s - 1) = 3 nRT / K,
     s = (V/V0)^(1/3)) and picks nRT values whose native V/V0 span ~1.05 ... 3.0;
  2. runs every point on both backends for T and 1.5 T (settling check) in zero gravity, drag 3/s;
  3. finds, by secant iteration on Bullet's gas_amount (= kPR), the factor f each point needs
     to reach native's V/V0 within 0.05%;
  4. runs Bullet with one factor fitted at the top point (and one at the middle point) for
     every pressure, and reports the residual.
It also measures the rest height of the low-pressure drop (scenes/drop_low_pressure.yaml) on
both backends, as shipped and settled (drag 1/s), with and without friction.

  /usr/bin/python3 scripts/inflation_curve.py [--softplan build/bin/softplan] [--quick]
"""

import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile

RADIUS = 0.5
MASS = 1.0
STIFFNESS = 100.0
DT = 1.0e-3
DRAG = 3.0
SETTLE_TIME = 8.0
TARGETS = [1.05, 1.1, 1.25, 1.5, 2.0, 2.5, 3.0]
QUICK_TARGETS = [1.05, 1.5, 2.0, 3.0]


def zero_g_scene(level, gas, max_time):
    return f"""softplan: 1
world:
  bounds: {{min: [-5, -5, -5], max: [5, 5, 5]}}
  gravity: [0.0, 0.0, 0.0]
body:
  mesh: {{type: icosphere, level: {level}, radius: {RADIUS}}}
  position: [0.0, 0.0, 0.0]
  mass: {MASS}
  stiffness: {STIFFNESS}
  damping: 0.05
  gas_amount: {gas!r}
constraints:
  max_spring_strain: 5.0
  min_volume_ratio: 0.1
simulation:
  dt: {DT}
  max_time: {max_time}
  drag: {DRAG}
"""


class Runner:
    def __init__(self, softplan, folder):
        self.softplan = softplan
        self.folder = folder
        self.count = 0

    def run(self, text, backend, tag):
        self.count += 1
        name = f"{tag}_{backend}_{self.count}"
        scene = os.path.join(self.folder, name + ".yaml")
        out = os.path.join(self.folder, name)
        with open(scene, "w") as f:
            f.write(text)
        proc = subprocess.run([self.softplan, "run", scene, "--backend", backend, "--out", out],
                              capture_output=True, text=True)
        path = os.path.join(out, "report.json")
        if not os.path.exists(path):
            sys.exit(f"{name}: no report (exit {proc.returncode}): {proc.stderr.strip()}")
        with open(path) as f:
            report = json.load(f)
        if report.get("status") != "ok":
            print(f"warning: {name}: status {report.get('status')}: {report.get('message')}",
                  file=sys.stderr)
        return report

    def volume(self, level, gas, backend, max_time=SETTLE_TIME):
        return self.run(zero_g_scene(level, gas, max_time), backend, f"l{level}")[
            "final_volume_ratio"]


def scaling(v):
    s = v ** (1.0 / 3.0)
    return s * (s - 1.0)


def secant_factor(runner, level, gas, target, v_bullet):
    """Factor f on Bullet's gas_amount that gives V/V0 = target (within 0.05%)."""
    f0, v0 = 1.0, v_bullet
    f1 = scaling(target) / scaling(v_bullet)  # the uniform-scaling guess
    v1 = runner.volume(level, gas * f1, "bullet")
    for _ in range(6):
        if abs(v1 / target - 1.0) < 5e-4 or v1 == v0:
            break
        f0, v0, f1 = f1, v1, f1 + (target - v1) * (f1 - f0) / (v1 - v0)
        v1 = runner.volume(level, gas * f1, "bullet")
    return f1, v1


def rest_heights(runner, pool, scene_path):
    with open(scene_path) as f:
        base = f.read()
    settled = base.replace("max_time: 3.0", "max_time: 8.0\n  drag: 1.0")
    frictionless = settled.replace("friction: 0.5", "friction: 0.0")
    cases = [("as shipped (3 s, drag 0, mu 0.5)", base),
             ("settled (8 s, drag 1/s, mu 0.5)", settled),
             ("settled (8 s, drag 1/s, mu 0)", frictionless)]
    jobs = {(label, b): pool.submit(runner.run, text, b, "drop")
            for label, text in cases for b in ("native", "bullet")}
    print("\n### Rest height, drop_low_pressure (nRT 5 J, 642 nodes, R 0.5 m, floor y = 0)\n")
    print("| case | native centroid y (m) | bullet centroid y (m) | gap (bullet − native) / R |"
          " native V/V0 | bullet V/V0 |")
    print("|---|---:|---:|---:|---:|---:|")
    for label, _ in cases:
        n, b = jobs[(label, "native")].result(), jobs[(label, "bullet")].result()
        yn, yb = n["final_centroid"][1], b["final_centroid"][1]
        print(f"| {label} | {yn:.4f} | {yb:.4f} | {100 * (yb - yn) / RADIUS:+.2f}% |"
              f" {n['final_volume_ratio']:.4f} | {b['final_volume_ratio']:.4f} |")


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--softplan", default=os.path.join(here, "build", "bin", "softplan"))
    ap.add_argument("--quick", action="store_true", help="4 pressures, level 3 only")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the scenes and runs")
    args = ap.parse_args()
    if not os.access(args.softplan, os.X_OK):
        sys.exit(f"{args.softplan}: not an executable")
    levels = [3] if args.quick else [2, 3]
    targets = QUICK_TARGETS if args.quick else TARGETS
    folder = tempfile.mkdtemp(prefix="inflation_curve_")
    runner = Runner(args.softplan, folder)
    # Threads, each waiting on one softplan process: --jobs processes at a time.
    pool = concurrent.futures.ThreadPoolExecutor(args.jobs)

    # 1. K per level from one native run at nRT = 5 J; nRT for each target V/V0.
    ks = {lv: pool.submit(runner.volume, lv, 5.0, "native") for lv in levels}
    points = []
    for lv in levels:
        k_sum = 3 * 5.0 / scaling(ks[lv].result())
        for t in targets:
            gas = float(f"{scaling(t) * k_sum / 3:.3g}")
            points.append((lv, gas))

    # 2. Both backends, T and 1.5 T.
    runs = {(p, b, T): pool.submit(runner.volume, p[0], p[1], b, T)
            for p in points for b in ("native", "bullet") for T in (SETTLE_TIME, 1.5 * SETTLE_TIME)}
    res = {k: v.result() for k, v in runs.items()}
    settle = max(abs(res[(p, b, 1.5 * SETTLE_TIME)] / res[(p, b, SETTLE_TIME)] - 1)
                 for p in points for b in ("native", "bullet"))
    vn = {p: res[(p, "native", SETTLE_TIME)] for p in points}
    vb = {p: res[(p, "bullet", SETTLE_TIME)] for p in points}

    # 3. The kPR factor each point needs.
    need = {p: pool.submit(secant_factor, runner, p[0], p[1], vn[p], vb[p]) for p in points}
    need = {p: f.result() for p, f in need.items()}

    # 4. One factor per level, fitted at the top point and at the middle point.
    fits = {}
    for lv in levels:
        pts = [p for p in points if p[0] == lv]
        for which, p_cal in (("top", pts[-1]), ("mid", pts[len(pts) // 2])):
            f = need[p_cal][0]
            fits[(lv, which)] = (f, p_cal, {p: pool.submit(runner.volume, lv, p[1] * f, "bullet")
                                            for p in pts})

    print(f"Settled V/V0, zero gravity: icosphere R {RADIUS} m, M {MASS} kg, k {STIFFNESS} N/m,"
          f" dt {DT} s, drag {DRAG}/s, {SETTLE_TIME:g} s; largest change from {SETTLE_TIME:g} s"
          f" to {1.5 * SETTLE_TIME:g} s: {settle:.1e} (relative).\n")
    print("| nodes | nRT (J) | native V/V0 | bullet V/V0 | bullet/native − 1 | kPR factor needed |"
          " bullet, f fitted at top | bullet, f fitted at mid |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for p in points:
        lv, gas = p
        cols = []
        for which in ("top", "mid"):
            f, p_cal, vols = fits[(lv, which)]
            mark = " (fit)" if p == p_cal else ""
            cols.append(f"{100 * (vols[p].result() / vn[p] - 1):+.2f}%{mark}")
        print(f"| {10 * 4 ** lv + 2} | {gas:g} | {vn[p]:.4f} | {vb[p]:.4f} |"
              f" {100 * (vb[p] / vn[p] - 1):+.2f}% | {need[p][0]:.4f} | {cols[0]} | {cols[1]} |")
    for (lv, which), (f, p_cal, _) in sorted(fits.items()):
        print(f"\nlevel {lv} ({10 * 4 ** lv + 2} nodes), f fitted at {which} (nRT {p_cal[1]:g} J):"
              f" {f:.4f}", end="")
    print()

    rest_heights(runner, pool, os.path.join(here, "scenes", "drop_low_pressure.yaml"))
    pool.shutdown()
    print(f"\n{runner.count} runs", end="")
    if args.keep:
        print(f"; scenes and runs in {folder}")
    else:
        import shutil
        shutil.rmtree(folder)
        print()


if __name__ == "__main__":
    main()
