#!/usr/bin/env bash
# Every problem+json the Rust suites and the curl suite received (recorded in
# target/problems/ by tests/util's HTTP helpers and the curl suite's `req`) is in plain
# words: no Rust type names (f64, usize, struct HandSpec, Some(..)) and no parser jargon
# ("EOF while parsing"). Run by tests/run-all.sh after both.
set -euo pipefail
dir=${1:?usage: plain-words.sh TARGET/problems}
shopt -s nullglob
files=("$dir"/*.jsonl)
total=$(cat "${files[@]}" /dev/null | wc -l)
if [ "$total" -lt 200 ]; then
    echo "plain-words: only $total problem answers recorded in $dir; the suites send hundreds" >&2
    exit 1
fi
pattern='struct [A-Z]|\b[fiu](8|16|32|64|128|size)\b|Some\(|EOF|Option<|Vec<|serde'
if grep -hoE ".{0,80}($pattern).{0,40}" "${files[@]}" | sort | uniq -c | sort -rn | head -20 | grep .; then
    echo "plain-words: the answers above carry Rust or parser words (of $total problems)" >&2
    exit 1
fi
echo "plain-words: $total problem answers, none with Rust type names or parser jargon"
