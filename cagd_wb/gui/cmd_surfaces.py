"""Surface commands of issue 18: analysis maps, triangular patches, Loop subdivision, Gordon surfaces, C^n joins.

Each command reads the selection, echoes one ``cagd_wb.features.surface_analysis`` / ``surface_tools``
``make_*`` call (replayable as a macro) inside one transaction, and recomputes; a failed recompute aborts it
(the document is as it was). With the wrong selection it says what to select and changes nothing.
"""
from cagd_wb.compat import QT_TRANSLATE_NOOP, complete_selection
from cagd_wb.errors import SelectionError
from cagd_wb.gui import commands
from cagd_wb.gui.cmd_curves import prepare_points, selected_vertices
from cagd_wb.gui.commands import CreateCommand, grouped_selection, has_elements, link_expr, links_expr, obj_expr

TOOLBAR = QT_TRANSLATE_NOOP("Workbench", "CAGD surfaces")
MENU = [QT_TRANSLATE_NOOP("Workbench", "&CAGD"), QT_TRANSLATE_NOOP("Workbench", "Surfaces")]
ORDER = 60



def _part_feature(doc, name, shape):
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = shape
    return obj


def wavy_surface(doc, name="AnalysisSurface"):
    """A bicubic B-spline face with bumps and saddles (test input of the analysis)."""
    import math
    import FreeCAD
    import Part
    poles = [[FreeCAD.Vector(10.0 * i, 10.0 * j, 6.0 * math.sin(1.3 * i) * math.cos(0.9 * j))
              for j in range(7)] for i in range(8)]
    s = Part.BSplineSurface()
    s.buildFromPolesMultsKnots(poles, [4, 1, 1, 1, 1, 4], [4, 1, 1, 1, 4], [0, 1, 2, 3, 4, 5], [0, 1, 2, 3, 4],
                               False, False, 3, 3)
    return _part_feature(doc, name, s.toShape())


class SurfaceCommand(CreateCommand):
    """A surface tool: no task panel (the properties say everything)."""

    EDIT = False


class SurfaceAnalysisCommand(SurfaceCommand):
    NAME = "CAGD_SurfaceAnalysis"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_SurfaceAnalysis", "Surface analysis")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_SurfaceAnalysis",
                                "Curvature map (Gaussian, mean, absolute) with a legend, zebra stripes or isophotes\n"
                                "on the selected faces (Part, PartDesign, STEP import, T-spline); Mode, Direction\n"
                                "and StripeWidth are properties.")

    MODULE, MAKE, TITLE = "cagd_wb.features.surface_analysis", "make_analysis", "Surface analysis"

    def arguments(self, doc):
        faces = grouped_selection("Face", "Faces", "faces (or objects with faces) to analyse")
        return f"{links_expr(faces)}, mode='Gaussian'"

    @classmethod
    def prepare_test(cls, doc):
        commands.select(doc, (wavy_surface(doc), "Face1"))


def triangular_points(n=3):
    """Control points of a cubic triangular patch over a triangle of side 40, lifted in the middle."""
    from cagd_wb.core.triangular import triangle_indices
    out = []
    for i, j, k in triangle_indices(n):
        x = 40.0 * (i + 0.5 * j) / n
        y = 40.0 * 0.866 * j / n
        z = 10.0 * (i * j + 2 * j * k + 3 * i * k) / n ** 2
        out.append((x, y, z))
    return out


class TriangularPatchCommand(SurfaceCommand):
    NAME = "CAGD_TriangularPatch"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_TriangularPatch", "Triangular Bézier patch")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_TriangularPatch",
                                "Triangular Bézier patch whose control points are the selected vertices: 3, 6, 10,\n"
                                "15 ... of them, in the order (i, j, n-i-j) for i = 0..n, j = 0..n-i. The control\n"
                                "net is drawn; the points stay linked to the vertices.")

    MODULE, MAKE, TITLE = "cagd_wb.features.surface_tools", "make_triangular", "Triangular patch"

    def arguments(self, doc):
        links = selected_vertices(3)
        count, n = len(links), 1
        while (n + 1) * (n + 2) // 2 < count:
            n += 1
        if (n + 1) * (n + 2) // 2 != count:
            raise SelectionError(f"select a triangular number of vertices (3, 6, 10, 15, ...) for a patch of "
                                 f"degree n ((n+1)(n+2)/2 points); {count} selected")
        return f"vertices={links_expr(links)}"

    @classmethod
    def prepare_test(cls, doc):
        prepare_points(doc, triangular_points(), "TriPoint")


def selected_mesh():
    picked = complete_selection()
    meshes = [o for o, _ in picked if hasattr(o, "Mesh")]
    if len(picked) == 0 or len(meshes) != 1 or len({o.Name for o, _ in picked}) != 1:
        raise SelectionError("select one mesh object (Mesh::Feature) to subdivide")
    return meshes[0]


class LoopSubdivideCommand(SurfaceCommand):
    NAME = "CAGD_LoopSubdivide"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_LoopSubdivide", "Loop subdivision")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_LoopSubdivide",
                                "Loop subdivision of the selected triangle mesh (Levels steps, boundary edges kept\n"
                                "sharp); the result is a new mesh object that follows the source.")

    MODULE, MAKE, TITLE = "cagd_wb.features.surface_tools", "make_loop", "Loop subdivision"

    def run(self, doc):
        src = obj_expr(selected_mesh())
        return self.create(doc, [self.call(doc, f"{src}, levels=2"), f"{src}.Visibility = False"])[0]

    @classmethod
    def prepare_test(cls, doc):
        from cagd_wb.occ.surfaces import box_mesh
        m = doc.addObject("Mesh::Feature", "LoopCube")
        m.Mesh = box_mesh(20.0)
        commands.select(doc, m)


def network_edges(doc, name="GordonNetwork", z_scale=1.0):
    """Three and three quadratic curves on z = 0.01 x^2 - 0.02 y^2 in one Part object, in mixed order."""
    import FreeCAD
    import Part
    V = FreeCAD.Vector
    a, b = 0.01 * z_scale, -0.02 * z_scale
    rows = []
    for y in (0.0, 15.0, 30.0):
        c = b * y * y
        rows.append([V(0, y, c), V(20, y, c), V(40, y, c + a * 1600)])
    for x in (0.0, 20.0, 40.0):
        c = a * x * x
        rows.append([V(x, 0, c), V(x, 15, c), V(x, 30, c + b * 900)])
    edges = []
    for k in (4, 2, 0, 5, 1, 3):
        bz = Part.BezierCurve()
        bz.setPoles(rows[k] if k != 5 else rows[k][::-1])
        edges.append(bz.toShape())
    return _part_feature(doc, name, Part.Compound(edges))


class GordonCommand(SurfaceCommand):
    NAME = "CAGD_Gordon"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Gordon", "Gordon surface")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Gordon",
                                "B-spline surface through a network of curves: select its edges or sketches (both\n"
                                "directions, any order). The intersection tolerance used is a read-only property.")

    MODULE, MAKE, TITLE = "cagd_wb.features.surface_tools", "make_gordon", "Gordon surface"

    def arguments(self, doc):
        return links_expr(grouped_selection("Edge", "Edges", "the edges (or sketches) of a curve network: at "
                                            "least 2 curves in each direction"))

    @classmethod
    def prepare_test(cls, doc):
        net = network_edges(doc, z_scale=0.5)
        doc.recompute()
        commands.select(doc, *[(net, f"Edge{k + 1}") for k in range(len(net.Shape.Edges))])


def c1_faces(doc, prefix="Join"):
    """Two bicubic Bézier faces joined C1 but not C2 along x = 30."""
    import math
    import FreeCAD
    import Part
    V = FreeCAD.Vector
    a = [[V(10.0 * i, 10.0 * j, 2.0 * math.sin(i + j)) for j in range(4)] for i in range(4)]
    b = [[None] * 4 for _ in range(4)]
    for j in range(4):
        last, prev = a[3][j], a[2][j]
        b[0][j] = V(last)
        b[1][j] = last * 2 - prev
        b[2][j] = last * 2 - prev + V(10, 0, 3.0 + j)
        b[3][j] = V(60.0, 10.0 * j, 1.0)
    out = []
    for name, poles in (("A", a), ("B", b)):
        s = Part.BezierSurface()
        s.increase(3, 3)
        for i in range(4):
            for j in range(4):
                s.setPole(i + 1, j + 1, poles[i][j])
        out.append(_part_feature(doc, f"{prefix}{name}", s.toShape()))
    return out


def selected_two_faces():
    picked = complete_selection()
    faces = []
    for obj, sub in picked:
        if sub.startswith("Face"):
            faces.append((obj, sub))
        elif not sub and has_elements(obj, "Faces") and len(obj.Shape.Faces) == 1:
            faces.append((obj, "Face1"))
        else:
            raise SelectionError(f"{sub or obj.Label} is not a face; select two faces that share an edge")
    if len(faces) != 2:
        raise SelectionError(f"select two faces that share an edge; {len(faces)} selected")
    return faces


class ContinuityCommand(SurfaceCommand):
    NAME = "CAGD_Continuity"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Continuity", "Continuity of a join")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Continuity",
                                "C^n order of two selected faces across their common edge (§15.5): the edge is\n"
                                "drawn in the colour of the order (C0 red, C1 orange, C2 green, C3+ blue).")

    MODULE, MAKE, TITLE = "cagd_wb.features.surface_tools", "make_continuity", "Continuity"

    def arguments(self, doc):
        (a, sa), (b, sb) = selected_two_faces()
        return f"{link_expr(a, sa)}, {link_expr(b, sb)}"

    @classmethod
    def prepare_test(cls, doc):
        a, b = c1_faces(doc)
        commands.select(doc, (a, "Face1"), (b, "Face1"))


class IsocurvesCommand(SurfaceCommand):
    NAME = "CAGD_Isocurves"
    MENU_TEXT = QT_TRANSLATE_NOOP("CAGD_Isocurves", "Isocurves")
    TOOLTIP = QT_TRANSLATE_NOOP("CAGD_Isocurves",
                                "Exact isocurves of the selected face's surface as edges; Direction (u, v, both)\n"
                                "and Count are properties.")

    MODULE, MAKE, TITLE = "cagd_wb.features.surface_tools", "make_isocurves", "Isocurves"

    def arguments(self, doc):
        picked = [(o, s) for o, s in complete_selection()]
        faces = [(o, s) for o, s in picked if s.startswith("Face")]
        faces += [(o, "Face1") for o, s in picked if not s and has_elements(o, "Faces") and len(o.Shape.Faces) == 1]
        if len(faces) != 1:
            raise SelectionError(f"select one face to draw its isocurves; {len(faces)} selected")
        return link_expr(*faces[0])

    @classmethod
    def prepare_test(cls, doc):
        commands.select(doc, (wavy_surface(doc, "IsocurveSurface"), "Face1"))


COMMANDS = [SurfaceAnalysisCommand, TriangularPatchCommand, LoopSubdivideCommand, GordonCommand, ContinuityCommand,
            IsocurvesCommand]
