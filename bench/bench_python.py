"""The Python bindings' step overhead (docs/performance.md, "Python"): sim.step(1000) from Python
against the same 1000 steps in a tight C++ loop (softplan._softplan._time_steps_in_cpp), both in
this process, alternated, best of R rounds; 642- and 10 242-node bodies, both backends.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py [ROUNDS]
"""
import pathlib
import sys
import time

import softplan
from softplan import _softplan

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main(rounds):
    base = softplan.load_scene(ROOT / "scenes" / "drop_low_pressure.yaml").with_overrides(
        {"world.gravity": [0, 0, 0], "obstacles": []})
    print("backend,nodes,python_s,cpp_s,ratio")
    for level in (3, 5):
        # Lighter nodes on the finer body: a smaller step keeps it stable.
        scene = base.with_overrides({"body.mesh": {"type": "icosphere", "level": level,
                                                   "radius": 0.5},
                                     "simulation.dt": 1e-3 if level == 3 else 2e-4})
        for backend in ("native", "bullet"):
            n = 1000 if level == 3 else 100
            py_best = cpp_best = float("inf")
            for _ in range(rounds):
                sim = softplan.Simulator(scene, backend=backend)
                start = time.perf_counter()
                taken = sim.step(n)
                py_best = min(py_best, time.perf_counter() - start)
                cpp_best = min(cpp_best, _softplan._time_steps_in_cpp(scene, backend, n))
                if taken != n or not sim.status["ok"]:
                    sys.exit(f"{backend} level {level}: unstable after {taken} steps")
            print(f"{backend},{sim.node_count},{py_best:.4f},{cpp_best:.4f},"
                  f"{py_best / cpp_best:.3f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
