"""Quad-map features that a user cannot break (issue 11): planar faces in any orientation, hard limits on every
count property enforced in ``execute``, memory estimated before allocating, and messages that name the property
to fix. App-side documents in plain Python; each bad value is refused with the exact class, the failed recompute
marks the object and keeps its last good shape."""
import struct
import zlib

import numpy as np
import pytest

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.errors import FormatError, GeometryError, ResourceError, SelectionError, TopologyError  # noqa: E402
from cagd_wb.features import quadmap as fq  # noqa: E402
from cagd_wb.png import read_png, write_png  # noqa: E402
from cagd_wb.samples.quadmap import checker_texture  # noqa: E402

SEED = [(0, 0, 0), (60, 0, 0), (40, 30, 0), (60, 20, 0)]


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("QuadInput")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


@pytest.fixture
def texture(tmp_path):
    path = str(tmp_path / "checker.png")
    write_png(path, checker_texture(64).astype(np.uint8))
    return path


def refused(obj, error, match):
    """``execute`` raises ``error`` naming the property; a recompute marks the object and keeps its shape."""
    before = obj.Shape.copy() if not obj.Shape.isNull() else None
    with pytest.raises(error, match=match):
        obj.Proxy.execute(obj)
    obj.touch()
    obj.Document.recompute()
    assert "Invalid" in obj.State
    if before is not None:
        assert obj.Shape.isEqual(before) or obj.Shape.isSame(before) or \
            abs(obj.Shape.BoundBox.DiagonalLength - before.BoundBox.DiagonalLength) == 0


# ---------------------------------------------------------------- planar faces in any orientation
@pytest.mark.parametrize("face", [f"Face{i}" for i in range(1, 7)])
def test_every_box_face_is_a_plane(doc, face):
    """Box faces 1-4 are vertical: "not in one plane" used to come from a normal computed over the corners
    in the order Q00, Q10, Q01, Q11 (a bow tie, whose Newell normal vanishes) and a +z fallback."""
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 30.0, 20.0, 10.0
    doc.recompute()
    quad = fq.make_quad(doc, face=(box, face))
    doc.recompute()
    assert "Invalid" not in quad.State, quad.getStatusString()
    assert quad.Kind == "convex" and list(quad.Weights) == [1.0] * 4  # a rectangle: rho = 1
    area = box.Shape.getElement(face).Area
    assert abs(quad.Shape.Area - area) <= 1e-9 * area
    normal = box.Shape.getElement(face).normalAt(0.5, 0.5)
    for v in quad.Shape.Vertexes:  # the patch lies in the face's own plane
        assert abs((v.Point - box.Shape.getElement(face).Vertexes[0].Point).dot(normal)) <= 1e-12 * 30


def test_rotated_face_and_its_vertices(doc):
    box = doc.addObject("Part::Box", "Box")
    box.Placement = FreeCAD.Placement(FreeCAD.Vector(5, -3, 7), FreeCAD.Rotation(FreeCAD.Vector(1, 2, 3), 37))
    doc.recompute()
    by_face = fq.make_quad(doc, face=(box, "Face3"))
    doc.recompute()
    assert "Invalid" not in by_face.State, by_face.getStatusString()
    # the same four corners as linked vertices (no face normal to lean on): the plane of least spread
    corners = [tuple(p) for p in np.array([[v.x, v.y, v.z] for v in by_face.Corners])]
    names = {}
    for i, v in enumerate(box.Shape.Vertexes):
        names[tuple(np.round([v.X, v.Y, v.Z], 9))] = f"Vertex{i + 1}"
    links = [(box, names[tuple(np.round(c, 9))]) for c in corners]
    by_vertices = fq.make_quad(doc, vertices=links)
    doc.recompute()
    assert "Invalid" not in by_vertices.State, by_vertices.getStatusString()
    assert by_vertices.Kind == by_face.Kind == "convex"
    assert abs(by_vertices.Shape.Area - by_face.Shape.Area) <= 1e-9 * by_face.Shape.Area


def test_plane_frame_does_not_depend_on_order_or_orientation():
    rng = np.random.default_rng(4)
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        e1 = np.cross(n, rng.normal(size=3))
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        uv = rng.uniform(-10, 10, (4, 2))
        pts = rng.uniform(-100, 100, 3) + uv[:, :1] * e1 + uv[:, 1:] * e2
        frames = [fq.PlaneFrame(pts[order]) for order in ([0, 1, 2, 3], [0, 1, 3, 2], [2, 0, 3, 1])]
        for f in frames:
            assert abs(abs(f.normal @ n) - 1) <= 1e-12
            assert np.allclose(f.to_world(f.to_local(pts)), pts, atol=1e-12 * 100)
        assert all(np.allclose(f.normal, frames[0].normal, rtol=0, atol=1e-13) for f in frames)  # same sign


def test_off_plane_corners_name_the_property(doc):
    quad = fq.make_quad(doc, corners=[(0, 0, 0), (10, 0, 0), (0, 10, 0), (10, 10, 1)])
    refused(quad, GeometryError, "Corners: the corners are not in one plane: corner Q.. is .* mm off their mean plane")


def test_curved_face_is_refused_by_name(doc):
    cyl = doc.addObject("Part::Cylinder", "Cyl")
    doc.recompute()
    quad = fq.make_quad(doc, face=(cyl, "Face1"))
    refused(quad, GeometryError, "Source: the face")


# ---------------------------------------------------------------- the quad's own properties
@pytest.mark.parametrize("value, match", [(0, "Isolines: must be >= 2"), (1, "Isolines: must be >= 2"),
                                          (-5, "Isolines: must be >= 2"),
                                          (10 ** 6, f"Isolines: must be <= {fq.MAX_ISOLINES}")])
def test_isolines_limits(doc, value, match):
    quad = fq.make_quad(doc, corners=SEED)
    doc.recompute()
    quad.Isolines = value
    refused(quad, GeometryError, match)


def test_isolines_at_the_limit(doc):
    quad = fq.make_quad(doc, corners=SEED)
    quad.Isolines = fq.MAX_ISOLINES
    doc.recompute()
    assert "Invalid" not in quad.State and len(quad.PencilS) >= 2 * fq.MAX_ISOLINES


@pytest.mark.parametrize("weights, free, match", [
    # non-finite numbers are refused by the shared input check (features/base.py) before the build, entry by
    # entry, even in the solved corner's slot: no NaN is accepted silently
    ([float("nan"), 1, 1, 1], "auto", r"ChosenWeights: must be finite, got nan \(entry 0\)"),
    ([1, float("inf"), 1, 1], "auto", r"ChosenWeights: must be finite, got inf \(entry 1\)"),
    ([1, 1, 1], "auto", "ChosenWeights: needs 4 values"),
    ([1, 1, float("nan"), 1], "Q01", r"ChosenWeights: must be finite, got nan \(entry 2\)"),
])
def test_chosen_weights(doc, weights, free, match):
    quad = fq.make_quad(doc, corners=SEED, weights=weights, free=free)
    refused(quad, GeometryError, match)


def test_the_solved_corners_entry_is_ignored(doc):
    quad = fq.make_quad(doc, corners=SEED, weights=[1, 1, 7.5, 1], free="Q01")
    doc.recompute()
    # the seed's example: w01 solved by (21.6) is 5/3 whatever ChosenWeights holds for it (to rounding)
    assert "Invalid" not in quad.State and abs(quad.Weights[2] - 5 / 3) <= 1e-15


def test_unsolvable_free_corner_names_free_corner(doc):
    quad = fq.make_quad(doc, corners=[(0, 0, 0), (4, 0, 0), (0, 4, 0), (2, 2, 0)], free="Q01")
    refused(quad, GeometryError, r"FreeCorner: \(21\.6\) cannot be solved for w01")


@pytest.mark.parametrize("corners, match", [
    ([(0, 0, 0), (0, 0, 0), (0, 1, 0), (1, 1, 0)], "Corners: corners Q00 and Q10 coincide"),
    ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], "Corners: a quad needs 4 corners"),
    ([(0, 0, 0), (1, 1, 0), (2, 2, 0), (3, 3, 0)], "Corners: the points are collinear"),
])
def test_bad_corners_name_corners(doc, corners, match):
    quad = fq.make_quad(doc, corners=corners)
    refused(quad, GeometryError, match)


def test_large_and_tiny_quads_recompute(doc):
    """Scale does not matter: the same quad at 1e-6 mm and at 1e9 mm gives the same weights and kind."""
    for a in (1e-6, 1e9):
        quad = fq.make_quad(doc, corners=np.array(SEED) * a + [0, 0, 1e3 * a])
        doc.recompute()
        assert "Invalid" not in quad.State, quad.getStatusString()
        assert quad.Kind == "convex" and abs(quad.Weights[2] - 5 / 3) <= 4e-16 * 5 / 3 * 8


# ---------------------------------------------------------------- map points
def _map(doc, quad):
    sk = doc.addObject("Part::Feature", "Curves")
    sk.Shape = Part.makePolygon([FreeCAD.Vector(*p) for p in [(30, 5, 0), (50, 10, 0), (45, 18, 0)]])
    doc.recompute()
    mp = fq.make_map_points(doc, quad, [(sk, "")])
    doc.recompute()
    assert "Invalid" not in mp.State, mp.getStatusString()
    return mp


@pytest.mark.parametrize("prop, value, error, match", [
    ("Samples", 1, GeometryError, "Samples: must be >= 2"),
    ("Samples", 0, GeometryError, "Samples: must be >= 2"),
    ("Samples", 10 ** 7, GeometryError, f"Samples: must be <= {fq.MAX_SAMPLES}"),
    ("SquareSize", float("nan"), GeometryError, "SquareSize: must be finite"),
    ("SquareSize", -1.0, GeometryError, "SquareSize: must be >= 0"),
    ("SquareSize", float("inf"), GeometryError, "SquareSize: must be finite"),
    ("SquareSize", 1e300, GeometryError, "SquareSize: must be <="),
])
def test_map_points_properties(doc, prop, value, error, match):
    mp = _map(doc, fq.make_quad(doc, corners=SEED))
    setattr(mp, prop, value)
    refused(mp, error, match)


def test_square_origin_nan(doc):
    mp = _map(doc, fq.make_quad(doc, corners=SEED))
    mp.SquareOrigin = FreeCAD.Vector(float("nan"), 0, 0)
    mp.SquarePlaced = True
    refused(mp, GeometryError, r"SquareOrigin: must be finite, got nan \(x\)")


def test_samples_budget_checked_before_sampling(doc):
    """101 edges x 10000 samples is above MAX_MAP_POINTS (1e6): refused before any edge is discretized."""
    quad = fq.make_quad(doc, corners=SEED)
    many = doc.addObject("Part::Feature", "ManyEdges")
    many.Shape = Part.Compound([Part.makeLine(FreeCAD.Vector(30 + 0.1 * i, 5, 0), FreeCAD.Vector(30 + 0.1 * i, 15, 0))
                                for i in range(101)])
    doc.recompute()
    mp = fq.make_map_points(doc, quad, [(many, "")])
    mp.Samples = fq.MAX_SAMPLES
    refused(mp, ResourceError, "Samples: 101 edges x 10000 samples: needs 1.01e\\+06 points")


def test_map_points_quad_link(doc):
    quad = fq.make_quad(doc, corners=SEED)
    mp = _map(doc, quad)
    quad.Corners = [FreeCAD.Vector(0, 0, 0)] * 2 + [FreeCAD.Vector(0, 1, 0), FreeCAD.Vector(1, 1, 0)]
    # (a recompute stops at the failed quad and leaves its dependants touched: execute directly)
    with pytest.raises(GeometryError, match="Quad: Birational quad: Corners: corners Q00 and Q10 coincide"):
        mp.Proxy.execute(mp)
    quad.Corners = [FreeCAD.Vector(*p) for p in SEED]
    doc.recompute()
    mp.Quad = None
    refused(mp, GeometryError, "Quad: must link a CAGD birational quad")


# ---------------------------------------------------------------- warped image
@pytest.mark.parametrize("value, match", [(0, "Resolution: must be >= 16"), (-3, "Resolution: must be >= 16"),
                                          (10 ** 6, f"Resolution: must be <= {fq.MAX_RESOLUTION}")])
def test_resolution_limits(doc, texture, value, match):
    warp = fq.make_warped_image(doc, texture, quad=fq.make_quad(doc, corners=SEED), resolution=32)
    doc.recompute()
    assert "Invalid" not in warp.State, warp.getStatusString()
    warp.Resolution = value
    refused(warp, GeometryError, match)


def test_warp_memory_estimated_before_allocating(doc, texture, monkeypatch):
    """Below the resolution limit, the warp's estimate (core.quadmap.warp_bytes) is checked against MAX_BYTES
    before any raster exists: with a 1 MB limit, 1000 pixels (about 200 MB here) are refused."""
    warp = fq.make_warped_image(doc, texture, quad=fq.make_quad(doc, corners=SEED), resolution=1000)
    monkeypatch.setattr(fq, "MAX_BYTES", 2 ** 20)
    refused(warp, ResourceError, "Resolution: a warp of 500 x 1000 pixels: needs")


def test_mesh_properties(doc, texture):
    v = [(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (2, 1)]
    warp = fq.make_warped_image(doc, texture, mesh=(np.array(v, float) * 20, [0, 1, 3, 4, 1, 2, 4, 5], 2),
                                resolution=32)
    doc.recompute()
    assert "Invalid" not in warp.State, warp.getStatusString()
    warp.MeshColumns = 0
    refused(warp, GeometryError, "MeshColumns: must be >= 1")
    warp.MeshColumns = 3
    refused(warp, GeometryError, "MeshColumns: must be <= 2")
    warp.MeshColumns = 1
    warp.MeshQuads = [0, 1, 3, 4, 1]
    refused(warp, GeometryError, "MeshQuads: needs 4 vertex indices a quad")
    warp.MeshQuads = [0, 1, 3, 40]
    with pytest.raises(TopologyError, match="MeshQuads: a quad refers to vertex 40"):
        warp.Proxy.execute(warp)


def _png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def test_bad_image_files(doc, tmp_path, texture):
    warp = fq.make_warped_image(doc, texture, quad=fq.make_quad(doc, corners=SEED), resolution=32)
    doc.recompute()
    text = tmp_path / "not.png"
    text.write_bytes(b"hello")
    warp.ImageFile = str(text)
    refused(warp, FormatError, "ImageFile: .* is not a PNG file")
    # a decompression bomb: the header says 10 x 10 but the data inflates to 100 MB; only the 410 bytes the
    # header promises are ever inflated, so it reads as the small image it claims to be
    header = _png_chunk(b"IHDR", struct.pack(">IIBBBBB", 10, 10, 8, 6, 0, 0, 0))
    bomb = tmp_path / "bomb.png"
    bomb.write_bytes(b"\x89PNG\r\n\x1a\n" + header + _png_chunk(b"IDAT", zlib.compress(b"\x00" * 10 ** 8))
                     + _png_chunk(b"IEND", b""))
    assert read_png(str(bomb)).shape == (10, 10, 4)
    short = tmp_path / "short.png"
    short.write_bytes(b"\x89PNG\r\n\x1a\n" + header + _png_chunk(b"IDAT", zlib.compress(b"\x00" * 100))
                      + _png_chunk(b"IEND", b""))
    warp.ImageFile = str(short)
    refused(warp, FormatError, "ImageFile: .* image data holds 100 bytes, the header needs 410")
    huge = tmp_path / "huge.png"
    big_header = _png_chunk(b"IHDR", struct.pack(">IIBBBBB", 10 ** 5, 10 ** 5, 8, 6, 0, 0, 0))
    huge.write_bytes(b"\x89PNG\r\n\x1a\n" + big_header + _png_chunk(b"IEND", b""))
    warp.ImageFile = str(huge)
    refused(warp, ResourceError, "ImageFile: .* is 100000 x 100000 pixels")


def test_source_errors_name_source(doc):
    verts = []
    for i, (x, y, z) in enumerate(SEED[:3]):
        v = doc.addObject("Part::Vertex", f"V{i}")
        v.X, v.Y, v.Z = float(x), float(y), float(z)
        verts.append((v, "Vertex1"))
    doc.recompute()
    quad = fq.make_quad(doc, vertices=verts)
    refused(quad, GeometryError, r"Source: a quad needs 4 vertices \(Q00, Q10, Q01, Q11\), got 3")
    box = doc.addObject("Part::Box", "Box")
    doc.recompute()
    quad.Source = [(box, ["Face9"])]
    with pytest.raises(SelectionError, match="Source: Box has no sub-element 'Face9'"):
        quad.Proxy.execute(quad)
