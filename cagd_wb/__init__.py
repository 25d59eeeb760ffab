"""CAGD Workbench: computer-aided geometric design algorithms for FreeCAD.

The package is layered (data flows one way): ``gui -> features -> occ -> core``.
``cagd_wb.core`` is pure numpy and never imports FreeCAD.
"""
import os

__version__ = "0.1.0"

#: Folder with icons and Qt ``.ui`` files, located from this file (FreeCAD exec's InitGui.py).
RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "resources")
ICONS = os.path.join(RESOURCES, "icons")


def icon(name):
    """Path of ``resources/icons/<name>.svg``."""
    return os.path.join(ICONS, name + ".svg")
