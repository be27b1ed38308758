"""Opens a run file's XDMF sidecar in each of ParaView's XDMF readers (run by pvpython or pvbatch).

    pvpython paraview_xdmf_check.py SIDECAR TIMES SPEEDS PARTICLES TRIANGLES VERTICES POINT_ARRAYS [READERS]

SIDECAR is the sidecar's path as the user gives it. TIMES and SPEEDS are comma-separated lists of
each frame's time [s] and mean particle speed [m/s] (from `flowlayer inspect`: the run file read
by flowlayer's own reader, not through the XDMF), PARTICLES the particles per frame, TRIANGLES
and VERTICES the wall mesh's size per frame and POINT_ARRAYS the comma-separated particle arrays
each frame must carry. For every reader and every time step: the particles block has PARTICLES
points, the arrays and the mean |velocity| of that frame; the walls block TRIANGLES triangles over
VERTICES points with the cell array `wall`. Prints one line per reader; exit 1 on the first
mismatch. READERS: a comma-separated subset of the three readers (default: all).
"""

import math
import sys

from paraview import servermanager
from paraview import simple

READERS = ("XDMFReader", "Xdmf3ReaderS", "Xdmf3ReaderT")


def fail(reader, what):
    print(f"{reader}: {what}")
    sys.exit(1)


def leaves(data):
    """The datasets of a composite dataset (multiblock, multipiece, nested), in traversal order."""
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    out = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def mean_speed(points):
    v = points.GetPointData().GetArray("velocity")
    n = v.GetNumberOfTuples()
    return sum(math.sqrt(sum(c * c for c in v.GetTuple3(i))) for i in range(n)) / n


def check_step(name, data, t, speed, particles, triangles, vertices, arrays):
    blocks = leaves(data)
    parts = [b for b in blocks if b.GetPointData().GetArray("diameter") is not None]
    walls = [b for b in blocks if b.GetCellData().GetArray("wall") is not None]
    if len(parts) != 1 or len(walls) != 1:
        fail(name, f"t = {t}: {len(parts)} particle blocks and {len(walls)} wall blocks (want 1 and 1)")
    p, w = parts[0], walls[0]
    if p.GetNumberOfPoints() != particles:
        fail(name, f"t = {t}: {p.GetNumberOfPoints()} particles, want {particles}")
    for a in arrays:
        arr = p.GetPointData().GetArray(a)
        if arr is None or arr.GetNumberOfTuples() != particles:
            fail(name, f"t = {t}: point array {a} missing or of the wrong length")
    if abs(mean_speed(p) - speed) > 1e-8 * max(speed, 1e-12) + 1e-12:
        fail(name, f"t = {t}: mean speed {mean_speed(p)} m/s, the run file's {speed} m/s")
    if w.GetNumberOfCells() != triangles or w.GetNumberOfPoints() != vertices:
        fail(name, f"t = {t}: walls {w.GetNumberOfCells()} cells over {w.GetNumberOfPoints()} points, "
             f"want {triangles} over {vertices}")
    if any(w.GetCellType(c) != 5 for c in range(w.GetNumberOfCells())):  # VTK_TRIANGLE
        fail(name, f"t = {t}: a wall cell is no triangle")


def check_reader(name, sidecar, times, speeds, particles, triangles, vertices, arrays):
    # The Xdmf2 reader's file property is FileNames, the Xdmf3 readers' FileName.
    r = getattr(simple, name)(**{"FileNames" if name == "XDMFReader" else "FileName": [sidecar]})
    r.UpdatePipelineInformation()
    steps = list(r.TimestepValues)
    if len(steps) != len(times) or any(abs(a - b) > 1e-8 * max(1.0, abs(b)) for a, b in zip(steps, times)):
        fail(name, f"time steps {steps}, want {times}")
    for t, speed in zip(steps, speeds):
        r.UpdatePipeline(t)
        check_step(name, servermanager.Fetch(r), t, speed, particles, triangles, vertices, arrays)
    simple.Delete(r)
    print(f"{name}({sidecar}): {len(steps)} time steps, {particles} particles with {', '.join(arrays)}, "
          f"walls {triangles} triangles over {vertices} points: ok")


def main(argv):
    sidecar, times, speeds, particles, triangles, vertices, arrays = argv[1:8]
    readers = argv[8].split(",") if len(argv) > 8 else READERS
    times = [float(t) for t in times.split(",")]
    speeds = [float(v) for v in speeds.split(",")]
    arrays = arrays.split(",")
    print(servermanager.vtkSMProxyManager.GetParaViewSourceVersion())
    for name in readers:
        check_reader(name, sidecar, times, speeds, int(particles), int(triangles), int(vertices), arrays)


if __name__ == "__main__":
    main(sys.argv)
