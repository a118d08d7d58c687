"""The layering rule of ARCHITECTURE.md: no module imports from a layer above its own."""

import ast
from pathlib import Path

import sailopt

PKG = Path(sailopt.__file__).parent
LAYERS = {  # lower number = lower layer
    "backend": 0, "errors": 0,
    "physics": 1,
    "problems": 2,
    "config": 3,
    "studies": 4,
    "reports": 5,
    "cli": 6, "__main__": 6, "__init__": 0, "bench": 6,
}


def _layer(module_path: Path) -> int:
    rel = module_path.relative_to(PKG)
    top = rel.parts[0].removesuffix(".py")
    return LAYERS[top]


def _imported_tops(tree: ast.AST, module_path: Path) -> set[str]:
    rel = module_path.relative_to(PKG)
    tops = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0 and node.module and node.module.startswith("sailopt"):
                parts = node.module.split(".")
                if len(parts) > 1:
                    tops.add(parts[1])
                else:
                    tops.update(a.name for a in node.names)
            elif node.level > 0:
                base = list(rel.parts[:-1])
                base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                target = base + (node.module.split(".") if node.module else [])
                if target:
                    tops.add(target[0])
                else:
                    tops.update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("sailopt."):
                    tops.add(a.name.split(".")[1])
    return tops


def test_every_module_belongs_to_a_layer():
    for path in PKG.rglob("*.py"):
        assert path.relative_to(PKG).parts[0].removesuffix(".py") in LAYERS, path


def test_no_upward_imports():
    violations = []
    for path in PKG.rglob("*.py"):
        own = _layer(path)
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for top in _imported_tops(tree, path):
            if top == "__version__":
                continue
            if top in LAYERS and LAYERS[top] > own:
                violations.append(f"{path.relative_to(PKG)} imports {top}")
    assert not violations, violations
