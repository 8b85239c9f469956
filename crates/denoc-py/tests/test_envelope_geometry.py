"""denoc.simplify(envelope="geometry"): envelopes from a URDF's collision boxes, a per-link
envelope winning, the warning of a mesh that is not found, and the refusal of a model
without geometry."""

import pytest

import denoc


def boxed_arm(folder):
    """A planar 2R arm (z axes, 1 m apart) whose links are boxes, link 1 from x = -0.2 to 1.2,
    link 2 from -0.6 to 1.0, and on link 2 a mesh that is not there (as in the CLI test)."""

    def link(name, mass, com, centre, length, extra=""):
        return (
            f'<link name="{name}"><inertial><origin xyz="{com} 0 0"/><mass value="{mass}"/>'
            '<inertia ixx="0.001" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>'
            f'<collision><origin xyz="{centre} 0 0"/><geometry><box size="{length} 0.4 0.4"/></geometry>'
            f"</collision>{extra}</link>"
        )

    def joint(name, parent, child, x):
        return (
            f'<joint name="{name}" type="continuous"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{x} 0 0"/><axis xyz="0 0 1"/></joint>'
        )

    missing = '<collision><geometry><mesh filename="meshes/gone.stl"/></geometry></collision>'
    path = folder / "boxed.urdf"
    path.write_text(
        '<robot name="boxed"><link name="base"/>'
        + joint("j1", "base", "l1", 0.0)
        + link("l1", 2.0, 0.5, 0.5, 1.4)
        + joint("j2", "l1", "l2", 1.0)
        + link("l2", 1.5, 0.4, 0.2, 1.6, missing)
        + "</robot>"
    )
    return path


def test_the_envelopes_are_the_collision_boxes(tmp_path):
    d = denoc.simplify(str(boxed_arm(tmp_path)), target="constant", envelope="geometry")
    assert d.feasible
    assert [e["kind"] for e in d.envelopes] == ["box", "box"]
    assert d.envelopes[1]["min"] == pytest.approx([-0.6, -0.2, -0.2])
    assert d.envelopes[1]["max"] == pytest.approx([1.0, 0.2, 0.2])
    sources = d.envelope_sources
    assert [s["from"] for s in sources] == ["the collision box of 'l1'", "the collision box of 'l2'"]
    assert "meshes/gone.stl" in sources[1]["warnings"][0]
    assert "warning: link 2 ('l2')" in str(d)
    assert d.to_dict()["envelope_sources"] == sources
    # every part's centre inside its link's box
    for p in d.parts:
        e = d.envelopes[p["link"] - 1]
        assert all(e["min"][i] <= p["position"][i] <= e["max"][i] for i in range(3)), p


def test_a_given_envelope_wins_over_the_geometry(tmp_path):
    d = denoc.simplify(str(boxed_arm(tmp_path)), target="constant", envelope=["1:capsule,0.3", "geometry"])
    assert d.envelopes[0]["kind"] == "capsule" and d.envelopes[0]["radius"] == 0.3
    assert d.envelope_sources[0]["from"].startswith("given for the link")
    assert d.envelope_sources[1]["from"] == "the collision box of 'l2'"


def test_without_geometry_the_default_envelopes_have_no_sources(tmp_path):
    assert denoc.simplify(str(boxed_arm(tmp_path)), target="constant").envelope_sources == []


def test_a_model_without_geometry_is_refused():
    with pytest.raises(denoc.OptionError) as e:
        denoc.simplify("saha2006-fig3", target="constant", envelope="geometry")
    assert e.value.what == "envelope"
    assert "no collision or visual geometry" in str(e.value)
    with pytest.raises(denoc.OptionError) as e:
        denoc.simplify("saha2006-fig3", target="constant", envelope="geometri")
    assert e.value.what == "envelope"
