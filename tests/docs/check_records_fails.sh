#!/usr/bin/env bash
# check_records_fails.sh FIXTURE — check_records.sh can fail: on FIXTURE (tests/docs/data/records)
# it must exit 1 and report exactly the lines marked "<!-- bad -->" (one per kind of offence),
# none of those marked "<!-- ok -->". Exit 0 when it does, 1 otherwise.
set -euo pipefail
fixture=$1
here=$(cd "$(dirname "$0")" && pwd)
rc=0
out=$("$here/check_records.sh" "$fixture" 2>/dev/null) || rc=$?
if [[ $rc -ne 1 ]]; then
  echo "check_records.sh exited $rc on the fixture (expected 1)"; echo "$out"; exit 1
fi
actual=$(sed -n 's/^\([^:]*:[0-9]*\):.*/\1/p' <<<"$out" | sort -u)
expected=$(cd "$fixture" && grep -rn -- '<!-- bad -->' doc datasets README.md | cut -d: -f1,2 | sort -u)
if [[ "$actual" != "$expected" ]]; then
  echo "reported lines differ from the fixture's bad lines"
  diff <(echo "$expected") <(echo "$actual") || true
  exit 1
fi
echo "check_records.sh reports the fixture's $(wc -l <<<"$expected") bad lines and no other"
