"""Algorithm 1 (layer, sweep, quiver), regimes and KPIs: the module against the CLI on the same
file, and on arrays against hand-calculated numbers."""

import math

import numpy as np
import pytest

import flowlayer
from conftest import DUMP, assert_columns_match, cli, read_csv

LAYER_COLUMNS = ["time", "vmin", "vmax", "n_flowing", "d_mean", "v_mean", "theta_deg", "h", "I"]
INTERVALS = "0.1-1.0,0.3-0.7,0.0-0.2"


def test_layer_matches_the_cli(cli_run, workdir):
    out = workdir / "layer.csv"
    cli("layer", cli_run, "--intervals", INTERVALS, "--bins", "1,3", "--reason", "--out", out, "--quiet")
    ref = read_csv(out)
    got = flowlayer.layer(cli_run, intervals=INTERVALS, bins=[1, 3])
    assert_columns_match(got, ref, LAYER_COLUMNS)
    np.testing.assert_array_equal(got["regime"], ref["regime"])
    np.testing.assert_array_equal(got["reason"], np.where(ref["reason"] == "nan", "", ref["reason"]))


def test_layer_on_the_callers_arrays_equals_layer_on_the_file(cli_run):
    frames = [
        flowlayer.Frame(f.positions, f.velocities, diameters=f.diameters, masses=f.masses, time=f.time, setup=f.setup)
        for f in flowlayer.read_frames(cli_run)
    ]
    a = flowlayer.layer(frames, intervals=[(0.1, 1.0), (0.3, 0.7)])
    b = flowlayer.layer(cli_run, intervals="0.1-1.0,0.3-0.7")
    for name in LAYER_COLUMNS:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_layer_on_arrays_gives_the_hand_calculated_inertial_number():
    # Four particles at vx = 0.5 m/s between z = 0 and 3 mm, one at rest 4 mm below, d = 2 mm:
    #  0.1-1.0: n = 4, V = 0.5, h = 3 mm, I = 2.5 * 0.5 * 0.002 / (0.003 sqrt(9.81 * 0.003))
    #  0-1.0:   n = 5, V = 0.4, h = 7 mm, I = 2.5 * 0.4 * 0.002 / (0.007 sqrt(9.81 * 0.007))
    pos = np.array([[0, 0, 0], [0.0005, 0, 0.001], [0.001, 0, 0.003], [0.0015, 0, 0.002], [0.0018, 0, -0.004]])
    vel = np.array([[0.5, 0, 0]] * 4 + [[0, 0, 0]])
    f = flowlayer.Frame(pos, vel, radii=np.full(5, 0.001), density=1500.0)
    r = flowlayer.layer(f, intervals="0.1-1.0,0-1.0")
    np.testing.assert_array_equal(r["n_flowing"], [4, 5])
    np.testing.assert_allclose(r["v_mean"], [0.5, 0.4], rtol=1e-12)
    np.testing.assert_allclose(r["h"], [0.003, 0.007], rtol=1e-9)
    expect = [2.5 * 0.5 * 0.002 / (0.003 * math.sqrt(9.81 * 0.003)), 2.5 * 0.4 * 0.002 / (0.007 * math.sqrt(9.81 * 0.007))]
    np.testing.assert_allclose(r["I"], expect, rtol=1e-9)
    assert list(r["regime"]) == ["gaseous", "gaseous"]
    at_rest = flowlayer.layer(flowlayer.Frame(pos, 0 * vel, radii=np.full(5, 0.001), density=1500.0), intervals="0.1-1.0")
    assert math.isnan(at_rest["I"][0]) and at_rest["regime"][0] == "undefined" and at_rest["reason"][0] != ""


def test_setup_options_apply_to_the_call_only(cli_run):
    # generic: no filter, every particle is in [0, 1]; the drum filter keeps fewer; a drum of
    # 1 mm radius about the axis holds none of the bed (it lies against the shell, 20 mm out).
    f = flowlayer.read_frame(cli_run, index=2)
    generic = flowlayer.layer(f, intervals="0-1.0", setup="generic")
    small = flowlayer.layer(f, intervals="0-1.0", drum_radius=0.001)
    assert f.setup.kind == "drum" and f.setup.drum_radius == pytest.approx(0.02)
    drum = flowlayer.layer(f, intervals="0-1.0")
    assert generic["n_flowing"][0] == len(f) > drum["n_flowing"][0] > small["n_flowing"][0] == 0
    with pytest.raises(flowlayer.InputError, match="--drum-radius"):
        flowlayer.layer(flowlayer.Frame(f.positions, f.velocities, diameters=f.diameters, masses=f.masses),
                        setup="drum")


def test_sweep_matches_the_cli(cli_run, workdir):
    out = workdir / "sweep.csv"
    cli("sweep", cli_run, "--intervals", "all", "--out", out, "--quiet")
    ref = read_csv(out)
    got = flowlayer.sweep(cli_run)
    assert len(got["vmin"]) == 55
    assert_columns_match(got, ref, [k for k in ref if k in got])
    assert len([k for k in ref if k in got]) == len(ref)


def test_quiver_matches_the_cli(cli_run, workdir):
    out = workdir / "quiver.csv"
    cli("quiver", cli_run, "--interval", "0.2-0.9", "--frame", "2", "--out", out, "--quiet")
    ref = read_csv(out)
    got = flowlayer.quiver(cli_run, interval="0.2-0.9", frame=2)
    np.testing.assert_array_equal(got["id"], ref["id"])
    assert_columns_match(got, ref, ["x", "z", "vx", "vz", "v_norm"])
    np.testing.assert_array_equal(got["flowing"], ref["flowing"].astype(bool))
    assert got["flowing"].dtype == bool
    with pytest.raises(flowlayer.InputError, match=str(cli_run)):
        flowlayer.quiver(cli_run, frame=99)


def test_the_hand_written_dump_through_the_reader_options():
    with pytest.raises(flowlayer.InputError, match="--drum-radius"):
        flowlayer.layer(str(DUMP), intervals="0.1-1.0", dt=1e-5)  # another code's file: no setup
    got = flowlayer.layer(str(DUMP), intervals="0.1-1.0", dt=1e-5, setup="generic")
    np.testing.assert_allclose(got["time"], [0.01, 0.02], rtol=1e-12)
    np.testing.assert_allclose(got["v_mean"], [0.5, 0.25], rtol=1e-12)


def test_regime_matches_the_cli_and_eq_15(workdir):
    out = workdir / "regime.csv"
    cli("regime", "--drum-diameter", "0.084", "--rpm", "1,10,60", "--dv", "0.0018", "--sphericity", "0.85", "--out", out)
    ref = read_csv(out)
    got = flowlayer.regime(0.084, [1, 10, 60], 0.0018, sphericity=0.85)
    assert_columns_match(got, ref, [k for k in ref if ref[k].dtype.kind == "f"])
    for k in ("regime", "mellmann", "mellmann_ranges"):
        np.testing.assert_array_equal(got[k], ref[k])
    omega = 60 * 2 * math.pi / 60
    assert got["Fr"][2] == pytest.approx(math.sqrt(omega**2 * 0.084 / (2 * 9.81)), rel=1e-14)
    with pytest.raises(flowlayer.InputError, match="rpm"):
        flowlayer.regime(0.084, [0], 0.0018)
    assert flowlayer.inertial_regime(0.01) == "dense"


def test_kpi_drum_matches_the_cli(cli_run, workdir):
    out = workdir / "kpi.csv"
    cli("kpi", "drum", cli_run, "--image-px", "200", "--from", "0", "--out", out)  # every frame, as the module
    ref = read_csv(out)
    with pytest.raises(flowlayer.InputError, match="start-up"):  # as the CLI without --from: all start-up
        flowlayer.kpi_drum(cli_run, image_px=200)
    (got,) = flowlayer.kpi_drum(cli_run, image_px=200, time_from=0)
    assert got["coi"] == pytest.approx(ref["coi"][0], rel=2e-8)
    assert got["line_angle_deg"] == pytest.approx(ref["line_angle_deg"][0], rel=2e-8)
    assert got["frames_used"] == ref["frames_used"][0] and got["rpm"] == ref["rpm"][0] == 30
    if not math.isnan(ref["daor_deg"][0]):
        assert got["daor_deg"] == pytest.approx(ref["daor_deg"][0], rel=2e-8)
    (frames,) = flowlayer.kpi_drum(flowlayer.read_frames(cli_run), image_px=200)
    assert frames["coi"] == got["coi"]


def test_heap_kpis_refuse_a_drum_run_naming_it(cli_run):
    for kpi in (flowlayer.kpi_ledge, flowlayer.kpi_incline):
        with pytest.raises(flowlayer.InputError) as e:
            kpi(str(cli_run))
        assert str(cli_run) in str(e.value)


def test_mean_ci_is_students_t():
    r = flowlayer.mean_ci([1.0, 2.0, 3.0])
    # Student t with 2 degrees of freedom in closed form: t_p = (2p - 1) sqrt(2 / (4 p (1 - p))),
    # p = 0.975; s = 1; half width t s / sqrt(3).
    t = 0.95 * math.sqrt(2 / (4 * 0.975 * 0.025))
    assert r["mean"] == 2.0 and r["sd"] == 1.0 and r["n"] == 3
    assert r["half_width"] == pytest.approx(t / math.sqrt(3), rel=1e-12)
