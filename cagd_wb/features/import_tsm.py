"""File -> Import / Open of Rhino / Fusion T-Splines ``.tsm`` (TS0200), registered by ``Init.py`` with
``FreeCAD.addImportType``. FreeCAD calls ``open(path)`` (a new document) or ``insert(path, doc_name)``; each
makes one ``CAGD::TSpline`` feature (:mod:`cagd_wb.features.tspline`). A file that cannot be read gives one
line in the Report view naming the file, line and record, and nothing is half-imported.
"""
import os

from cagd_wb.errors import CagdError
from cagd_wb.features.base import message_of, report


def _import(path, doc):
    from cagd_wb.core.tspline import TSpline
    from cagd_wb.features.tspline import make_tspline
    try:
        ts = TSpline.load(path)
    except CagdError as exc:
        report("error", f"T-spline import: {message_of(exc)}")
        return None
    name = os.path.splitext(os.path.basename(path))[0] or "TSpline"
    obj = make_tspline(doc, tspline=ts, name=name)
    doc.recompute()
    report("message", f"T-spline import: {path}: {ts.count} control points, {len(ts.faces())} faces")
    return obj


def open(path):  # noqa: A001 (FreeCAD's importer protocol names it so)
    import FreeCAD
    name = os.path.splitext(os.path.basename(path))[0] or "TSpline"
    doc = FreeCAD.newDocument(name)
    return _import(path, doc)


def insert(path, doc_name):
    import FreeCAD
    try:
        doc = FreeCAD.getDocument(doc_name)
    except NameError:
        doc = FreeCAD.newDocument(doc_name)
    return _import(path, doc)
