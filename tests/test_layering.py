"""The package's layers import downward only (ARCHITECTURE.md): the environment imports
nothing that flies in it; the GNC package nothing of a plant's dynamics but the state's
layout; the dynamics nothing of the mission."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "ramair"


def _imports(folder: Path) -> set[tuple[str, str]]:
    """(file, module) of every ramair import in `folder`'s files, at any depth of the code
    (an import inside a function is an import too)."""
    found = set()
    for path in folder.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                found.add((path.name, node.module))
            elif isinstance(node, ast.Import):
                found.update((path.name, a.name) for a in node.names)
    return {(f, m) for f, m in found if m.startswith("ramair")}


@pytest.mark.parametrize(
    "layer, above",
    [
        ("environment", ("aero", "steady", "dynamics", "inflation", "mission", "report", "cli")),
        ("dynamics", ("mission", "report", "cli")),
        ("mission/gnc", ("mission.flight", "mission.reduced", "mission.montecarlo", "report")),
    ],
)
def test_a_layer_imports_nothing_above_it(layer, above):
    upward = {
        (f, m) for f, m in _imports(SRC / layer) if any(m.startswith(f"ramair.{a}") for a in above)
    }
    assert not upward, upward
