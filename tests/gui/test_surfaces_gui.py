"""The surface commands of issue 18 in the real FreeCAD GUI under Xvfb (tests/gui/script_surfaces.py)."""
from guitest import script_tests

SHOTS = ["surface_gaussian.png", "surface_mean.png", "surface_zebra.png", "surface_isophotes.png",
         "surface_triangular.png", "surface_loop.png", "surface_gordon.png", "surface_continuity.png"]

run, test_exits_cleanly, test_no_traceback, test_every_check_passes, test_screenshots_written = script_tests(
    "script_surfaces.py", min_checks=50, screenshots=SHOTS, timeout=600)


def test_big_map_rendered(run):
    """The ~1e5-triangle analysis map was built and redrawn; the time a rotated frame took is printed (-s)."""
    results = run.results or {}
    assert results.get("big_triangles", 0) >= 80_000, results.get("big_triangles")
    print(f"\n{results['big_triangles']} triangles: {1000 * results['seconds_per_frame']:.1f} ms a rotated frame "
          f"(FreeCAD's mesh view of the same triangles: {1000 * results['seconds_per_frame_plain_mesh']:.1f} ms)")
