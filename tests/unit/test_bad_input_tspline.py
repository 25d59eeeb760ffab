"""Bad T-spline input gets a cagd_wb.errors exception naming the record and line (issues 11 and 13)."""
import json
from pathlib import Path

import numpy as np
import pytest

from cagd_wb.core.tspline import TSpline
from cagd_wb.core.tspline.samples import default_patch
from cagd_wb.errors import DegreeError, FormatError, GeometryError, TopologyError

DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "tsm"


@pytest.fixture(scope="module")
def simple_lines():
    path = DATA / "simple.tsm"
    if not path.exists():
        pytest.skip(f"sample data {path} not present")
    return path.read_bytes().split(b"\n")


def write(tmp_path, lines, name="bad.tsm"):
    path = tmp_path / name
    path.write_bytes(b"\n".join(lines))
    return path


def edit(lines, prefix, new):
    """Replace the first line starting with ``prefix``; returns (lines, its 1-based line number)."""
    out = list(lines)
    k = next(i for i, x in enumerate(out) if x.startswith(prefix))
    out[k] = new
    return out, k + 1


def test_good_file_loads(simple_lines, tmp_path):
    assert TSpline.load(write(tmp_path, simple_lines)).count == 23


def test_truncated_in_a_record(simple_lines, tmp_path):
    k = next(i for i, x in enumerate(simple_lines) if x.startswith(b"l "))
    cut = simple_lines[:k] + [b"l 11 14"]
    with pytest.raises(FormatError, match=rf"line {k + 1} \('l' record\): needs 7 fields"):
        TSpline.load(write(tmp_path, cut))


def test_truncated_between_records(simple_lines, tmp_path):
    k = next(i for i, x in enumerate(simple_lines) if x.startswith(b"0g "))
    with pytest.raises(FormatError, match=r"grip map .* 23 grips but there are 3 '0g' records .*truncated"):
        TSpline.load(write(tmp_path, simple_lines[:k + 3]))
    k = next(i for i, x in enumerate(simple_lines) if x.startswith(b"l "))
    with pytest.raises(FormatError, match=rf"no '0g' records .* ends at line {k + 5} \('l' record\): truncated"):
        TSpline.load(write(tmp_path, simple_lines[:k + 5]))


def test_links_that_disagree(simple_lines, tmp_path):
    lines, n = edit(simple_lines, b"l 11 14 1 0 0 0 0", b"l 11 13 1 0 0 0 0")  # next 14 -> 13
    with pytest.raises(FormatError, match=rf"line {n} \('l' record\): next link 13 names"):
        TSpline.load(write(tmp_path, lines))
    lines, n = edit(simple_lines, b"l 11 14 1 0 0 0 0", b"l 11 14 2 0 0 0 0")  # opposite 1 -> 2
    with pytest.raises(FormatError, match=rf"line {n} \('l' record\): opposite link 2"):
        TSpline.load(write(tmp_path, lines))
    lines, n = edit(simple_lines, b"l 11 14 1 0 0 0 0", b"l 11 14 1 5 0 0 0")  # vertex 0 -> 5
    with pytest.raises(FormatError, match=rf"line {n + 1} \('l' record\): opposite link 0 starts at vertex 5"):
        TSpline.load(write(tmp_path, lines))


def test_face_that_is_not_a_quad(simple_lines, tmp_path):
    lines, _ = edit(simple_lines, b"l 11 14 1 0 0 0 0", b"l 11 14 1 0 0 0 1")  # a corner becomes a side
    with pytest.raises(FormatError, match=r"line \d+ \('f' record\): face 0 is not a quad: .* 3 corners"):
        TSpline.load(write(tmp_path, lines))


@pytest.mark.parametrize("value", [b"-0.5", b"nan", b"inf", b"half"])
def test_bad_knot_interval(simple_lines, tmp_path, value):
    lines, n = edit(simple_lines, b"e 0 0.5", b"e 0 " + value)
    with pytest.raises(FormatError, match=rf"line {n} \('e' record\): knot interval"):
        TSpline.load(write(tmp_path, lines))


def test_intervals_that_do_not_add_up(simple_lines, tmp_path):
    lines, _ = edit(simple_lines, b"e 9 1", b"e 9 0.75")  # the top edge of face 2 no longer matches its bottom
    with pytest.raises(FormatError, match=r"line \d+ \('f' record\): the knot intervals of face 2 do not close"):
        TSpline.load(write(tmp_path, lines))


def test_grip_map_not_covering_the_grips(simple_lines, tmp_path):
    k = next(i for i, x in enumerate(simple_lines) if x.startswith(b"0m gv 0"))
    with pytest.raises(FormatError, match=r"grip map .* 22 grips but there are 23"):
        TSpline.load(write(tmp_path, simple_lines[:k] + simple_lines[k + 1:]))
    lines, n = edit(simple_lines, b"0m gv 0", b"0m gv 3")  # grip 1 mapped to vertex 3; cg 0 lists it
    with pytest.raises(FormatError, match=r"\('0m' record\): grip 1 is mapped to vertex 3 by the grip map, not 0"):
        TSpline.load(write(tmp_path, lines))
    lines, n = edit(simple_lines, b"0m cg 1 4", b"0m cg 1 4 1 0 0 0")  # cg without its grip
    with pytest.raises(FormatError, match=rf"line {n} \('0m' record\): dimensions \[1, 0, 0, 0\] need 1 grips"):
        TSpline.load(write(tmp_path, lines))


def test_binary_and_foreign_files(tmp_path):
    blob = bytes(range(256)) * 8
    for suffix in (".tsm", ".json", ".ctsm"):
        path = tmp_path / f"blob{suffix}"
        path.write_bytes(blob)
        with pytest.raises(FormatError, match="binary"):
            TSpline.load(path)
    path = tmp_path / "latin.tsm"
    path.write_bytes(b"#TS0200\ndegree 3\nf 0 0 caf\xe9\n")
    with pytest.raises(FormatError, match=r"line 3: byte 0xe9 .* not ASCII"):
        TSpline.load(path)
    path = tmp_path / "latin.json"
    path.write_bytes(b'{"format": "cagd-tmesh", "note": "caf\xe9"}')
    with pytest.raises(FormatError, match="not UTF-8"):
        TSpline.load(path)
    path = tmp_path / "other.tsm"
    path.write_text("deg 1000000001 3\n")
    with pytest.raises(FormatError, match=r"line 1: expected the header '#TS0200'"):
        TSpline.load(path)
    with pytest.raises(FormatError, match="cannot read"):
        TSpline.load(tmp_path / "missing.tsm")


def test_huge_degrees_are_refused_at_once(simple_lines, tmp_path):
    lines, n = edit(simple_lines, b"degree 3", b"degree 1000000001")
    with pytest.raises(FormatError, match=rf"line {n} \('degree' record\): degree 1000000001 must be odd and "
                                          r"between 1 and 1000"):
        TSpline.load(write(tmp_path, lines))
    lines, n = edit(simple_lines, b"degree 3", b"degree 2")
    with pytest.raises(FormatError, match=rf"line {n} \('degree' record\): degree 2 must be odd"):
        TSpline.load(write(tmp_path, lines))
    path = tmp_path / "big.ctsm"
    path.write_text("deg 1000000001 3\nv 0 0 0\n")
    with pytest.raises(GeometryError, match=r"line 1: deg p"):
        TSpline.load(path)


def test_from_dict_degrees_and_indices():
    d = default_patch().to_dict()
    with pytest.raises(DegreeError, match=r"degree\[0\]"):
        TSpline.from_dict(dict(d, degree=[3.5, 3.9]))
    bad = json.loads(json.dumps(d))
    bad["vertices"][0][0] = 10 ** 30
    with pytest.raises(TopologyError, match=r"vertex 0 has index \[1000000000000000000000000000000, "):
        TSpline.from_dict(bad)
    bad["vertices"][0][0] = 2.5
    with pytest.raises(TopologyError, match="vertex 0 has a non-integer index"):
        TSpline.from_dict(bad)
    with pytest.raises(GeometryError, match="version 7"):
        TSpline.from_dict(dict(d, version=7))
    with pytest.raises(GeometryError, match="'tsm'"):
        TSpline.from_dict({"format": "cagd-tmesh", "version": 2})


def test_json_nesting_bomb(tmp_path):
    path = tmp_path / "bomb.json"
    path.write_text("[" * 100000 + "]" * 100000)
    with pytest.raises(FormatError, match="nested too deeply"):
        TSpline.load(path)


def test_weights_of_the_tsm_grips(simple_lines, tmp_path):
    lines, n = edit(simple_lines, b"0g 5 0 0 1", b"0g 5 0 0 0")
    with pytest.raises(FormatError, match=rf"line {n} \('0g' record\): grip 1 has weight 0"):
        TSpline.load(write(tmp_path, lines))
    lines, n = edit(simple_lines, b"0g 5 0 0 1", b"0g 5 0 nan 1")
    with pytest.raises(FormatError, match=rf"line {n} \('0g' record\): z is nan"):
        TSpline.load(write(tmp_path, lines))
    assert np.isfinite(TSpline.load(write(tmp_path, simple_lines)).control_points).all()


def mutations(lines, rng, count):
    """Random edits of a file's lines: delete, renumber, cut fields, duplicate, poison a number, truncate."""
    for _ in range(count):
        out = list(lines)
        for _ in range(int(rng.integers(1, 3))):
            if len(out) < 3:
                break
            k = int(rng.integers(1, len(out)))
            op = int(rng.integers(0, 6))
            toks = out[k].split(b" ")
            if op == 0:
                del out[k]
            elif op == 1 and len(toks) > 1:
                toks[int(rng.integers(1, len(toks)))] = str(int(rng.integers(-3, 60))).encode()
                out[k] = b" ".join(toks)
            elif op == 2 and len(toks) > 2:
                out[k] = b" ".join(toks[:int(rng.integers(1, len(toks)))])
            elif op == 3:
                out.insert(k, out[int(rng.integers(1, len(out)))])
            elif op == 4 and len(toks) > 1:
                bad = [b"nan", b"inf", b"1e400", b"x", b"9" * 25][int(rng.integers(5))]
                toks[int(rng.integers(1, len(toks)))] = bad
                out[k] = b" ".join(toks)
            elif op == 5:
                out = out[:k]
        yield b"\n".join(out)


def test_mutated_files_give_cagd_errors_only(simple_lines):
    """3000 mutations of simple/mouse/face.tsm raised nothing but CagdError when this test was written (and
    found one IndexError: a file without '0g' records, now a FormatError); 60 of them run here."""
    from cagd_wb.core.tspline import general
    from cagd_wb.errors import CagdError
    rng = np.random.default_rng(2024)
    loaded = refused = 0
    for data in mutations(simple_lines, rng, 60):
        try:
            general.from_bytes(data, "mutated.tsm")
            loaded += 1
        except CagdError:
            refused += 1
    assert loaded + refused == 60 and refused > 0


@pytest.mark.parametrize("point", [(float("nan"), 0.5), (0.5, float("inf")), (-1.0, 0.5)])
def test_insert_into_a_tsm_model_outside_its_faces(simple_lines, tmp_path, point):
    from cagd_wb.errors import DomainError
    ts = TSpline.load(write(tmp_path, simple_lines))
    with pytest.raises(DomainError, match=r"inserted point \(" + str(point[0])[:3]):
        ts.insert([point])
