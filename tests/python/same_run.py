"""Comparing two runs for bit-identical results (test_pickle.py, test_threads.py)."""
import numpy as np

# Wall-clock figures differ between any two runs; everything else must not.
_TIMINGS = ("wall_seconds", "plan_seconds")


def timeless(value):
    """The report with its wall-clock figures left out, at any depth."""
    if isinstance(value, dict):
        return {k: timeless(v) for k, v in value.items()
                if k in ("simulated_seconds",) or not (k in _TIMINGS or k.endswith("_seconds"))}
    if isinstance(value, list):
        return [timeless(v) for v in value]
    return value


def essence(result):
    """What two runs of the same scene must agree on, bit for bit: the report less its timings,
    every trajectory column and the roadmap."""
    roadmap = result.roadmap or {}
    return (timeless(result.report),
            {k: np.asarray(v) for k, v in result.trajectory.items()},
            {k: np.asarray(v) for k, v in roadmap.items()})


def assert_same_run(a, b):
    report_a, columns_a, roadmap_a = essence(a) if not isinstance(a, tuple) else a
    report_b, columns_b, roadmap_b = essence(b) if not isinstance(b, tuple) else b
    assert report_a == report_b
    assert columns_a.keys() == columns_b.keys() and roadmap_a.keys() == roadmap_b.keys()
    for name in columns_a:
        assert np.array_equal(columns_a[name], columns_b[name]), name
    for name in roadmap_a:
        assert np.array_equal(roadmap_a[name], roadmap_b[name]), name
