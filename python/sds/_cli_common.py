"""What every ``sds`` sub-command shares: the command registry (``command``, ``Arg``), the exit
statuses and ``UsageError``, ``_mapping`` (a spec, or a usage error naming what is valid), and the
point streams (``filter_points``). cli.py holds the entry point and the point commands; the other
sub-command modules (cli_analysis.py, cli_paper.py, cli_reproject.py) import only this module, so
no module imports a half-loaded cli.py.

Stream format (binding, from docs/conventions.md section 9; docs/cli.md):
- input: one point a line; the first two numbers (three with ``--xyz`` on the sphere side) are
  separated by a run of spaces/tabs or by one comma (with optional spaces around it);
- lines that are blank or whose first non-blank character is ``#`` are copied to the output (trailing
  whitespace removed), so output line N always belongs to input line N;
- anything after the leading numbers (ids, labels) is copied unchanged after the results, starting
  with the separator that followed the last number;
- output: the results separated by one space, each written with ``%.17g`` (negative zero as ``0``),
  ``nan`` for points outside the domain;
- a line that does not start with the numbers it needs: everything before it is written, then
  ``sds: line N: ...`` on stderr and exit status 2.

Speed: stdin is read in blocks of up to ``CHUNK_BYTES`` (a few ten thousand lines), each block is
parsed by numpy's C parser when it holds plain numeric lines only (per-line parsing otherwise, or to
find a bad line), mapped with one vectorised API call, and written with one ``write``. Memory stays
constant for any stream length; a point typed at a terminal is answered at once.
"""

from __future__ import annotations

import argparse
import errno
import io
import re
import sys
import warnings
from dataclasses import dataclass, field
from typing import Callable, Sequence
from . import _core

# Block size of one read from stdin: about 25,000 to 50,000 typical lines.
CHUNK_BYTES = 1 << 20
# Longest accepted input line; longer ones are an error, so memory stays bounded on any stream.
MAX_LINE_BYTES = 1 << 20

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130

SPHERE_SIDES = ("sphere", "hemisphere")


class UsageError(Exception):
    """A mistake of the user (bad spec, bad option, bad input line): exit status 2."""



# ---------------------------------------------------------------------------------------------
# Command registry
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Arg:
    """One ``add_argument`` call, kept for later: ``Arg("--grid", type=int, help=...)``."""

    flags: tuple
    options: dict

    def __init__(self, *flags, **options):
        object.__setattr__(self, "flags", flags)
        object.__setattr__(self, "options", options)


@dataclass(frozen=True)
class Command:
    name: str
    run: Callable[[argparse.Namespace], int]
    summary: str
    description: str
    examples: Sequence[str] = ()
    arguments: Sequence[Arg] = field(default_factory=tuple)


COMMANDS: list[Command] = []


def command(name, *, summary, description, examples=(), arguments=()):
    """Register ``func(args) -> int`` as the subcommand ``sds NAME``."""

    def register(func):
        COMMANDS.append(Command(name, func, summary, description, tuple(examples), tuple(arguments)))
        return func

    return register


def _mapping(spec: str):
    """``sds.Mapping(spec)``, with the API's SpecError (which lists what is valid) as a usage error."""
    import sds

    try:
        return sds.Mapping(spec)
    except sds.SpecError as exc:
        # the API's "Mapping: " prefix names the Python function, not what the user typed
        message = str(exc).strip().removeprefix("Mapping: ") or f"{spec!r} is not a valid mapping spec."
        if message[-1:].isalnum():
            message += "."
        if "sds list" not in message:
            message += "\nRun 'sds list' to see every mapping."
        raise UsageError(message) from None


# ---------------------------------------------------------------------------------------------
# Point streams
# ---------------------------------------------------------------------------------------------

_WS = rb"[ \t\f\v\r]"
_TOKEN = rb"([^\s,]+)"
_SEP = rb"(?:" + _WS + rb"*," + _WS + rb"*|" + _WS + rb"+)"
_POINT_RE: dict[int, re.Pattern] = {}

# Bytes that may appear in a chunk for numpy's parser (fast path) to be used on it: digits, the
# characters of floats, nan/inf/infinity, spaces, tabs and line ends. Any other byte (a comma, '#',
# '_' which float() but not numpy would accept, a label) sends the chunk to the per-line parser.
_FAST_BYTES = b"0123456789.+-eE \t\r\nnaiftyNAIFTY"


def _point_re(k: int) -> re.Pattern:
    if k not in _POINT_RE:
        _POINT_RE[k] = re.compile(_WS + rb"*" + _TOKEN + (_SEP + _TOKEN) * (k - 1))
    return _POINT_RE[k]


def _number(token: bytes) -> float:
    """float() of one token, without the underscores that Python (but no other parser) allows."""
    if b"_" in token:
        raise ValueError(token)
    return float(token)


class _BadLine(Exception):
    def __init__(self, lineno: int, message: str):
        super().__init__(f"line {lineno}: {message}")


def _show(line: bytes, limit: int = 60) -> str:
    text = line.decode("utf-8", "backslashreplace")
    if len(text) > limit:
        text = text[: limit - 3] + "..."
    return repr(text)


_SPLIT = re.compile(_SEP)


def _diagnose(line: bytes, k: int, what: str) -> str:
    """Why ``line`` does not start with ``k`` numbers, as a sentence."""
    fields = _SPLIT.split(line.strip(), maxsplit=k)[:k]
    for i in range(k):
        if i >= len(fields):
            return f"expected {k} numbers ({what}) but found only {i} in {_show(line)}."
        if fields[i] == b"":
            return f"number {i + 1} of {k} ({what}) is missing in {_show(line)}."
        try:
            _number(fields[i])
        except ValueError:
            return f"{_show(fields[i])} is not a number (expected {what}) in {_show(line)}."
    return f"expected {k} numbers ({what}) at the start of {_show(line)}."


def _parse_fast(data: bytes, k: int, n_lines: int):
    """An (n_lines, k) float64 array when every line of ``data`` is exactly k plain numbers, else None.

    numpy's loadtxt parses floats as float() does (PyOS_string_to_double) and checks that every row
    has the same number of columns; it skips blank lines, so equal row and line counts prove that
    output rows and input lines are aligned.
    """
    if data.translate(None, _FAST_BYTES):
        return None
    if b"\r" in data and data.count(b"\r") != data.count(b"\r\n"):  # a lone CR ends a line for loadtxt
        return None
    import numpy as np

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            values = np.loadtxt(io.BytesIO(data), dtype=np.float64, comments=None, ndmin=2)
    except ValueError:
        return None
    if values.shape != (n_lines, k):
        return None
    return values


class _Stream:
    """Turns blocks of input bytes into output bytes with one ``compute`` call per block."""

    def __init__(self, k_in: int, n_out: int, compute, what: str, out):
        self.k_in = k_in
        self.n_out = n_out
        self.compute = compute
        self.what = what
        self.out = out
        self.lines_done = 0
        self.row = b" ".join([b"%.17g"] * n_out)
        self.row_nl = self.row + b"\n"
        self.pattern = _point_re(k_in)

    def _results(self, columns):
        """compute(*columns) as an (n, n_out) float64 array, negative zeros made positive."""
        import numpy as np

        outs = self.compute(*columns)
        n = columns[0].shape[0]
        table = np.empty((n, self.n_out), dtype=np.float64)
        for j, o in enumerate(outs):
            table[:, j] = o
        table += 0.0  # -0.0 + 0.0 == +0.0: write "0", not "-0"
        return table

    def chunk(self, data: bytes) -> None:
        """Process complete lines (``data`` ends with a newline); on a bad line write what comes
        before it and raise _BadLine."""
        import numpy as np

        n_lines = data.count(b"\n")
        values = _parse_fast(data, self.k_in, n_lines)
        if values is not None:
            columns = [np.ascontiguousarray(values[:, j]) for j in range(self.k_in)]
            table = self._results(columns)
            # %.17g rows formatted in Rust (byte-identical to Python's %; 5x faster)
            self.out.write(_core.format_rows(table.reshape(-1), self.n_out))
            self.out.flush()
            self.lines_done += n_lines
            return

        # Per-line parsing: comments, blank lines, commas, extra columns, or a bad line.
        k = self.k_in
        lines = data.split(b"\n")
        lines.pop()  # data ends with b"\n"
        numbers: list[float] = []
        templates: list[bytes] = []
        bad = None
        match = self.pattern.match
        for i, line in enumerate(lines):
            line = line.rstrip()
            head = line.lstrip()
            if not head or head[:1] == b"#":
                templates.append(line.replace(b"%", b"%%") + b"\n")
                continue
            m = match(line)
            try:
                if m is None:
                    raise ValueError
                numbers.extend([_number(t) for t in m.groups()])
            except ValueError:
                bad = _BadLine(self.lines_done + i + 1, _diagnose(line, k, self.what))
                break
            rest = line[m.end():]
            templates.append(self.row + rest.replace(b"%", b"%%") + b"\n")

        n_points = len(numbers) // k
        if n_points:
            points = np.array(numbers, dtype=np.float64).reshape(n_points, k)
            columns = [np.ascontiguousarray(points[:, j]) for j in range(k)]
            results = tuple(self._results(columns).ravel().tolist())
        else:
            results = ()
        if templates:
            self.out.write(b"".join(templates) % results)
            self.out.flush()
        if bad is not None:
            raise bad
        self.lines_done += len(lines)


def filter_points(k_in: int, n_out: int, compute, what: str, stdin=None, stdout=None) -> int:
    """Run a point filter: read lines of ``k_in`` numbers from ``stdin``, write ``n_out`` results each.

    ``compute(*columns) -> sequence of n_out arrays`` gets contiguous float64 arrays of equal
    length and is called once per block of lines. ``what`` names the input columns for error
    messages ("lon lat in degrees"). Returns the exit status; a bad line raises UsageError after
    the lines before it have been written.
    """
    stdin = stdin if stdin is not None else _binary(sys.stdin, "standard input")
    stdout = stdout if stdout is not None else _binary(sys.stdout, "standard output")
    read = getattr(stdin, "read1", None) or stdin.read
    stream = _Stream(k_in, n_out, compute, what, stdout)
    carry = b""
    try:
        while True:
            block = read(CHUNK_BYTES)
            if not block:
                if carry:  # a last line without its newline
                    stream.chunk(carry + b"\n")
                break
            data = carry + block if carry else block
            cut = data.rfind(b"\n") + 1
            if cut == 0:
                carry = data
                if len(carry) > MAX_LINE_BYTES:
                    raise _BadLine(
                        stream.lines_done + 1, f"the line is longer than {MAX_LINE_BYTES} bytes."
                    )
                continue
            carry = data[cut:]
            stream.chunk(data if cut == len(data) else data[:cut])
    except _BadLine as exc:
        raise UsageError(str(exc)) from None
    return EXIT_OK


def _binary(stream, name: str):
    if stream is None:
        raise OSError(errno.EBADF, f"there is no {name} (it is closed)")
    return getattr(stream, "buffer", stream)
