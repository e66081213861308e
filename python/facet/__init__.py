"""facet: turn freeform 3D designs into things that can be built.

numpy in, numpy out, over the same C++ libraries as the `facet` command line:

    import facet
    mesh = facet.read("design.obj")               # or facet.Mesh(V, F)
    planar, report = facet.planarize(mesh, weights="HLL")
    print(report["quality"]["verified_max_planarity"])
    facet.write("planar.obj", planar)

Functions: read, write, generate, planarize, dualize, vsa, spaceframe, pointfold, and the
submodule facet.zome (read, write, check, bom, approx, panel). Keyword arguments mirror the CLI options and
their defaults; each returns the result and a report dict. Errors are exceptions derived from
facet.FacetError: InputError (and its TopologyError), IoError, SolverError, with the CLI's
message. Long calls release the GIL; `progress=lambda stage, fraction: ...` is called from the
calling thread; Ctrl-C stops a call cleanly with KeyboardInterrupt. See docs/python.md.
"""
from ._facet import (  # noqa: F401
    FacetError,
    InputError,
    IoError,
    Mesh,
    PointFold,
    SolverError,
    SpaceFrame,
    TopologyError,
    __version__,
    dualize,
    generate,
    planarize,
    pointfold,
    read,
    shape_names,
    spaceframe,
    vsa,
    write,
    zome,
)

__all__ = [
    "FacetError", "InputError", "IoError", "Mesh", "PointFold", "SolverError", "SpaceFrame",
    "TopologyError", "dualize", "generate", "planarize", "pointfold", "read", "shape_names",
    "spaceframe", "vsa", "write", "zome",
]
