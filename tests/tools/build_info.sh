#!/usr/bin/env bash
# build_info.sh SOURCE_DIR CXX CMAKE — cmake/build_info.cmake, the script that writes the build
# information at build time: a source tree without git (a tarball), and one unpacked inside
# another git repository, say "unknown"; the source tree itself, when it is a git work tree,
# gives `git rev-parse --short=12 HEAD` (with "-dirty" exactly when tracked files differ); flags
# with quotes and backslashes give a file that compiles.
set -euo pipefail
src=$1
cxx=$2
cmake=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "build info: $*"; exit 1; }
gen() {  # gen SOURCE_DIR OUT [FLAGS]
  "$cmake" "-DSOURCE_DIR=$1" "-DIN=$src/cmake/build_info.cpp.in" "-DOUT=$2" -DVERSION=1.2.3 -DNATIVE=OFF \
    "-DFLAGS=${3:--O2}" -DAVX2_FLAGS=-mavx2 "-DCOMPILER=GNU 12" -P "$src/cmake/build_info.cmake"
}
commit_of() { sed -n 's/.*commit() { return "\(.*\)"; }/\1/p' "$1"; }

mkdir "$tmp/tarball"
gen "$tmp/tarball" "$tmp/a.cpp"
[ "$(commit_of "$tmp/a.cpp")" = unknown ] || fail "outside git: $(commit_of "$tmp/a.cpp"), want unknown"
grep -q 'version() { return "1.2.3"; }' "$tmp/a.cpp" || fail "version not written"
grep -q 'native() { return false; }' "$tmp/a.cpp" || fail "native not written"

if command -v git >/dev/null; then
  mkdir -p "$tmp/outer/inner"
  git -C "$tmp/outer" init -q
  git -C "$tmp/outer" -c user.name=t -c user.email=t@t commit -q --allow-empty -m x
  gen "$tmp/outer/inner" "$tmp/b.cpp"
  [ "$(commit_of "$tmp/b.cpp")" = unknown ] || fail "inside another repository: $(commit_of "$tmp/b.cpp"), want unknown"
  if [ "$(git -C "$src" rev-parse --show-toplevel 2>/dev/null)" -ef "$src" ]; then
    want=$(git -C "$src" rev-parse --short=12 HEAD)
    [ -z "$(git -C "$src" status --porcelain --untracked-files=no)" ] || want="$want-dirty"
    gen "$src" "$tmp/c.cpp"
    [ "$(commit_of "$tmp/c.cpp")" = "$want" ] || fail "source tree: $(commit_of "$tmp/c.cpp"), want $want"
  fi
fi

gen "$tmp/tarball" "$tmp/d.cpp" '-O2 -DNAME="a b" -DPATH=C:\dir'
"$cxx" -std=c++20 -fsyntax-only -I "$src" "$tmp/d.cpp" || fail "flags with quotes give invalid C++"
grep -qF 'compile_flags() { return "-O2 -DNAME=\"a b\" -DPATH=C:\\dir"; }' "$tmp/d.cpp" ||
  fail "flags not kept as written: $(grep compile_flags "$tmp/d.cpp")"
echo "build info: unknown outside git, the work tree's commit inside it, any flags"
