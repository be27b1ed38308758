#!/usr/bin/env bash
# install_smoke.sh BUILD_DIR VERSION CMAKE — `CMAKE --install BUILD_DIR` into a fresh prefix, then the
# installed program run from another working directory (with no FLOWLAYER_SETUPS): --version
# names VERSION; an unknown protocol is refused with the list of protocols it found, quick among
# them, in PREFIX/share/flowlayer/datasets/setups (not the source tree's); a short quick-protocol
# drum run starts with the installed quick overlay applied (G / 10, 45 % of the Rayleigh time);
# libraries, public headers and the campaign files are installed.
set -euo pipefail
build=$1
version=$2
cmake=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install smoke: $*"; exit 1; }
prefix="$tmp/prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "install failed"; }
fl="$prefix/bin/flowlayer"
[ -x "$fl" ] || fail "no $fl"
data="$prefix/share/flowlayer/datasets"
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
unset FLOWLAYER_SETUPS

out=$("$fl" --version)
[[ $out == "flowlayer $version (commit "* ]] || fail "--version printed '$out', want 'flowlayer $version (commit ...)'"

set +e
err=$("$fl" simulate drum --protocol nosuch --out x.h5 2>&1 >/dev/null)
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "an unknown protocol exited $rc, want 2: $err"
[[ $err == *"choose paper, quick"* ]] || fail "the protocols found lack quick: $err"
[[ $err == *" in $data/setups)"* ]] || fail "the protocols were not looked up in $data/setups: $err"

# The installed quick overlay reaches a run: G / 10 and 45 % of the Rayleigh time (its header).
"$fl" simulate drum --protocol quick --stop-at 0.002 --threads 1 --out run.h5 >"$tmp/run.log" 2>&1 ||
  { cat "$tmp/run.log"; fail "quick run failed"; }
grep -q "protocol 'quick'.*G = 3.3 MPa.*(45 % of Rayleigh)" "$tmp/run.log" ||
  { cat "$tmp/run.log"; fail "the quick overlay did not reach the run"; }

for f in include/flowlayer/analysis/io/runfile.hpp include/flowlayer/dem/system.hpp include/flowlayer/sim/driver.hpp \
         include/flowlayer/sim/build_info.hpp include/flowlayer/tools/cli_util.hpp \
         share/flowlayer/datasets/campaigns/smoke.toml share/flowlayer/datasets/measured/table1_ledge_drum.toml; do
  [ -s "$prefix/$f" ] || fail "$f not installed"
done
[ ! -e "$prefix/include/flowlayer/analysis/io/detail" ] || fail "internal headers installed"
libs=$(find "$prefix" -name 'libflowlayer_*.a' | wc -l)
[ "$libs" -ge 13 ] || fail "$libs libraries installed, want 13"
echo "install smoke: installed program, datasets, $libs libraries and headers work from another directory"
