"""denoc.analyze through Python: classes as the CLI finds them, to_sympy equal to the GIM,
errors, pickling and the Jupyter tables."""

import functools
import json
import pickle
import subprocess

import numpy as np
import pytest

import denoc
from conftest import REPO, rel_dev

CLI = REPO / "target" / "debug" / "denoc"
MODELS = denoc.bundled_models()
SYMBOLIC_MODELS = ["saha2006-fig3-symbolic", "planar-2r", "planar-3r", "puma560", "scara", "stanford"]
# the paper's geometry of Fig. 3 (crates/denoc/models/saha2006-fig3-symbolic.toml notes)
PAPER = {n: 0.0 for n in ["a1", "d2y", "d2z", "d3y", "d3z", "I2xy", "I2xz", "I2yz", "I3xy", "I3xz", "I3yz"]}


def cli(*args):
    """The CLI's stdout for `denoc ARGS` (the debug binary of this tree)."""
    if not CLI.exists():
        subprocess.run(["cargo", "build", "-q", "-p", "denoc-cli"], cwd=REPO, check=True)
    run = subprocess.run([str(CLI), *args], cwd=REPO, capture_output=True, text=True, check=True)
    return run.stdout


@functools.lru_cache(maxsize=None)
def analysis(model, symbolic=False):
    return denoc.analyze(model, symbolic=symbolic)


@functools.lru_cache(maxsize=None)
def cli_json(model, symbolic=False):
    return json.loads(cli("analyze", model, "--json", *(["--symbolic"] if symbolic else [])))


def classes(d):
    return [(e["row"], e["col"], e["class"], e["depends_on"]) for e in d["elements"]]


def test_fig3_paper_geometry_decouples_joint_1_and_makes_i33_constant():
    a = denoc.analyze(denoc.load("saha2006-fig3-symbolic"), symbolic=True, set=PAPER)
    assert a.symbolic and a.dof == 3
    assert a.element(2, 1).kind == "zero" and a.element(3, 1).kind == "zero"
    assert a.element(1, 2).kind == "zero"  # the upper triangle is the lower one
    assert a.element(3, 3).kind == "constant" and a.element(3, 3).joints == []
    i32 = a.element(3, 2)
    assert (i32.row, i32.col, i32.kind, i32.joints) == (3, 2, "varying", [3])
    assert i32.conditions == ["d3x = 0"]
    assert "a1" not in a.parameters and "a2" in a.parameters and a.symbols["a1"] == 0.0


def test_fig3_symbolic_i32_conditions_in_the_model_symbols():
    a = denoc.analyze(denoc.load("saha2006-fig3-symbolic"), symbolic=True)
    i32 = a.element(3, 2)
    assert i32.kind == "varying" and i32.joints == [3]
    assert i32.conditions == ["d3x = 0", "d3y = 0"]
    assert i32.constant.text == "d3x = 0 and d3y = 0 (a2, m3 ≠ 0)"
    assert i32.constant.possible and i32.constant.assumed_nonzero == ["a2", "m3"]
    assert "d_{3x}" in i32.constant.latex and i32.latex and "C3" in i32.expression
    targets = [c.target for c in a.conditions]
    assert "i32 constant" in targets and targets[-3:] == ["constant GIM", "constant diagonal GIM", "zero gravity"]
    assert a.gim_conditions["constant_diagonal"].possible is False


def test_numeric_fig3_zero_elements_and_amplitude():
    a = analysis("saha2006-fig3")
    assert not a.symbolic
    assert [a.element(2, 1).kind, a.element(3, 1).kind] == ["zero", "zero"]
    i22 = a.element(2, 2)
    assert i22.kind == "varying" and i22.joints == [3] and i22.amplitude == pytest.approx(0.16116, rel=1e-5)
    assert a.element(3, 3).amplitude == 0.0 and a.element(3, 3).latex is None


@pytest.mark.parametrize("model", MODELS)
def test_numeric_classes_equal_the_cli_json(model):
    got, want = analysis(model).to_dict(), cli_json(model)
    assert classes(got) == classes(want)
    assert [e["conditions"] for e in got["elements"]] == [e["conditions"] for e in want["elements"]]
    assert [(e.row, e.col, e.kind, e.joints) for e in analysis(model).elements] == classes(want)


@pytest.mark.parametrize("model", SYMBOLIC_MODELS)
def test_symbolic_to_dict_is_the_cli_json(model):
    assert analysis(model, True).to_dict() == cli_json(model, True)


def test_text_and_latex_are_the_cli_output():
    assert str(analysis("planar-2r")) == cli("analyze", "planar-2r")
    assert str(analysis("saha2006-fig3-symbolic", True)) == cli("analyze", "saha2006-fig3-symbolic", "--symbolic")
    assert analysis("planar-2r").to_latex() == cli("analyze", "planar-2r", "--latex")
    want = cli("analyze", "saha2006-fig3-symbolic", "--symbolic", "--latex")
    assert analysis("saha2006-fig3-symbolic", True).to_latex() == want


def test_a_loaded_robot_without_symbols_gets_the_cli_classes():
    a = denoc.analyze(denoc.load("puma560"), symbolic=True)
    assert classes(a.to_dict()) == classes(cli_json("puma560", True))
    assert len(a.parameters) == 60 and a.symbols["m2"] == pytest.approx(denoc.load("puma560").masses[1])


def gim_of_sympy(a):
    """A function of q: every element's to_sympy() at the model's symbol values."""
    import sympy as sp

    names = [k for k, v in a.symbols.items() if v is not None]
    args = [sp.Symbol(k) for k in names] + [sp.Symbol(f"q{k + 1}") for k in range(a.dof)]
    values = [a.symbols[k] for k in names]
    fs = [(e.row - 1, e.col - 1, sp.lambdify(args, e.to_sympy(), "math")) for e in a.elements]

    def gim(q):
        out = np.zeros((a.dof, a.dof))
        for r, c, f in fs:
            out[r, c] = out[c, r] = f(*values, *q)
        return out

    return gim


@pytest.mark.parametrize(
    "robot,symbolic",
    [("saha2006-fig3-symbolic", True), ("planar-2r", True), ("puma560", True), ("ur5", False), ("scara", False)],
)
def test_to_sympy_equals_the_gim_at_random_states(robot, symbolic, rng):
    pytest.importorskip("sympy")
    arm = denoc.load(robot)
    a = denoc.analyze(arm if robot.startswith("saha") else robot, symbolic=symbolic)
    lo, hi = np.nan_to_num(arm.limits["lower"], neginf=-np.pi), np.nan_to_num(arm.limits["upper"], posinf=np.pi)
    gim = gim_of_sympy(a)
    for _ in range(5):
        q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
        assert rel_dev(gim(q), arm.gim(q)) < 1e-9


def test_gravity_components_have_sympy_forms_too(rng):
    pytest.importorskip("sympy")
    import sympy as sp

    arm = denoc.load("planar-2r")
    a = analysis("planar-2r", True)
    q = rng.standard_normal(2)
    values = {sp.Symbol(k): v for k, v in a.symbols.items()}
    qs = sp.symbols("q1 q2")
    g = [float(e.to_sympy().subs(values).subs(dict(zip(qs, q)))) for e in a.gravity]
    assert rel_dev(g, arm.gravity(q)) < 1e-12
    assert [e.row for e in a.gravity] == [1, 2] and a.gravity[0].col is None


def test_numeric_analysis_of_ur5_and_panda():
    ur5 = analysis("ur5")
    assert ur5.dof == 6 and len(ur5.elements) == 21 and not ur5.coriolis_vanishes
    assert all(1 not in e.joints for e in ur5.elements)  # no element depends on joint 1
    assert ur5.element(6, 6).kind == "constant"
    panda = analysis("panda")
    assert panda.dof == 7 and len(panda.elements) == 28
    assert panda.element(7, 7).kind == "constant" and panda.element(7, 7).conditions == []
    bare = denoc.analyze(denoc.load("planar-3r"), conditions=False)
    assert all(e.conditions == [] for e in bare.elements)
    assert any(e.conditions for e in analysis("planar-3r").elements)
    varying = [e for e in panda.elements if e.kind == "varying"]
    assert varying and all(e.amplitude > 0 for e in varying)


def test_the_linear_system_of_planar_2r():
    s = analysis("planar-2r").linear_system()
    assert s["involved"] == ["h2x", "h2y"] and (s["rank"], s["nullity"]) == (2, 18)
    assert s["matrix"].shape == (len(s["rows"]), 20) and s["rhs"].shape == (len(s["rows"]),)
    assert np.abs(s["matrix"] @ s["null_space"]).max() < 1e-9
    assert np.abs(s["matrix"] @ s["values"]).max() > 0.1  # this arm's i11 varies
    assert len(s["parameters"]) == 20 and s["parameters"][10] == "m2"


def test_max_memory_accepts_sizes_and_refuses_bad_ones():
    assert denoc.analyze("planar-2r", symbolic=True, max_memory="512M").dof == 2
    assert denoc.analyze("planar-2r", symbolic=True, max_memory=1 << 30).dof == 2
    for bad in ["12X", "0", "-1G", "lots", -5, 0, 1.5, True]:
        with pytest.raises(denoc.OptionError) as e:
            denoc.analyze("planar-2r", symbolic=True, max_memory=bad)
        assert e.value.what == "max_memory"


def test_a_too_small_memory_limit_is_a_too_large_error():
    with pytest.raises(denoc.TooLargeError) as e:
        denoc.analyze("puma560", symbolic=True, max_memory="1M")
    assert e.value.limit == 1 << 20 and e.value.size > e.value.limit and e.value.unit == "bytes"


def test_unknown_symbols_and_out_of_range_elements():
    with pytest.raises(denoc.UnknownSymbolError) as e:
        denoc.analyze("saha2006-fig3-symbolic", symbolic=True, set={"zz9": 1.0})
    assert e.value.name == "zz9" and "a2" in e.value.known
    with pytest.raises(denoc.UnknownSymbolError):
        denoc.analyze(denoc.load("ur5"), set={"a1": 0.0})
    a = analysis("planar-2r")
    for row, col in [(3, 1), (1, 0), (0, 2)]:
        with pytest.raises(denoc.OutOfRangeError) as e:
            a.element(row, col)
        assert e.value.count == 2 and e.value.index in (row, col)


def test_set_values_reach_both_routes():
    a = denoc.analyze("saha2006-fig3-symbolic", set={"a1": 0.2})
    b = denoc.analyze(denoc.load("saha2006-fig3-symbolic", set={"a1": 0.2}))
    assert a.to_dict() == b.to_dict()
    assert a.to_dict() != analysis("saha2006-fig3-symbolic").to_dict()
    assert a.symbols["a1"] == 0.2


@pytest.mark.parametrize("robot", ["planar-2r", "robot"])
@pytest.mark.parametrize("symbolic", [False, True])
def test_pickle_runs_the_analysis_again(robot, symbolic):
    r = denoc.load("planar-3r") if robot == "robot" else robot
    a = denoc.analyze(r, symbolic=symbolic, max_memory="1G")
    b = pickle.loads(pickle.dumps(a))
    assert isinstance(b, denoc.Analysis) and b.to_dict() == a.to_dict() and str(b) == str(a)


def test_html_tables_escape_their_text():
    arm = denoc.load("planar-2r")
    odd = denoc.loads(arm.to_toml().replace('name = "planar-2r"', 'name = "a<b & c"', 1))
    a = denoc.analyze(odd, symbolic=True)
    page = a._repr_html_()
    assert page.count("<table>") == 1 and "a&lt;b &amp; c" in page and "a<b" not in page
    assert page.count("<tr>") == 1 + len(a.elements) and "varying" in page
    one = a.element(2, 1)._repr_html_()
    assert "<table>" in one and "i21" in one


def test_reprs_and_docstrings():
    a = analysis("saha2006-fig3-symbolic", True)
    assert repr(a).startswith("<denoc.Analysis 'saha2006-fig3-symbolic' (symbolic route")
    assert repr(a.element(3, 2)) == "<denoc.Element i32: varying in q3>"
    assert len(a) == 6
    for obj in [denoc.analyze, denoc.Analysis, denoc.Element, denoc.Analysis.element, denoc.Element.to_sympy]:
        assert obj.__doc__ and len(obj.__doc__) > 40, obj


def test_an_element_pickles_as_an_element_of_its_analysis():
    import pickle

    a = denoc.analyze(denoc.load("saha2006-fig3-symbolic"), symbolic=True)
    for e in (a.element(3, 2), a.elements[0], a.gravity[1]):
        back = pickle.loads(pickle.dumps(e))
        assert (back.row, back.col, back.kind, back.expression) == (e.row, e.col, e.kind, e.expression)
        assert back.conditions == e.conditions
