#!/usr/bin/python3
"""`flowlayer sweep` against the numpy program algorithm1_sweep.py on a small dump.

    check_sweep.py FLOWLAYER BENCH_MAKE_DUMP WORKDIR

Writes a dump of three synthetic drum frames (bench_make_dump), runs both programs on it and
compares every cell of the two CSVs: the same empty cells, numbers within 1e-7 relative (the
two sum in different orders). Exit 0 when they agree, 1 naming the first cell that differs,
77 (skipped) when numpy is not installed.
"""
import csv
import pathlib
import subprocess
import sys

try:
    import numpy  # noqa: F401  (algorithm1_sweep.py needs it)
except ImportError:
    print("numpy is not installed: skipped")
    sys.exit(77)

HERE = pathlib.Path(__file__).resolve().parent
RADIUS = "0.042"


def make_dump(gen, work):
    """Three frames of 4,000 particles, steps 0, 1000, 2000, one file."""
    parts = []
    for k in range(3):
        part = work / f"frame{k}.dump"
        subprocess.run([gen, "--particles", "4000", "--seed", str(k + 1), "--step", str(1000 * k), "--out", part],
                       check=True)
        parts.append(part.read_bytes())
    dump = work / "three_frames.dump"
    dump.write_bytes(b"".join(parts))
    return dump


def rows(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return list(csv.reader(out.splitlines()))


def differs(a, b):
    if a == b:
        return False
    if a == "" or b == "":
        return True
    x, y = float(a), float(b)
    return abs(x - y) > 1e-7 * max(abs(x), abs(y)) + 1e-300


def main():
    flowlayer, gen, work = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    dump = make_dump(gen, work)
    ours = rows([flowlayer, "sweep", dump, "--drum-radius", RADIUS, "--quiet"])
    ref = rows([sys.executable, HERE / "algorithm1_sweep.py", dump, "--drum-radius", RADIUS])
    if ours[0] != ref[0] or len(ours) != len(ref) or len(ours) != 56:
        print(f"header or row count differs: {len(ours)} rows against {len(ref)}")
        return 1
    defined = 0
    for r, (a, b) in enumerate(zip(ours[1:], ref[1:]), start=1):
        for name, x, y in zip(ours[0], a, b):
            if differs(x, y):
                print(f"row {r} ({a[0]}-{a[1]}), column {name}: flowlayer {x!r}, numpy {y!r}")
                return 1
        defined += int(a[3])
    if defined == 0:
        print("no interval has a defined I: the dump does not test the thickness")
        return 1
    print(f"55 intervals agree ({defined} interval-frames with a defined I)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
