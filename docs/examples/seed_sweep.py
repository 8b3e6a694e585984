"""A seed sweep in Python (docs/python.md): narrow_gap with a small body over seeds 1..N on both
backends; success, simulated time and max strain per seed, plotted with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/seed_sweep.py [N] [OUT.png]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

import softplan  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main(seeds, out):
    scene = softplan.load_scene(ROOT / "scenes" / "narrow_gap.yaml").with_overrides(
        {"body.mesh": {"type": "icosphere", "level": 2, "radius": 0.25}})
    fig, (ax_time, ax_strain) = plt.subplots(1, 2, figsize=(9, 3.5))
    for backend, marker in (("native", "o"), ("bullet", "s")):
        rows = []
        for seed in range(1, seeds + 1):
            r = softplan.run(scene, backend=backend, seed=seed)
            rows.append((seed, r.success, r.report["simulated_seconds"],
                         r.report["max_spring_strain"]))
            print(f"{backend} seed {seed}: {r.outcome}, {r.report['simulated_seconds']:.2f} s, "
                  f"max strain {r.report['max_spring_strain']:.3f}")
        ok = sum(1 for row in rows if row[1])
        label = f"{backend} ({ok}/{seeds} reached the goal)"
        ax_time.plot([r[0] for r in rows], [r[2] for r in rows], marker, label=label)
        ax_strain.plot([r[0] for r in rows], [r[3] for r in rows], marker, label=backend)
    ax_time.set(xlabel="seed", ylabel="simulated time to the goal (s)")
    ax_strain.set(xlabel="seed", ylabel="max spring strain")
    ax_strain.axhline(scene.limits["max_spring_strain"], color="red", lw=0.8, label="limit")
    ax_time.legend(fontsize=8)
    ax_strain.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5,
         sys.argv[2] if len(sys.argv) > 2 else "seed_sweep.png")
