"""The ``sds`` command line: a Unix filter like PROJ's ``proj``.

Commands (see ``sds COMMAND --help`` and docs/cli.md):

    sds list                      every canonical mapping spec with a one-line description
    sds forward SPEC [--xyz]      map points toward the map (sphere -> disc -> square)
    sds inverse SPEC [--xyz]      map points back

Adding a command is one function plus its registration: decorate a function ``f(args) -> int``
with ``@command(NAME, summary=..., description=..., examples=[...], arguments=[Arg(...), ...])``.
A command that reads points the way ``sds forward`` does (``sds analyze --points``) builds a
``compute`` function over column arrays and hands it to ``filter_points``.

Stream format (binding, from docs/conventions.md section 9):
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

Exit status: 0 success (also when the reader of stdout stops early, as ``| head`` does), 1 an
unexpected internal error or an I/O error, 2 a usage error (bad spec, bad option, bad input line),
130 interrupted (Ctrl-C).

Speed: stdin is read in blocks of up to ``CHUNK_BYTES`` (a few ten thousand lines), each block is
parsed by numpy's C parser when it holds plain numeric lines only (per-line parsing otherwise, or to
find a bad line), mapped with one vectorised API call, and written with one ``write``. Memory stays
constant for any stream length; a point typed at a terminal is answered at once.
"""

from __future__ import annotations

import argparse
import errno
import io
import os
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


def _epilog(examples: Sequence[str]) -> str | None:
    if not examples:
        return None
    return "examples:\n" + "\n".join("  " + line for line in examples)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sds",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=(
            "Mappings between the sphere, the disc and the square (M. Lambers, 'Mappings between\n"
            "Sphere, Disc, and Square', JCGT 2016). The point commands are Unix filters like\n"
            "PROJ's proj: points on standard input, one a line; results on standard output."
        ),
        epilog=_epilog(
            [
                "sds list",
                'echo "0 90" | sds forward hemisphere/lambert        # prints: 0 0',
                "sds inverse quincuncial/lambert/shirley < xy.txt > lonlat.txt",
                "sds COMMAND --help                                 # details of one command",
            ]
        ),
    )
    parser.add_argument("--version", action="version", version=f"sds {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", title="commands")
    for cmd in COMMANDS:
        p = sub.add_parser(
            cmd.name,
            help=cmd.summary,
            description=cmd.description,
            epilog=_epilog(cmd.examples),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        for arg in cmd.arguments:
            p.add_argument(*arg.flags, **arg.options)
        p.set_defaults(_run=cmd.run)
    return parser


def _version() -> str:
    # The extension's own version (the crate's, which is the package's): importlib.metadata
    # would cost every start some 30 ms.
    return _core.__version__


# ---------------------------------------------------------------------------------------------
# Entry point
# ---------------------------------------------------------------------------------------------


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default ``sys.argv[1:]``) and return the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or argparse's own usage error (status 2)
        return _exit_code(exc.code)
    if getattr(args, "_run", None) is None:
        parser.print_usage(sys.stderr)
        _error("no command given; try 'sds list' or 'sds --help'.")
        return EXIT_USAGE
    try:
        return args._run(args)
    except UsageError as exc:
        _error(str(exc))
        return EXIT_USAGE
    except BrokenPipeError:
        # The reader of our output has gone (`sds forward ... | head`): not an error of ours.
        # Point stdout at /dev/null so the interpreter's final flush cannot complain.
        _silence_stdout()
        return EXIT_OK
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED
    except OSError as exc:
        _error(_os_error_message(exc))
        return EXIT_FAILURE
    except Exception as exc:  # a bug: a sentence, not a traceback (SDS_DEBUG=1 shows it)
        if os.environ.get("SDS_DEBUG"):
            raise
        _error(
            f"internal error ({type(exc).__name__}: {exc}). This is a bug in sds; "
            "run again with SDS_DEBUG=1 to see where it happened."
        )
        return EXIT_FAILURE


def _os_error_message(exc: OSError) -> str:
    """A file error as a sentence that names the file, the way Unix tools do:
    '/x/y.jpg: No such file or directory.' (the OS error's text alone when it names no file)."""
    what = exc.strerror or str(exc)
    if exc.filename is None:
        return f"{what}."
    target = os.fsdecode(exc.filename)
    if exc.filename2 is not None:
        target += f" -> {os.fsdecode(exc.filename2)}"
    return f"{target}: {what}."


def _exit_code(code) -> int:
    if code is None:
        return EXIT_OK
    if isinstance(code, int):
        return code
    return EXIT_USAGE


def _error(message: str) -> None:
    try:
        sys.stderr.write(f"sds: {message}\n")
        sys.stderr.flush()
    except (OSError, ValueError):
        pass


def _silence_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, io.UnsupportedOperation):
        pass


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


# ---------------------------------------------------------------------------------------------
# Commands
# ---------------------------------------------------------------------------------------------

_SPEC_HELP = (
    "the mapping, e.g. hemisphere/lambert, disc/elliptical, sphere/equidistant/squircle, "
    "quincuncial/stereographic/conformal, with options such as ,beta=0.4 (mixture), "
    ",center=south, ,lat0=LAT,lon0=LON (the map centre in degrees); 'sds list' shows every mapping"
)
_XYZ_HELP = (
    "points on the sphere are unit vectors x y z (z towards the north pole, x towards lon 0, "
    "y towards lon 90 E) instead of lon lat in degrees: read by forward, written by inverse"
)

_STREAM_TEXT = """\
Input (standard input): one point a line, its numbers separated by spaces, tabs
or a comma. Points on the sphere are longitude and latitude in degrees (lon lat,
PROJ's order), or unit vectors x y z with --xyz; points of the disc or the square
are plain numbers (u v, or x y).
Lines that are blank or start with # are copied to the output (trailing
whitespace removed), so output line N always belongs to input line N. Anything
after the point's numbers (ids, labels) is copied unchanged after the results.

Output (standard output): the results, separated by one space, with 17
significant digits (printf's %.17g); 'nan nan' for a point outside the
mapping's domain (outside the closed disc or square, the other hemisphere,
|lat| > 90, NaN or inf). Returned longitudes lie in (-180, 180].

A line that does not start with the numbers of a point ends the run: the
results of all lines before it are written, its line number is named on
standard error, and the exit status is 2 (also for a bad SPEC)."""


def _point_filter(args: argparse.Namespace, inverse: bool) -> int:
    m = _mapping(args.spec)
    sphere = m.domain in SPHERE_SIDES
    if args.xyz and not sphere:
        raise UsageError(
            f"--xyz is for points on the sphere, but {m.spec} maps the {m.domain} to the "
            f"{m.codomain}; give its points as two plain numbers."
        )
    plane_what = {"disc": "u v, a point of the disc", "square": "x y, a point of the square"}
    if not inverse:
        if args.xyz:
            return filter_points(3, 2, m.forward_xyz, "x y z, a unit vector")
        if sphere:
            def forward_degrees(lon, lat):
                return m.forward(lon, lat, degrees=True)

            return filter_points(2, 2, forward_degrees, "lon lat in degrees")
        return filter_points(2, 2, m.forward, plane_what.get(m.domain, "two numbers"))
    what = plane_what.get(m.codomain, "two numbers")
    if args.xyz:
        return filter_points(2, 3, m.inverse_xyz, what)
    if sphere:
        def inverse_degrees(a, b):
            return m.inverse(a, b, degrees=True)

        return filter_points(2, 2, inverse_degrees, what)
    return filter_points(2, 2, m.inverse, what)


_POINT_ARGS = (
    Arg("spec", metavar="SPEC", help=_SPEC_HELP),
    Arg("--xyz", action="store_true", help=_XYZ_HELP),
)


@command(
    "list",
    summary="every mapping spec, with a one-line description",
    description=(
        "Print every canonical mapping spec, one a line: the spec, spaces, then a short\n"
        "description. Options (,beta=B ,center=north|south ,lat0=LAT,lon0=LON) can be\n"
        "added to a spec where the mapping takes them; see docs/cli.md."
    ),
    examples=["sds list", "sds list | grep quincuncial"],
)
def cmd_list(args: argparse.Namespace) -> int:
    import sds

    specs = list(sds.list_mappings())
    width = max((len(s) for s in specs), default=0)
    text = "".join(f"{s:<{width}}  {sds.describe(s)}\n" for s in specs)
    out = _binary(sys.stdout, "standard output")
    out.write(text.encode("utf-8"))
    out.flush()
    return EXIT_OK


@command(
    "forward",
    summary="map points toward the map: sphere -> disc -> square",
    description="Map points with SPEC toward the map (sphere -> disc -> square).\n\n" + _STREAM_TEXT,
    examples=[
        '$ echo "0 90" | sds forward hemisphere/lambert',
        "0 0",
        '$ printf "0 -90 south-pole\\n" | sds forward quincuncial/lambert/shirley',
        "1 1 south-pole",
        '$ echo "0 0 1" | sds forward sphere/equidistant --xyz',
        "0 0",
        "$ sds forward quincuncial/stereographic/conformal < lonlat.txt > xy.txt",
    ],
    arguments=_POINT_ARGS,
)
def cmd_forward(args: argparse.Namespace) -> int:
    return _point_filter(args, inverse=False)


@command(
    "inverse",
    summary="map points back from the map: square -> disc -> sphere",
    description="Map points with SPEC back from the map (square -> disc -> sphere).\n\n"
    + _STREAM_TEXT,
    examples=[
        '$ echo "0 0" | sds inverse hemisphere/lambert',
        "0 90",
        '$ echo "1 1" | sds inverse quincuncial/lambert/shirley',
        "0 -90",
        '$ echo "0 0" | sds inverse sphere/lambert --xyz',
        "0 0 1",
        "$ sds inverse disc/elliptical < square.txt > disc.txt",
    ],
    arguments=_POINT_ARGS,
)
def cmd_inverse(args: argparse.Namespace) -> int:
    return _point_filter(args, inverse=True)


from . import cli_reproject  # noqa: E402,F401  (sds reproject)
from . import cli_paper  # noqa: E402,F401  (sds draw, sds paper)
from . import cli_analysis  # noqa: E402,F401  (sds analyze, sds precision)
from . import cli_shader  # noqa: E402,F401  (sds shader)


if __name__ == "__main__":
    sys.exit(main())
