"""What a packaged install relies on, checked in the tree (the wheel itself: tools/test_wheel.py,
`make test-wheel`): the embedded data inside the package, SDS_DATA, file errors that name the
file, the licence and metadata, and the README's Rust example being the crate's doctest."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import sds

REPO = Path(__file__).resolve().parents[1]
SDS = [sys.executable, "-m", "sds"]


def test_data_lives_in_the_package():
    pkg = Path(sds.__file__).resolve().parent
    assert sds.data_path() == pkg / "data"
    for name in ("README.md", "bluemarble-4096x2048.jpg", "naturalearth/LICENSE-world-atlas",
                 "naturalearth/countries-110m.json", "naturalearth/land-50m.json"):
        assert (pkg / "data" / name).is_file(), name
    # The repository's data/ (README, docs, tests) is the same folder.
    assert (REPO / "data").resolve() == (pkg / "data").resolve()


def test_sds_data_overrides(tmp_path, monkeypatch):
    monkeypatch.setenv("SDS_DATA", str(tmp_path))
    assert sds.data_path("naturalearth/countries-110m.json") == tmp_path / "naturalearth" / "countries-110m.json"


def _run(args, env=None):
    return subprocess.run(SDS + args, capture_output=True, text=True, env=env, cwd=REPO)


@pytest.mark.parametrize("args,named", [
    (["paper", "--out", "{tmp}/p", "--size", "16", "--precision-grid", "16", "--quiet"],
     "{tmp}/nodata/bluemarble-4096x2048.jpg"),
    (["draw", "sphere/lambert", "{tmp}/x.svg"], "{tmp}/nodata/naturalearth/countries-110m.json"),
])
def test_missing_data_is_named(tmp_path, args, named):
    env = dict(os.environ, SDS_DATA=str(tmp_path / "nodata"))
    r = _run([a.format(tmp=tmp_path) for a in args], env=env)
    assert r.returncode != 0
    assert named.format(tmp=tmp_path) in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


def test_os_errors_name_the_file():
    from sds.cli import _os_error_message

    e = FileNotFoundError(2, "No such file or directory", "/x/y.jpg")
    assert _os_error_message(e) == "/x/y.jpg: No such file or directory."
    assert _os_error_message(OSError(5, "Input/output error")) == "Input/output error."


def _rust_blocks(text: str) -> list[str]:
    return re.findall(r"```rust\n(.*?)```", text, re.S)


def test_readme_rust_example_is_the_crate_doctest():
    # crates/sds/README.md runs as a doctest (lib.rs: #[doc = include_str!("../README.md")]);
    # the repository README's example must be that very code.
    top = _rust_blocks((REPO / "README.md").read_text())
    crate = _rust_blocks((REPO / "crates" / "sds" / "README.md").read_text())
    assert len(top) == 1 and top[0] in crate
    lib = (REPO / "crates" / "sds" / "src" / "lib.rs").read_text()
    assert '#[doc = include_str!("../README.md")]' in lib and "#[cfg(doctest)]" in lib


def test_licence_and_metadata():
    lic = (REPO / "LICENSE").read_text()
    assert lic.startswith("MIT License") and "LICENSE-world-atlas" in lic and "Blue Marble" in lic
    py = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert py["license"] == "MIT" and "LICENSE" in py["license-files"]
    assert any(d.lower().startswith("pillow") for d in py["dependencies"])
    assert {"Source", "Issues", "Paper"} <= set(py["urls"]) and py["keywords"] and py["classifiers"]


# The naming rule, for every crate of the workspace (crates/FOLDER): the folder `sds` is the
# package `sphere-disc-square`, a folder `sds-X` the package `sphere-disc-square-X` (crates.io
# names: `sds` alone is short and generic); the library keeps the short name, the folder with
# `-` as `_` (`sds`, `sds_image`, ...), except the Python extension, whose library is `_core`
# (the module sds._core). Dependencies name the package and keep the short name as the key:
# `sds = { package = "sphere-disc-square", path = "../sds" }`.
LIB_EXCEPTIONS = {"sds-python": "_core"}
CRATES = sorted(p.parent.name for p in (REPO / "crates").glob("*/Cargo.toml"))


def _package_name(folder: str) -> str:
    assert folder == "sds" or folder.startswith("sds-"), folder
    return "sphere-disc-square" + folder[len("sds"):]


def test_workspace_is_the_crates_folder():
    ws = tomllib.loads((REPO / "Cargo.toml").read_text())["workspace"]["members"]
    assert sorted(ws) == [f"crates/{c}" for c in CRATES]


def test_make_names_real_packages():
    # `cargo test -p NAME` etc. in the Makefile and mk/*.mk take package names, not folders
    # (`-p sds-raster` would fail: the package is sphere-disc-square-raster).
    names = {_package_name(c) for c in CRATES}
    used = set()
    for f in [REPO / "Makefile", *sorted((REPO / "mk").glob("*.mk"))]:
        used |= {m for m in re.findall(r"(?:^|\s)-p\s+((?:sds|sphere-disc-square)[A-Za-z0-9_-]*)", f.read_text(), re.M)}
    assert used and used <= names, sorted(used - names)


@pytest.mark.parametrize("folder", CRATES)
def test_crates_are_ready_to_publish(folder):
    package, lib = _package_name(folder), LIB_EXCEPTIONS.get(folder, folder.replace("-", "_"))
    d = REPO / "crates" / folder
    toml = tomllib.loads((d / "Cargo.toml").read_text())
    assert toml["package"]["name"] == package and toml["lib"]["name"] == lib
    for key in ("license", "rust-version", "repository"):
        assert toml["package"][key] == {"workspace": True}, key
    assert (d / "README.md").is_file() and toml["package"]["readme"] == "README.md"
    assert (d / "LICENSE").read_text() == (REPO / "LICENSE").read_text()
    for dep in toml.get("dependencies", {}).values():
        if isinstance(dep, dict) and "path" in dep:
            assert dep["package"].startswith("sphere-disc-square"), dep
    if toml["package"].get("publish", True):
        assert 1 <= len(toml["package"]["keywords"]) <= 5
        assert all(dep.get("version") for dep in toml.get("dependencies", {}).values()
                   if isinstance(dep, dict) and "path" in dep)
