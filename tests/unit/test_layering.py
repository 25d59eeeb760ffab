"""The layer rules of docs/architecture.md, checked on the source text (``ast``, nothing is imported).

- ``cagd_wb/core`` is pure numpy: it never imports ``cagd_wb.occ``, ``features``, ``gui`` or ``checks``, nor
  FreeCAD, FreeCADGui, Part, Qt (PySide, PySide2/6, PyQt, shiboken) or pivy, at module level or inside a function.
- Product code never imports ``cagd_wb.checks``: only the checks themselves and the command line
  (``cagd_wb/__main__.py``, ``cagd_wb/selftest.py``) do.
- No ``_private`` name crosses modules: ``from m import _name`` and ``m._name`` on an imported module ``m`` are
  refused unless ``m`` is the importing module itself. A name that other modules need is public, in a module
  documented as a low-level API.
- Size: no module of ``cagd_wb/core`` over 700 lines, no function of ``cagd_wb/`` over 80 lines unless a comment
  ``# long: <reason>`` sits on its ``def`` line (or on a line of its signature).

Only ``cagd_wb/`` is scanned: tests may import the privates of the module they test. Every failure lists
``file:line``.
"""
import ast
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "cagd_wb"

CORE_FORBIDDEN_PACKAGES = ("cagd_wb.occ", "cagd_wb.features", "cagd_wb.gui", "cagd_wb.checks")
CORE_FORBIDDEN_TOP = {"FreeCAD", "FreeCADGui", "Part", "PySide", "PySide2", "PySide6", "PyQt5", "PyQt6",
                      "shiboken2", "shiboken6", "pivy"}
#: Modules (besides cagd_wb.checks.*) that may import the checks: the command line.
CHECKS_IMPORTERS = {"cagd_wb.__main__", "cagd_wb.selftest"}
MAX_CORE_MODULE_LINES = 700
MAX_FUNCTION_LINES = 80
LONG_MARK = re.compile(r"#\s*long:\s*\S")


def source_files():
    return sorted(PACKAGE.rglob("*.py"))


def module_name(path):
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def is_package(path):
    return path.name == "__init__.py"


def resolve(module, node, package):
    """The absolute module name of an ``ImportFrom`` node (relative imports resolved)."""
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if not package:
        base = base[:-1]
    if node.level > 1:
        base = base[:-(node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def module_exists(name):
    """Whether ``name`` (``cagd_wb.x.y``) is a module or package of the checkout."""
    rel = pathlib.Path(*name.split("."))
    return (ROOT / rel.with_suffix(".py")).is_file() or (ROOT / rel / "__init__.py").is_file()


def imports(path):
    """``[(line, imported module, [names])]`` of every import in ``path``, at any depth (lazy ones too).

    ``importlib.import_module("x")`` and ``__import__("x")`` with a constant name count as imports of ``x``."""
    module, package = module_name(path), is_package(path)
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom):
            out.append((node.lineno, resolve(module, node, package), [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            out.extend((node.lineno, a.name, []) for a in node.names)
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant):
            fn = node.func
            name = fn.attr if isinstance(fn, ast.Attribute) else getattr(fn, "id", "")
            if name in ("import_module", "__import__") and isinstance(node.args[0].value, str):
                out.append((node.lineno, node.args[0].value, []))
    return out


def where(path, line):
    return f"{path.relative_to(ROOT)}:{line}"


def core_violations():
    out = []
    for path in source_files():
        if not module_name(path).startswith("cagd_wb.core"):
            continue
        for line, target, names in imports(path):
            full = [target] + [f"{target}.{n}" for n in names]
            if any(t == p or t.startswith(p + ".") for t in full for p in CORE_FORBIDDEN_PACKAGES) \
                    or target.split(".")[0] in CORE_FORBIDDEN_TOP:
                out.append(f"{where(path, line)} core imports {target}{' (' + ', '.join(names) + ')' if names else ''}")
    return out


def checks_violations():
    out = []
    for path in source_files():
        module = module_name(path)
        if module == "cagd_wb.checks" or module.startswith("cagd_wb.checks.") or module in CHECKS_IMPORTERS:
            continue
        for line, target, names in imports(path):
            full = [target] + [f"{target}.{n}" for n in names]
            if any(t == "cagd_wb.checks" or t.startswith("cagd_wb.checks.") for t in full):
                out.append(f"{where(path, line)} product code imports {target}")
    return out


def module_aliases(tree, module, package):
    """``{local name: module}`` for the names bound to cagd_wb modules by imports anywhere in ``tree``."""
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("cagd_wb") and a.asname:
                    aliases[a.asname] = a.name
        elif isinstance(node, ast.ImportFrom):
            base = resolve(module, node, package)
            for a in node.names:
                if base.startswith("cagd_wb") and module_exists(f"{base}.{a.name}"):
                    aliases[a.asname or a.name] = f"{base}.{a.name}"
    return aliases


def private(name):
    return name.startswith("_") and not name.startswith("__")


def private_violations():
    out = []
    for path in source_files():
        module, package = module_name(path), is_package(path)
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                target = resolve(module, node, package)
                for a in node.names:
                    if private(a.name) and target != module and not module_exists(f"{target}.{a.name}"):
                        out.append(f"{where(path, node.lineno)} imports the private {target}.{a.name}")
        aliases = module_aliases(tree, module, package)
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and private(node.attr) and isinstance(node.value, ast.Name):
                target = aliases.get(node.value.id)
                if target and target != module:
                    out.append(f"{where(path, node.lineno)} uses the private {target}.{node.attr}")
    return out


def long_functions():
    out = []
    for path in source_files():
        lines = path.read_text().splitlines()
        for node in ast.walk(ast.parse("\n".join(lines), str(path))):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            length = node.end_lineno - node.lineno + 1
            signature = lines[node.lineno - 1:max(node.lineno, node.body[0].lineno - 1)]
            if length > MAX_FUNCTION_LINES and not any(LONG_MARK.search(s) for s in signature):
                out.append(f"{where(path, node.lineno)} {node.name}() has {length} lines "
                           f"(> {MAX_FUNCTION_LINES}, and no '# long: <reason>' on its def line)")
    return out


def long_core_modules():
    out = []
    for path in source_files():
        if module_name(path).startswith("cagd_wb.core"):
            count = len(path.read_text().splitlines())
            if count > MAX_CORE_MODULE_LINES:
                out.append(f"{where(path, 1)} has {count} lines (> {MAX_CORE_MODULE_LINES})")
    return out


def report(found):
    return "\n" + "\n".join(found)


def test_the_scan_sees_every_layer():
    """The rules below would pass vacuously if the scan found nothing: it must see core, checks and the CLI."""
    names = {module_name(p) for p in source_files()}
    assert {"cagd_wb.core.bezier", "cagd_wb.checks", "cagd_wb.__main__", "cagd_wb.selftest"} <= names
    assert any(t.startswith("cagd_wb.checks") for _, t, _ in imports(PACKAGE / "__main__.py"))


def test_core_imports_no_outer_layer():
    found = core_violations()
    assert not found, report(found)


def test_product_code_does_not_import_checks():
    found = checks_violations()
    assert not found, report(found)


def test_no_private_name_crosses_modules():
    found = private_violations()
    assert not found, report(found)


def test_core_modules_are_short():
    found = long_core_modules()
    assert not found, report(found)


def test_functions_are_short():
    found = long_functions()
    assert not found, report(found)
