"""Runs and simulators in Python threads: the GIL is released while they compute, the step
callback takes it back, and concurrent runs give bit for bit what the same runs give one after
another."""
import threading

import numpy as np
import pytest

import softplan
from same_run import assert_same_run

SMALL_BODY = {"body.mesh": {"type": "icosphere", "level": 2, "radius": 0.25}}


def three_runs(scenes):
    """Short runs of different kinds: planning on each backend and a free drop."""
    gap = softplan.load_scene(scenes / "narrow_gap.yaml").with_overrides(SMALL_BODY)
    drop = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.2})
    return [(gap, {"seed": 3}), (gap, {"seed": 4, "backend": "bullet"}), (drop, {})]


def in_threads(work):
    """Calls each of `work` in a thread of its own, all started together; their results."""
    results = [None] * len(work)
    errors = []
    start = threading.Barrier(len(work))

    def body(i):
        try:
            start.wait()
            results[i] = work[i]()
        except BaseException as e:  # re-raised below, in the test's thread
            errors.append(e)

    threads = [threading.Thread(target=body, args=(i,)) for i in range(len(work))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    return results


def recorded_run(scene, options):
    seen = []
    result = softplan.run(scene, on_step=lambda record: seen.append(record["time"]), **options)
    return result, seen


def test_runs_in_threads_equal_the_same_runs_one_after_another(scenes):
    runs = three_runs(scenes)
    one_by_one = [recorded_run(scene, options) for scene, options in runs]
    together = in_threads([lambda s=scene, o=options: recorded_run(s, o) for scene, options in runs])
    for (alone, seen_alone), (threaded, seen_threaded) in zip(one_by_one, together):
        assert_same_run(threaded, alone)
        # Each thread's callback saw its own run's records, every one, in order.
        assert seen_threaded == seen_alone == list(alone.trajectory["time"])
    assert one_by_one[0][0].report["backend"] == "native"
    assert one_by_one[1][0].report["backend"] == "bullet"


def counted_while(work):
    """How often this thread got to run while `work` ran in another one."""
    started = threading.Event()
    thread = threading.Thread(target=lambda: (started.set(), work()))
    thread.start()
    started.wait()
    count = 0
    while thread.is_alive():
        count += 1
    thread.join()
    return count


def test_a_run_and_a_step_release_the_gil(scenes):
    drop = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.3})
    # Held for the whole call, this thread would not run again until it returned.
    assert counted_while(lambda: softplan.run(drop)) > 1000
    sim = softplan.Simulator(drop)
    assert counted_while(lambda: sim.step(300)) > 1000
    assert sim.step_count == 300


def test_a_simulator_stepping_in_another_thread_refuses_other_calls(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    sim = softplan.Simulator(scene)
    refusals = []
    thread = threading.Thread(target=sim.step, args=(1000,))
    thread.start()
    while thread.is_alive():
        try:
            sim.positions
        except RuntimeError as e:
            refusals.append(str(e))
    thread.join()
    assert refusals, "the step ended before this thread saw it"
    assert "stepping in another thread" in refusals[0]
    assert sim.step_count == 1000  # the refused calls did not disturb the step
    alone = softplan.Simulator(scene)
    alone.step(1000)
    assert np.array_equal(sim.positions, alone.positions)


def test_a_callback_error_in_one_thread_leaves_the_others_alone(scenes):
    drop = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.2})

    def failing():
        def stop(record):
            if record["index"] == 3:
                raise KeyError("stop")
        with pytest.raises(KeyError):
            softplan.run(drop, on_step=stop)
        return "raised"

    alone = softplan.run(drop)
    failed, fine = in_threads([failing, lambda: softplan.run(drop)])
    assert failed == "raised"
    assert_same_run(fine, alone)
