"""Running a setup through the driver: the same run as the CLI's, the progress callback, an
exception in it stopping the run with a checkpoint, resuming, and bad overrides."""

import os
import threading
import time

import numpy as np
import pytest

import flowlayer
from conftest import RUN_OVERRIDES, TINY_DRUM


class Stop(Exception):
    pass


def last_frame(path):
    return flowlayer.read_frames(path)[-1]


def assert_same_run(a, b):
    fa, fb = flowlayer.read_frames(a), flowlayer.read_frames(b)
    assert [f.time for f in fa] == [f.time for f in fb]
    np.testing.assert_array_equal(fa[-1].ids, fb[-1].ids)
    np.testing.assert_array_equal(fa[-1].positions, fb[-1].positions)  # bit for bit
    np.testing.assert_array_equal(fa[-1].velocities, fb[-1].velocities)


def test_the_resolved_setup_is_the_cli_runs(cli_run):
    text = flowlayer.setup_toml("drum", setup_file=TINY_DRUM, overrides={**RUN_OVERRIDES, "protocol.threads": 1})
    assert text == flowlayer.read_frame(cli_run).setup.setup_text


def test_a_run_equals_the_cli_run_and_reports_increasing_progress(cli_run, workdir):
    seen = []
    out = workdir / "py.h5"
    r = flowlayer.run_setup("drum", out, setup_file=TINY_DRUM, overrides=RUN_OVERRIDES, threads=1,
                            progress=lambda t, end: seen.append((t, end)))
    assert r["end"] == "complete" and r["frames"] == len(flowlayer.read_frames(cli_run))
    assert len(seen) >= 3
    times = [t for t, _ in seen]
    assert all(b > a for a, b in zip(times, times[1:]))
    assert all(end == pytest.approx(0.06 + 0.1 + 0.15) for _, end in seen) and times[-1] <= seen[0][1]
    assert_same_run(out, cli_run)


def test_an_exception_in_the_callback_stops_the_run_with_a_checkpoint(cli_run, workdir):
    out = workdir / "stopped.h5"
    calls = []

    def progress(t, end):
        calls.append(t)
        if len(calls) == 5:
            raise Stop(f"at t = {t}")

    with pytest.raises(Stop, match="at t = "):
        flowlayer.run_setup("drum", out, setup_file=TINY_DRUM, overrides=RUN_OVERRIDES, threads=1, progress=progress)
    assert len(calls) == 5
    assert not out.exists() and os.path.exists(f"{out}.partial") and os.path.exists(f"{out}.ckpt")
    with pytest.raises(flowlayer.InputError, match="unfinished run"):
        flowlayer.run_setup("drum", out, setup_file=TINY_DRUM, overrides=RUN_OVERRIDES, threads=1)
    r = flowlayer.run_setup("drum", out, resume=True, threads=1)
    assert r["end"] == "complete" and not os.path.exists(f"{out}.ckpt")
    assert_same_run(out, cli_run)


def test_stop_at_ends_with_a_checkpoint(workdir):
    out = workdir / "stop_at.h5"
    r = flowlayer.run_setup("drum", out, setup_file=TINY_DRUM, overrides=RUN_OVERRIDES, threads=1, stop_at=0.02)
    assert r["end"] == "stopped" and r["time"] == pytest.approx(0.02, abs=1e-4) and os.path.exists(r["checkpoint"])


def test_bad_overrides_raise_naming_the_key(workdir):
    with pytest.raises(flowlayer.InputError) as e:
        flowlayer.setup_toml("drum", overrides={"protocol.rpmm": 3.0})
    assert "overrides" in str(e.value) and "protocol.rpmm" in str(e.value)
    with pytest.raises(flowlayer.InputError, match="geometry.diameter"):
        flowlayer.run_setup("drum", workdir / "bad.h5", overrides={"geometry.diameter": -0.04}, stop_at=1e-3)
    with pytest.raises(flowlayer.InputError, match="kind"):
        flowlayer.setup_toml("silo")


def test_the_run_releases_the_gil(workdir):
    # The run goes on in another thread while this one keeps running Python: with the GIL free
    # during the run this thread runs all along (many iterations, no gap as long as the run);
    # with the GIL held by the call it could not run at all until the call returned.
    ticks, running = [], threading.Event()

    def run():
        running.set()
        flowlayer.run_setup("drum", workdir / "gil.h5", setup_file=TINY_DRUM, overrides=RUN_OVERRIDES, threads=1,
                            stop_at=0.1)

    t = threading.Thread(target=run)
    t.start()
    running.wait()
    start = time.monotonic()
    while t.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    t.join()
    took = time.monotonic() - start
    gaps = [b - a for a, b in zip([start] + ticks, ticks)]
    assert len(ticks) >= 3 and max(gaps) < 0.5 * took, (len(ticks), max(gaps), took)
