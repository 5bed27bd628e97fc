"""The house rules of docs/architecture.md, checked on the source itself.

- imports go one way, down the layers listed below (a package may import itself);
- the core (everything below ``present``) imports neither ezdxf, click nor matplotlib;
- no module is over 600 lines and no function over 80 (the issue's "about": a little
  room above the aim of ~600 and ~80 is deliberately not given);
- imports sit at module top, except the few lazy loads named in :data:`LAZY`;
- every module that docs/architecture.md names exists.
"""
from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "dxfturn"

#: The layers, lowest first. A module may import from its own layer or below.
LAYERS = [
    {"units", "values", "errors", "model", "resources", "parallel", "digest", "collector", "remember"},
    {"geom"}, {"motion"}, {"rules"}, {"checks"}, {"fillets"}, {"analysis"},
    {"present"}, {"io"}, {"pipeline"}, {"regress"}, {"cli"},
]
LEVEL = {name: i for i, layer in enumerate(LAYERS) for name in layer}
CORE = LEVEL["analysis"]

#: What may be imported inside a function: heavy or optional adapters loaded on use
#: (dask: only ``dxfturn study`` runs on it, an optional dependency, the ``study`` extra).
LAZY = ("dxfturn.pipeline", "dxfturn.io.compat", "matplotlib", "ezdxf", "dask")

MAX_MODULE_LINES, MAX_FUNCTION_LINES = 600, 80


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(ROOT).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        yield ".".join(parts), path, ast.parse(path.read_text(encoding="utf-8"))


def _level(module: str) -> int | None:
    parts = module.split(".")
    return LEVEL.get(parts[1]) if len(parts) > 1 and parts[0] == "dxfturn" else None


def _imports(tree, annotations=True):
    """(line, module imported, inside a function?) for every import of the tree;
    without ``annotations``, those under ``if TYPE_CHECKING:`` (never run) left out."""
    def visit(node, inner):
        for child in ast.iter_child_nodes(node):
            if not annotations and isinstance(child, ast.If) and ast.unparse(child.test) == "TYPE_CHECKING":
                continue
            nested = inner or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                for a in child.names:
                    yield child.lineno, a.name, inner
            elif isinstance(child, ast.ImportFrom) and child.module == "dxfturn":
                for a in child.names:       # from dxfturn import pipeline
                    yield child.lineno, f"dxfturn.{a.name}", inner
            elif isinstance(child, ast.ImportFrom) and child.level == 0 and child.module:
                yield child.lineno, child.module, inner
            yield from visit(child, nested)
    yield from visit(tree, False)


MODULES = list(_modules())


def test_every_module_has_a_layer():
    unknown = [m for m, _, _ in MODULES if m != "dxfturn" and _level(m) is None]
    assert not unknown, f"put these in a layer of tests/test_architecture.py and docs/architecture.md: {unknown}"


def test_imports_go_one_way():
    back = []
    for module, _, tree in MODULES:
        mine = _level(module)
        # annotation-only imports (under TYPE_CHECKING) may name any layer: they never run
        for line, target, _ in _imports(tree, annotations=False):
            theirs = _level(target)
            if mine is not None and theirs is not None and theirs > mine:
                back.append(f"{module}:{line} imports {target}")
    assert not back, "imports up the layers:\n" + "\n".join(back)


def test_the_core_knows_no_dxf_click_or_matplotlib():
    found = [f"{module}:{line} imports {target}" for module, _, tree in MODULES
             if (_level(module) or 0) <= CORE and module != "dxfturn"
             for line, target, _ in _imports(tree) if target.split(".")[0] in ("ezdxf", "click", "matplotlib")]
    assert not found, "\n".join(found)


def test_no_import_inside_a_function_but_the_lazy_ones():
    found = [f"{module}:{line} imports {target}" for module, _, tree in MODULES
             for line, target, inner in _imports(tree) if inner and not target.startswith(LAZY)]
    assert not found, "move these imports to the module top:\n" + "\n".join(found)


def test_modules_and_functions_stay_small():
    long_modules = [f"{m} ({n} lines)" for m, path, _ in MODULES
                    if (n := len(path.read_text(encoding="utf-8").splitlines())) > MAX_MODULE_LINES]
    long_functions = [f"{m}.{node.name} ({node.end_lineno - node.lineno + 1} lines)" for m, _, tree in MODULES
                      for node in ast.walk(tree) if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
                      and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES]
    assert not long_modules and not long_functions, f"split: {long_modules + long_functions}"


def test_the_architecture_page_names_real_modules():
    page = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    named = set(re.findall(r"`(dxfturn/[\w/]+(?:\.py|/))`", page))
    assert len(named) > 20, "the page names the modules as `dxfturn/...py`"
    missing = sorted(n for n in named if not (ROOT / n).exists())
    assert not missing, f"docs/architecture.md names modules that do not exist: {missing}"
    for module, path, _ in MODULES:
        if module.count(".") == 1 and path.name == "__init__.py":
            assert f"`dxfturn/{module.split('.')[1]}/`" in page, f"docs/architecture.md does not name {module}"


@pytest.mark.parametrize("name, heavy", [("dxfturn", ("ezdxf", "matplotlib", "shapely", "dxfturn.pipeline", "dask")),
                                         ("dxfturn.cli", ("ezdxf", "matplotlib", "dxfturn.pipeline", "dask"))])
def test_importing_stays_light(name, heavy):
    """``import dxfturn`` loads nothing heavy until ``dxfturn.run`` is used; the command
    line loads the core (its choice lists are the core's constants) but no adapter."""
    code = f"import sys, {name}; print(sorted(m for m in {heavy!r} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]", f"import {name} loads {out.stdout.strip()}"
