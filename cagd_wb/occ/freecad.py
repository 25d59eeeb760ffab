"""Locate and import FreeCAD in a plain Python process (inside FreeCAD it is already there).

FreeCAD's lib folder differs between Debian releases; ``FREECAD_LIB`` overrides the search. FreeCAD
must be imported before Part, or the process crashes (a fact measured on Debian 12).
"""
import os
import sys

LIB_CANDIDATES = ("/usr/lib/freecad-python3/lib", "/usr/lib/freecad/lib", "/usr/local/lib/freecad/lib")


def lib_folder():
    """The folder holding ``FreeCAD.so``, or ``None`` when none is found."""
    env = os.environ.get("FREECAD_LIB")
    for folder in ([env] if env else []) + list(LIB_CANDIDATES):
        if folder and os.path.exists(os.path.join(folder, "FreeCAD.so")):
            return folder
    return None


def import_freecad():
    """Import and return ``(FreeCAD, Part)``; raises ImportError with the folders tried."""
    if "FreeCAD" not in sys.modules:
        folder = lib_folder()
        if folder is None:
            raise ImportError("FreeCAD not found; set FREECAD_LIB or install it (apt-get install freecad); "
                              f"tried {', '.join(LIB_CANDIDATES)}")
        if folder not in sys.path:
            sys.path.append(folder)
    import FreeCAD  # noqa: F401  (must come before Part)
    import Part
    return FreeCAD, Part


def available():
    try:
        import_freecad()
        return True
    except ImportError:
        return False
