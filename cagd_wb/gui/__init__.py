"""The FreeCAD GUI side: commands (``cmd_*.py`` modules, discovered by :mod:`.commands`), view providers,
task panels, and :mod:`.launch` (runs the real GUI under Xvfb; importable without FreeCAD).

Nothing here is imported by the App-side layers (``features``, ``occ``, ``core``).
"""
