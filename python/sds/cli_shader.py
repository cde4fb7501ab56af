"""``sds shader``: print the shader code of a mapping (python/sds/shader.py, docs/gpu.md).

Registered by one import line at the end of cli.py.
"""

from __future__ import annotations

import os
import sys

from ._cli_common import Arg, UsageError, command
from .shaders import DIRECTIONS, LANGS, shader


@command(
    "shader",
    summary="print a mapping as shader code (WGSL, GLSL, HLSL, MSL, SPIR-V)",
    description=(
        "Print the mapping SPEC as self-contained shader code: the functions NAME_forward and\n"
        "NAME_inverse (vec2 of f32 -> vec2 of f32; sphere points (lon, lat) in radians) and an\n"
        "example compute kernel NAME_main, with a header naming the spec, the conventions and the\n"
        "accuracy measured on a Vulkan driver (docs/gpu.md). WGSL is the source; the other\n"
        "languages are naga's translations. SPIR-V is binary: give -o FILE or redirect the output."
    ),
    examples=(
        "sds shader quincuncial/lambert/shirley                 # WGSL, both directions",
        "sds shader hemisphere/lambert/conformal --lang glsl --direction inverse",
        "sds shader sphere/equidistant,lat0=48,lon0=11 --lang msl --name envmap",
        "sds shader disc/shirley --lang spirv -o shirley.spv",
    ),
    arguments=(
        Arg("spec", metavar="SPEC", help="mapping spec (see `sds list`)"),
        Arg("--lang", default="wgsl", choices=LANGS, help="output language (default wgsl)"),
        Arg("--direction", default="both", choices=DIRECTIONS, help="which functions (default both)"),
        Arg("--name", default="sds", metavar="PREFIX", help="prefix of every top-level name (default sds)"),
        Arg("-o", "--out", metavar="FILE", help="write to FILE instead of standard output"),
    ),
)
def _shader_command(args) -> int:
    try:
        code = shader(args.spec, args.lang, direction=args.direction, name=args.name)
    except ValueError as e:
        raise UsageError(str(e)) from None
    data = code.encode("utf-8") if isinstance(code, str) else code
    if args.out:
        tmp = args.out + ".part"
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, args.out)
        return 0
    if isinstance(code, bytes) and sys.stdout.isatty():
        raise UsageError("SPIR-V is binary: give -o FILE or redirect standard output")
    out = sys.stdout.buffer
    out.write(data)
    out.flush()
    return 0
