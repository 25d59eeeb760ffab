"""The bench's compiled anchor: OCC's own C++ ``Geom_BSplineCurve/Surface::D0/D1`` loops (``occ_anchor.cpp``).

The program is compiled once per source version against the system's OpenCASCADE (the one FreeCAD links:
headers from Debian's ``libocct-foundation-dev`` and ``libocct-modeling-data-dev``, which ``make bench``
installs) into ``$XDG_CACHE_HOME/cagd-wb`` (default ``~/.cache/cagd-wb``). It is fed the same curve or surface
and the same parameters that our code evaluates in the same run, and it writes back its D0 points so that the
bench can check that both sides computed the same thing.

When the compiler, the headers or the libraries are missing, :func:`anchor` raises :class:`AnchorUnavailable`
with the reason, and the bench row says "not measured (reason)": a made-up figure is never shown.
"""
import hashlib
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "occ_anchor.cpp")
INCLUDE_DIRS = ("/usr/include/opencascade", "/usr/local/include/opencascade", "/usr/include/occt")
LIBRARIES = ("TKG3d", "TKGeomBase", "TKMath", "TKernel")
PEER_NAME = "OCC C++ (Geom_BSpline D0/D1 loop)"


class AnchorUnavailable(RuntimeError):
    """The compiled anchor cannot be built or run here; the message says why."""


def _cache_dir():
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "cagd-wb")


def _include_dir():
    for d in INCLUDE_DIRS:
        if os.path.exists(os.path.join(d, "Geom_BSplineSurface.hxx")):
            return d
    raise AnchorUnavailable("OCC headers not found (install libocct-foundation-dev libocct-modeling-data-dev)")


def anchor():
    """Path of the compiled anchor, building it when its source changed; :class:`AnchorUnavailable` otherwise."""
    compiler = shutil.which("g++") or shutil.which("c++")
    if compiler is None:
        raise AnchorUnavailable("no C++ compiler (install g++)")
    include = _include_dir()
    with open(SOURCE, "rb") as fh:
        digest = hashlib.sha256(fh.read() + include.encode()).hexdigest()[:16]
    exe = os.path.join(_cache_dir(), f"occ_anchor-{digest}")
    if os.path.exists(exe):
        return exe
    os.makedirs(_cache_dir(), exist_ok=True)
    tmp = exe + f".{os.getpid()}.partial"
    cmd = [compiler, "-O2", "-std=c++17", f"-I{include}", SOURCE, "-o", tmp] + [f"-l{lib}" for lib in LIBRARIES]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise AnchorUnavailable(f"compiling the anchor failed: {exc}") from None
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["(no message)"])[-1]
        raise AnchorUnavailable(f"compiling the anchor failed: {last[:200]}")
    os.replace(tmp, exe)
    return exe


def _occ_knots(knots):
    """Distinct knots and multiplicities of a full knot vector (OCC's form)."""
    k = np.asarray(knots, dtype=float)
    distinct, mults = np.unique(k, return_counts=True)
    return distinct, mults


def _numbers(values):
    return " ".join(repr(float(x)) for x in np.ravel(values))


def curve_definition(curve):
    """The anchor's text definition of a (non-periodic) ``BSplineCurve``."""
    knots, mults = _occ_knots(curve.knots)
    p = np.asarray(curve.points, dtype=float)
    rational = curve.weights is not None
    parts = [f"{curve.degree} {p.shape[0]} {p.shape[1]} {int(rational)} {knots.size}",
             _numbers(knots), " ".join(str(int(m)) for m in mults), _numbers(p)]
    if rational:
        parts.append(_numbers(curve.weights))
    return "\n".join(parts) + "\n"


def surface_definition(surface):
    """The anchor's text definition of a (non-periodic, 3-D) ``BSplineSurface``."""
    uk, um = _occ_knots(surface.knots_u)
    vk, vm = _occ_knots(surface.knots_v)
    p = np.asarray(surface.points, dtype=float)
    rational = surface.weights is not None
    parts = [f"{surface.degree_u} {surface.degree_v} {p.shape[0]} {p.shape[1]} {int(rational)} {uk.size} {vk.size}",
             _numbers(uk), " ".join(str(int(m)) for m in um), _numbers(vk), " ".join(str(int(m)) for m in vm),
             _numbers(p[..., :3])]
    if rational:
        parts.append(_numbers(surface.weights))
    return "\n".join(parts) + "\n"


def time_anchor(kind, definition, params, repeats=5, timeout=600):
    """Run the anchor on ``params`` (curve: ``(n,)``; surface: ``(n, 2)``).

    Returns ``{"points": n, "d0_seconds": s, "d1_seconds": s, "d0": (n, 3) points}`` with the median wall time
    of one pass over all parameters.
    """
    exe = anchor()
    with tempfile.TemporaryDirectory(prefix="cagd-anchor-") as tmp:
        dfile, pfile, ofile = (os.path.join(tmp, n) for n in ("def.txt", "params.bin", "out.bin"))
        with open(dfile, "w") as fh:
            fh.write(definition)
        np.ascontiguousarray(params, dtype="<f8").tofile(pfile)
        try:
            done = subprocess.run([exe, kind, dfile, pfile, ofile, str(repeats)], capture_output=True, text=True,
                                  timeout=timeout)
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise AnchorUnavailable(f"running the anchor failed: {exc}") from None
        if done.returncode != 0:
            raise AnchorUnavailable(f"the anchor failed: {done.stderr.strip()[:200]}")
        result = json.loads(done.stdout)
        result["d0"] = np.fromfile(ofile, dtype="<f8").reshape(-1, 3)
    return result
