"""The catalogue (sds.catalogue()): its rows agree with what the mappings do, every list of names
in the package comes from it, and python/sds keeps no method or projection name of its own."""
import ast
import math
import pathlib
import re

import numpy as np
import pytest

import sds
from conftest import CATALOGUE

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_the_canonical_specs_are_the_families_rows():
    assert list(CATALOGUE.specs()) == sds.list_mappings()
    for f in CATALOGUE.families:
        for s in f.specs:
            m = sds.Mapping(s)
            assert m.parts[0] == f.name and m.domain == f.domain, s


def test_option_specs_parse_and_keep_their_options():
    for s in CATALOGUE.option_specs:
        m = sds.Mapping(s)
        assert "," in m.spec, (s, m.spec)


@pytest.mark.parametrize("row", CATALOGUE.methods, ids=lambda r: r.name)
def test_a_method_row_says_what_its_map_does(row):
    m = f"disc/{row.name}"
    rng = np.random.default_rng(1)
    r, t = np.sqrt(rng.uniform(0, 0.8, 400)), rng.uniform(-np.pi, np.pi, 400)
    tis = sds.tissot(m, r * np.cos(t), r * np.sin(t))
    assert bool(np.all(np.abs(tis.D_A - 1) < 1e-12)) == row.equal_area, row.name
    assert bool(np.all(np.abs(tis.D_I - 1) < 1e-9)) == row.conformal, row.name
    # singular corners: the Jacobian blows up as the disc point approaches (1/sqrt2, 1/sqrt2)
    c = math.sqrt(0.5) * (1 - 1e-9)
    near = float(sds.tissot(m, c, c).D_A)
    assert (near > 1e3) == row.singular_corners, (row.name, near)
    assert bool(sds.Mapping(m).singular_points) == row.singular_corners
    # kinks on the diagonals: the derivative jumps across |x| = |y|
    x = np.array([0.5 - 1e-7, 0.5 + 1e-7])
    u, v = sds.Mapping(m).inverse(x, np.full(2, 0.5))
    eps = 1e-6
    d = []
    for xi in x:
        a = np.array(sds.Mapping(m).inverse(np.array([xi - eps, xi]), np.full(2, 0.5)))
        d.append((a[:, 1] - a[:, 0]) / eps)
    jump = float(np.abs(d[1] - d[0]).max())
    assert (jump > 1e-3) == row.kinks_on_diagonals, (row.name, jump)


@pytest.mark.parametrize("row", CATALOGUE.projections, ids=lambda r: r.name)
def test_a_projection_row_says_what_its_map_does(row):
    rng = np.random.default_rng(2)
    lon, lat = rng.uniform(-np.pi, np.pi, 300), np.arcsin(rng.uniform(0.05, 0.95, 300))
    tis = sds.tissot(f"hemisphere/{row.name}", lon, lat)
    assert bool(np.all(np.abs(tis.D_A - 1) < 1e-12)) == row.equal_area, row.name
    assert bool(np.all(np.abs(tis.D_I - 1) < 1e-12)) == row.conformal, row.name
    # the hemisphere scale makes the equator the rim
    u, v = sds.Mapping(f"hemisphere/{row.name}").forward(0.3, 0.0)
    assert abs(math.hypot(u, v) - 1) < 1e-15
    if row.whole_sphere:
        sds.Mapping(f"sphere/{row.name}")
    else:
        with pytest.raises(ValueError, match="cannot map the whole sphere"):
            sds.Mapping(f"sphere/{row.name}")
    if row.parameter:
        p = row.parameter
        m = sds.Mapping(f"hemisphere/{row.name},{p.name}={p.min}")
        assert f"{p.name}=" in m.spec
        with pytest.raises(ValueError, match="outside"):
            sds.Mapping(f"hemisphere/{row.name},{p.name}={p.max + 1}")
    assert row.table3_method in [m.name for m in CATALOGUE.methods]


def _string_literals(path):
    """String constants of a module, docstrings left out."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docs.add(id(body[0].value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            yield node.lineno, node.value


def test_python_sds_keeps_no_method_or_projection_names():
    """Names come from the catalogue; help texts (examples in the CLI's --help, message
    sentences) may name mappings, but no code path chooses by a literal name."""
    names = [r.name for r in CATALOGUE.methods] + [r.name for r in CATALOGUE.projections]
    word = re.compile(r"(?<![\w-])(" + "|".join(map(re.escape, names)) + r")(?![\w-])")
    offenders = []
    for path in sorted((ROOT / "python" / "sds").glob("*.py")):
        for line, text in _string_literals(path):
            # help and messages are sentences or example commands; a bare name or a spec
            # fragment is code
            if word.search(text) and not (" " in text.strip() or text.startswith("sds ")):
                offenders.append(f"{path.name}:{line}: {text!r}")
    assert not offenders, "name literals outside docs strings:\n" + "\n".join(offenders)
