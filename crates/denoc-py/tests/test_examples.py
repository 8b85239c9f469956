"""The examples of the repository run: the design sweep on a process pool, the notebook."""

import importlib.util
import sys
import time

import pytest

from conftest import REPO

EXAMPLES = REPO / "examples"


def _module(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # the worker processes import it by name
    spec.loader.exec_module(module)
    return module


def test_the_sweep_on_a_process_pool_equals_the_serial_evaluation():
    sweep = _module("sweep")
    import denoc

    parallel = sweep.sweep([0.3, 0.7], [0.0, 0.2], workers=2)
    arm = denoc.load("saha2006-fig3-symbolic")
    serial = [sweep.evaluate(arm, a2, d3x) for a2 in (0.3, 0.7) for d3x in (0.0, 0.2)]
    assert parallel == serial
    # d3x = 0 leaves only i11 varying (the paper's point); any offset makes i22 and i32 vary too
    assert [r["varying"] for r in parallel] == [1, 3, 1, 3]
    assert all(r["feasible"] and r["added_mass"] > 0 for r in parallel)


def test_the_fig3_notebook_runs():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    notebook = nbformat.read(EXAMPLES / "fig3.ipynb", as_version=4)
    start = time.perf_counter()
    nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(REPO)}}).execute()
    seconds = time.perf_counter() - start
    print(f"examples/fig3.ipynb ran in {seconds:.1f} s")
    outputs = [o for c in notebook.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    html = [o["data"]["text/html"] for o in outputs if o.output_type == "execute_result" and "text/html" in o.get("data", {})]
    assert len(html) >= 3 and all("<table" in h for h in html), "analysis, design and simulation render as tables"
    assert any(o.output_type == "display_data" and "image/png" in o.get("data", {}) for o in outputs), "the plot"
