"""The warped image keeps its texture inside the .FCStd (a document opened elsewhere still recomputes)."""
import os

from cagd_wb.occ.freecad import import_freecad

FreeCAD, Part = import_freecad()

from cagd_wb.features import quadmap as fq  # noqa: E402
from cagd_wb.samples.quadmap import texture_file  # noqa: E402

CORNERS = [(0, 0, 0), (12, 0, 0), (8, 6, 0), (12, 4, 0)]


def _reopen(doc, folder):
    path = os.path.join(folder, doc.Name + ".FCStd")
    doc.saveAs(path)
    FreeCAD.closeDocument(doc.Name)
    return FreeCAD.openDocument(path)


def test_texture_travels_inside_the_document(tmp_path):
    tex = texture_file(str(tmp_path / "tex"))
    doc = FreeCAD.newDocument("warp_inside")
    quad = fq.make_quad(doc, corners=CORNERS)
    warp = fq.make_warped_image(doc, tex, quad=quad)
    doc.recompute()
    name = warp.Name
    assert warp.getTypeIdOfProperty("ImageFile") == "App::PropertyFileIncluded"
    os.remove(tex)  # the original file is gone; the document holds its copy
    doc2 = _reopen(doc, str(tmp_path))
    try:
        w = doc2.getObject(name)
        assert os.path.exists(w.ImageFile)
        w.touch()
        doc2.recompute()
        assert "Invalid" not in w.State and w.Shape.isValid()
    finally:
        FreeCAD.closeDocument(doc2.Name)


def test_schema_1_outside_path_is_migrated_into_the_document(tmp_path):
    tex = texture_file(str(tmp_path / "tex"))
    doc = FreeCAD.newDocument("warp_schema1")
    quad = fq.make_quad(doc, corners=CORNERS)
    warp = fq.make_warped_image(doc, tex, quad=quad)
    # Make it look like a schema-1 object: the texture as a plain outside path.
    warp.removeProperty("ImageFile")
    warp.addProperty("App::PropertyFile", "ImageFile", "Warp", "old")
    warp.ImageFile = tex
    warp.SchemaVersion = 1
    name = warp.Name
    doc2 = _reopen(doc, str(tmp_path))
    try:
        w = doc2.getObject(name)
        assert w.SchemaVersion == 2
        assert w.getTypeIdOfProperty("ImageFile") == "App::PropertyFileIncluded"
        assert os.path.exists(w.ImageFile) and w.ImageFile != tex
    finally:
        FreeCAD.closeDocument(doc2.Name)
