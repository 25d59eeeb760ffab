# CAGD Workbench, GUI side. FreeCAD exec's this file inside a function: names defined at the top level
# here are invisible to the methods below, so every import happens inside them.


class CagdWorkbench(Workbench):  # noqa: F821 (Workbench is provided by FreeCAD when it exec's this file)
    """Computer-aided geometric design: Bézier, B-spline and friends, checked against OpenCASCADE."""

    MenuText = "CAGD"
    ToolTip = "Computer-aided geometric design: Bézier and B-spline curves, curvature combs, ..."

    def __init__(self):
        import cagd_wb
        self.__class__.Icon = cagd_wb.icon("CAGD_Workbench")

    def Initialize(self):
        from cagd_wb.gui import commands
        commands.register_all()
        for toolbar, names in commands.toolbars():
            self.appendToolbar(toolbar, names)
        for menu, names in commands.menus():
            self.appendMenu(menu, names)

    def Activated(self):
        pass

    def Deactivated(self):
        pass

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(CagdWorkbench())  # noqa: F821
