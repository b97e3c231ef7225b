"""Mutation testing of the modules the guidance's accuracy rests on: each mutant (one
operator or constant changed) is written into a copy of the source tree and the module's
tests are run against it; a mutant the tests fail on is killed. Prints the kill rate per
module and every survivor (line, what was changed).

    python benchmarks/mutation.py [MODULE ...] [--workers 2]

The copy has a numba cache of its own, warmed once: a mutant recompiles only its own
module and what imports it (`ramair.compiled.depends_on`). Operators: + −, × ÷, the
comparisons (< ≤ > ≥, == ≠), and/or, a unary minus dropped, `if c` → `if not c`, and
numbers (0 → 1, an integer +1, a float ×2).
"""

from __future__ import annotations

import argparse
import ast
import copy
import os
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: module file (under src/) → the tests that answer for it.
TARGETS = {
    "ramair/mission/dispersion.py": [
        "tests/mission/test_montecarlo.py",
        "-k",
        "dispersion or draw",
    ],
    "ramair/mission/gnc/estimator.py": ["tests/mission/test_navigation.py"],
    "ramair/mission/gnc/control.py": [
        "tests/mission/test_control.py",
        "tests/mission/test_laws.py",
        "tests/mission/test_guided.py",
        "-k",
        "control or laws or integral or rate_loop or spiral or homing or course",
    ],
    "ramair/mission/gnc/laws/phased.py": ["tests/mission/test_laws.py"],
    "ramair/mission/gnc/laws/homing.py": ["tests/mission/test_laws.py", "-k", "homing or registry"],
    "ramair/mission/gnc/laws/course.py": ["tests/mission/test_laws.py", "-k", "course or registry"],
}
TIMEOUT = 600  # s a mutant: longer is counted killed (a hang is noticed)

SWAPS = {
    ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
    ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt,
    ast.Eq: ast.NotEq, ast.NotEq: ast.Eq, ast.And: ast.Or, ast.Or: ast.And,
}  # fmt: skip


def _sites(tree: ast.AST):
    """(node, kind) of every place a mutant can be made, in the functions' bodies."""
    for fn in ast.walk(tree):
        if not isinstance(fn, ast.FunctionDef):
            continue
        body = fn.body[1:] if ast.get_docstring(fn) else fn.body
        for stmt in body:
            for node in ast.walk(stmt):
                if isinstance(node, ast.BinOp) and type(node.op) in SWAPS:
                    yield node, "op"
                elif isinstance(node, ast.BoolOp) and type(node.op) in SWAPS:
                    yield node, "op"
                elif isinstance(node, ast.Compare) and type(node.ops[0]) in SWAPS:
                    yield node, "cmp"
                elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
                    yield node, "neg"
                elif isinstance(node, ast.If):
                    yield node, "if"
                elif (
                    isinstance(node, ast.Constant)
                    and isinstance(node.value, int | float)
                    and not isinstance(node.value, bool)
                ):
                    yield node, "num"


def mutants(source: str):
    """(line, description, mutated source) of every mutant of a module."""
    tree = ast.parse(source)
    count = sum(1 for _ in _sites(tree))
    for k in range(count):
        mutated = copy.deepcopy(tree)
        node, kind = list(_sites(mutated))[k]
        before = ast.unparse(node).splitlines()[0][:60]
        if kind == "op":
            node.op = SWAPS[type(node.op)]()
        elif kind == "cmp":
            node.ops[0] = SWAPS[type(node.ops[0])]()
        elif kind == "neg":
            parent = next(
                p for p in ast.walk(mutated) for c in ast.iter_child_nodes(p) if c is node
            )
            for field, value in ast.iter_fields(parent):
                if value is node:
                    setattr(parent, field, node.operand)
                elif isinstance(value, list):
                    setattr(parent, field, [node.operand if v is node else v for v in value])
        elif kind == "if":
            node.test = ast.UnaryOp(ast.Not(), node.test)
        else:
            v = node.value
            node.value = 1 if v == 0 and isinstance(v, int) else (
                1.0 if v == 0 else (v + 1 if isinstance(v, int) else 2.0 * v)
            )  # fmt: skip
        after = ast.unparse(node).splitlines()[0][:60] if kind != "neg" else before[1:]
        yield node.lineno, f"{before} → {after}", ast.unparse(ast.fix_missing_locations(mutated))


def _run(tree: Path, cache: Path, tests: list[str]) -> bool:
    """Whether the tests pass against the source tree `tree` (its src/ and tests/)."""
    env = {
        **os.environ,
        "PYTHONPATH": f"{tree / 'src'}{os.pathsep}{tree}",
        "NUMBA_CACHE_DIR": str(cache),
    }
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
    try:
        done = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return False
    return done.returncode == 0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("modules", nargs="*", default=list(TARGETS))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--sample", type=int, default=0, help="at most this many mutants a module, evenly spaced"
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        trees = []
        skip = shutil.ignore_patterns("*.nb?", "__pycache__")
        for w in range(args.workers):  # a copy of the project each: its tests, its sources
            tree = Path(folder) / f"tree{w}"
            for part in ("src", "tests"):
                shutil.copytree(ROOT / part, tree / part, ignore=skip)
            (tree / "examples").symlink_to(ROOT / "examples")
            shutil.copy(ROOT / "pyproject.toml", tree / "pyproject.toml")
            trees.append((tree, Path(folder) / f"cache{w}"))
        for module in args.modules:
            tests = TARGETS[module]
            source = (trees[0][0] / "src" / module).read_text()
            for tree, cache in trees:  # warm each copy's cache; the tests must pass unmutated
                if not _run(tree, cache, tests):
                    raise SystemExit(f"{module}: its tests fail unmutated")
            todo = list(mutants(source))
            if args.sample and len(todo) > args.sample:  # evenly spaced, the same every run
                todo = [todo[round(k * len(todo) / args.sample)] for k in range(args.sample)]
            free = list(trees)

            def judge(item, free=free, module=module, tests=tests, source=source):
                line, what, text = item
                tree, cache = free.pop()
                path = tree / "src" / module
                try:
                    path.write_text(text)
                    return line, what, not _run(tree, cache, tests)
                finally:
                    path.write_text(source)
                    free.append((tree, cache))

            with ThreadPoolExecutor(args.workers) as pool:
                results = list(pool.map(judge, todo))
            killed = sum(1 for *_, k in results if k)
            print(f"{module}: {killed} of {len(results)} mutants killed "
                  f"({killed / max(len(results), 1):.0%})", flush=True)  # fmt: skip
            for line, what, k in results:
                if not k:
                    print(f"  survived: line {line}: {what}", flush=True)


if __name__ == "__main__":
    main()
