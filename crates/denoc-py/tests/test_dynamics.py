"""The kernels through Python: Pinocchio's numbers, batches equal to loops, array-likes."""

import numpy as np
import pytest

import denoc
from conftest import PINOCCHIO, fixtures, rel_dev

RTOL = 1e-9
FIXTURES = fixtures()


@pytest.mark.parametrize("name,data", FIXTURES, ids=[n for n, _ in FIXTURES])
def test_every_kernel_agrees_with_pinocchio_through_the_python_api(name, data):
    arm = denoc.load(str(PINOCCHIO / data["urdf"]))
    assert arm.joint_names == data["joint_names"]
    worst = {}
    for s in data["samples"]:
        q, v, a, tau_aba = (np.array(s[k]) for k in ("q", "v", "a", "tau_aba"))
        got = {
            "M": arm.gim(q),
            "tau": arm.inverse_dynamics(q, v, a),
            "g": arm.gravity(q),
            "C": arm.coriolis(q, v),
            "nle": arm.nle(q, v),
            "ddq": arm.forward_dynamics(q, v, tau_aba),
        }
        got["ddq_ldl"] = arm.forward_dynamics_cholesky(q, v, tau_aba)
        for key, value in got.items():
            want = np.array(s["ddq" if key == "ddq_ldl" else key])
            worst[key] = max(worst.get(key, 0.0), rel_dev(value, want.reshape(value.shape)))
    print(f"{name}: largest relative deviation from Pinocchio through Python "
          + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    assert max(worst.values()) < RTOL, worst


def test_pinocchio_names_are_aliases(rng):
    arm = denoc.load("panda")
    q, v, a = rng.standard_normal((3, 7))
    assert np.array_equal(arm.rnea(q, v, a), arm.inverse_dynamics(q, v, a))
    assert np.array_equal(arm.crba(q), arm.gim(q))
    assert np.array_equal(arm.aba(q, v, a), arm.forward_dynamics(q, v, a))
    assert np.array_equal(arm.nle(q, v), arm.nonlinear_effects(q, v))
    assert np.array_equal(arm.generalized_gravity(q), arm.gravity(q))
    assert np.array_equal(arm.coriolis_matrix(q, v), arm.coriolis(q, v))
    assert arm.nv == arm.dof == 7


KERNELS = [
    ("gim", 1),
    ("inverse_dynamics", 3),
    ("forward_dynamics", 3),
    ("forward_dynamics_cholesky", 3),
    ("gravity", 1),
    ("coriolis", 2),
    ("nonlinear_effects", 2),
]


@pytest.mark.parametrize("kernel,inputs", KERNELS)
@pytest.mark.parametrize("states", [5, 1000])
def test_a_batch_equals_the_loop_bit_for_bit(kernel, inputs, states, rng):
    arm = denoc.load("ur5")
    args = [rng.uniform(-2, 2, (states, 6)) for _ in range(inputs)]
    batch = getattr(arm, kernel)(*args)
    assert batch.dtype == np.float64 and batch.flags.c_contiguous
    one = [getattr(arm, kernel)(*(x[k] for x in args)) for k in range(states)]
    assert batch.shape == (states,) + one[0].shape
    assert np.array_equal(batch, np.stack(one))


def test_defaults_are_zero_rates_and_accelerations(rng):
    arm = denoc.load("puma560")
    q = rng.uniform(-1, 1, 6)
    # the same physics by two recursions: equal to rounding
    assert rel_dev(arm.inverse_dynamics(q), arm.gravity(q)) < 1e-13
    assert rel_dev(arm.nle(q), arm.gravity(q)) < 1e-13
    Q = rng.uniform(-1, 1, (300, 6))
    assert rel_dev(arm.inverse_dynamics(Q), arm.gravity(Q)) < 1e-13
    assert np.array_equal(arm.inverse_dynamics(Q), arm.inverse_dynamics(Q, np.zeros((300, 6)), np.zeros((300, 6))))


def test_any_array_like_of_numbers_is_read(rng):
    arm = denoc.load("ur5")
    q = rng.uniform(-1, 1, 6)
    want = arm.gim(q)
    assert np.array_equal(arm.gim(list(q)), want)
    assert np.array_equal(arm.gim(tuple(q)), want)
    Q = rng.uniform(-1, 1, (200, 6))
    want_batch = arm.gim(Q)
    assert np.array_equal(arm.gim(np.asfortranarray(Q)), want_batch)
    assert np.array_equal(arm.gim(Q.tolist()), want_batch)
    wide = np.zeros((200, 12))
    wide[:, ::2] = Q
    assert np.array_equal(arm.gim(wide[:, ::2]), want_batch)  # a strided view
    assert np.array_equal(arm.gravity([0, 1, 0, 0, 1, 0]), arm.gravity(np.array([0.0, 1, 0, 0, 1, 0])))
    assert np.array_equal(arm.gravity(Q.astype(np.float32).astype(np.float64)), arm.gravity(Q.astype(np.float32)))


@pytest.mark.parametrize(
    "args,what,found",
    [
        (([0.0] * 5,), "q", "(5,)"),
        ((np.zeros((4, 5)),), "q", "(4, 5)"),
        ((np.zeros((2, 3, 6)),), "q", "(2, 3, 6)"),
        ((np.zeros(6), np.zeros(4)), "qd", "(4,)"),
        ((np.zeros((3, 6)), np.zeros((2, 6))), "qd", "(2, 6)"),
        ((np.zeros((3, 6)), np.zeros(6)), "qd", "(6,)"),
    ],
)
def test_a_wrong_shape_is_a_value_error_naming_argument_and_shapes(args, what, found):
    arm = denoc.load("ur5")
    with pytest.raises(denoc.InputError) as e:
        arm.inverse_dynamics(*args)
    assert isinstance(e.value, ValueError)
    assert e.value.what == what and e.value.found == found
    assert what in str(e.value) and found in str(e.value)


@pytest.mark.parametrize("bad", [["a"] * 6, [1 + 2j] * 6, [None] * 6, "abcdef"])
def test_what_is_not_real_numbers_is_refused(bad):
    with pytest.raises(denoc.InputError) as e:
        denoc.load("ur5").gim(bad)
    assert e.value.what == "q"


def test_a_non_finite_state_names_its_joint_and_its_row():
    arm = denoc.load("ur5")
    q = np.zeros(6)
    q[3] = np.inf
    with pytest.raises(denoc.InputError) as e:
        arm.gim(q)
    assert (e.value.kind, e.value.what, e.value.index) == ("NonFinite", "q", 3)
    for states in (10, 1000):  # the one-thread and the parallel route
        Q = np.zeros((states, 6))
        Q[7, 2] = np.nan
        Q[9, 1] = np.nan
        with pytest.raises(denoc.InputError) as e:
            arm.gravity(Q)
        assert (e.value.state, e.value.index) == (7, 2), "the first failing state"
        assert "state 7" in str(e.value)


def test_forward_dynamics_of_a_singular_gim_is_a_singular_inertia_error():
    # a rod along the joint axis: no inertia about it, so I(q) = 0 for every q
    arm = denoc.loads(
        """<robot name="rod"><link name="base"/><link name="l1"><inertial><mass value="1"/>
        <origin xyz="0 0 0"/><inertia ixx="0.1" iyy="0.1" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>""",
        source="rod.urdf",
    )
    assert arm.gim([0.3]).shape == (1, 1) and arm.gim([0.3])[0, 0] == 0.0
    assert any(p.field and "singular" in p.message for p in arm.check())
    with pytest.raises(denoc.SingularInertiaError) as e:
        arm.forward_dynamics([0.3], [0.0], [1.0])
    assert isinstance(e.value, ArithmeticError) and e.value.joint == 1  # 1-based, as printed
    assert "batch" not in str(e.value)


def test_bench_times_every_kernel():
    timings = denoc.load("planar-2r").bench(quick=True)
    assert set(timings) >= {"gim", "inverse", "forward", "forward_cholesky", "gravity", "coriolis"}
    assert all(t > 0 for t in timings.values())
    with pytest.raises(denoc.OptionError) as e:
        denoc.load("planar-2r").bench(batch_ms=-1)
    assert e.value.what == "batch_ms"
