"""Features that a user cannot break (issue 11, item 5), on the App side: every bad input gets a message that
names the property to fix, a failed recompute keeps the last good shape and writes one line to the Report
view, a newer file is refused, link cycles are refused, and counts have hard maxima checked before any work.
"""
import re
import sys
import zipfile

import numpy as np
import pytest

from cagd_wb.core.bezier import BezierCurve

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.errors import (DegreeError, FormatError, GeometryError, ResourceError, SelectionError,  # noqa: E402
                            ToleranceError)
from cagd_wb.features import base, curves  # noqa: E402
from cagd_wb.features import interval as fi  # noqa: E402
from cagd_wb.occ import shapes  # noqa: E402
from cagd_wb.samples import interval as samples_interval  # noqa: E402

PTS = [(0, 0, 0), (15, 40, 0), (45, -25, 0), (70, 30, 0), (90, 5, 0)]


@pytest.fixture
def doc():
    d = FreeCAD.newDocument("BadInput")
    name = d.Name
    yield d
    if name in FreeCAD.listDocuments():
        FreeCAD.closeDocument(name)


@pytest.fixture
def reported(monkeypatch):
    """Every ``(kind, text)`` the features write to the Report view or the log."""
    lines = []
    monkeypatch.setattr(base, "report", lambda kind, text: lines.append((kind, text)))
    return lines


def _vertices(doc, coords):
    out = []
    for i, (x, y, z) in enumerate(coords):
        v = doc.addObject("Part::Vertex", f"V{i}")
        v.X, v.Y, v.Z = float(x), float(y), float(z)
        out.append((v, "Vertex1"))
    doc.recompute()
    return out


def _fails(doc, obj, error, message, skipped=False):
    """``obj.execute`` raises exactly ``error`` with ``message``; a recompute marks it and keeps its shape.

    ``skipped``: FreeCAD may not recompute ``obj`` at all, in a link cycle (it recomputes only some objects of
    it: "The graph must be a DAG") or after one of its inputs failed; it then stays touched, never valid."""
    length = obj.Shape.Length
    with pytest.raises(error) as info:
        obj.Proxy.execute(obj)
    assert str(info.value) == message
    obj.touch()
    doc.recompute()
    if skipped:
        assert "Invalid" in obj.State or "Touched" in obj.State
    else:
        assert "Invalid" in obj.State and obj.getStatusString() == message
    assert obj.Shape.Length == length  # the last good shape stays (exactly the same shape)


# --- 1. one line in the Report view, the traceback in the log -------------------------------------------
def test_a_failed_recompute_writes_one_report_line_and_logs_the_traceback(doc, reported):
    obj = curves.make_bezier(doc, points=PTS)
    doc.recompute()
    obj.Weights = [1, 1, -1, 1, 1]
    doc.recompute()
    errors = [t for k, t in reported if k == "error"]
    logs = [t for k, t in reported if k == "log"]
    assert errors == ["Bézier curve: Weights: weight 2 is -1; weights must be > 0"]
    assert len(logs) == 1 and logs[0].startswith("Bézier curve: recompute failed\nTraceback")
    assert "in build" in logs[0] and logs[0].rstrip().endswith("Weights: weight 2 is -1; weights must be > 0")


def test_freecads_own_record_has_no_inner_frames(doc, capfd):
    # The real console (FreeCAD writes errors to stderr when its console observer is on): our one line, and
    # FreeCAD's own record of the exception with only the frame of execute, never the frames inside build.
    old = {k: FreeCAD.Console.GetStatus("Console", k) for k in ("Err", "Log")}
    FreeCAD.Console.SetStatus("Console", "Err", True)
    FreeCAD.Console.SetStatus("Console", "Log", False)
    try:
        obj = curves.make_bezier(doc, points=PTS, weights=[1, 1, -1, 1, 1])
        doc.recompute()
        sys.stdout.flush()
    finally:
        for k, v in old.items():
            FreeCAD.Console.SetStatus("Console", k, bool(v))
    out, err = capfd.readouterr()
    text = out + err
    line = "Bézier curve: Weights: weight 2 is -1; weights must be > 0"
    lines = text.splitlines()
    assert lines[0] == line                      # ours, before FreeCAD's record
    record = lines[1:]
    # FreeCAD's own record of the exception follows: 0.20 prints the (cut) traceback; 1.0 ends it with its own
    # "Label: message" line, the same words as ours
    assert record.count(line) <= 1 and (line not in record or record[-1] == line)
    assert "in build" not in text and "validate.py" not in text and "curves.py" not in text
    assert "Invalid" in obj.State


# --- 2. newer schema, enumeration out of range ------------------------------------------------------------
def _rewrite(path, out, edit):
    with zipfile.ZipFile(path) as z:
        files = {n: z.read(n) for n in z.namelist()}
    files["Document.xml"] = edit(files["Document.xml"].decode()).encode()
    with zipfile.ZipFile(out, "w") as z:
        for n, b in files.items():
            z.writestr(n, b)


def _band_file(doc, tmp_path):
    src, _ = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    doc.recompute()
    assert "Invalid" not in band.State
    return band


def test_a_file_from_a_newer_schema_is_refused_not_relabelled(doc, tmp_path, reported):
    band = _band_file(doc, tmp_path)
    length = band.Shape.Length
    band.SchemaVersion = 7
    path = str(tmp_path / "newer.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    d = FreeCAD.openDocument(path)
    try:
        again = d.getObject("ToleranceBand")
        message = ("saved by a newer CAGD Workbench (schema 7); this version reads schema 1 and older: update the "
                   "workbench to recompute it (the object is left as it was saved)")
        assert ("error", f"Tolerance band: {message}") in reported
        assert again.SchemaVersion == 7            # not relabelled
        assert not [t for k, t in reported if "migrated" in t]
        _fails(d, again, FormatError, message)
        assert abs(again.Shape.Length - length) <= 1e-9 * length
        assert again.SchemaVersion == 7
    finally:
        FreeCAD.closeDocument(d.Name)


def test_an_enumeration_index_out_of_range_is_refused(doc, tmp_path, reported):
    _band_file(doc, tmp_path)
    path = str(tmp_path / "band.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    bad = str(tmp_path / "bad-enum.FCStd")
    _rewrite(path, bad, lambda xml: re.sub(
        r'(name="Degree" type="App::PropertyEnumeration"[^>]*>\s*<Integer value=")\d+', r"\g<1>9", xml))
    d = FreeCAD.openDocument(bad)
    try:
        again = d.getObject("ToleranceBand")
        message = "Degree: the stored choice is out of range of its 4 choices (4, 2, 6, 8); choose one of them"
        assert ("error", f"Tolerance band: {message}") in reported
        _fails(d, again, FormatError, message)
        again.Degree = "6"                          # the user picks a choice: it recomputes again
        d.recompute()
        assert "Invalid" not in again.State
    finally:
        FreeCAD.closeDocument(d.Name)


# --- 3. self-links and link cycles --------------------------------------------------------------------------
def test_a_curve_whose_vertices_point_at_itself_is_refused(doc):
    obj = curves.make_bezier(doc, vertices=_vertices(doc, PTS))
    doc.recompute()
    points = list(obj.Points)
    obj.Vertices = [(obj, "Vertex1"), (obj, "Vertex2")]
    _fails(doc, obj, SelectionError, "Vertices: links Bézier curve to itself; link another object")
    assert list(obj.Points) == points               # nothing of the object was rewritten either


def test_a_comb_on_its_own_edge_is_refused(doc):
    bez = curves.make_bezier(doc, points=PTS)
    comb = curves.make_comb(doc, (bez, "Edge1"), density=16)
    doc.recompute()
    edges = len(comb.Shape.Edges)
    comb.Edge = (comb, ["Edge1"])
    _fails(doc, comb, SelectionError, "Edge: links Curvature comb to itself; link another object")
    assert len(comb.Shape.Edges) == edges


def test_a_band_on_itself_and_a_check_in_itself_are_refused(doc):
    src, probe = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    chk = fi.make_check(doc, band, (probe, "Edge1"))
    doc.recompute()
    band.Source = (band, ["Edge1"])
    _fails(doc, band, SelectionError, "Source: links Tolerance band to itself; link another object")
    band.Source = (src, ["Edge1"])
    chk.Band = chk
    _fails(doc, chk, SelectionError, "Band: links Check in band to itself; link another object")


def test_a_cycle_of_two_features_is_refused_on_both(doc):
    a = curves.make_bezier(doc, points=PTS, name="A")
    b = curves.make_bezier(doc, points=PTS[::-1], name="B")
    doc.recompute()
    a.Vertices = [(b, "Vertex1"), (b, "Vertex2")]
    b.Vertices = [(a, "Vertex1"), (a, "Vertex2")]
    a.Label, b.Label = "Curve A", "Curve B"
    _fails(doc, a, SelectionError, "Vertices: Curve B depends on Curve A (a link cycle: Curve A -> Curve B -> "
                                   "Curve A); link an object that does not depend on this one", skipped=True)
    _fails(doc, b, SelectionError, "Vertices: Curve A depends on Curve B (a link cycle: Curve B -> Curve A -> "
                                   "Curve B); link an object that does not depend on this one", skipped=True)
    assert "Invalid" in a.State or "Invalid" in b.State


def test_a_band_on_the_check_of_itself_is_a_cycle(doc):
    src, probe = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.05, zone=2.0)
    chk = fi.make_check(doc, band, (probe, "Edge1"))
    doc.recompute()
    assert chk.Shape.Edges                          # the probe's parts outside the band
    band.Source = (chk, ["Edge1"])
    _fails(doc, band, SelectionError, "Source: Check in band depends on Tolerance band (a link cycle: Tolerance "
                                      "band -> Check in band -> Tolerance band); link an object that does not "
                                      "depend on this one")


# --- 4. messages name the property ----------------------------------------------------------------------------
def test_missing_links_name_their_property(doc):
    src, probe = samples_interval.band_edges(doc)
    bez = curves.make_bezier(doc, points=PTS)
    comb = curves.make_comb(doc, (bez, "Edge1"))
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    chk = fi.make_check(doc, band, (probe, "Edge1"))
    doc.recompute()
    comb.Edge = None
    _fails(doc, comb, SelectionError, "Edge: no edge is linked; link an edge of an object")
    band.Source = None
    _fails(doc, band, SelectionError, "Source: no edge is linked; link an edge of an object")
    band.Source = (src, ["Edge1"])
    chk.Probe = None
    _fails(doc, chk, SelectionError, "Probe: no edge is linked; link an edge of an object")
    chk.Probe = (probe, ["Edge1"])
    chk.Band = bez
    _fails(doc, chk, SelectionError, "Band: Bézier curve is not a tolerance band")
    chk.Band = None
    _fails(doc, chk, SelectionError, "Band: no band is linked; link a tolerance band")
    bez.Vertices = [(probe, "Edge1")]
    _fails(doc, bez, SelectionError, "Vertices: BandProbe.Edge1 is an edge, not a vertex")


def test_a_comb_on_an_edge_with_a_zero_tangent_follows_the_cusp_rule(doc):
    # A Bézier edge whose first two control points coincide has P'(0) = 0 (2.5). The kernel's rule
    # (core.bezier.frenet): the second and third derivatives are not parallel there (m = 3 < 2j = 4), so the
    # curvature's limit is infinite: the comb draws a zero tooth at t = 0 and scales the others by the largest
    # finite curvature.
    pts = [(0, 0, 0), (0, 0, 0), (10, 10, 0), (20, 0, 0)]
    cusp = curves.make_bezier(doc, points=pts)
    comb = curves.make_comb(doc, (cusp, "Edge1"), scale=1.0, density=16)
    doc.recompute()
    assert "Invalid" not in comb.State
    base, tips, kappa = shapes.comb(cusp.Shape.Edges[0], 16, 1.0)
    want = BezierCurve(np.array(pts, dtype=float)).curvature(np.linspace(0, 1, 16))
    assert np.isinf(kappa[0]) and np.array_equal(tips[0], base[0])
    assert np.array_equal(kappa[1:], np.abs(want[1:]))
    assert comb.MaxCurvature == float(np.abs(want[1:]).max())


@pytest.mark.parametrize("prop, value, error, message", [
    ("Scale", float("nan"), GeometryError, "Scale: must be finite, got nan"),
    ("Scale", -2.0, GeometryError, "Scale: must be >= 0, got -2"),
    ("Density", 1, GeometryError, "Density: must be >= 2, got 1"),
    ("Density", -5, GeometryError, "Density: must be >= 2, got -5"),
])
def test_comb_values_name_their_property(doc, prop, value, error, message):
    bez = curves.make_bezier(doc, points=PTS)
    comb = curves.make_comb(doc, (bez, "Edge1"), scale=1.0, density=16)
    doc.recompute()
    setattr(comb, prop, value)
    _fails(doc, comb, error, message)


def test_curve_values_name_their_property(doc):
    obj = curves.make_bspline(doc, points=PTS)
    doc.recompute()
    obj.Points = [FreeCAD.Vector(*p) for p in PTS[:-1]] + [FreeCAD.Vector(90, float("nan"), 0)]
    _fails(doc, obj, GeometryError, "Points: must be finite, got nan (vector 4, y)")
    obj.Points = [FreeCAD.Vector(*p) for p in PTS]
    obj.Weights = [1, float("inf"), 1, 1, 1]
    _fails(doc, obj, GeometryError, "Weights: must be finite, got inf (entry 1)")
    obj.Weights = []
    obj.Degree = 2000
    _fails(doc, obj, DegreeError, "Degree: 2000 is above the limit of 1000")
    obj.Degree = 3
    obj.Knots = [0, 0, 0, 0, float("nan"), 1, 1, 1, 1]
    _fails(doc, obj, GeometryError, "Knots: must be finite, got nan (entry 4)")


def test_too_many_bezier_points_name_points(doc):
    obj = curves.make_bezier(doc, points=PTS)
    doc.recompute()
    obj.Points = [FreeCAD.Vector(i, (i % 3) * 5.0, 0) for i in range(30)]
    _fails(doc, obj, GeometryError, "Points: OCC Bézier curves have degree <= 25, this one has 29")


@pytest.mark.parametrize("prop, value, error, message", [
    ("Tolerance", float("nan"), GeometryError, "Tolerance: must be finite, got nan"),
    ("Tolerance", -1.0, ToleranceError, "Tolerance: must be a finite number > 0, got -1.0"),
    ("Zone", -1.0, ToleranceError, "Zone: must be a finite number >= 0, got -1.0"),
    ("Zone", float("inf"), GeometryError, "Zone: must be finite, got inf"),
])
def test_band_values_name_their_property(doc, prop, value, error, message):
    src, _ = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    doc.recompute()
    setattr(band, prop, value)
    _fails(doc, band, error, message)


def test_a_band_tolerance_below_the_certifiable_floor_names_tolerance(doc):
    circle = doc.addObject("Part::Circle", "Circle")
    circle.Radius = 50.0
    band = fi.make_band(doc, (circle, "Edge1"), tolerance=0.01)
    doc.recompute()
    band.Tolerance = 1e-12
    with pytest.raises(ToleranceError, match=r"^Tolerance: 1e-12 is below what double precision can certify "
                                             r".*: use Tolerance >= \S+$"):
        band.Proxy.execute(band)


def test_a_check_on_a_broken_band_names_the_band_and_its_property(doc):
    src, probe = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    chk = fi.make_check(doc, band, (probe, "Edge1"))
    doc.recompute()
    band.Tolerance = float("nan")
    _fails(doc, chk, GeometryError, "Band: Tolerance band: Tolerance: must be finite, got nan", skipped=True)
    assert "Invalid" in band.State


# --- 5. counts: hard maxima and memory estimates before any allocation ------------------------------------------
@pytest.mark.parametrize("density", [10 ** 7, 10 ** 9])
def test_comb_density_has_a_hard_maximum(doc, density):
    bez = curves.make_bezier(doc, points=PTS)
    comb = curves.make_comb(doc, (bez, "Edge1"), density=16)
    doc.recompute()
    comb.Density = density
    _fails(doc, comb, ResourceError, f"Density: {density} is above the limit of {curves.MAX_TEETH}")


def test_comb_memory_is_estimated_before_allocating(doc, monkeypatch):
    bez = curves.make_bezier(doc, points=PTS)
    comb = curves.make_comb(doc, (bez, "Edge1"), density=16)
    doc.recompute()
    monkeypatch.setattr(curves, "MAX_BYTES", 64 * 1024)   # a limit below 64 teeth * 2 KiB
    comb.Density = 64
    _fails(doc, comb, ResourceError, "Density: a comb of 64 teeth: needs 128 KiB, above the limit of 64 KiB")


def test_check_samples_have_a_hard_maximum_even_without_the_constraint(doc, tmp_path):
    src, probe = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    chk = fi.make_check(doc, band, (probe, "Edge1"), samples=64)
    doc.recompute()
    chk.Samples = (10 ** 7, 16, 10 ** 8, 1)      # the constraint's bounds can be replaced from Python
    assert chk.Samples == 10 ** 7
    _fails(doc, chk, ResourceError, f"Samples: 10000000 is above the limit of {fi.MAX_SAMPLES}")
    chk.Samples = (8, 1, 100, 1)
    _fails(doc, chk, GeometryError, "Samples: must be >= 16, got 8")


def test_check_samples_bounds_after_reopening(doc, tmp_path):
    src, probe = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    fi.make_check(doc, band, (probe, "Edge1"), samples=64)
    doc.recompute()
    path = str(tmp_path / "check.FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    d = FreeCAD.openDocument(path)
    try:
        chk = d.getObject("CheckInBand")
        assert "Touched" not in chk.State          # restoring the bounds does not ask for a recompute
        chk.Samples = 200000                         # FreeCAD does not save the bounds; they are put back
        assert chk.Samples == fi.MAX_SAMPLES
    finally:
        FreeCAD.closeDocument(d.Name)
    # A file whose value lies beyond the bounds keeps it, and the check refuses to run.
    bad = str(tmp_path / "many-samples.FCStd")
    _rewrite(path, bad, lambda xml: re.sub(
        r'(name="Samples" type="App::PropertyIntegerConstraint"[^>]*>\s*<Integer value=")\d+', r"\g<1>200000", xml))
    d = FreeCAD.openDocument(bad)
    try:
        chk = d.getObject("CheckInBand")
        assert chk.Samples == 200000
        _fails(d, chk, ResourceError, f"Samples: 200000 is above the limit of {fi.MAX_SAMPLES}")
    finally:
        FreeCAD.closeDocument(d.Name)


def test_check_memory_is_estimated_before_classifying(doc, monkeypatch):
    src, probe = samples_interval.band_edges(doc)
    band = fi.make_band(doc, (src, "Edge1"), tolerance=0.5)
    chk = fi.make_check(doc, band, (probe, "Edge1"), samples=400)
    doc.recompute()
    pieces = band.Pieces
    # 4 arrays of (256 points, pieces * 65 boxes, 2 coordinates) float64: the estimate of classify_points.
    need = 4 * 256 * pieces * 65 * 2 * 8
    monkeypatch.setattr(fi, "MAX_BYTES", need - 1)
    chk.touch()
    with pytest.raises(ResourceError, match=r"^Samples: classifying 400 samples against a band of "
                                            rf"{pieces} pieces .*: needs .*, above the limit of"):
        chk.Proxy.execute(chk)


# --- 6. nothing dropped silently -----------------------------------------------------------------------------------
def test_an_outside_range_that_occ_cannot_trim_is_kept():
    # OCC refuses to trim a Bézier curve outside its parameter range [0, 1] ("BRep_API: command not done"):
    # the range is then drawn as the polyline through probe points, where it used to be dropped.
    class Probe:
        Curve = Part.BezierCurve()

        @staticmethod
        def valueAt(t):  # noqa: N802 (Part's name)
            return FreeCAD.Vector(t, 2 * t, 0)

    with pytest.raises(Part.OCCError):
        Part.Edge(Probe.Curve, 2.0, 3.0)
    part = fi.outside_part(Probe, 2.0, 3.0)
    ends = [tuple(v.Point) for v in (part.Vertexes[0], part.Vertexes[-1])]
    assert ends == [(2.0, 4.0, 0.0), (3.0, 6.0, 0.0)]
    # 32 collinear chords of the segment from (2, 4) to (3, 6): its length up to a few roundings of 6.
    assert abs(part.Length - 5 ** 0.5) <= 32 * 4 * 2.2e-16 * 6
    trimmed = fi.outside_part(type("P", (), {"Curve": Part.BezierCurve()}), 0.25, 0.75)
    assert trimmed.ParameterRange == (0.25, 0.75)   # a range OCC can trim stays an exact edge


def test_no_broad_except_pass_in_the_features():
    import pathlib
    root = pathlib.Path(curves.__file__).parent
    for path in sorted(root.glob("*.py")):
        text = path.read_text()
        assert not re.search(r"except Exception[^\n]*:\s*\n\s*pass\b", text), path.name
        assert not re.search(r"except:\s*\n", text), path.name


def test_helpers_say_which_number_is_wrong():
    prop = base.Prop("App::PropertyFloatList", "Knots", "x", "x")
    with pytest.raises(GeometryError, match=r"^Knots: must be finite, got nan \(entry 1\)$"):
        base.check_number(prop, [0.0, float("nan")])
    base.check_number(prop, [0.0, 1.0])
    count = base.Prop("App::PropertyInteger", "Isolines", "x", "x", lo=2, hi=100)
    with pytest.raises(GeometryError, match=r"^Isolines: must be >= 2, got 0$"):
        base.check_number(count, 0)
    with pytest.raises(ResourceError, match=r"^Isolines: 101 is above the limit of 100$"):
        base.check_number(count, 101)
    assert base.check_number(count, 50) is None
    origin = base.Prop("App::PropertyVector", "SquareOrigin", "x", "x")
    with pytest.raises(GeometryError, match=r"^SquareOrigin: must be finite, got nan \(y\)$"):
        base.check_number(origin, FreeCAD.Vector(0, float("nan"), 0))
