#!/bin/sh
# The XDMF sidecar of a small drum run (walls, --frame-fields force,contacts) opened in each of
# ParaView's XDMF readers (XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT) by pvpython, headless:
# paraview_xdmf_check.py compares every time step with the run file as flowlayer's own reader
# (`inspect`) gives it. Exit 77 (ctest: skipped) where ParaView's Python is not installed.
#   paraview_xdmf.sh FLOWLAYER_EXE SOURCE_DIR
set -eu
exe=$1
src=$2
pv=$(command -v pvpython || command -v pvbatch || true)
if [ -z "$pv" ]; then
  echo "skipped: no pvpython or pvbatch on PATH (ParaView; Debian 12: apt-get install paraview python3-paraview)"
  exit 77
fi
if [ ! -x "$exe" ]; then
  echo "skipped: $exe is not built (a build of the readers' tests alone, such as CI's sanitizer subset)"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/run"
cd "$dir/run"
if ! "$exe" simulate drum --setup-file "$src/tests/diagnose/data/tiny_drum.toml" --settle 0.1 --rotate 0.15 \
  --threads 1 --frame-fields force,contacts --out drum.h5 >sim.log 2>&1; then
  cat sim.log
  exit 1
fi
"$exe" inspect drum.h5 --out frames.csv 2>/dev/null
column() { tail -n +2 frames.csv | cut -d, -f"$1" | paste -sd, -; }
times=$(column 3)
speeds=$(column 5)
particles=$(tail -n +2 frames.csv | cut -d, -f4 | sort -u)
# The drum's walls (doc/runfile.md): the shell a band of 2 x 72 vertices, 144 triangles; each end
# plate a disk of 72 triangles around its centre, 73 vertices: 288 triangles over 290 vertices.
arrays=id,diameter,mass,velocity,angular_velocity,material,force,contacts
check() { "$pv" "$src/tests/io/paraview_xdmf_check.py" "$1" "$times" "$speeds" "$particles" 288 290 "$arrays" ${2:-}; }
"$pv" --version 2>/dev/null || true
# A path with a directory part, relative to the working directory: every reader.
check ./drum.h5.xdmf
(cd .. && check run/drum.h5.xdmf)
# The bare file name: the Xdmf2 reader. ParaView 5.11's Xdmf3 readers join the bare name itself
# with the references (drum.h5.xdmfdrum.h5) and find no data (doc/runfile.md).
check drum.h5.xdmf XDMFReader
