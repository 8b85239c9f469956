"""Models from Python: loading, properties, files, problems, errors and pickling."""

import concurrent.futures
import pickle

import numpy as np
import pytest

import denoc
from conftest import REPO, rel_dev

MODELS = REPO / "crates" / "denoc" / "models"

BRANCHING = """<robot name="fork">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="left"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="right"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jl" type="revolute"><parent link="l1"/><child link="left"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jr" type="revolute"><parent link="l1"/><child link="right"/><origin xyz="-0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_every_bundled_model_loads_by_name():
    names = denoc.bundled_models()
    assert {"ur5", "panda", "iiwa", "puma560", "saha2006-fig3"} <= set(names)
    for name in names:
        arm = denoc.load(name)
        assert arm.source == f"bundled:{name}"
        assert len(arm.joint_names) == arm.dof == len(arm) == len(arm.joint_types)
        assert arm.total_mass == pytest.approx(arm.masses.sum())


def test_a_path_and_its_text_give_the_same_arm(rng):
    q = rng.uniform(-1, 1, 6)
    by_name = denoc.load("ur5")
    by_path = denoc.load(MODELS / "ur5_robot.urdf")  # a pathlib.Path
    assert by_path.source == str(MODELS / "ur5_robot.urdf")
    by_text = denoc.loads((MODELS / "ur5_robot.urdf").read_text())
    assert np.array_equal(by_name.gim(q), by_path.gim(q))
    assert np.array_equal(by_name.gim(q), by_text.gim(q))
    puma = denoc.loads((MODELS / "puma560.toml").read_text(), format="toml")
    assert np.array_equal(puma.gim(q), denoc.load("puma560").gim(q))


def test_properties_of_the_puma():
    puma = denoc.load("puma560")
    assert puma.dof == 6 and puma.joint_types == ["revolute"] * 6
    assert np.array_equal(puma.gravity_vector, [0.0, 0.0, -9.81])
    limits = puma.limits
    assert set(limits) == {"lower", "upper", "velocity", "effort"}
    assert np.all(limits["lower"] < limits["upper"])
    dh = puma.dh
    assert dh["convention"] in ("standard", "modified") and dh["a"].shape == (6,)
    written, joint = puma.inertial_parameters(), puma.inertial_parameters(frame="joint")
    assert written["com"].shape == (6, 3) and joint["inertia"].shape == (6, 3, 3)
    assert np.array_equal(written["mass"], joint["mass"])
    assert np.allclose(joint["inertia"], np.transpose(joint["inertia"], (0, 2, 1)))
    with pytest.raises(denoc.OptionError) as e:
        puma.inertial_parameters(frame="world")
    assert e.value.what == "frame"


def test_a_branching_urdf_needs_a_tip():
    with pytest.raises(denoc.BranchingTreeError) as e:
        denoc.loads(BRANCHING, source="fork.urdf")
    assert e.value.link == "l1" and sorted(e.value.tips) == ["left", "right"]
    assert isinstance(e.value, denoc.ModelError) and e.value.file == "fork.urdf"
    arm = denoc.loads(BRANCHING, tip="left")
    assert arm.joint_names == ["j1", "jl"]  # jr held at 0, its link lumped into l1


def one_link(inertia='ixx="0.1" iyy="0.1" izz="0.1"'):
    return f"""<robot name="one"><link name="base"/>
      <link name="l1"><inertial><mass value="1"/><inertia {inertia} ixy="0" ixz="0" iyz="0"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""


def test_an_invalid_model_names_file_link_and_field(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(one_link('ixx="-0.1" iyy="0.1" izz="0.1"'))
    with pytest.raises(denoc.ModelError) as e:
        denoc.load(str(bad))
    err = e.value
    assert (err.kind, err.file, err.link, err.field) == ("InvalidModel", str(bad), "l1", "inertia")
    assert err.problems and err.problems[0].severity == "error"
    assert isinstance(err.problems[0], denoc.Problem) and "l1" in str(err.problems[0])


def test_parse_errors_files_and_names():
    with pytest.raises(denoc.ModelError) as e:
        denoc.loads('name = "x"\n[[joint]\n', format="toml", source="broken.toml")
    assert e.value.kind == "Parse" and e.value.file == "broken.toml" and e.value.line == 2
    with pytest.raises(denoc.FileError) as e:
        denoc.load("no/such/arm.urdf")
    assert isinstance(e.value, OSError) and e.value.path == "no/such/arm.urdf"
    with pytest.raises(denoc.UnknownModelError) as e:
        denoc.load("ur6")
    assert isinstance(e.value, LookupError) and "ur5" in e.value.available
    with pytest.raises(denoc.OptionError):
        denoc.loads("x", format="sdf")


def test_symbols_of_a_toml_model():
    fig3 = denoc.load("saha2006-fig3-symbolic")
    assert fig3.symbols["a2"] == 0.5 and fig3.symbols["m3"] == pytest.approx(0.4029)
    longer = fig3.with_values(a2=0.7)
    assert longer.symbols["a2"] == 0.7 and fig3.symbols["a2"] == 0.5
    assert denoc.load("saha2006-fig3-symbolic", set={"a2": 0.7}).symbols == longer.symbols
    with pytest.raises(denoc.UnknownSymbolError) as e:
        fig3.with_values(a9=1.0)
    assert e.value.name == "a9" and "a2" in e.value.known and "a9" in str(e.value)
    for plain in ("ur5", "puma560"):  # a URDF, a TOML model without symbols
        with pytest.raises(denoc.UnknownSymbolError) as e:
            denoc.load(plain).with_values(a2=1.0)
        assert e.value.known == [] and "no symbols" in str(e.value)
        assert denoc.load(plain).symbols == {}


@pytest.mark.parametrize("name", ["ur5", "puma560", "saha2006-fig3-symbolic", "stanford"])
def test_urdf_and_toml_texts_and_files_load_back_to_the_same_dynamics(name, tmp_path, rng):
    arm = denoc.load(name)
    q = rng.uniform(-1, 1, arm.dof)
    for path in (tmp_path / "a.urdf", tmp_path / "a.toml"):
        arm.save(str(path))
        back = denoc.load(str(path))
        assert rel_dev(back.gim(q), arm.gim(q)) < 1e-12
        assert rel_dev(back.inverse_dynamics(q, q, q), arm.inverse_dynamics(q, q, q)) < 1e-12
    assert rel_dev(denoc.loads(arm.to_toml()).gim(q), arm.gim(q)) < 1e-12
    assert rel_dev(denoc.loads(arm.to_urdf()).gim(q), arm.gim(q)) < 1e-12


def test_save_refuses_an_unknown_extension_and_a_missing_folder(tmp_path):
    arm = denoc.load("planar-2r")
    with pytest.raises(denoc.OptionError):
        arm.save(str(tmp_path / "arm.sdf"))
    with pytest.raises(denoc.OutputError) as e:
        arm.save(str(tmp_path / "nowhere" / "arm.toml"))
    assert isinstance(e.value, OSError) and "does not exist" in str(e.value)
    assert not (tmp_path / "nowhere").exists()


def test_check_lists_problems_as_objects():
    assert denoc.load("ur5").check() == []
    problems = denoc.loads(one_link('ixx="0.1" iyy="0.1" izz="0.2000001"')).check()
    assert any(p.severity == "warning" and p.name == "l1" and p.field == "inertia" for p in problems), problems


@pytest.mark.parametrize("name", ["ur5", "saha2006-fig3-symbolic", "stanford", "planar-2r", "panda-file", "fork"])
def test_a_loaded_robot_pickles_bit_for_bit(name, rng):
    if name == "panda-file":
        arm = denoc.load(str(MODELS / "panda_arm.urdf"))
    elif name == "fork":
        arm = denoc.loads(BRANCHING, tip="left", source="fork.urdf")
    else:
        arm = denoc.load(name, set={"a2": 0.61} if "symbolic" in name else None)
    back = pickle.loads(pickle.dumps(arm))
    q = rng.uniform(-1, 1, (50, arm.dof))
    assert back.source == arm.source and back.joint_names == arm.joint_names
    assert np.array_equal(back.gim(q), arm.gim(q))
    assert np.array_equal(back.inverse_dynamics(q, q, q), arm.inverse_dynamics(q, q, q))
    assert back.symbols == arm.symbols


def test_an_exception_pickles_with_its_fields():
    with pytest.raises(denoc.InputError) as e:
        denoc.load("ur5").gim([1.0, 2.0])
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is denoc.InputError
    assert (back.what, back.found, str(back)) == ("q", "(2,)", str(e.value))


def _largest_gravity_torque(arm, seed):
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (2000, arm.dof))
    return float(np.abs(arm.gravity(q)).max())  # a batch on all cores


@pytest.mark.parametrize("start", ["fork", "spawn"])
def test_robots_cross_process_boundaries_and_batches_run_in_forked_children(start):
    import multiprocessing

    arm = denoc.load("panda")
    here = [_largest_gravity_torque(arm, 1), _largest_gravity_torque(arm, 2)]  # the parent's pool is running
    context = multiprocessing.get_context(start)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        remote = list(pool.map(_largest_gravity_torque, [arm, arm], [1, 2], timeout=120))
    assert remote == here


def test_a_robot_renders_as_an_escaped_table_in_jupyter():
    arm = denoc.loads(one_link().replace('name="one"', 'name="a&lt;b&gt;"').replace('name="j1"', 'name="j&lt;1&gt;"'))
    html = arm._repr_html_()
    assert html.startswith("<table") and html.count("<tr>") == 2  # header and one joint
    assert "j&lt;1&gt;" in html and "<b>" not in html and "j<1>" not in html


def test_check_lists_the_problems_of_an_invalid_model_instead_of_raising(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(one_link('ixx="-0.1" iyy="0.1" izz="0.1"'))
    problems = denoc.check(bad)
    assert problems and problems[0].severity == "error" and (problems[0].name, problems[0].field) == ("l1", "inertia")
    with pytest.raises(denoc.ModelError) as e:
        denoc.load(bad)
    assert [str(p) for p in e.value.problems] == [str(p) for p in problems if p.severity == "error"]
    assert denoc.check("ur5") == []
    with pytest.raises(denoc.FileError):
        denoc.check(tmp_path / "missing.urdf")
