"""Part shapes of T-splines: the sewn shell of exact B-spline patches, and its incremental update.

``tspline_shell(ts)`` converts a kernel T-spline into B-spline patches
(:meth:`cagd_wb.core.tspline.TSpline.to_bspline_patches`) and sews their faces into a shell.

``PatchShell`` keeps that shape together with private ``Part.BSplineSurface`` copies of the patches and their
homogeneous poles. When control points move on the same T-mesh, :meth:`PatchShell.moved` adds each moved
point's change times its patch coefficients (:meth:`TSpline.patch_influence`, a window of poles around its
support) to the poles, sets only those poles on the private surfaces (``setPole``), makes a face of a copy of
each changed surface (a face shares its surface with the geometry it was made from, so the private surface is
never handed out) and swaps it into the previous shell (``replaceShape``); a shell of several faces is sewn
again. It returns ``None`` when it cannot update (a pole weight would not stay positive, a patch whose weights
needed the positive-weight knot insertion, more than ``MAX_MOVED`` moved points): the caller rebuilds.
"""
import numpy as np

from cagd_wb.core.tspline.patches import patch_plan
from cagd_wb.occ import to_part
from cagd_wb.occ.freecad import import_freecad

MAX_MOVED = 16  # above this many moved points a full rebuild is about as fast


def sewn_shape(surfaces, scale=1.0):
    """Part faces of kernel B-spline surfaces, sewn into a shell (a solid when the shell is closed), scaled."""
    _, Part = import_freecad()
    faces = [to_part(srf).toShape() for srf in surfaces]
    return _assemble(Part, faces, scale)


def _assemble(Part, faces, scale=1.0):
    shape = Part.Shell(faces)
    if len(faces) > 1:
        shape.sewShape()
        shells = shape.Shells if shape.ShapeType != "Shell" else [shape]
        if len(shells) == 1:
            shape = shells[0]
    if shape.ShapeType == "Shell" and shape.isClosed():
        shape = Part.Solid(shape)
    if scale != 1.0:
        shape = shape.copy()
        shape.scale(scale)
    return shape


def tspline_shell(ts, scale=1.0):
    """The exact Part shape of a kernel T-spline: one B-spline face per patch of ``ts.to_bspline_patches()``
    (:mod:`cagd_wb.core.tspline.patches` for index-space T-splines), sewn along the shared edges."""
    return sewn_shape([srf for srf, _, _ in ts.to_bspline_patches()], scale)


class PatchShell:
    """The shape of an index-space T-spline, with what it needs to follow moved control points (see module)."""

    def __init__(self, ts):
        _, Part = import_freecad()
        self.ts = ts
        patches = ts.to_bspline_patches()
        plan = patch_plan(ts)
        self.poles, self.surfaces, self.editable = [], [], []
        for (srf, _, _), (_, ku, kv, *_rest) in zip(patches, plan):
            w = np.ones(srf.points.shape[:2]) if srf.weights is None else np.asarray(srf.weights, dtype=float)
            self.poles.append(np.concatenate([srf.points * w[..., None], w[..., None]], axis=-1))
            self.surfaces.append(to_part(srf))
            # a patch whose knots were refined to make its weights positive no longer matches the plan
            self.editable.append(srf.knots_u.size == ku.size and srf.knots_v.size == kv.size)
        self.faces = [g.copy().toShape() for g in self.surfaces]
        self.shape = _assemble(Part, self.faces)
        if len(self.faces) == 1 and self.shape.ShapeType == "Shell":
            self.faces = list(self.shape.Faces)  # the face as the shell holds it, for replaceShape

    def moved(self, ts):
        """The shape of ``ts`` (same mesh as ``self.ts``, some control points moved), updating this object in
        place; ``None`` (and this object unchanged) when only a rebuild can give it."""
        if ts.mesh is not self.ts.mesh or self.shape.ShapeType != "Shell":
            return None
        old_p, old_w = self.ts.control_points, self.ts.weights
        new_p, new_w = ts.control_points, ts.weights
        changed = np.nonzero(np.any(old_p != new_p, axis=1) | (old_w != new_w))[0]
        if changed.size == 0:
            self.ts = ts
            return self.shape
        if changed.size > MAX_MOVED:
            return None
        delta = (np.concatenate([new_p[changed] * new_w[changed, None], new_w[changed, None]], axis=1) -
                 np.concatenate([old_p[changed] * old_w[changed, None], old_w[changed, None]], axis=1))
        poles = {}  # patch -> updated copy of its homogeneous poles; windows touched
        touched = {}
        for k, d in zip(changed.tolist(), delta):
            for r, i0, j0, ck in ts.patch_influence(k):
                if not self.editable[r]:
                    return None
                h = poles.setdefault(r, self.poles[r].copy())
                h[i0:i0 + ck.shape[0], j0:j0 + ck.shape[1]] += ck[..., None] * d
                touched.setdefault(r, []).append((i0, i0 + ck.shape[0], j0, j0 + ck.shape[1]))
        for r, h in poles.items():
            if np.any(h[..., -1] <= 0):
                return None
        FreeCAD, Part = import_freecad()
        reweighted = bool(np.any(delta[:, -1] != 0))
        faces = list(self.faces)
        for r, h in poles.items():
            geom = self.surfaces[r]
            for i0, i1, j0, j1 in touched[r]:
                blk = h[i0:i1, j0:j1]
                xyz = (blk[..., :3] / blk[..., 3:]).tolist()
                for i in range(i1 - i0):
                    for j in range(j1 - j0):
                        v = FreeCAD.Vector(*xyz[i][j])
                        if reweighted:  # OCC's setPole with a weight rescans every weight: only when needed
                            geom.setPole(i0 + i + 1, j0 + j + 1, v, float(blk[i, j, 3]))
                        else:
                            geom.setPole(i0 + i + 1, j0 + j + 1, v)
            faces[r] = geom.copy().toShape()
        if len(faces) == 1:
            shape = self.shape.replaceShape([(self.faces[0], faces[0])])
        else:
            shape = _assemble(Part, faces)
        for r, h in poles.items():
            self.poles[r] = h
        self.faces, self.shape, self.ts = faces, shape, ts
        return shape
