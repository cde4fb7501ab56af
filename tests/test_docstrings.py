"""Every public name of ``sds`` (``sds.__all__``, and the public methods of its classes) has a
docstring with an example, and the examples run (doctest). `make docs` renders the same
docstrings (docs/api.md)."""

import doctest
import inspect

import pytest

import sds

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE | doctest.IGNORE_EXCEPTION_DETAIL


def _public():
    for name in sds.__all__:
        if name == "__version__":
            continue
        obj = getattr(sds, name)
        yield name, obj
        if inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if not attr.startswith("_") and inspect.isfunction(value):
                    yield f"{name}.{attr}", value


PUBLIC = dict(_public())


def test_all_is_what_the_package_offers():
    # The functions the README's tour and docs use are in __all__ (and so in the API reference).
    for name in ("Mapping", "tissot", "analyze", "reproject", "read_image", "write_image", "draw_map",
                 "load_world", "data_path", "list_mappings", "describe"):
        assert name in sds.__all__
    assert len(set(sds.__all__)) == len(sds.__all__)
    assert all(hasattr(sds, n) for n in sds.__all__)


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_docstring_has_an_example_that_runs(name):
    obj = PUBLIC[name]
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        # An exception (sds.SpecError, defined in the Rust extension) says when it is raised;
        # the functions that raise it show it in their examples (sds.describe).
        assert (obj.__doc__ or "").strip(), f"{name}: no docstring"
        return
    finder = doctest.DocTestFinder(recurse=False)
    tests = [t for t in finder.find(obj, name, globs={"sds": sds}) if t.examples]
    assert tests, f"{name}: the docstring has no example (>>> ...)"
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    for t in tests:
        runner.run(t)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{name}: {result.failed} of {result.attempted} examples failed (see the output above)"


def test_api_reference_lists_every_public_name():
    # docs/api.md (the page `make docs` renders) documents each name of sds.__all__.
    from pathlib import Path

    api = (Path(__file__).resolve().parents[1] / "docs" / "api.md").read_text()
    missing = [n for n in sds.__all__ if n != "__version__"
               and not any(f"{kind}:: sds.{n}\n" in api for kind in ("autofunction", "autoclass", "autoexception"))]
    assert not missing, missing
