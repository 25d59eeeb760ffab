"""Does a document saved by one FreeCAD restore in another? (0.20 -> 1.0 and 1.0 -> 0.20)

Run by ``tests/freecad1/run.sh`` (it is not a ``test_*`` file, so ``pytest tests`` does not collect it)::

    CAGD_RESTORE_DOC=doc.FCStd [CAGD_SAVE_DOC=out.FCStd] python3 -m pytest tests/freecad1/restore_check.py

``doc.FCStd`` and its manifest ``doc.json`` come from ``cagd_fc1_fixture.py save`` in the other FreeCAD.
Checked for every object of the manifest: it exists with the same type; a FeaturePython proxy comes back
as the same class with the same JSON state; every plain property has the same value; the shape as restored
and the shape after a forced recompute in this FreeCAD match the saving FreeCAD's (type, sub-shape counts,
volume, area, length, bounding box, vertex coordinates), and nothing is marked invalid. The document's
Python values are JSON, never pickles. With ``CAGD_SAVE_DOC``, this FreeCAD saves the fixture document too,
for the other direction.
"""
import base64
import json
import math
import os
import sys
import zipfile

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)  # the fixture proxy's module, imported by FreeCAD on restore

DOC = os.environ.get("CAGD_RESTORE_DOC", "")
SAVE = os.environ.get("CAGD_SAVE_DOC", "")
if not DOC:
    pytest.skip("run by tests/freecad1/run.sh with CAGD_RESTORE_DOC=<document saved by the other FreeCAD>",
                allow_module_level=True)

import cagd_fc1_fixture as fixture  # noqa: E402  (imports FreeCAD, then Part)

FreeCAD, Part = fixture.FreeCAD, fixture.Part

with open(os.path.splitext(DOC)[0] + ".json") as _fh:
    MANIFEST = json.load(_fh)
OBJECTS = MANIFEST["objects"]

# Property names that FreeCAD 1.0 renamed; restoring an older document migrates the value to the new name
# (and a 0.20 restoring a 1.0 document reads the old name from the new one only if it knows it: see docs).
RENAMED = {"Support": "AttachmentSupport", "AttachmentSupport": "Support"}

# Shape numbers: the restored shape is the saved BRep (up to the 17 digits it is written with); the
# recomputed one is rebuilt by this FreeCAD's OCC, whose mass-property integration may differ in the last
# bits. Lengths scale with the part's size.
REL = 1e-9


def close(a, b, scale):
    return math.isclose(a, b, rel_tol=REL, abs_tol=REL * scale)


def compare_values(a, b, path="value"):
    """Differences between two JSON values (floats compared to 1e-12 relative), as text lines."""
    if isinstance(a, float) or isinstance(b, float):
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
            return [] if math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12) else [f"{path}: {a!r} != {b!r}"]
        return [f"{path}: {a!r} != {b!r}"]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} items != {len(b)} items"]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += compare_values(x, y, f"{path}[{i}]")
        return out
    if isinstance(a, dict) and isinstance(b, dict):
        out = [f"{path}: key {k!r} only on one side" for k in sorted(set(a) ^ set(b))]
        for k in sorted(set(a) & set(b)):
            out += compare_values(a[k], b[k], f"{path}.{k}")
        return out
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]


def compare_shapes(expected, actual, what):
    if expected is None or actual is None:
        return [] if expected is actual else [f"{what}: shape {expected and 'present'} vs {actual and 'present'}"]
    out = []
    for key in ("type", "counts", "valid"):
        if expected[key] != actual[key]:
            out.append(f"{what}: {key} {expected[key]!r} != {actual[key]!r}")
    bb = expected["bbox"]
    scale = max(1.0, *(abs(x) for x in bb))
    for key in ("volume", "area", "length"):
        if not close(expected[key], actual[key], scale ** {"volume": 3, "area": 2, "length": 1}[key]):
            out.append(f"{what}: {key} {expected[key]!r} != {actual[key]!r}")
    for i, (x, y) in enumerate(zip(bb, actual["bbox"])):
        if not close(x, y, scale):
            out.append(f"{what}: bounding box[{i}] {x!r} != {y!r}")
    worst = vertex_distance(expected["vertices"], actual["vertices"])
    if worst > REL * scale:
        out.append(f"{what}: vertices moved by up to {worst:.3g}")
    return out


def vertex_distance(a, b):
    """Hausdorff distance of two vertex sets (sorting alone would pair the wrong vertices when two of them
    differ in the last bit of x)."""
    import numpy as np
    a, b = np.asarray(a, dtype=float).reshape(-1, 3), np.asarray(b, dtype=float).reshape(-1, 3)
    if len(a) == 0 or len(b) == 0:
        return 0.0 if len(a) == len(b) else math.inf
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


@pytest.fixture(scope="module")
def doc():
    document = FreeCAD.openDocument(DOC)
    restored = fixture.describe(document)
    yield document, restored
    FreeCAD.closeDocument(document.Name)


@pytest.fixture(scope="module")
def recomputed(doc):
    document, _ = doc
    for obj in document.Objects:
        obj.touch()
    document.recompute()
    return fixture.describe(document)


def test_manifest_was_written_by_another_version():
    # The point of the check: the saving and the restoring FreeCAD differ (0.20 <-> 1.0).
    assert MANIFEST["freecad"] != fixture.version_string(), (MANIFEST["freecad"], fixture.version_string())
    assert len(OBJECTS) >= 6


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_object_restores(doc, name):
    _, restored = doc
    want = OBJECTS[name]
    assert name in restored, f"{name} ({want['type']}) is missing after restore"
    got = restored[name]
    assert got["type"] == want["type"]
    assert got["proxy"] == want["proxy"], f"{name}: proxy {got['proxy']} (module not importable?)"
    if want["proxy"]:
        assert compare_values(want["state"], got["state"], "proxy state") == []
    problems = []
    for prop, spec in want["properties"].items():
        new = prop if prop in got["properties"] else RENAMED.get(prop)
        if new not in got["properties"]:
            known_here = fixture.static_properties(want["type"]) or set()
            if spec.get("static") and prop not in known_here and new not in known_here:
                continue  # a built-in property this FreeCAD does not have (1.0's AttacherEngine in 0.20)
            problems.append(f"property {prop} is gone")
            continue
        if got["properties"][new]["type"] != spec["type"]:
            problems.append(f"property {prop}: type {spec['type']} -> {got['properties'][new]['type']}")
        problems += compare_values(spec["value"], got["properties"][new]["value"], prop)
    problems += compare_shapes(want["shape"], got["shape"], "restored shape")
    assert problems == [], f"{name}: " + "; ".join(problems)


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_object_recomputes(recomputed, name):
    got = recomputed[name]
    assert not got["invalid"], (f"{name} is marked invalid after recompute in FreeCAD {fixture.version_string()}: "
                                f"{got['status']}")
    problems = compare_shapes(OBJECTS[name]["shape"], got["shape"], "recomputed shape")
    assert problems == [], f"{name}: " + "; ".join(problems)


def python_values(path):
    """``(module, class, decoded text)`` of every PropertyPythonObject value in the document's XML files."""
    import xml.etree.ElementTree as ET
    out = []
    with zipfile.ZipFile(path) as z:
        for member in z.namelist():
            if not member.endswith(".xml"):
                continue
            for el in ET.fromstring(z.read(member)).iter("Python"):
                raw = el.get("value", "")
                text = base64.b64decode(raw).decode("utf-8") if el.get("encoded") == "yes" else raw
                out.append((el.get("module"), el.get("class"), text))
    return out


def test_document_holds_json_not_pickles():
    values = python_values(DOC)
    proxies = [n for n, o in OBJECTS.items() if o["proxy"]]
    assert len(values) >= len(proxies) > 0
    for module, cls, text in values:
        json.loads(text)  # a pickle is not JSON: this raises


@pytest.mark.skipif(not SAVE, reason="CAGD_SAVE_DOC not set")
def test_save_for_the_other_version():
    manifest = fixture.save(SAVE)
    assert manifest["freecad"] == fixture.version_string()
    assert not [n for n, o in manifest["objects"].items() if o["invalid"]]
    values = python_values(SAVE)
    assert values and all(json.loads(text) is not None for _, _, text in values)
