"""One table of tolerances: compiler.ir.check.TOLERANCES, and no other "sums to 1" test."""

import ast
import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from compiler.ir import check
from compiler.ir.check import TOLERANCES, off_one

ROOT = Path(__file__).resolve().parents[3]
CHECKER = ROOT / "compiler" / "ir" / "check.py"
#: Names a module would give its own tolerance on row or belief sums.
OWN_TOLERANCE = re.compile(
    r"(ROW|SUM|BELIEF|RENORMALI[SZ]E|CASSANDRA|STOCHASTIC)\w*_?(ATOL|TOL|TOLERANCE)$"
)


def sources():
    for package in ("compiler", "solver"):
        for path in sorted((ROOT / package).rglob("*.py")):
            if path != CHECKER:
                yield path


def is_one(node: ast.AST) -> bool:
    return isinstance(node, ast.Constant) and node.value in (1, 1.0) and node.value is not True


def sums_to_one_tests(tree: ast.AST) -> list[int]:
    """Lines of ``abs(x - 1) <op> tol`` (``np.abs`` too): a hand-written "sums to 1" test."""
    lines = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call) or len(node.args) != 1:
            continue
        name = (
            node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
        )
        arg = node.args[0]
        if name in ("abs", "fabs") and isinstance(arg, ast.BinOp) and isinstance(arg.op, ast.Sub):
            if is_one(arg.right) or is_one(arg.left):
                lines.append(node.lineno)
    return lines


def test_the_table_names_two_tolerances_and_is_frozen():
    assert dataclasses.asdict(TOLERANCES) == {"exact": 1e-9, "typed": 1e-5}
    with pytest.raises(dataclasses.FrozenInstanceError):
        TOLERANCES.exact = 1e-3  # type: ignore[misc]
    for name in ("exact", "typed"):
        assert f"\n{name} " in check.__doc__, f"the module docstring's table explains {name!r}"


def test_typed_in_benchmark_beliefs_pass_typed_but_not_exact():
    totals = np.array([1.000005, 1.000008, 0.99999946])  # 4x4.95, 4x5x2.95, TagAvoid
    assert not off_one(totals, TOLERANCES.typed).any()
    assert off_one(totals, TOLERANCES.exact).all()
    assert off_one(np.array([np.nan, np.inf]), TOLERANCES.typed).all()


def test_no_other_module_defines_a_row_or_belief_tolerance():
    found = []
    for path in sources():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in tree.body:
            targets = node.targets if isinstance(node, ast.Assign) else []
            if isinstance(node, ast.AnnAssign):
                targets = [node.target]
            for target in targets:
                if isinstance(target, ast.Name) and OWN_TOLERANCE.search(target.id):
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno} {target.id}")
    assert found == [], "use compiler.ir.check.TOLERANCES instead"


def test_no_other_module_tests_sums_to_one_by_itself():
    found = [
        f"{path.relative_to(ROOT)}:{line}"
        for path in sources()
        for line in sums_to_one_tests(ast.parse(path.read_text(encoding="utf-8")))
    ]
    assert found == [], "use compiler.ir.check.off_one"
