#!/usr/bin/env python3
"""The README's examples, run as printed.

An example is a ```sh block after a marker line `<!-- example: NAME -->` (optionally
`<!-- example: NAME rtol=1e-3 -->`); the ```json block right after it, if any, is its
printed output. Each is run with bash (pipefail) from the repository's root, against
the service at --base (every `localhost:8080` and `127.0.0.1:8080` of the script is
replaced by it), and:

- its exit status must be 0;
- its output, read as a stream of JSON values, must equal the printed one: strings,
  booleans, nulls and keys exactly, numbers within `atol + rtol * |printed|` (atol
  1e-9, rtol 1e-6 unless the marker says otherwise).

    python3 tests/readme/examples.py --base http://127.0.0.1:PORT          # check
    python3 tests/readme/examples.py --base http://127.0.0.1:PORT --write  # rewrite outputs

Last line: "N passed, N failed"; the exit status is the number failed.
"""
import argparse
import json
import pathlib
import re
import subprocess
import sys

MARKER = re.compile(r"<!-- example: ([\w.-]+)((?:\s+\w+=[^\s]+)*)\s*-->")


def examples(lines):
    """(name, options, script, (start, end) of the output block or None, after-script line)."""
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i].strip())
        if not m:
            i += 1
            continue
        name, opts = m.group(1), dict(o.split("=", 1) for o in m.group(2).split())
        j = i + 1
        while not lines[j].startswith("```sh"):
            j += 1
        k = j + 1
        while not lines[k].startswith("```"):
            k += 1
        script = "\n".join(lines[j + 1 : k])
        o = k + 1
        while o < len(lines) and lines[o].strip() == "":
            o += 1
        out = None
        if o < len(lines) and lines[o].startswith("```json"):
            e = o + 1
            while not lines[e].startswith("```"):
                e += 1
            out = (o + 1, e)
        yield name, opts, script, out, k + 1
        i = k + 1


def values(text):
    """The JSON values of `text`, one after another."""
    dec, i, out = json.JSONDecoder(), 0, []
    text = text.strip()
    while i < len(text):
        v, i = dec.raw_decode(text, i)
        out.append(v)
        while i < len(text) and text[i].isspace():
            i += 1
    return out


def wrapped(value, width=100):
    """`value` as compact JSON, one line when it fits in `width`, else one top-level
    key (or item) a line, as the README prints its answers."""
    line = json.dumps(value, separators=(",", ":"), ensure_ascii=False)
    if len(line) <= width or not isinstance(value, (dict, list)):
        return [line]
    if isinstance(value, dict):
        parts = [json.dumps(k) + ":" + json.dumps(v, separators=(",", ":"), ensure_ascii=False)
                 for k, v in value.items()]
        opening, closing = "{", "}"
    else:
        parts = [json.dumps(v, separators=(",", ":"), ensure_ascii=False) for v in value]
        opening, closing = "[", "]"
    return [(opening if i == 0 else " ") + p + ("," if i < len(parts) - 1 else closing)
            for i, p in enumerate(parts)]


def differ(got, want, rtol, atol, at="$"):
    """Where `got` first differs from `want`, or None."""
    num = (int, float)
    if isinstance(want, bool) or isinstance(got, bool):
        return None if got == want else f"{at}: {got!r} != {want!r}"
    if isinstance(want, num) and isinstance(got, num):
        ok = abs(got - want) <= atol + rtol * abs(want)
        return None if ok else f"{at}: {got!r} != {want!r}"
    if isinstance(want, dict) and isinstance(got, dict):
        if list(got) != list(want):
            return f"{at}: keys {list(got)} != {list(want)}"
        for k in want:
            d = differ(got[k], want[k], rtol, atol, f"{at}.{k}")
            if d:
                return d
        return None
    if isinstance(want, list) and isinstance(got, list):
        if len(got) != len(want):
            return f"{at}: {len(got)} items != {len(want)}"
        for n, (g, w) in enumerate(zip(got, want)):
            d = differ(g, w, rtol, atol, f"{at}[{n}]")
            if d:
                return d
        return None
    return None if got == want else f"{at}: {got!r} != {want!r}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", required=True)
    ap.add_argument("--readme", default="README.md")
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args()
    readme = pathlib.Path(args.readme)
    root = readme.resolve().parent
    lines = readme.read_text().split("\n")
    passed = failed = 0
    rewrites = []
    host = args.base.removeprefix("http://")
    for name, opts, script, out, _ in examples(lines):
        run = subprocess.run(
            ["bash", "-o", "pipefail", "-c",
             script.replace("localhost:8080", host).replace("127.0.0.1:8080", host)],
            cwd=root, capture_output=True, text=True, timeout=300,
        )
        problem = None
        if run.returncode != 0:
            problem = f"exit {run.returncode}: {run.stderr.strip()[:400]}"
        elif out is not None:
            want_text = "\n".join(lines[out[0] : out[1]])
            try:
                got, want = values(run.stdout), values(want_text)
            except ValueError as e:
                got, want, problem = None, None, f"not JSON ({e}): {run.stdout[:400]}"
            if problem is None:
                if args.write:
                    if got != want:
                        rewrites.append((out, [l for v in got for l in wrapped(v)]))
                else:
                    rtol = float(opts.get("rtol", "1e-6"))
                    d = differ(got, want, rtol, 1e-9) if len(got) == len(want) else \
                        f"{len(got)} JSON values printed, {len(want)} in the README"
                    problem = d
        if problem:
            failed += 1
            print(f"FAIL  readme {name}: {problem}")
        else:
            passed += 1
            print(f"ok    readme {name}")
    if args.write and rewrites:
        for (start, end), new in sorted(rewrites, reverse=True):
            lines[start:end] = new
        readme.write_text("\n".join(lines))
        print(f"rewrote {len(rewrites)} outputs in {readme}")
    print(f"{passed} passed, {failed} failed")
    sys.exit(failed)


if __name__ == "__main__":
    main()
