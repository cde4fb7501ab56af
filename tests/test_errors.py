"""Errors by kind (docs/errors.md): a bad spec is sds.SpecError (a ValueError); a file that cannot be
opened, read or written is the OSError of its kind (FileNotFoundError, PermissionError,
IsADirectoryError, NotADirectoryError), a file that is there but wrong a ValueError, and every
message names the file; the CLI turns both into a sentence and exit status 2. And the type stub
of the extension names everything the extension has."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import sds
from sds import _core
from sds import vector

ROOT = Path(__file__).resolve().parents[1]
SDS = [sys.executable, "-m", "sds"]


def small_png(path: Path) -> Path:
    sds.write_image(path, np.zeros((4, 8, 3), np.uint8))
    return path


# ---------------------------------------------------------------------------------------------
# SpecError
# ---------------------------------------------------------------------------------------------


def test_spec_error_is_a_value_error_exported_by_sds():
    assert issubclass(sds.SpecError, ValueError)
    assert sds.SpecError is _core.SpecError
    assert "SpecError" in sds.__all__


@pytest.mark.parametrize("call", [
    lambda: sds.Mapping("disc/bogus"),
    lambda: sds.Mapping("hemisphere/mixture,beta=2"),
    lambda: sds.Mapping("sphere/stereographic"),
    lambda: sds.Mapping(3),
    lambda: sds.Mapping("disc/\udcff"),
    lambda: sds.describe("nope"),
    lambda: sds.reproject(np.zeros((4, 8, 3), np.uint8), to="bogus/spec"),
    lambda: sds.reproject(np.zeros((4, 4, 3), np.uint8), to="equirect", from_="disc/bogus"),
    lambda: sds.raster.space(42),
])
def test_a_bad_spec_is_a_spec_error(call):
    with pytest.raises(sds.SpecError) as info:
        call()
    assert str(info.value)


def test_other_refusals_stay_plain_value_errors():
    m = sds.Mapping("disc/shirley")
    with pytest.raises(ValueError) as info:
        m.forward(1j, 0.5)
    assert type(info.value) is ValueError


def test_the_cli_says_a_bad_spec_in_a_sentence_with_status_2():
    r = subprocess.run(SDS + ["forward", "disc/bogus"], input="0 0\n", capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.startswith("sds: ") and "Traceback" not in r.stderr
    assert "bogus" in r.stderr


# ---------------------------------------------------------------------------------------------
# Files: OSError by kind, ValueError for bad content; the file named in every message
# ---------------------------------------------------------------------------------------------


def test_a_missing_file_is_file_not_found(tmp_path):
    missing = tmp_path / "missing.png"
    for call in (sds.read_image, sds.raster.probe_image, sds.raster.read_image_with_format):
        with pytest.raises(FileNotFoundError, match="missing.png"):
            call(missing)
    with pytest.raises(FileNotFoundError, match="missing.json"):
        vector.load_world(str(tmp_path / "missing.json"))
    with pytest.raises(FileNotFoundError, match="missing.tif"):
        sds.raster.reproject_file(tmp_path / "missing.tif", tmp_path / "out.png", to="sphere/lambert",
                                  from_="equirect", size=(8, 8), filter="bilinear", background=[0, 0, 0, 0],
                                  alpha=False, add_alpha=True, memory=1 << 20)


def test_a_missing_output_folder_is_file_not_found(tmp_path):
    out = tmp_path / "no" / "such" / "out.png"
    with pytest.raises(FileNotFoundError, match="out.png"):
        sds.raster.check_output(out)
    with pytest.raises(FileNotFoundError, match="out.png"):
        sds.write_image(out, np.zeros((4, 4, 3), np.uint8))


def test_folders_in_the_wrong_place_are_is_a_directory_and_not_a_directory(tmp_path):
    folder = tmp_path / "folder.png"
    folder.mkdir()
    with pytest.raises(IsADirectoryError, match="folder.png"):
        sds.read_image(folder)
    with pytest.raises(IsADirectoryError, match="folder.png"):
        sds.write_image(folder, np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(IsADirectoryError):
        vector.load_world(str(tmp_path))
    a_file = small_png(tmp_path / "a.png")
    with pytest.raises(NotADirectoryError, match="out.png"):
        sds.write_image(a_file / "out.png", np.zeros((4, 4, 3), np.uint8))


def test_an_unreadable_file_is_a_permission_error(tmp_path):
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        pytest.skip("running as root: a file without read permission is readable all the same")
    locked = small_png(tmp_path / "locked.png")
    locked.chmod(0)
    data = tmp_path / "locked.json"
    data.write_text("{}")
    data.chmod(0)
    try:
        with pytest.raises(PermissionError, match="locked.png"):
            sds.read_image(locked)
        with pytest.raises(PermissionError, match="locked.json"):
            vector.load_world(str(data))
    finally:
        locked.chmod(0o644)
        data.chmod(0o644)


def test_a_file_that_is_there_but_wrong_is_a_value_error(tmp_path):
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"not a png at all" * 8)
    empty = tmp_path / "empty.png"
    empty.write_bytes(b"")
    for path in (garbage, empty):
        with pytest.raises(ValueError, match=path.name) as info:
            sds.read_image(path)
        assert not isinstance(info.value, OSError)
    with pytest.raises(ValueError, match="out.gif"):
        sds.raster.check_output(tmp_path / "out.gif")
    bad_json = tmp_path / "bad.json"
    bad_json.write_text("{ not json")
    with pytest.raises(ValueError, match="bad.json"):
        vector.load_world(str(bad_json))


@pytest.mark.parametrize("args, words", [
    (["reproject", "{tmp}/missing.png", "{tmp}/o.png", "--to", "sphere/lambert"], "missing.png"),
    (["reproject", "{tmp}/a.png", "{tmp}/no/o.png", "--to", "sphere/lambert"], "does not exist"),
    (["reproject", "{tmp}/a.png", "{tmp}/a.png/o.png", "--to", "sphere/lambert"], "is not a folder"),
    (["reproject", "{tmp}", "{tmp}/o.png", "--to", "sphere/lambert"], "it is a folder"),
    (["draw", "sphere/lambert", "{tmp}/x.svg", "--data", "{tmp}/nope.json"], "no such data file"),
])
def test_the_cli_says_file_problems_in_a_sentence_with_status_2(tmp_path, args, words):
    small_png(tmp_path / "a.png")
    r = subprocess.run(SDS + [a.format(tmp=tmp_path) for a in args], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.stderr.startswith("sds: ") and r.stderr.rstrip().endswith(".") and "Traceback" not in r.stderr, r.stderr
    assert words in r.stderr, r.stderr


def test_the_cli_says_a_bad_raster_image_in_a_sentence_with_status_2(tmp_path):
    pytest.importorskip("PIL", reason="sds draw needs Pillow")
    garbage = tmp_path / "garbage.jpg"
    garbage.write_bytes(b"not a jpeg" * 10)
    r = subprocess.run(SDS + ["draw", "sphere/lambert", str(tmp_path / "x.svg"), "--raster", str(garbage)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.stderr.startswith("sds: cannot read ") and "garbage.jpg" in r.stderr and "Traceback" not in r.stderr


# ---------------------------------------------------------------------------------------------
# The type stub of the extension
# ---------------------------------------------------------------------------------------------


def _stub():
    tree = ast.parse((ROOT / "python" / "sds" / "_core.pyi").read_text(encoding="utf-8"))
    top, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            top.add(node.target.id)
    return top, classes


def test_the_stub_covers_all_of_core():
    top, classes = _stub()
    have = {n for n in dir(_core) if not (n.startswith("__") and n.endswith("__"))} | {"__version__"}
    assert have - top == set(), f"in sds._core but not in _core.pyi: {sorted(have - top)}"
    assert top - have == set(), f"in _core.pyi but not in sds._core: {sorted(top - have)}"
    for name, members in classes.items():
        cls = getattr(_core, name)
        public = {n for n in vars(cls) if not n.startswith("__")}
        if name == "SpecError":
            continue  # an exception class: its members are ValueError's
        assert public - members == set(), f"{name}: not in the stub: {sorted(public - members)}"
        assert members - public - {"__init__"} == set(), f"{name}: in the stub only: {sorted(members - public)}"
