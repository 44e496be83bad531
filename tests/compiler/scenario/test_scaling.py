"""The generated scenarios of benchmarks/compile_scaling.py are valid, local models."""

import importlib.util

import yaml

from compiler.ir.check import check_model, errors
from compiler.pipeline import compile_text
from tests.conftest import PROJECT


def load_benchmark():
    spec = importlib.util.spec_from_file_location(
        "compile_scaling", PROJECT / "benchmarks" / "compile_scaling.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_generated_scenario_is_valid_and_local():
    bench = load_benchmark()
    model = compile_text(yaml.safe_dump(bench.factored_scenario(3)), "local3.yaml")
    assert (model.num_states, model.num_actions) == (1000, 7)
    assert errors(check_model(model)) == []
    # local dynamics: at most 4 successors per row (move x drift), whatever |S| is
    assert max(int(t.getnnz(axis=1).max()) for t in model.T) <= 4


def test_table_has_one_row_per_measurement(capsys):
    bench = load_benchmark()
    assert bench.main(["--sources", "factored", "--max-exponent", "2"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 3 and lines[2].startswith("| local, 2 vars x 10 values | 100 | 5 |")
