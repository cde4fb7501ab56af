"""Shader code for every mapping: ``sds.shader(spec, lang=...)`` and ``sds shader``.

The code comes from the Rust crate crates/sds-shader through the extension: one WGSL source of
the building blocks (f32, our own transcendental functions), composed per spec into
``sds_forward`` / ``sds_inverse`` (``vec2<f32> -> vec2<f32>``; sphere points (lon, lat) in
radians) plus an example compute kernel ``sds_main``, and translated by naga to the other
languages. docs/gpu.md has the conventions and the accuracy measured on a Vulkan driver.
"""

from __future__ import annotations

from . import _core
from ._api import Mapping

LANGS = ("wgsl", "glsl", "glsl-es", "hlsl", "msl", "spirv")
DIRECTIONS = ("forward", "inverse", "both")


def shader(spec: str, lang: str = "wgsl", *, direction: str = "both", name: str = "sds") -> str | bytes:
    """The shader code of a mapping spec (any spec ``sds.Mapping`` accepts, options included).

    ``lang``: one of wgsl, glsl (GLSL 450), glsl-es (GLSL ES 3.1), hlsl, msl, spirv; SPIR-V comes
    back as bytes (a binary module), the others as text with a header comment that names the
    spec, the conventions and the measured accuracy. ``direction``: forward, inverse or both.
    ``name``: the prefix of every top-level name (``NAME_forward``, ``NAME_inverse``, ...).
    Raises :class:`sds.SpecError` for a bad spec and ValueError for a bad language, direction or
    name, each with a sentence naming what is valid.

    >>> code = sds.shader("disc/shirley", "glsl")
    >>> code.splitlines()[0]
    '#version 450 core'
    >>> "sds_forward" in sds.shader("quincuncial/lambert/shirley", "wgsl", direction="forward")
    True
    """
    Mapping(spec)  # a bad spec (or a non-string) is a SpecError, as everywhere in sds
    return _core._shader(spec, lang, direction, name)
