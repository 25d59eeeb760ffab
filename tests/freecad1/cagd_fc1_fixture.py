"""A FreeCAD document that one FreeCAD version saves and another restores (0.20 -> 1.0 and 1.0 -> 0.20).

``python3 tests/freecad1/cagd_fc1_fixture.py save OUT.FCStd`` (or :func:`save`) builds the document and
writes ``OUT.FCStd`` plus ``OUT.json``, the manifest: for every object its type, proxy class, proxy state,
plain property values and a summary of its shape (type, sub-shape counts, volume, area, length, bounding box,
vertex coordinates), as the saving FreeCAD computed them. ``restore_check.py`` opens the document in the
other FreeCAD and compares.

Contents:
- plain Part objects: a box, a cylinder, their boolean cut (the topological-naming rework of 1.0 touches
  exactly these), a face of a rational B-spline surface and an edge of a rational Bézier curve built by the
  kernel and converted by :func:`cagd_wb.occ.to_part`;
- ``Fixture``: a ``Part::FeaturePython`` with a proxy defined here (every common property type, a link, a
  unicode string, JSON proxy state, a shape built in ``execute``);
- the workbench's own features, through every ``demo_*(doc)`` entry of :mod:`cagd_wb.samples` that runs
  without the GUI, and the curve features of :mod:`cagd_wb.features.curves`.

The proxy lives in this module under a unique top-level name (``cagd_fc1_fixture``): FreeCAD stores the
module name in the document and imports it on restore, so this folder must be on ``sys.path`` there.
"""
import json
import os
import sys
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
for _p in (REPO, HERE):
    if _p not in sys.path:
        sys.path.insert(0, _p)

from cagd_wb.occ.freecad import import_freecad  # noqa: E402

FreeCAD, Part = import_freecad()

STATE = {"fixture": 1, "note": "Bézier ✓", "numbers": [1, 2.5, -3]}

# Property types whose values compare as JSON across versions (links compare by the target's name).
SIMPLE = {"App::PropertyFloat", "App::PropertyInteger", "App::PropertyBool", "App::PropertyString",
          "App::PropertyEnumeration", "App::PropertyFloatList", "App::PropertyIntegerList",
          "App::PropertyVector", "App::PropertyVectorList", "App::PropertyPlacement", "App::PropertyLength",
          "App::PropertyDistance", "App::PropertyAngle", "App::PropertyIntegerConstraint",
          "App::PropertyFloatConstraint", "App::PropertyPercent", "App::PropertyStringList",
          "App::PropertyLink", "App::PropertyLinkGlobal", "App::PropertyLinkList", "App::PropertyLinkSub",
          "App::PropertyLinkSubGlobal", "App::PropertyLinkSubList", "App::PropertyLinkSubListGlobal",
          "App::PropertyPrecision", "App::PropertyQuantity", "App::PropertyFile"}
# Properties that describe the session, not the document.
VOLATILE = {"Label2", "ExpressionEngine", "Visibility", "Shape", "Proxy", "_ElementMapVersion"}


class FixtureProxy:
    """A FeaturePython proxy as the architecture guide prescribes: JSON state, restore guard, a shape."""

    def __init__(self, obj):
        obj.Proxy = self
        self.state = dict(STATE)
        obj.addProperty("App::PropertyFloat", "Radius", "Fixture", "sphere radius").Radius = 2.5
        obj.addProperty("App::PropertyInteger", "Count", "Fixture", "an integer").Count = 7
        obj.addProperty("App::PropertyBool", "Flag", "Fixture", "a bool").Flag = True
        obj.addProperty("App::PropertyString", "Note", "Fixture", "unicode text").Note = STATE["note"]
        obj.addProperty("App::PropertyEnumeration", "Mode", "Fixture", "an enumeration")
        obj.Mode = ["Bezier", "BSpline", "NURBS"]
        obj.Mode = "NURBS"
        obj.addProperty("App::PropertyFloatList", "Weights", "Fixture", "floats").Weights = [1.0, 0.5, 2.0, 1.0]
        obj.addProperty("App::PropertyVectorList", "Points", "Fixture", "polyline").Points = [
            FreeCAD.Vector(0, 0, 0), FreeCAD.Vector(3, 1, 0), FreeCAD.Vector(4, 4, 1), FreeCAD.Vector(1, 5, 2)]
        obj.addProperty("App::PropertyLink", "Source", "Fixture", "a link")
        obj.addProperty("App::PropertyInteger", "SchemaVersion", "Base", "layout version").SchemaVersion = 1
        obj.setEditorMode("SchemaVersion", 2)

    def dumps(self):
        return self.state

    def loads(self, state):
        self.state = state
        return None

    __getstate__ = dumps

    def __setstate__(self, state):
        return self.loads(state)

    def onChanged(self, obj, prop):
        if "Restore" in obj.State:
            return

    def execute(self, obj):
        shift = FreeCAD.Vector(0, 0, 0)
        if obj.Source is not None and hasattr(obj.Source, "Shape"):
            shift = FreeCAD.Vector(obj.Source.Shape.BoundBox.XMax + 5, 0, 0)
        wire = Part.makePolygon([p + shift for p in obj.Points])
        ball = Part.makeSphere(obj.Radius, shift + FreeCAD.Vector(0, 0, 10))
        # Part.Compound, not Part.makeCompound: the latter segfaults in a plain python3 on FreeCAD 1.0.
        obj.Shape = Part.Compound([wire, ball])


# --- the document ---------------------------------------------------------------------------------------
def _kernel_geometry(doc):
    import numpy as np
    from cagd_wb.core.bezier import BezierCurve
    from cagd_wb.core.bspline import BSplineSurface, clamped_knots
    from cagd_wb.occ import to_part

    curve = BezierCurve(np.array([[0, 0, 0], [1, 3, 0], [4, 3, 1], [6, 0, 2.0]]), np.array([1, 2, 0.5, 1.0]))
    edge = doc.addObject("Part::Feature", "KernelBezierEdge")
    edge.Shape = to_part(curve).toShape()
    u = np.linspace(0, 4, 4)
    pts = np.array([[[x, y, np.sin(x) * np.cos(y)] for y in u] for x in u], dtype=float)
    weights = np.ones((4, 4))
    weights[1, 2] = 2.0
    surf = BSplineSurface(2, 3, clamped_knots(2, 4), clamped_knots(3, 4), pts, weights)
    face = doc.addObject("Part::Feature", "KernelBSplineFace")
    face.Shape = to_part(surf).toShape()


def _demo_entries():
    """``[(module, name, fn)]``: the ``demo_*`` functions of :mod:`cagd_wb.samples`' modules (as the demo runs
    them, ``cagd_wb/gui/demo_script.py``, which starts the GUI when imported)."""
    import importlib
    import pkgutil

    import cagd_wb.samples as samples
    out = []
    for info in sorted(pkgutil.iter_modules(samples.__path__), key=lambda m: m.name):
        mod = importlib.import_module(f"{samples.__name__}.{info.name}")
        out.extend((info.name, n, getattr(mod, n)) for n in sorted(vars(mod))
                   if n.startswith("demo_") and getattr(getattr(mod, n), "__module__", None) == mod.__name__)
    return out


def _workbench_features(doc, notes):
    """The workbench's own features: the curve features, then every demo_* entry that runs without the GUI."""
    curves_file = os.path.join(REPO, "cagd_wb", "features", "curves.py")
    if os.path.exists(curves_file):
        from cagd_wb.features import curves
        pts = [(0, 0, 0), (2, 4, 0), (6, 4, 1), (8, 0, 0), (10, -2, 1)]
        bez = curves.make_bezier(doc, points=pts, weights=[1, 2, 1, 0.5, 1], name="WbBezier")
        curves.make_bspline(doc, points=pts, degree=3, name="WbBSpline")
        doc.recompute()
        curves.make_comb(doc, (bez, "Edge1"), density=16, name="WbComb")
    else:
        notes.append("cagd_wb/features/curves.py is missing: no curve features")
    try:
        demos = _demo_entries()
    except Exception as exc:  # a broken module of others is reported, not hidden
        notes.append(f"cagd_wb.samples failed to load: {type(exc).__name__}: {exc}")
        demos = []
    for module, name, fn in demos:
        before = {o.Name for o in doc.Objects}
        try:
            fn(doc)
        except Exception as exc:
            # Some demos need the GUI (view providers, the 3D view); their objects are left out.
            notes.append(f"demo {module}.{name} without the GUI: {type(exc).__name__}: {exc}")
            for o in [o for o in doc.Objects if o.Name not in before]:
                try:
                    doc.removeObject(o.Name)
                except Exception:
                    pass
        else:
            notes.append(f"demo {module}.{name}: {len({o.Name for o in doc.Objects} - before)} objects")


def build(doc):
    """Fill ``doc`` and recompute; returns notes on what was left out and why."""
    notes = []
    box = doc.addObject("Part::Box", "Box")
    box.Length, box.Width, box.Height = 10, 20, 30
    cyl = doc.addObject("Part::Cylinder", "Cylinder")
    cyl.Radius, cyl.Height = 4, 40
    cyl.Placement = FreeCAD.Placement(FreeCAD.Vector(5, 10, -5), FreeCAD.Rotation(FreeCAD.Vector(1, 0, 0), 0))
    cut = doc.addObject("Part::Cut", "Cut")
    cut.Base, cut.Tool = box, cyl
    _kernel_geometry(doc)
    fix = doc.addObject("Part::FeaturePython", "Fixture")
    FixtureProxy(fix)
    fix.Source = cut
    doc.recompute()
    _workbench_features(doc, notes)
    doc.recompute()
    return notes


# --- the manifest -----------------------------------------------------------------------------------------
def _value(v):
    """A JSON value for a property value (links by name; vectors, placements as lists)."""
    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if hasattr(v, "Name") and hasattr(v, "TypeId") and hasattr(v, "Document"):
        return {"link": v.Name}
    if isinstance(v, FreeCAD.Vector):
        return [v.x, v.y, v.z]
    if isinstance(v, FreeCAD.Placement):
        return [*_value(v.Base), *v.Rotation.Q]
    if hasattr(v, "Value") and hasattr(v, "Unit"):  # Quantity
        return float(v.Value)
    if isinstance(v, (list, tuple)):
        return [_value(x) for x in v]
    return repr(v)


def shape_summary(shape):
    if shape is None or shape.isNull():
        return None
    bb = shape.BoundBox
    return {
        "type": shape.ShapeType,
        "counts": [len(shape.Solids), len(shape.Faces), len(shape.Edges), len(shape.Vertexes)],
        "volume": shape.Volume, "area": shape.Area, "length": shape.Length,
        "bbox": [bb.XMin, bb.YMin, bb.ZMin, bb.XMax, bb.YMax, bb.ZMax],
        "vertices": sorted([v.Point.x, v.Point.y, v.Point.z] for v in shape.Vertexes),
        "valid": shape.isValid(),
    }


def proxy_name(obj):
    proxy = getattr(obj, "Proxy", None)
    if proxy is None or isinstance(proxy, str) or not hasattr(proxy, "__class__"):
        return None
    cls = proxy.__class__
    return f"{cls.__module__}.{cls.__qualname__}"


def proxy_state(obj):
    proxy = getattr(obj, "Proxy", None)
    for attr in ("dumps", "__getstate__"):
        fn = getattr(proxy, attr, None)
        if callable(fn):
            return fn()
    return None


def status_of(obj):
    """FreeCAD's own words for an object's state (the recompute error when it failed)."""
    try:
        return obj.getStatusString()
    except Exception:
        return ",".join(obj.State)


_STATIC = {}


def static_properties(type_id):
    """The properties every object of ``type_id`` has in this FreeCAD (those of a fresh one): the others of
    an object are dynamic (added by its proxy, restored by any version)."""
    if type_id not in _STATIC:
        scratch = FreeCAD.newDocument("CagdScratch")
        try:
            _STATIC[type_id] = set(scratch.addObject(type_id, "Probe").PropertiesList)
        except Exception:
            _STATIC[type_id] = None
        finally:
            FreeCAD.closeDocument(scratch.Name)
    return _STATIC[type_id]


def describe(doc):
    out = {}
    for obj in doc.Objects:
        props = {}
        static = static_properties(obj.TypeId) or set()
        for name in obj.PropertiesList:
            if name in VOLATILE or obj.getTypeIdOfProperty(name) not in SIMPLE:
                continue
            props[name] = {"type": obj.getTypeIdOfProperty(name), "value": _value(getattr(obj, name)),
                           "static": name in static}
        out[obj.Name] = {
            "type": obj.TypeId, "label": obj.Label, "proxy": proxy_name(obj),
            "state": json.loads(json.dumps(proxy_state(obj))) if proxy_name(obj) else None,
            "properties": props,
            "shape": shape_summary(obj.Shape) if hasattr(obj, "Shape") else None,
            "invalid": "Invalid" in obj.State or "Error" in obj.State,
            "status": status_of(obj),
        }
    return out


def version_string():
    return ".".join(FreeCAD.Version()[:3])


def save(path):
    """Build the document, save it to ``path`` and the manifest to ``path`` with ``.json``; returns the manifest."""
    doc = FreeCAD.newDocument("CagdFixture")
    try:
        notes = build(doc)
        manifest = {"freecad": version_string(), "python": sys.version.split()[0], "notes": notes,
                    "objects": describe(doc)}
        bad = [n for n, o in manifest["objects"].items() if o["invalid"]]
        if bad:
            raise RuntimeError(f"objects failed to recompute before saving: {bad}")
        doc.saveAs(path)
    finally:
        FreeCAD.closeDocument(doc.Name)
    with open(os.path.splitext(path)[0] + ".json", "w") as fh:
        json.dump(manifest, fh, indent=1, ensure_ascii=False)
    return manifest


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2 or argv[0] != "save":
        print("usage: cagd_fc1_fixture.py save OUT.FCStd", file=sys.stderr)
        return 2
    try:
        manifest = save(os.path.abspath(argv[1]))
    except Exception:
        traceback.print_exc()
        return 1
    print(f"FreeCAD {manifest['freecad']} saved {len(manifest['objects'])} objects to {argv[1]}")
    for note in manifest["notes"]:
        print("  " + note)
    return 0


if __name__ == "__main__":
    # Run as a script, this file is __main__; the proxy must be stored under the importable module name.
    import cagd_fc1_fixture
    sys.exit(cagd_fc1_fixture.main())
