#!/usr/bin/env python3
"""atheris (libFuzzer for Python) target: the CLI's point-stream parser, ``sds.cli.filter_points``.

Why atheris and not a Rust target: the line parser that users run is Python (python/sds/cli.py:
numpy's loadtxt as a fast path for plain numeric blocks, a per-line regex parser otherwise, Rust
only for formatting the output rows). A Rust re-implementation fuzzed with cargo-fuzz would test
code that nobody runs; atheris fuzzes the code itself, with coverage feedback from the Python
bytecode.

Each input is: 1 byte picking the mode (spec, direction, --xyz), 1 byte picking the block size
(cli.CHUNK_BYTES) and 1 the read size of the fake stdin (so lines cross block boundaries), then the
stream. The checks (docs/conventions.md section 9, docs/errors.md) against an independent oracle written here
line by line (its own tokenizer, no regex, float() per token, the API on one point at a time,
Python's %.17g):

- the stream either succeeds, or raises UsageError "line N: <sentence>" for the first bad line N;
  nothing else escapes (no other exception, no warning);
- the output is byte for byte the oracle's: one line per input line up to the bad line, blank and
  comment lines copied (trailing whitespace removed), results as %.17g (``0`` for -0, ``nan``),
  anything after the numbers copied unchanged.

Run: ``make fuzz-python`` (mk/fuzz.mk) or
``.venv/bin/python fuzz/python/cli_lines.py fuzz/scratch/cli_lines fuzz/corpus/cli_lines -max_total_time=60``.
"""

from __future__ import annotations

import io
import sys
import warnings

import atheris

with atheris.instrument_imports(include=["sds"]):
    from sds import cli

import numpy as np

import sds

MODES = [
    # (spec, direction, k_in, n_out)
    ("quincuncial/lambert/shirley", "forward", 2, 2),
    ("quincuncial/stereographic/conformal", "inverse", 2, 2),
    ("disc/squircle", "forward", 2, 2),
    ("hemisphere/equidistant", "inverse", 2, 2),
    ("sphere/lambert/elliptical", "forward_xyz", 3, 2),
    ("sphere/harmonic-mean", "inverse_xyz", 2, 3),
]
MAPPINGS = {spec: sds.Mapping(spec) for spec, *_ in MODES}
WS = b" \t\f\v\r"  # cli._WS; \n ends a line
SPACE = WS + b"\n"  # bytes.isspace()


def compute_for(spec, direction):
    m = MAPPINGS[spec]
    if direction == "forward":
        return lambda a, b: m.forward(a, b, degrees=m.domain != "disc")
    if direction == "inverse":
        return lambda a, b: m.inverse(a, b, degrees=m.domain != "disc")
    return getattr(m, direction)


class Reader:
    """A binary stdin that hands out at most ``step`` bytes a read."""

    def __init__(self, data: bytes, step: int):
        self.data, self.pos, self.step = data, 0, step

    def read1(self, n: int) -> bytes:
        n = min(n, self.step)
        chunk = self.data[self.pos:self.pos + n]
        self.pos += len(chunk)
        return chunk


def number(token: bytes):
    if b"_" in token:
        return None
    try:
        return float(token)
    except ValueError:
        return None


def parse_line(line: bytes, k: int):
    """(numbers, rest) of a point line, or None if it does not start with k numbers. Tokens are
    maximal runs of bytes that are neither space nor comma; between two, either spaces with one
    comma among them, or spaces only."""
    i, n = 0, len(line)
    while i < n and line[i] in WS:
        i += 1
    values = []
    for j in range(k):
        if j:
            s = i
            while i < n and line[i] in WS:
                i += 1
            if i < n and line[i:i + 1] == b",":
                i += 1
                while i < n and line[i] in WS:
                    i += 1
            elif i == s:
                return None
        start = i
        while i < n and line[i] not in SPACE and line[i:i + 1] != b",":
            i += 1
        if i == start:
            return None
        v = number(line[start:i])
        if v is None:
            return None
        values.append(v)
    return values, line[i:]


def oracle(data: bytes, k: int, n_out: int, compute):
    lines = data.split(b"\n")
    if lines[-1] == b"":
        lines.pop()
    out = []
    for i, raw in enumerate(lines):
        line = raw.rstrip()
        head = line.lstrip()
        if not head or head[:1] == b"#":
            out.append(line + b"\n")
            continue
        parsed = parse_line(line, k)
        if parsed is None:
            return b"".join(out), i + 1
        values, rest = parsed
        res = compute(*(np.array([v]) for v in values))
        assert len(res) == n_out
        out.append(b" ".join(b"%.17g" % (float(r[0]) + 0.0) for r in res) + rest + b"\n")
    return b"".join(out), None


def TestOneInput(data: bytes) -> None:
    if len(data) < 3:
        return
    spec, direction, k, n_out = MODES[data[0] % len(MODES)]
    chunk = 1 + data[1] % 64
    step = 1 + data[2] % 97
    body = data[3:]
    compute = compute_for(spec, direction)
    want, want_bad = oracle(body, k, n_out, compute)
    out = io.BytesIO()
    saved = cli.CHUNK_BYTES
    cli.CHUNK_BYTES = chunk
    bad = None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            cli.filter_points(k, n_out, compute, "the numbers", stdin=Reader(body, step), stdout=out)
    except cli.UsageError as exc:
        bad = str(exc)
    finally:
        cli.CHUNK_BYTES = saved
    got = out.getvalue()
    if want_bad is None:
        assert bad is None, (spec, direction, chunk, step, body, bad)
    else:
        assert bad is not None and bad.startswith(f"line {want_bad}: "), (spec, direction, body, want_bad, bad)
        assert bad.rstrip().endswith(".") and len(bad.split()) >= 4, bad
    assert got == want, (spec, direction, chunk, step, body, got, want)


def main() -> None:
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
