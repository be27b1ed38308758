#!/usr/bin/env bash
# check_records.sh ROOT — the documents are records, not a work diary.
#
# Scans every regular file under ROOT/doc and ROOT/datasets (in a git checkout those git does not
# ignore) and the file ROOT/README.md, line by line, and prints FILE:LINE: RULE: TEXT for each offence; exits 1 if there is any, 0 if none,
# 2 on a usage error. Rules:
#
# (a) Machine paths. An absolute path is a "/" at the start of a line or after a blank or one of
#     ( [ { < ` ' " = , ; | followed by a letter, "_", "." or "~" (so "m/s", "1/3", "a / b",
#     "/2" and the "//" of a URL are not paths). It is an offence unless its first component
#     is one of dev, proc, sys, usr, etc, bin, sbin, lib, lib64 (system locations that name the
#     same thing on every machine: /dev/null, /usr/bin/time, /proc/loadavg), or setup, frames or
#     provenance (objects inside a run file, doc/runfile.md: /setup/setup_toml, /frames/000003,
#     /provenance/resume_1), or it is the
#     placeholder /path/to/... . So /work/..., /tmp/..., /home/..., /root/..., /Users/...,
#     /mnt/..., /opt/..., /var/... are offences. A path that starts with "~/" (a home folder) is
#     an offence as well.
# (b) Work-log numbering: "session", "stretch" or "stop" (any case, optionally plural), then
#     blanks or "-", an optional "#" or "no.", then a digit ("session 11", "Sessions 6-10",
#     "stop 17", "stretch-3"); an ordinal before the word ("the 4th session"); and a label made
#     of a capital letter and optional digits followed by two or more primes (ASCII ' or ′, or
#     one of ″ ‴ ⁗: A'', B1''', C″).
# (c) Relative paths that leave the repository: a "../" sequence that, resolved from the
#     folder of the file it is in, climbs above ROOT (e.g. "../shared/paper" in README.md).
set -euo pipefail
[[ $# -eq 1 && -d $1 ]] || { echo "usage: check_records.sh ROOT (a directory)" >&2; exit 2; }
exec python3 - "$1" <<'PY'
import os, re, sys

import subprocess

root = os.path.abspath(sys.argv[1])


def listed(root):
    """In a git checkout, the files git tracks or would track (not those it ignores: run files of
    runs in progress); elsewhere every file."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard",
                              "--", "doc", "datasets"], capture_output=True, check=True).stdout
        names = sorted(n for n in out.decode().split("\0") if n)
        return [os.path.join(root, n) for n in names if os.path.isfile(os.path.join(root, n))]
    except (OSError, subprocess.CalledProcessError):
        found = []
        for top in ("doc", "datasets"):
            for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
                dirnames.sort()
                found += [os.path.join(dirpath, f) for f in sorted(filenames)]
        return found


files = listed(root)
if os.path.isfile(os.path.join(root, "README.md")):
    files.append(os.path.join(root, "README.md"))

ALLOWED_ROOTS = {"dev", "proc", "sys", "usr", "etc", "bin", "sbin", "lib", "lib64",  # the system's
                 "setup", "frames", "provenance"}  # objects inside a run file (HDF5)
abs_path = re.compile(r"""(?:^|(?<=[\s(\[{<`'"=,;|]))(/[A-Za-z_.~][^\s`'"()\[\]{}<>,;|]*)""")
home_path = re.compile(r"""(?:^|(?<=[\s(\[{<`'"=,;|]))(~/[^\s`'"()\[\]{}<>,;|]*)""")
worklog = re.compile(
    r"\b(?:sessions?|stretch(?:es)?|stops?)[\s-]+(?:#|no\.\s*)?\d"
    r"|\b\d+(?:st|nd|rd|th)\s+(?:session|stretch|stop)\b",
    re.IGNORECASE)
primes = re.compile(r"\b[A-Z][0-9]*(?:['′]{2,}|[″‴⁗])")
updir = re.compile(r"""(?:^|(?<=[\s(\[{<`'"=,;|:]))((?:\.\./)+[^\s`'"()\[\]{}<>,;|]*)""")

bad = 0
def report(path, lineno, rule, text):
    global bad
    bad += 1
    print(f"{os.path.relpath(path, root)}:{lineno}: {rule}: {text}")

for path in files:
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except UnicodeDecodeError:
        continue  # not text
    here = os.path.dirname(path)
    for n, line in enumerate(lines, 1):
        for m in abs_path.finditer(line):
            first = m.group(1)[1:].split("/", 1)[0]
            if first not in ALLOWED_ROOTS and not m.group(1).startswith("/path/to/"):
                report(path, n, "machine path", m.group(1))
        for m in home_path.finditer(line):
            report(path, n, "machine path", m.group(1))
        for m in worklog.finditer(line):
            report(path, n, "work-log numbering", line[max(0, m.start() - 20):m.end() + 20].strip())
        for m in primes.finditer(line):
            report(path, n, "work-log table label", m.group(0))
        for m in updir.finditer(line):
            target = os.path.normpath(os.path.join(here, m.group(1)))
            if os.path.commonpath([root, target]) != root:
                report(path, n, "path outside the repository", m.group(1))

if bad:
    print(f"check_records: {bad} offence(s) in {os.path.relpath(root)}", file=sys.stderr)
    sys.exit(1)
print(f"check_records: {len(files)} files clean")
PY
