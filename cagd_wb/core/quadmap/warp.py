"""Image warping by inverse mapping (seed §21.4-§21.5, texture mapping): every output pixel centre goes through
the rational linear inverse of a quad (or a quad mesh) and samples the texture there.

- ``sample_texture(texture, u, v)``: bilinear texture samples.
- ``pixel_centres(bbox, shape)``, ``warp_bytes(shape, channels)``: the raster and its memory estimate.
- ``warp_image(quad, texture, bbox, shape)``, ``warp_image_mesh(mesh, texture, bbox, shape, quad_uv)``.
"""
import numpy as np

from cagd_wb.core.quadmap.mesh import QuadMesh
from cagd_wb.core.quadmap.quad import BirationalQuad
from cagd_wb.core.validate import MAX_BYTES, as_array, as_count, check_budget
from cagd_wb.errors import DomainError, GeometryError, ResourceError

#: Longest side of a warped raster (pixels); the memory estimate :func:`warp_bytes` is checked as well.
MAX_RASTER_SIDE = 16384


def sample_texture(texture, u, v):
    """Bilinear samples of ``texture`` ``(H, W, C)`` at texture coordinates ``u`` (left to right) and ``v``
    (bottom to top) in [0, 1]; outside [0, 1] or NaN gives zeros (transparent). Returns ``(N, C)`` floats."""
    tex = _texture(texture)
    h, w = tex.shape[:2]
    u, v = as_array(u, "u", finite=False).ravel(), as_array(v, "v", finite=False).ravel()
    if u.shape != v.shape:
        raise DomainError(f"u, v: {u.size} and {v.size} values; give one v per u")
    check_budget(8 * (10 + 5 * tex.shape[2]) * u.size, MAX_BYTES, f"u, v: {u.size} samples")
    ok = (u >= 0) & (u <= 1) & (v >= 0) & (v <= 1)  # False for NaN
    x = np.where(ok, u, 0.0) * (w - 1)
    y = (1.0 - np.where(ok, v, 0.0)) * (h - 1)  # row 0 is the top of the image
    x0, y0 = np.minimum(np.floor(x).astype(int), w - 2 if w > 1 else 0), \
        np.minimum(np.floor(y).astype(int), h - 2 if h > 1 else 0)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    out = (tex[y0, x0] * (1 - fx) * (1 - fy) + tex[y0, x1] * fx * (1 - fy)
           + tex[y1, x0] * (1 - fx) * fy + tex[y1, x1] * fx * fy)
    out[~ok] = 0.0
    return out


def _texture(texture):
    tex = as_array(texture, "texture")
    if tex.ndim != 3 or min(tex.shape) < 1:
        raise GeometryError(f"texture: must have shape (H, W, C), got {tex.shape}")
    check_budget(tex.nbytes, MAX_BYTES, "texture")
    return tex


def _raster(bbox, shape, channels=4):
    """Validated ``((x0, y0, x1, y1), (H, W))``; refuses a raster whose warp would need more than MAX_BYTES."""
    b = as_array(bbox, "bbox")
    if b.shape != (4,):
        raise GeometryError(f"bbox: must be (xmin, ymin, xmax, ymax), got shape {b.shape}")
    if not (b[2] > b[0] and b[3] > b[1]):
        raise GeometryError(f"bbox: needs xmin < xmax and ymin < ymax, got {b.tolist()}")
    if isinstance(shape, (str, bytes)) or np.ndim(shape) != 1 or len(shape) != 2:
        raise GeometryError(f"shape: must be (H, W), got {shape!r}")
    h, w = as_count(shape[0], "shape[0] (H)", 1), as_count(shape[1], "shape[1] (W)", 1)
    if max(h, w) > MAX_RASTER_SIDE:
        raise ResourceError(f"shape: {h} x {w} pixels; each side must be <= {MAX_RASTER_SIDE}")
    check_budget(warp_bytes((h, w), channels), MAX_BYTES, f"shape: a warp of {h} x {w} pixels")
    return tuple(float(x) for x in b), (h, w)


def warp_bytes(shape, channels=4):
    """Memory a warp of ``shape = (H, W)`` pixels and ``channels`` channels needs at its peak, in bytes:
    pixel centres (2 floats a pixel), the grids they are made of (2), (s, t) (2), the inverse's temporaries
    (about 8), and the sampler's indices, fractions and four weighted taps (about 8 + 5 C)."""
    h, w = (int(x) for x in shape)
    return h * w * 8 * (22 + 5 * int(channels))


def pixel_centres(bbox, shape):
    """World coordinates ``(H*W, 2)`` of the pixel centres of a raster ``shape = (H, W)`` covering
    ``bbox = (xmin, ymin, xmax, ymax)``, row 0 at the top."""
    (x0, y0, x1, y1), (h, w) = _raster(bbox, shape)
    xs = x0 + (np.arange(w) + 0.5) * (x1 - x0) / w
    ys = y1 - (np.arange(h) + 0.5) * (y1 - y0) / h
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def warp_image(quad, texture, bbox, shape):
    """Inverse-mapping image warp: every output pixel centre P goes to ``(s, t) = quad.inverse(P)`` by the
    rational linear inverse (21.8)-(21.11) and samples ``texture`` at ``(u, v) = (s, t)``; pixels outside the
    square's image (or on the singular line) stay transparent. Returns ``(H, W, C)`` floats."""
    if not isinstance(quad, BirationalQuad):
        raise GeometryError(f"quad: expected a BirationalQuad, got {type(quad).__name__}")
    tex = _texture(texture)
    bbox, shape = _raster(bbox, shape, tex.shape[2])
    st = quad.inverse(pixel_centres(bbox, shape))
    return sample_texture(tex, st[:, 0], st[:, 1]).reshape(shape[0], shape[1], tex.shape[2])


def warp_image_mesh(mesh, texture, bbox, shape, quad_uv):
    """The same warp for a :class:`QuadMesh`: point location plus the rational inverse per pixel; quad ``k``
    shows the texture rectangle ``quad_uv[k] = ((u0, v0), (u1, v1))``, ``u = u0 + s (u1 - u0)``."""
    if not isinstance(mesh, QuadMesh):
        raise GeometryError(f"mesh: expected a QuadMesh, got {type(mesh).__name__}")
    tex = _texture(texture)
    bbox, shape = _raster(bbox, shape, tex.shape[2])
    uv = as_array(quad_uv, "quad_uv")
    if uv.shape != (len(mesh.maps), 2, 2):
        raise GeometryError(f"quad_uv: must have shape ({len(mesh.maps)}, 2, 2), got {uv.shape}")
    k, st = mesh.inverse(pixel_centres(bbox, shape))
    inside = k >= 0
    u = np.full(k.shape, np.nan)
    v = np.full(k.shape, np.nan)
    kk = k[inside]
    u[inside] = uv[kk, 0, 0] + st[inside, 0] * (uv[kk, 1, 0] - uv[kk, 0, 0])
    v[inside] = uv[kk, 0, 1] + st[inside, 1] * (uv[kk, 1, 1] - uv[kk, 0, 1])
    return sample_texture(tex, u, v).reshape(shape[0], shape[1], tex.shape[2])
