"""Every CSV a verb writes has the unit of each of its columns named in that verb's --help.

    csv_units.py FLOWLAYER_EXE SOURCE_DIR

Runs layer (and --profile), sweep, quiver, inspect, regime, kpi drum (--out, --profile-out),
kpi ledge and kpi incline (--profile-out, on dumps of heaps built here) and campaign report
(runs.csv, summary.csv of a two-run campaign), reads each CSV's header and checks that the verb's
help footer names every column followed by its unit in brackets: `name [unit]`, or one bracket
for a group `a, b [unit]` whose members are all columns of that CSV. Exit 1 listing the columns
without a unit.
"""

import csv
import math
import pathlib
import re
import subprocess
import sys
import tempfile
import tomllib

EXE, SOURCE = sys.argv[1], pathlib.Path(sys.argv[2])
DUMP = SOURCE / "tests" / "tools" / "data" / "layer.liggghts"
TINY_DRUM = SOURCE / "tests" / "diagnose" / "data" / "tiny_drum.toml"
CAMPAIGN = SOURCE / "tests" / "tools" / "data" / "slurm_campaign.toml"
READ = ["--setup", "generic", "--dt", "1e-5"]


def flowlayer(*args):
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"flowlayer {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p.stdout


def header(path_or_text):
    text = path_or_text.read_text() if isinstance(path_or_text, pathlib.Path) else path_or_text
    return next(csv.reader(text.splitlines()))


def footer(*verb):
    """The help's column part: from its first "columns (units):" on."""
    text = flowlayer(*verb, "--help")
    at = text.find("columns (units):")
    if at < 0:
        sys.exit(f"flowlayer {' '.join(verb)} --help names no columns")
    return re.sub(r"\s+", " ", text[at:])


def unit_of(column, text, columns, patterns=()):
    """The unit the text names for `column`: after a whole-word occurrence, the first bracket,
    with only other columns of the same CSV (and parenthesised notes) in between."""
    names = [column] + [p for p, members in patterns if column in members]
    for name in names:
        for m in re.finditer(r"(?<![\w.])" + re.escape(name) + r"(?![\w])", text):
            rest = text[m.end():]
            gap, bracket, after = rest.partition("[")
            if not bracket:
                continue
            gap = re.sub(r"\([^)]*\)", "", gap)
            words = [w for w in re.split(r"[,\s]+", gap) if w and w != "and"]
            if any(c in gap for c in "].;:") or any(w not in columns and w not in dict(patterns) for w in words):
                continue
            unit = after.split("]", 1)[0].strip()
            if unit:
                return unit
    return None


def check(label, columns, text, patterns=()):
    missing = [c for c in columns if unit_of(c, text, columns, patterns) is None]
    print(f"{label}: {len(columns)} columns, {'every unit named' if not missing else 'no unit for ' + ', '.join(missing)}")
    return missing


def write_dump(path, step, rows, d):
    mass = 1047.0 * math.pi / 6.0 * d**3
    lines = [f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\nITEM: BOX BOUNDS ff ff ff\n"]
    lines += ["-1 1\n"] * 3
    lines.append("ITEM: ATOMS id type x y z vx vy vz radius mass\n")
    lines += [f"{i + 1} 1 {x!r} {y!r} {z!r} 0 0 0 {0.5 * d!r} {mass!r}\n" for i, (x, y, z) in enumerate(rows)]
    path.write_text("".join(lines))
    return path


def column_tops(axis, s0, s1, top, d):
    out = []
    s = s0 + 0.5 * d
    while s < s1:
        for k in range(2):
            p = [0.0, 0.0, top(s) - (k + 0.5) * d]
            p[axis] = s
            out.append(p)
        s += d
    return out


PSD = "[psd]\nbase_diameter = 1.5e-3\nscale = [1.0]\nmass_fraction = [100.0]\n"


def heap_inputs(tmp):
    """A ledge heap and an incline's two states (the geometry of the default setups), as dumps."""
    d, tan = 1.5e-3, math.tan(math.radians(30.0))
    (tmp / "ledge.toml").write_text('[setup]\nkind = "ledge"\n' + PSD)
    ledge = write_dump(tmp / "ledge.liggghts", 1, column_tops(1, 0.0, 0.183, lambda y: 0.03 + (0.183 - y) * tan, d), d)
    (tmp / "incline.toml").write_text('[setup]\nkind = "incline"\n' + PSD)
    plate = column_tops(0, -0.1, 0.412, lambda x: 0.06 if x < 0 else max(0.06 - x * tan, 0.0), d)
    plate = [p for p in plate if p[2] > 0]
    pile = column_tops(0, 0.402, 0.522, lambda x: -0.04 - (x - 0.402) * tan, d)
    # The default incline: the tilt starts at 0.5 + 1.5 + 2 = 4 s and the run ends at 30 s.
    a = write_dump(tmp / "incline_a.liggghts", 40000, plate, d)
    b = write_dump(tmp / "incline_b.liggghts", 300000, pile, d)
    return ledge, [a, b]


def main():
    with tempfile.TemporaryDirectory(prefix="flowlayer_csv_units_") as d:
        missing = check_all(pathlib.Path(d))
    if missing:
        sys.exit(f"columns without a unit in --help: {', '.join(missing)}")


def check_all(tmp):
    missing = []
    prof = tmp / "profile.csv"
    out = flowlayer("layer", DUMP, *READ, "--intervals", "0.1-1.0", "--reason", "--profile", prof)
    text = footer("layer")
    missing += check("layer", header(out), text)
    missing += check("layer --profile", header(prof), text[text.find("--profile:"):])
    missing += check("sweep", header(flowlayer("sweep", DUMP, *READ, "--intervals", "0.1-1.0")), footer("sweep"))
    quiver = flowlayer("quiver", DUMP, *READ, "--interval", "0.1-1.0", "--frame", "0")
    missing += check("quiver", header(quiver), footer("quiver"))
    missing += check("inspect", header(flowlayer("inspect", DUMP, "--dt", "1e-5")), footer("inspect"))
    regime = flowlayer("regime", "--drum-diameter", "0.084", "--rpm", "1,10", "--dv", "1.5e-3")
    missing += check("regime", header(regime), footer("regime"))

    run = tmp / "drum.h5"
    flowlayer("simulate", "drum", "--setup-file", TINY_DRUM, "--settle", "0.1", "--rotate", "0.8", "--threads", "1",
              "--out", run)
    flowlayer("kpi", "drum", run, "--out", tmp / "kpi.csv", "--profile-out", tmp / "kpi_profile.csv")
    text = footer("kpi", "drum")
    missing += check("kpi drum --out", header(tmp / "kpi.csv"), text)
    missing += check("kpi drum --profile-out", header(tmp / "kpi_profile.csv"), text[text.find("--profile-out:"):])

    ledge, incline = heap_inputs(tmp)
    flowlayer("kpi", "ledge", ledge, "--setup-file", tmp / "ledge.toml", "--profile-out", tmp / "ledge.csv")
    missing += check("kpi ledge --profile-out", header(tmp / "ledge.csv"), footer("kpi", "ledge"))
    flowlayer("kpi", "incline", *incline, "--setup-file", tmp / "incline.toml", "--dt", "1e-4", "--profile-out",
              tmp / "incline.csv")
    missing += check("kpi incline --profile-out", header(tmp / "incline.csv"), footer("kpi", "incline"))

    flowlayer("campaign", "run", CAMPAIGN, "--dir", tmp / "campaign", "--workers", "2")
    flowlayer("campaign", "report", tmp / "campaign", "--out", tmp / "report", "--no-plots")
    factors = [f["name"] for f in tomllib.loads(CAMPAIGN.read_text())["design"]["factor"]]
    text = footer("campaign", "report")
    runs = header(tmp / "report" / "runs.csv")
    missing += check("campaign report runs.csv", runs, text, [("one column per factor", factors)])
    summary = header(tmp / "report" / "summary.csv")
    kpis = [c[: -len("_mean")] for c in summary if c.endswith("_mean")]
    per_kpi = [c for c in summary if c.endswith(("_mean", "_ci95"))]
    missing += check("campaign report summary.csv", summary, text[text.find("summary.csv:"):],
                     [("one column per factor", factors), ("KPI_mean", per_kpi), ("KPI_ci95", per_kpi)])
    for k in kpis:  # each recorded KPI's own unit is named too
        if unit_of(k, text, runs) is None:
            missing.append(k)
            print(f"campaign report: no unit for the KPI {k}")
    return missing


if __name__ == "__main__":
    main()
