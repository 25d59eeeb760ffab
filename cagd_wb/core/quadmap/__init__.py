"""Birational quadrilateral maps (seed ch. 21).

A planar quad ``Q00, Q10, Q01, Q11`` defines the bilinear map (21.1), generally 2:1 with an inverse that
needs a square root. Giving the corners weights that satisfy (21.6),

    w00 w11 / (w01 w10) = rho = |Q01 Q00 Q10| |Q10 Q11 Q01| / (|Q11 Q01 Q00| |Q00 Q10 Q11|),

makes the rational bilinear map (21.2) birational: the s-isoparameter lines form a pencil through the axis
point ``A_s`` and the t-isoparameter lines a pencil through ``A_t`` (21.3), and the inverse is rational
linear, (21.8)-(21.11).

Notation used throughout: ``|ABC|`` is the triple product of homogeneous points ``(x, y, 1)``, i.e. twice the
signed area of triangle ABC. The *turn* at a corner is the triple product of the corner with its two
neighbours along the boundary ``Q00 -> Q10 -> Q11 -> Q01``:

    T00 = |Q01 Q00 Q10|,  T10 = |Q00 Q10 Q11|,  T11 = |Q10 Q11 Q01|,  T01 = |Q11 Q01 Q00|,

so (21.6) reads ``w00 w11 T01 T10 = w01 w10 T00 T11`` and the affine weights (21.13) are
``w00 : w10 : w01 : w11 = T11 : T01 : T10 : T00``. All four turns share a sign for a convex quad; one
differs at the concave corner of a non-convex quad (rho < 0, a negative weight, Fig. 21.4.a); two differ for
a twisted (self-intersecting) quad (Fig. 21.4.b); a zero turn means three collinear corners (Fig. 21.3), whose
middle corner gets weight 0.

Expanding ``A_s`` and ``A_t`` with ``(A x B) x (C x D) = (A.(B x D)) C - (A.(B x C)) D`` turns the inversion
equations into two edge-line functions each:

    (21.8)  s = a L0 / (a L0 - b L1),  a = -w01 T11, b = -w11 T01
    (21.9)  s = a L0 / (a L0 - b L1),  a = -w00 T10, b = -w10 T00
    (21.10) t = a M0 / (a M0 - b M1),  a =  w10 T11, b =  w11 T10
    (21.11) t = a M0 / (a M0 - b M1),  a =  w00 T01, b =  w01 T00

with ``L0 = |Q00 Q01 P|`` (edge s = 0), ``L1 = |Q10 Q11 P|`` (edge s = 1), ``M0 = |Q00 Q10 P|`` (edge t = 0),
``M1 = |Q01 Q11 P|`` (edge t = 1). Nothing here passes through the axis points, which go to infinity as the
quad approaches a parallelogram: the inverse stays as well conditioned as the edge distances are.

The package, one concern a module:

- :mod:`~cagd_wb.core.quadmap.quad`: corner predicates (``turns``, ``classify``, ``rho``), ``solve_weight``
  (21.6) and :class:`BirationalQuad` (forward (21.2), inverse (21.8)-(21.11), axis points, singular line);
- :mod:`~cagd_wb.core.quadmap.mesh`: ``mesh_weights`` and :class:`QuadMesh` (§21.5);
- :mod:`~cagd_wb.core.quadmap.warp`: texture sampling and image warps;
- :mod:`~cagd_wb.core.quadmap.bilinear`: the plain bilinear map (21.1) and its classic inverses (the bench's
  comparison peers).

Every public name is importable from here, as before the package existed.
"""
from cagd_wb.core.quadmap.bilinear import (
    MAX_NEWTON_ITERATIONS,
    bilinear_forward,
    bilinear_inverse_newton,
    bilinear_inverse_roots,
)
from cagd_wb.core.quadmap.mesh import MAX_MESH_QUADS, QuadMesh, mesh_weights
from cagd_wb.core.quadmap.quad import (
    COLLINEAR_ULPS,
    CORNERS,
    DEGENERATE_RTOL,
    INVERSE_BLOCK,
    MAX_ISOLINE_POINTS,
    SINGULAR_ULPS,
    WEIGHT_RTOL,
    BirationalQuad,
    classify,
    default_free_corner,
    local_frame,
    local_turns,
    parameter_pairs,
    point_rows,
    pow2_weights,
    rho,
    solve_weight,
    turns,
    validate_corners,
)
from cagd_wb.core.quadmap.warp import (
    MAX_RASTER_SIDE,
    pixel_centres,
    sample_texture,
    warp_bytes,
    warp_image,
    warp_image_mesh,
)

__all__ = [
    "COLLINEAR_ULPS", "CORNERS", "DEGENERATE_RTOL", "INVERSE_BLOCK", "MAX_ISOLINE_POINTS", "MAX_MESH_QUADS",
    "MAX_NEWTON_ITERATIONS",
    "MAX_RASTER_SIDE", "SINGULAR_ULPS", "WEIGHT_RTOL", "BirationalQuad", "QuadMesh", "bilinear_forward",
    "bilinear_inverse_newton", "bilinear_inverse_roots", "classify", "default_free_corner", "local_frame",
    "local_turns", "mesh_weights", "parameter_pairs", "pixel_centres", "point_rows", "pow2_weights", "rho",
    "sample_texture", "solve_weight", "turns", "validate_corners", "warp_bytes", "warp_image", "warp_image_mesh",
]
