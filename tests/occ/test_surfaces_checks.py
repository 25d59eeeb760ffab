"""The surface toolkit's verify entry passes on fresh input, and its bench entry returns well-formed rows."""
import numpy as np

from cagd_wb.checks.surfaces import bench_surfaces, verify_surfaces


def test_verify_surfaces_rows_pass():
    rows = verify_surfaces(np.random.default_rng(12))
    assert len(rows) == 5
    for row in rows:
        assert row["max_dev"] <= row["tol"], row


def test_bench_surfaces_rows():
    rows = bench_surfaces(quick=True)
    keys = {"benchmark", "ours", "peer", "peer_name", "unit", "higher_is_better"}
    for row in rows:
        assert keys <= set(row) and row["ours"] > 0 and row["peer"] > 0
    # The triangle row: ours is the count behind a proven bound at that deflection.
    assert rows[0]["unit"] == "triangles" and rows[0]["higher_is_better"] is False
