"""CLI robustness (issue 6, part 3): hostile input, closed pipes and streams, constant memory.

Every error is a sentence on stderr, never a traceback, with exit status 2 for the user's mistakes
(usage, bad spec, bad option, an unparsable line with its number, an unreadable input file) and 1
for a failing standard stream (closed, disk full); see docs/errors.md. The in-process part fuzzes
the stream parser with hypothesis: the result of a stream must not depend on how it is cut into
blocks, nor on which of the two parsers (numpy's fast path, the per-line path) reads a line.
"""

from __future__ import annotations

import io
import os
import re
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sds import cli
from conftest import METHODS

REPO = Path(__file__).resolve().parents[1]


def _sds_command() -> list[str]:
    for candidate in (Path(sys.executable).with_name("sds"), REPO / ".venv" / "bin" / "sds"):
        if candidate.exists():
            return [str(candidate)]
    return [sys.executable, "-m", "sds"]


SDS = _sds_command()
SDS_SH = shlex.join(SDS)


def run(args, stdin: bytes = b"", timeout: float = 120, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(SDS + list(args), input=stdin, capture_output=True, timeout=timeout, **kw)


def run_inprocess(args, stdin: bytes = b"") -> subprocess.CompletedProcess:
    """cli.main(args) in this process, with byte streams for stdin, stdout and stderr (no
    start-up cost; the subprocess tests below check the same end to end)."""
    fin = io.TextIOWrapper(io.BytesIO(stdin), encoding="utf-8")
    fout, ferr = io.TextIOWrapper(io.BytesIO(), encoding="utf-8"), io.TextIOWrapper(io.BytesIO(), encoding="utf-8")
    saved = sys.stdin, sys.stdout, sys.stderr
    sys.stdin, sys.stdout, sys.stderr = fin, fout, ferr
    try:
        rc = cli.main(list(args))
    finally:
        sys.stdin, sys.stdout, sys.stderr = saved
    fout.flush()
    ferr.flush()
    return subprocess.CompletedProcess(args, rc, fout.buffer.getvalue(), ferr.buffer.getvalue())


def assert_sentence(err: bytes) -> str:
    """stderr is one or more lines of prose from sds (or argparse's usage), never a traceback."""
    text = err.decode("utf-8", "replace")
    assert "Traceback" not in text and "Fatal Python error" not in text, text
    assert text.endswith("\n") and text.strip(), repr(text)
    assert text.startswith(("sds", "usage:")), text
    last = text.strip().splitlines()[-1]
    assert len(last.split()) >= 3, f"not a sentence: {last!r}"
    return text


# ---------------------------------------------------------------------------------------------
# Usage errors: exit 2, a sentence
# ---------------------------------------------------------------------------------------------

USAGE_CASES = {
    "no command": [],
    "unknown command": ["bogus"],
    "missing spec": ["forward"],
    "unknown option": ["forward", "hemisphere/lambert", "--bogus"],
    "extra argument": ["inverse", "disc/shirley", "extra"],
    "empty spec": ["forward", ""],
    "blank spec": ["forward", "  "],
    "bad method": ["forward", "disc/nope"],
    "bad projection": ["forward", "hemisphere/mercator/shirley"],
    "bad layout": ["inverse", "torus/lambert"],
    "missing method": ["forward", "quincuncial/lambert"],
    "whole sphere stereographic": ["forward", "sphere/stereographic"],
    "beta out of range": ["forward", "hemisphere/mixture,beta=2"],
    "beta nan": ["forward", "hemisphere/mixture,beta=nan"],
    "beta on lambert": ["forward", "hemisphere/lambert,beta=0.5"],
    "bad center": ["forward", "hemisphere/lambert,center=up"],
    "lat0 out of range": ["forward", "hemisphere/lambert,lat0=91"],
    "lat0 inf": ["forward", "hemisphere/lambert,lat0=inf"],
    "lon0 not a number": ["forward", "hemisphere/lambert,lon0=east"],
    "option without value": ["forward", "hemisphere/lambert,lat0"],
    "unknown spec option": ["forward", "hemisphere/lambert,zoom=2"],
    "center and lat0": ["forward", "hemisphere/lambert,center=south,lat0=10"],
    "disc with aspect": ["forward", "disc/shirley,lat0=10"],
    "xyz on the disc": ["forward", "disc/stretch", "--xyz"],
    "very long spec": ["forward", "hemisphere/" + "x" * 100_000],
    "control characters": ["forward", "disc/\x1b[31mred"],
}


@pytest.mark.parametrize("args", USAGE_CASES.values(), ids=USAGE_CASES.keys())
def test_usage_errors_exit_2_with_a_sentence(args):
    r = run_inprocess(args, stdin=b"0 0\n")
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert_sentence(r.stderr)
    assert r.stdout == b""


@pytest.mark.parametrize("name", ["no command", "unknown option", "bad method", "very long spec"])
def test_usage_errors_end_to_end(name):
    r = run(USAGE_CASES[name], stdin=b"0 0\n")
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert_sentence(r.stderr)
    assert r.stdout == b""


def test_a_bad_spec_names_what_is_valid():
    r = run(["forward", "disc/nope"], stdin=b"0 0\n")
    assert ", ".join(METHODS).encode() in r.stderr, r.stderr


def test_a_spec_that_is_not_text_is_named_as_the_spec():
    r = subprocess.run(SDS + ["forward", os.fsdecode(b"disc/\xff\xfe")], input=b"0 0\n", capture_output=True, timeout=60)
    assert r.returncode == 2
    text = assert_sentence(r.stderr)
    assert "spec" in text.lower() and "codec" not in text, text
    assert "UTF-8" in text and "Mapping:" not in text, text


# ---------------------------------------------------------------------------------------------
# Bad input lines: exit 2, "line N: ...", the lines before it written
# ---------------------------------------------------------------------------------------------

BAD_LINES = {
    "one number": b"5",
    "a word": b"north pole",
    "trailing garbage in a number": b"1 2abc",
    "hex float": b"0x1p3 0",
    "digit groups": b"1_0 2",
    "two commas": b"1,,2",
    "leading comma": b",1 2",
    "a lone sign": b"- 1",
    "an exponent without digits": b"1e 2",
    "nul byte": b"1\x00 2",
    "invalid utf-8": b"\xff\xfe 1",
    "arabic-indic digits": "\u0661 \u0662".encode(),
    "fullwidth digits": "\uff11 \uff12".encode(),
    "no-break space as a separator": b"1\xc2\xa02",
    "binary garbage": bytes(range(1, 32)).replace(b"\n", b"").replace(b"\r", b""),
    "one number and a form feed": b"1\x0c\x0b",
    "semicolon separator": b"1;2",
}


@pytest.mark.parametrize("bad", BAD_LINES.values(), ids=BAD_LINES.keys())
def test_an_unparsable_line_names_its_number(bad):
    stdin = b"# header\n0 90\n\n" + bad + b"\n0 90\n"
    r = run_inprocess(["forward", "hemisphere/lambert"], stdin=stdin)
    assert r.returncode == 2, (r.returncode, r.stderr)
    text = assert_sentence(r.stderr)
    assert text.startswith("sds: line 4: "), text
    assert text.count("\n") == 1, text
    assert r.stdout.splitlines() == [b"# header", b"0 0", b""]


def test_an_unparsable_line_end_to_end():
    r = run(["forward", "hemisphere/lambert"], stdin=b"0 90\n\xff\xfe 1\n0 90\n")
    assert r.returncode == 2
    assert assert_sentence(r.stderr).startswith("sds: line 2: ")
    assert r.stdout == b"0 0\n"


def test_an_unparsable_line_in_the_fast_path_names_its_number():
    # numeric-only blocks go to numpy's parser; a bad token among them must still be found
    stdin = b"10 20\n" * 70_000 + b"10 2e\n" + b"10 20\n" * 5
    r = run_inprocess(["inverse", "disc/squircle"], stdin=stdin)
    assert r.returncode == 2
    assert assert_sentence(r.stderr).startswith("sds: line 70001: ")
    assert r.stdout.count(b"\n") == 70_000


def test_a_line_longer_than_the_limit_is_refused():
    stdin = b"0 0\n" + b"1" * (cli.MAX_LINE_BYTES + 10)  # no newline: it could grow without end
    r = run_inprocess(["forward", "disc/stretch"], stdin=stdin)
    assert r.returncode == 2
    assert "line 2: the line is longer than" in assert_sentence(r.stderr)
    assert r.stdout == b"0 0\n"


def test_a_long_line_with_a_label_passes_through():
    label = b"x" * 200_000
    r = run_inprocess(["forward", "disc/stretch"], stdin=b"0.5 0 " + label + b"\n")
    assert r.returncode == 0 and r.stdout == b"0.5 0 " + label + b"\n"


def test_line_ends_of_every_kind():
    r = run_inprocess(["forward", "disc/stretch"], stdin=b"0.5 0\r\n0 0.5\n0.25 0")
    assert r.returncode == 0 and r.stdout == b"0.5 0\n0 0.5\n0.25 0\n", r.stdout
    # a lone CR is not a line end: "0.5 0\r0 0.5" is one line with an extra column
    r = run_inprocess(["forward", "disc/stretch"], stdin=b"0.5 0\r0 0.5\n")
    assert r.returncode == 0 and r.stdout.count(b"\n") == 1


# ---------------------------------------------------------------------------------------------
# Unreadable input and failing streams
# ---------------------------------------------------------------------------------------------


def test_closed_stdin_is_a_sentence():
    r = subprocess.run(["bash", "-c", f"{SDS_SH} forward hemisphere/lambert <&-"], capture_output=True, timeout=60)
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert "standard input" in assert_sentence(r.stderr)


def test_closed_stdout_is_a_sentence():
    r = subprocess.run(["bash", "-c", f"echo '1 2' | {SDS_SH} forward hemisphere/lambert >&-"], capture_output=True, timeout=60)
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert "standard output" in assert_sentence(r.stderr)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_disk_is_a_sentence(tmp_path):
    src = tmp_path / "in.txt"
    src.write_bytes(b"10 20\n" * 100_000)
    with open(src, "rb") as fin, open("/dev/full", "wb") as fout:
        r = subprocess.run(SDS + ["forward", "hemisphere/lambert"], stdin=fin, stdout=fout, stderr=subprocess.PIPE, timeout=60)
    assert r.returncode == 1
    assert "No space left on device" in assert_sentence(r.stderr)


@pytest.mark.xfail(strict=True, reason="CLI finding: with a directory as standard input (sds forward S < DIR), "
                   "CPython itself aborts at start-up ('Fatal Python error: init_sys_streams: <stdin> is a "
                   "directory'), before any sds code runs; a console script cannot catch it")
def test_a_directory_as_stdin_is_a_sentence(tmp_path):
    r = subprocess.run(["bash", "-c", f"{SDS_SH} forward hemisphere/lambert < {shlex.quote(str(tmp_path))}"],
                       capture_output=True, timeout=60)
    assert r.returncode == 2
    assert_sentence(r.stderr)


def _command_exists(name: str) -> bool:
    return any(c.name == name for c in cli.COMMANDS)


@pytest.mark.parametrize("make_input", ["missing", "garbage"])
def test_an_unreadable_input_file_is_exit_2(tmp_path, make_input):
    if not _command_exists("reproject"):
        pytest.skip("no sds reproject yet")
    src = tmp_path / "in.png"
    if make_input == "garbage":
        src.write_bytes(b"\x89PNG\r\n\x1a\n" + os.urandom(64))
    r = run(["reproject", str(src), str(tmp_path / "out.png"), "--to", "quincuncial/lambert/shirley"])
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert_sentence(r.stderr)
    assert not (tmp_path / "out.png").exists()


def test_interrupt_exits_130_quietly():
    # SIGINT back to its default in the child: a shell without job control starts background
    # jobs (a CI script's `... &`) with SIGINT ignored, and Python then keeps it ignored.
    p = subprocess.Popen(SDS + ["forward", "hemisphere/lambert"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        p.stdin.write(b"10 20\n")
        p.stdin.flush()
        assert p.stdout.readline() != b"", "a point typed at a terminal is answered at once"
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
    finally:
        p.kill()
    assert p.returncode == 130, (p.returncode, err)
    assert b"Traceback" not in err


# ---------------------------------------------------------------------------------------------
# Closed pipes: `| head` ends quietly, on every path
# ---------------------------------------------------------------------------------------------

PIPE_CASES = {
    "forward, numeric block": ("forward hemisphere/lambert", b"10 20\n"),
    "forward, per-line path": ("forward quincuncial/lambert/shirley", b"10,20,label\n# comment\n"),
    "inverse --xyz": ("inverse sphere/equidistant --xyz", b"0.1 0.2\n"),
    "forward --xyz": ("forward sphere/lambert --xyz", b"0 0 1\n"),
}


@pytest.mark.parametrize("cmd, line", PIPE_CASES.values(), ids=PIPE_CASES.keys())
def test_head_closes_the_pipe_quietly(tmp_path, cmd, line):
    src = tmp_path / "in.txt"
    src.write_bytes(line * (1_500_000 // len(line)))  # more than one read block and pipe buffer
    for reader in ("head -n 1", "true"):
        script = f"{SDS_SH} {cmd} < {shlex.quote(str(src))} | {reader} > /dev/null; exit ${{PIPESTATUS[0]}}"
        r = subprocess.run(["bash", "-c", script], capture_output=True, timeout=120)
        assert r.stderr == b"", (reader, r.stderr)
        assert r.returncode == 0, (reader, r.returncode)


@pytest.mark.parametrize("args", [["list"], ["--help"], ["forward", "--help"]])
def test_head_on_short_outputs_is_quiet(args):
    script = f"{SDS_SH} {shlex.join(args)} | head -n 1 > /dev/null; exit ${{PIPESTATUS[0]}}"
    r = subprocess.run(["bash", "-c", script], capture_output=True, timeout=60)
    assert r.stderr == b"" and r.returncode == 0, r.stderr


# ---------------------------------------------------------------------------------------------
# Constant memory on long streams, and throughput (printed, not asserted)
# ---------------------------------------------------------------------------------------------


def _stream_rss(args, generator: str, n: int):
    """Peak RSS (MiB) and seconds of `sds ARGS` reading n lines made by a shell generator."""
    gen = subprocess.Popen(["bash", "-c", f"{generator} | head -n {n}"], stdout=subprocess.PIPE)
    t0 = time.perf_counter()
    p = subprocess.Popen(SDS + args, stdin=gen.stdout, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    gen.stdout.close()
    _, status, usage = os.wait4(p.pid, 0)
    seconds = time.perf_counter() - t0
    err = p.stderr.read()
    p.stderr.close()
    gen.wait()
    assert os.waitstatus_to_exitcode(status) == 0, err
    return usage.ru_maxrss / 1024, seconds


STREAMS = {
    # numeric lines only: numpy's parser
    "fast path": (["forward", "quincuncial/lambert/shirley"], "yes '12.5 -33.25'", 1_000_000),
    # commas, labels and comments: the per-line parser
    "per-line path": (["inverse", "disc/elliptical"], "yes $'0.5,-0.25,id\\n# c'", 125_000),
}


@pytest.mark.parametrize("args, generator, n", STREAMS.values(), ids=STREAMS.keys())
def test_a_long_stream_runs_in_constant_memory(args, generator, n, capsys):
    rss1, t1 = _stream_rss(args, generator, n)
    rss4, t4 = _stream_rss(args, generator, 4 * n)
    with capsys.disabled():
        print(f"\n[sds {' '.join(args)}: {n:,} lines {rss1:.0f} MiB {t1:.2f} s; {4 * n:,} lines {rss4:.0f} MiB "
              f"{t4:.2f} s, {4 * n / t4:,.0f} lines/s]")
    # Memory independent of the length: four times the lines, the same peak (a block is 1 MiB,
    # its arrays a few MiB; allow 32 MiB of slack for allocator noise).
    assert rss4 < rss1 + 32, (rss1, rss4)
    assert rss4 < 400, rss4


# ---------------------------------------------------------------------------------------------
# In-process fuzzing of the stream parser (hypothesis)
# ---------------------------------------------------------------------------------------------


class _Reader(io.RawIOBase):
    """A byte stream that hands out at most `step` bytes a read, as a slow pipe does."""

    def __init__(self, data: bytes, step: int):
        self.data, self.pos, self.step = data, 0, step

    def readable(self):
        return True

    def read1(self, n=-1):
        n = self.step if n < 0 else min(n, self.step)
        out = self.data[self.pos:self.pos + n]
        self.pos += len(out)
        return out

    read = read1


def _filter(data: bytes, k_in=2, step=None, chunk=None):
    """Run cli.filter_points on `data` with a stand-in mapping; (output bytes, error or None)."""

    def compute(*cols):
        # two outputs that expose every input bit: a linear map of the columns
        with np.errstate(all="ignore"):
            return sum(cols), cols[0] - 2.0 * cols[-1]

    out = io.BytesIO()
    old = cli.CHUNK_BYTES
    if chunk:
        cli.CHUNK_BYTES = chunk
    try:
        stdin = _Reader(data, step or len(data) + 1)
        cli.filter_points(k_in, 2, compute, "two numbers", stdin=stdin, stdout=out)
        err = None
    except cli.UsageError as exc:
        err = str(exc)
    finally:
        cli.CHUNK_BYTES = old
    return out.getvalue(), err


NUMBER = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True).map(lambda v: repr(v).encode()),
    st.floats(width=32).map(lambda v: ("%.9g" % v).encode()),
    st.integers(-10**20, 10**20).map(lambda v: str(v).encode()),
    st.sampled_from([b"nan", b"-nan", b"+inf", b"-Infinity", b"INF", b"1e308", b"1e309", b"-0", b"+0.", b".5",
                     b"5.", b"1E-400", b"4.9e-324", b"00012", b"-.0e0"]),
)
JUNK = st.sampled_from([b"x", b"1e", b"--1", b"0x10", b"1_0", b"", b"nan(1)", b"\xff", b"1.2.3", b"e5", b"."])
SEP = st.sampled_from([b" ", b"  ", b"\t", b",", b" , ", b", ", b" \t "])
TAIL = st.sampled_from([b"", b"", b" label", b",id,7", b"\tx y", b"  ", b" %s %d %%", b" 3 4"])


@st.composite
def stream_lines(draw):
    kind = draw(st.sampled_from(["point"] * 6 + ["blank", "comment", "junk"]))
    if kind == "blank":
        return draw(st.sampled_from([b"", b"   ", b"\t"]))
    if kind == "comment":
        return draw(st.sampled_from([b"#", b"# header, with 1 2", b"  # indented", b"#%s"]))
    lead = draw(st.sampled_from([b"", b"", b" ", b"\t"]))
    a = draw(NUMBER if kind == "point" else st.one_of(NUMBER, JUNK))
    b = draw(NUMBER if kind == "point" else JUNK)
    return lead + a + draw(SEP) + b + draw(TAIL)


@settings(max_examples=int(os.environ.get("SDS_FUZZ_EXAMPLES", "150")), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(stream_lines(), min_size=1, max_size=25), st.sampled_from([b"\n", b"\r\n"]),
       st.booleans(), st.integers(1, 40))
def test_stream_result_is_independent_of_blocks_and_parsers(lines, eol, final_eol, step):
    """Line by line, in one block, in blocks of a few bytes, and through either parser, a stream
    gives the same output and the same first bad line."""
    data = eol.join(lines) + (eol if final_eol else b"")
    if not final_eol and lines[-1] == b"":
        lines = lines[:-1]  # an empty last piece after the last line end is no line
    # The oracle: each line on its own.
    want, want_err = b"", None
    for i, line in enumerate(lines):
        out, err = _filter(line + b"\n")
        if err is not None:
            want_err = re.sub(r"^line 1:", f"line {i + 1}:", err)
            break
        want += out
    for kw in ({}, {"step": step}, {"chunk": step}, {"chunk": 3 * step, "step": step}):
        got, err = _filter(data, **kw)
        assert (got, err) == (want, want_err), (kw, data)


@settings(max_examples=int(os.environ.get("SDS_FUZZ_EXAMPLES", "150")), deadline=None)
@given(st.lists(st.tuples(NUMBER, NUMBER), min_size=1, max_size=40))
def test_numeric_blocks_read_the_same_by_both_parsers(pairs):
    """A block of plain numeric lines (numpy's parser, Rust formatting where available) gives the
    bytes that the per-line parser (float(), Python's %.17g) gives."""
    body = b"".join(a + b" " + b + b"\n" for a, b in pairs)
    fast, err_fast = _filter(body)
    slow, err_slow = _filter(b"#\n" + body)  # a comment sends the block to the per-line parser
    assert err_fast is None and err_slow is None, (err_fast, err_slow)
    assert b"#\n" + fast == slow


@settings(max_examples=int(os.environ.get("SDS_FUZZ_EXAMPLES", "150")), deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True), min_size=1, max_size=60))
def test_output_numbers_are_17_significant_digits_and_read_back(values):
    """Every output number reads back to the very bits (negative zero written as 0)."""
    body = b"".join(repr(v).encode() + b" 0\n" for v in values)
    out, err = _filter(body, k_in=2)
    assert err is None
    rows = out.splitlines()
    assert len(rows) == len(values)
    for v, row in zip(values, rows):
        s = row.split()[0]
        assert s == (b"%.17g" % (v + 0.0)), (v, row)
        back = float(s)
        assert (np.isnan(back) and np.isnan(v)) or back == v
