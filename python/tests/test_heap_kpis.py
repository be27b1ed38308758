"""The heap KPIs on heaps built at known angles: `kpi_ledge` and `kpi_incline` of another code's
dumps (written here, one file per dumped step) with the test's setup file, against the
constructed angles and against the CLI's `kpi ledge|incline` on the same files."""

import math

import numpy as np
import pytest

import flowlayer
from conftest import cli, read_csv

D = 1.5e-3  # [m] the one particle diameter of the setups below (D50; bins of 2 D50 = 3 mm)
DT = 1e-4  # [s] the time step the dumps' TIMESTEP counts

PSD = f"[psd]\nbase_diameter = {D}\nscale = [1.0]\nmass_fraction = [100.0]\n"
LEDGE = '[setup]\nkind = "ledge"\n[geometry]\nlength = 0.183\nledge_height = 0.008\nledge_inset = 0.0\n' + PSD
# The incline: top bin x in [-0.1, 0], plate to x_end = 0.2 + 0.212, the receiving bin from
# x_end - 0.01 over 0.12, its rim 0.03 below the plate, 0.1 deep; the tilt starts after
# 0.5 / 1.0 + 1.5 + 2.0 = 4 s and the run ends 39.9 / 1.9 + 5 s later, at 30 s.
INCLINE = (
    '[setup]\nkind = "incline"\n[geometry]\nbin_length = 0.1\nsegment1_length = 0.2\nsegment2_length = 0.212\n'
    "receiver_length = 0.12\nreceiver_depth = 0.1\nreceiver_drop = 0.03\nreceiver_offset = -0.01\n"
    "[protocol]\nfill_mass = 0.5\nfill_rate = 1.0\nsettle_time = 1.5\nhatch_settle = 2.0\ntilt_rate_deg = 1.9\n"
    "tilt_angle_deg = 39.9\nafter_tilt = 5.0\n" + PSD
)
X_END, RX0, RX1, DROP, FLOOR = 0.412, 0.402, 0.522, 0.03, -0.13
TILT_START, END = 4.0, 30.0


def columns(axis, s0, s1, top, layers=3):
    """Sphere centres (N x 3) in columns along `axis` from s0 to s1, the top `layers` spheres of
    each, the highest touching top(s)."""
    rows = []
    for s in np.arange(s0 + 0.5 * D, s1, D):
        for k in range(layers):
            x = [0.0, 0.0, top(s) - (k + 0.5) * D]
            x[axis] = s
            rows.append(x)
    return np.array(rows)


def write_dump(path, step, x):
    """One LIGGGHTS `dump custom` frame of spheres of diameter D at rest."""
    lo, hi = x.min(axis=0) - D, x.max(axis=0) + D
    lines = [f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(x)}\nITEM: BOX BOUNDS ff ff ff\n"]
    lines += [f"{lo[k]!r} {hi[k]!r}\n" for k in range(3)]
    lines.append("ITEM: ATOMS id type x y z vx vy vz radius mass\n")
    mass = 1047.0 * math.pi / 6.0 * D**3
    lines += [f"{i + 1} 1 {p[0]!r} {p[1]!r} {p[2]!r} 0 0 0 {0.5 * D!r} {mass!r}\n" for i, p in enumerate(x)]
    path.write_text("".join(lines))
    return path


def fitted_bins_match(fit, rows):
    """The module's surface bins and line equal the CLI's --profile-out rows (6 digits)."""
    np.testing.assert_allclose(fit["s"], rows["s_m"], rtol=1e-5)
    np.testing.assert_allclose(fit["top"], rows["top_m"], rtol=1e-5)
    np.testing.assert_allclose(fit["intercept"] + fit["slope"] * fit["s"], rows["fit_m"], rtol=1e-5, atol=1e-9)


def test_kpi_ledge_of_a_dump_is_the_built_angle_and_the_clis(tmp_path):
    deg, yl = 35.0, 0.183
    x = columns(1, 0.0, yl, lambda y: 0.028 + (yl - y) * math.tan(math.radians(deg)))
    dump = write_dump(tmp_path / "heap.liggghts", 100000, x)
    setup = tmp_path / "ledge.toml"
    setup.write_text(LEDGE)
    with pytest.raises(flowlayer.InputError) as e:
        flowlayer.kpi_ledge(str(dump))
    assert e.value.field == "--setup-file"
    k = flowlayer.kpi_ledge(str(dump), setup_file=str(setup))
    # Each 3 mm bin's top is on the line to within D tan(deg); over the fit window, 80 % of the
    # box, that tilts the line by at most about 3 D tan(deg) / (0.8 yl).
    assert k["saor_deg"] == pytest.approx(deg, abs=math.degrees(3 * D * math.tan(math.radians(deg)) / (0.8 * yl)))
    assert k["window"] == pytest.approx((0.1 * yl, 0.9 * yl))
    assert k["bin_width"] == pytest.approx(2 * D)
    prof = tmp_path / "ledge_profile.csv"
    out = cli("kpi", "ledge", dump, "--setup-file", setup, "--profile-out", prof).stdout
    assert f"sAoR = {k['saor_deg']:.2f} deg" in out
    fitted_bins_match(k["fit"], read_csv(prof))


def incline_dumps(tmp_path):
    """The plate's heap at the tilt start (a 60 mm plateau over the top bin, then 30 deg) and,
    at the end, a pile in the receiving bin falling at 25 deg: one dump file each, named against
    their time order."""
    plate = columns(0, -0.1, X_END, lambda s: 0.06 if s < 0 else max(0.06 - s * math.tan(math.radians(30.0)), 0.0))
    plate = plate[plate[:, 2] > 0.0]
    pile = columns(0, RX0, RX1, lambda s: -DROP - 0.01 - (s - RX0) * math.tan(math.radians(25.0)))
    b = write_dump(tmp_path / "dump_b.liggghts", round(TILT_START / DT), plate)
    a = write_dump(tmp_path / "dump_a.liggghts", round(END / DT), pile)
    return [str(a), str(b)]


def test_kpi_incline_of_dumps_is_the_built_angles_and_the_clis(tmp_path):
    dumps = incline_dumps(tmp_path)
    setup = tmp_path / "incline.toml"
    setup.write_text(INCLINE)
    with pytest.raises(flowlayer.InputError) as e:
        flowlayer.kpi_incline(dumps, setup_file=str(setup))
    assert e.value.field == "--dt"
    k = flowlayer.kpi_incline(dumps, setup_file=str(setup), dt=DT)
    assert "(2 files)" in k["run"]
    assert k["psi1_time"] == pytest.approx(TILT_START)
    # Bin tops on the lines to within D tan(angle), over about 100 mm of slope (Psi_1) and the
    # central 72 mm of the receiving bin (Psi_3): a few tenths of a degree.
    assert k["psi1"] == pytest.approx(30.0, abs=0.5)
    assert k["psi3"] == pytest.approx(25.0, abs=0.5)
    prof = tmp_path / "incline_profile.csv"
    out = cli("kpi", "incline", *dumps, "--setup-file", setup, "--dt", DT, "--profile-out", prof).stdout
    assert f"Psi_1 = {k['psi1']:.2f}, Psi_3 = {k['psi3']:.2f}" in out
    rows = read_csv(prof)
    for name in ("psi1", "psi3"):
        fit = k[f"{name}_fit"]
        sel = (rows["kpi"] == name) & (rows["in_fit"] == 1)
        fitted_bins_match(fit, {c: rows[c][sel] for c in ("s_m", "top_m", "fit_m")})
