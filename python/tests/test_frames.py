"""Frames: the readers with the CLI's options, numpy views without copies, frames from arrays, errors."""

import gc
import math
import os

import numpy as np
import pytest

import flowlayer
from conftest import cli, read_csv


def test_module_is_the_built_one():
    built = os.environ.get("PYTHONPATH", "").split(os.pathsep)[0]
    assert built and os.path.dirname(flowlayer.__file__) == os.path.abspath(built)


def write_dump(path, step, rows):
    lines = ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(rows)), "ITEM: BOX BOUNDS ff ff ff"]
    lines += ["-100 100"] * 3 + ["ITEM: ATOMS id type x y z vx vy vz radius"]
    lines += [" ".join(map(str, r)) for r in rows]
    path.write_text("\n".join(lines) + "\n")


def test_dump_read_with_density_time_step_and_length_scale(tmp_path):
    # Two particles in mm and mm/s, no mass column: mass = density * pi d^3 / 6 with d in metres.
    path = tmp_path / "mm.liggghts"
    write_dump(path, 300, [(7, 1, 1.0, 2.0, 3.0, 10.0, 0.0, -5.0, 1.5), (9, 1, -4.0, 0.5, 8.0, 0.0, 2.0, 0.0, 0.5)])
    (f,) = flowlayer.read_frames(path, density=2000.0, dt=1e-5, length_scale=1e-3)
    assert f.step == 300 and f.time == pytest.approx(300 * 1e-5, rel=1e-15)
    np.testing.assert_array_equal(f.ids, [7, 9])
    np.testing.assert_allclose(f.positions, [[1e-3, 2e-3, 3e-3], [-4e-3, 0.5e-3, 8e-3]], rtol=1e-15)
    np.testing.assert_allclose(f.velocities, [[0.01, 0.0, -0.005], [0.0, 0.002, 0.0]], rtol=1e-15)
    np.testing.assert_allclose(f.radii, [1.5e-3, 0.5e-3], rtol=1e-15)
    np.testing.assert_allclose(f.diameters, [3e-3, 1e-3], rtol=1e-15)
    np.testing.assert_allclose(f.masses, [2000 * math.pi * 3e-3**3 / 6, 2000 * math.pi * 1e-3**3 / 6], rtol=1e-14)
    assert f.angular_velocities is None


def test_run_file_frames_agree_with_cli_inspect(cli_run, workdir):
    out = workdir / "inspect.csv"
    cli("inspect", cli_run, "--out", out)
    ref = read_csv(out)
    frames = flowlayer.read_frames(cli_run)
    assert len(frames) == len(ref["time"]) >= 3
    for f, t, n, vmax, vmean in zip(frames, ref["time"], ref["particles"], ref["max_speed"], ref["mean_speed"]):
        speed = np.linalg.norm(f.velocities, axis=1)
        assert f.time == pytest.approx(t, rel=1e-8)
        assert len(f) == n == f.positions.shape[0]
        assert speed.max() == pytest.approx(vmax, rel=1e-8)
        assert speed.mean() == pytest.approx(vmean, rel=1e-8)
    assert frames[0].setup.kind == "drum" and frames[0].setup.drum_radius == pytest.approx(0.02)


def test_frame_arrays_are_views_of_the_frame(cli_run):
    f = flowlayer.read_frame(cli_run, index=1)
    for name in ("positions", "velocities", "diameters", "masses", "ids"):
        a = getattr(f, name)
        assert not a.flags.owndata and a.base is f, name
        assert getattr(f, name).ctypes.data == a.ctypes.data, name  # the same memory on every access
    p = f.positions
    p[0, 0] += 1.0
    assert f.positions[0, 0] == p[0, 0]  # a view, not a copy
    before = p.copy()
    del f
    gc.collect()
    np.testing.assert_array_equal(p, before)  # the view keeps its frame alive
    assert p.base.time > 0


def test_results_own_the_moved_vectors(cli_run):
    h = flowlayer.layer(cli_run, intervals="0.1-1.0")["h"]
    assert not h.flags.owndata and type(h.base).__name__ == "PyCapsule"


def test_frame_from_arrays_is_validated():
    pos = np.zeros((2, 3))
    f = flowlayer.Frame(pos, pos, radii=np.array([1e-3, 2e-3]), density=1000.0, time=0.5)
    np.testing.assert_array_equal(f.diameters, [2e-3, 4e-3])
    np.testing.assert_array_equal(f.ids, [0, 1])
    with pytest.raises(flowlayer.InputError, match="positions.*shape"):
        flowlayer.Frame(np.zeros((2, 2)), pos, radii=np.ones(2), density=1.0)
    with pytest.raises(flowlayer.InputError, match="masses or density"):
        flowlayer.Frame(pos, pos, radii=np.ones(2))
    with pytest.raises(flowlayer.InputError, match="diameter.*> 0") as e:
        flowlayer.Frame(pos, pos, radii=np.array([1e-3, -1.0]), density=1.0)
    assert e.value.file == "arrays" and e.value.field == "diameter"


def test_a_missing_file_raises_naming_it(tmp_path):
    missing = tmp_path / "nothing_here.h5"
    with pytest.raises(flowlayer.InputError) as e:
        flowlayer.read_frames(missing)
    assert str(missing) in str(e.value) and e.value.file == str(missing)
    assert isinstance(e.value, ValueError)


def test_a_bad_dump_raises_with_the_cli_message(tmp_path):
    path = tmp_path / "bad.liggghts"
    write_dump(path, 10, [(1, 1, 0.0, 0.0, "zero", 0.0, 0.0, 0.0, 1e-3)])
    with pytest.raises(flowlayer.InputError) as e:
        flowlayer.read_frames(path, density=1000.0)
    assert e.value.file == str(path) and e.value.line == 10
    p = cli("inspect", path, "--density", "1000", check=False)
    assert p.returncode == 2 and str(e.value) in p.stderr


def test_a_bad_option_is_refused_by_both_naming_it_and_its_value(tmp_path):
    # The CLI checks its options while parsing (the option's whole range); the module the
    # reader's own condition: both name the option and the value, neither reads the file.
    with pytest.raises(flowlayer.InputError) as e:
        flowlayer.read_frames(tmp_path / "x.h5", density=-1.0)
    assert e.value.field == "--density" and e.value.value == "-1"
    p = cli("inspect", tmp_path / "x.h5", "--density", "-1", check=False)
    assert p.returncode == 2 and "--density" in p.stderr and "(value '-1')" in p.stderr
    with pytest.raises(TypeError, match="unexpected keyword argument 'densty'"):
        flowlayer.read_frames(tmp_path / "x.h5", densty=1.0)


def test_an_edem_csv_is_read_frame_by_time(tmp_path):
    # Two time steps of five particles in SI units (the CSV's header gives the units).
    path = tmp_path / "export.csv"
    rows = ["Time [s],Particle ID,Position X [m],Position Y [m],Position Z [m],Velocity X [m/s],Velocity Y [m/s],"
            "Velocity Z [m/s],Diameter [m],Mass [kg]"]
    for t, v in ((0.5, 0.3), (1.0, 0.15)):
        rows += [f"{t},{i},{0.001 * i},0,{0.002 * i},{v},0,{-v},0.002,1e-5" for i in range(1, 6)]
    path.write_text("\n".join(rows) + "\n")
    frames = flowlayer.read_frames(path, format="edem")
    assert [f.time for f in frames] == [0.5, 1.0]
    np.testing.assert_array_equal(frames[1].ids, [1, 2, 3, 4, 5])
    np.testing.assert_allclose(frames[1].positions[:, 2], [0.002, 0.004, 0.006, 0.008, 0.010], rtol=1e-15)
    np.testing.assert_allclose(frames[1].velocities[0], [0.15, 0.0, -0.15], rtol=1e-15)
    np.testing.assert_allclose(frames[0].radii, np.full(5, 0.001), rtol=1e-15)
    assert flowlayer.read_frame(path, time=0.9).time == 1.0
