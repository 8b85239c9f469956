"""denoc.simulate and denoc.Simulation, checked against the CLI and against physics."""

import collections.abc
import csv
import json
import pickle
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import denoc
from conftest import REPO

ARM = "saha2006-fig3"
CONTROLLERS = ["pd", "pid", "pd-gravity", "computed-torque", "none"]
SERIES = ["q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref"]
CLI = REPO / "target" / "debug" / "denoc"


@pytest.fixture(scope="module")
def cli():
    """The CLI binary (built once by `cargo build -p denoc-cli` if missing)."""
    if not CLI.exists() or CLI.stat().st_size == 0:
        subprocess.run(["cargo", "build", "-q", "-p", "denoc-cli"], cwd=REPO, check=True)

    def run(*args):
        out = subprocess.run([str(CLI), "simulate", *args], capture_output=True, text=True, check=True)
        return out.stdout

    return run


def flags(kwargs):
    """The CLI flags of the keyword arguments of denoc.simulate."""
    out = []
    for k, v in kwargs.items():
        flag = "--" + ("from" if k == "from_" else k.replace("_", "-"))
        if v is True:
            out.append(flag)
        elif isinstance(v, (list, tuple)):
            out.append(f"{flag}={','.join(repr(float(x)) for x in v)}")
        else:
            out.append(f"{flag}={v}")
    return out


def read_csv(text):
    rows = list(csv.reader(text.splitlines()))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def arm():
    return denoc.load(ARM)


@pytest.fixture(scope="module")
def runs(arm):
    return {c: denoc.simulate(arm, controller=c, trajectory="demo") for c in CONTROLLERS}


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_controller_shapes_and_finite(runs, controller):
    run = runs[controller]
    n_samples = 251  # the 2 s demo and 0.5 s of settling, every 10 ms, both ends
    assert run.samples == n_samples and run.dof == 3 and run.controller == controller
    assert run["t"].shape == (n_samples,) and run["t"].dtype == np.float64
    assert run["t"][0] == 0.0 and run["t"][-1] == pytest.approx(2.5, abs=0)
    for key in SERIES:
        assert run[key].shape == (n_samples, 3), key
        assert np.isfinite(run[key]).all(), key
    for name, value in run.metrics.items():
        if name != "energy_drift":
            assert value.shape == (3,) and np.isfinite(value).all(), name
    assert (run.metrics["energy_drift"] is None) == (controller != "none")
    assert run.trajectory == (None if controller == "none" else "demo")


def test_recorded_acceleration_is_the_arms_forward_dynamics(arm, runs):
    run = runs["pd-gravity"]
    qdd = arm.forward_dynamics(run["q"], run["qd"], run["tau"])
    assert np.abs(qdd - run["qdd"]).max() < 1e-9 * max(1.0, np.abs(qdd).max())


def test_mapping_protocol(runs):
    run = runs["pd"]
    assert isinstance(run, collections.abc.Mapping)
    assert list(run) == ["t", *SERIES] == run.keys() and len(run) == 8
    assert "tau" in run and "nope" not in run and 3 not in run
    with pytest.raises(KeyError):
        run["nope"]
    assert run.get("nope") is None and run.get("nope", 7) == 7
    assert all(np.array_equal(v, run[k]) for k, v in run.items())
    d = run.to_dict()
    assert isinstance(d, dict) and set(d) == {"t", *SERIES, "metrics", "events", "stats"}
    assert np.array_equal(d["q"], run["q"]) and d["stats"] == run.stats
    assert run.stats["steps"] > 0 and run.stats["evaluations"] >= 6 * run.stats["steps"]
    assert "251 samples" in repr(run) and "Integrator:" in str(run)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"controller": "pd"},
        {"controller": "pid", "omega": 12.0, "zeta": 0.8, "output_step": 0.02},
        {"controller": "computed-torque", "integrator": "rk4", "step": 0.002, "duration": 1.5},
        {"controller": "pd-gravity", "trajectory": "trapezoidal", "from_": [0.1, 0.2, -0.3],
         "to": [1.0, -0.5, 0.7], "move_time": 1.2, "from_qd": [0.0, 0.1, 0.0]},
        {"controller": "none", "from_": [0.0, 1.0, 0.5], "rtol": 1e-9, "atol": 1e-11},
        {"controller": "pd", "trajectory": "quintic", "to": [0.5, 0.5, 0.5], "no_torque_limits": True},
    ],
)
def test_csv_and_metrics_equal_the_clis(cli, tmp_path, kwargs):
    run = denoc.simulate(ARM, **kwargs)
    out = tmp_path / "run.csv"
    summary = json.loads(cli(ARM, *flags(kwargs), f"--out={out}", "--json"))
    header, cli_rows = read_csv(out.read_text())
    ours = tmp_path / "ours.csv"
    assert run.to_csv(ours) is None
    our_header, our_rows = read_csv(ours.read_text())
    assert our_header == header and header[:2] == ["t", "q_joint1"]
    assert our_rows.shape == cli_rows.shape == (run.samples, 1 + 7 * 3)
    np.testing.assert_allclose(our_rows, cli_rows, rtol=1e-12, atol=1e-12)
    assert run.to_csv() == ours.read_text()
    # the arrays are the CSV's columns
    assert np.array_equal(our_rows[:, 0], run["t"])
    for g, key in enumerate(SERIES):
        assert np.array_equal(our_rows[:, 1 + 3 * g:4 + 3 * g], run[key]), key
    mine = run.summary()
    assert summary.pop("output") == str(out) and mine.pop("output") is None
    assert set(mine) == set(summary)
    for key, value in summary.items():
        if isinstance(value, list) and value and isinstance(value[0], float):
            np.testing.assert_allclose(mine[key], value, rtol=1e-12, atol=1e-15, err_msg=key)
        elif key == "energy_drift" and value is not None:
            for k, v in value.items():
                assert mine[key][k] == pytest.approx(v, rel=1e-9, abs=1e-15), k
        else:
            assert mine[key] == value, key


def test_json_record_equals_the_clis(cli, tmp_path):
    out = tmp_path / "run.json"
    cli(ARM, "--controller=pid", f"--out={out}")
    run = denoc.simulate(ARM, controller="pid")
    theirs, ours = json.loads(out.read_text()), json.loads(run.to_json())
    assert theirs.keys() == ours.keys() and theirs["controller"] == "pid"
    np.testing.assert_allclose(ours["tau"], theirs["tau"], rtol=1e-12, atol=1e-12)


def test_computed_torque_tracks_better_than_pd(runs):
    ct = runs["computed-torque"].metrics["peak_error"].max()
    pd = runs["pd"].metrics["peak_error"].max()
    # the exact model cancels the dynamics: CT follows the demo to integration error
    assert ct < 1e-6 and pd > 1e-2 and ct < 1e-4 * pd


def test_computed_torque_on_a_wrong_model_tracks_worse(arm, runs):
    heavy = denoc.loads(re.sub(r"(?m)^mass = ([0-9.]+)", lambda m: f"mass = {1.5 * float(m[1])}", arm.to_toml()))
    assert np.allclose(heavy.masses, 1.5 * arm.masses)
    wrong = denoc.simulate(arm, controller="computed-torque", model=heavy)
    matched = runs["computed-torque"].metrics["peak_error"].max()
    assert wrong.metrics["peak_error"].max() > 100 * matched
    # the plant is the arm: its recorded motion is the arm's forward dynamics
    assert np.allclose(arm.forward_dynamics(wrong["q"], wrong["qd"], wrong["tau"]), wrong["qdd"], atol=1e-8)
    with pytest.raises(denoc.InputError) as e:
        denoc.simulate(arm, controller="computed-torque", model="planar-2r")
    assert e.value.expected == 3 and e.value.found == 2


def test_gains_from_another_arm_changes_the_gains(arm, runs):
    heavy = denoc.loads(re.sub(r"(?m)^mass = ([0-9.]+)", lambda m: f"mass = {4 * float(m[1])}", arm.to_toml()))
    stiff = denoc.simulate(arm, controller="pd", gains_from=heavy)
    # four times the inertia, four times the gains: smaller errors on the same arm
    assert stiff.metrics["peak_error"].max() < 0.5 * runs["pd"].metrics["peak_error"].max()


def test_free_motion_conserves_energy(arm, cli, runs):
    run = runs["none"]
    assert np.all(run["tau"] == 0.0) and np.all(run["q_ref"] == run["q"][0])
    drift = run.metrics["energy_drift"]
    theirs = json.loads(cli(ARM, "--controller=none", "--json"))["energy_drift"]
    assert drift["relative"] == pytest.approx(theirs["relative"], rel=1e-9)
    assert drift["peak_kinetic"] > 1.0 and drift["relative"] < 1e-6
    # independently: E - E(0) = T - T(0) + ∫ g(q)ᵀ q̇ dt (gravity is ∂V/∂q), by trapezoids
    q, qd, t = run["q"], run["qd"], run["t"]
    kinetic = 0.5 * np.einsum("ki,kij,kj->k", qd, arm.gim(q), qd)
    power = np.einsum("ki,ki->k", arm.gravity(q), qd)
    potential = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    energy = kinetic - kinetic[0] + potential
    assert np.abs(energy).max() < 1e-3 * kinetic.max()
    assert kinetic.max() == pytest.approx(drift["peak_kinetic"], rel=1e-12)
    # it fell through joint 2's lower limit: the same event as the CLI's (1-based there)
    assert [e["kind"] for e in run.events] == ["lower-limit"] and run.events[0]["joint"] == 1
    assert run.summary()["events"][0]["joint"] == 2


@pytest.mark.parametrize("integrator,options", [("dopri5", {}), ("dopri5", {"rtol": 1e-6, "atol": 1e-8}),
                                                ("dopri5", {"initial_step": 1e-4, "max_step": 0.01}),
                                                ("rk4", {}), ("rk4", {"step": 0.005})])
def test_every_integrator(integrator, options):
    run = denoc.simulate(ARM, controller="none", integrator=integrator, **options)
    assert run.metrics["energy_drift"]["relative"] < 1e-4
    s = run.stats
    if integrator == "rk4":
        assert s["rejected"] == 0 and s["steps"] == round(2.5 / options.get("step", 1e-3))
        assert 4 * s["steps"] <= s["evaluations"] <= 4 * s["steps"] + 1  # 4 stages a step
    if "max_step" in options:
        assert s["steps"] >= 250


def test_bad_names_and_values_are_option_errors():
    cases = [
        ({"controller": "lqr"}, "controller"), ({"trajectory": "spline"}, "trajectory"),
        ({"integrator": "euler"}, "integrator"), ({"duration": -1.0}, "duration"),
        ({"omega": 0.0}, "omega"), ({"move_time": float("nan")}, "move_time"),
        ({"output_step": 0.0}, "output_step"), ({"integrator": "rk4", "step": -1e-3}, "step"),
        ({"rtol": float("inf")}, "rtol"),
    ]
    for kwargs, what in cases:
        with pytest.raises(denoc.OptionError) as e:
            denoc.simulate(ARM, **kwargs)
        assert e.value.what == what, kwargs
        assert isinstance(e.value, ValueError)
    # a step longer than the run, found by the library, named by its keyword
    with pytest.raises(denoc.OptionError) as e:
        denoc.simulate(ARM, integrator="rk4", step=10.0, duration=1.0)
    assert e.value.what == "step"


def test_wrong_length_vectors_are_input_errors():
    for kwargs, what in [({"trajectory": "quintic", "from_": [0.0, 1.0]}, "from_"),
                         ({"trajectory": "quintic", "to": np.zeros(4)}, "to"),
                         ({"from_qd": [1.0]}, "from_qd"),
                         ({"trajectory": "quintic", "to": np.zeros((2, 3))}, "to")]:
        with pytest.raises(denoc.InputError) as e:
            denoc.simulate(ARM, **kwargs)
        assert e.value.what == what, kwargs
    with pytest.raises(denoc.InputError) as e:
        denoc.simulate(ARM, trajectory="quintic", to=[0.0, float("nan"), 0.0])
    assert e.value.kind == "NonFinite" and e.value.what == "to" and e.value.index == 1
    with pytest.raises(denoc.InputError):
        denoc.simulate(3.0)


def test_conflicting_settings():
    for kwargs in [{"from_": [0.0, 0.0, 0.0]},  # the demo has its own ends
                   {"controller": "none", "to": [0.0, 0.0, 0.0]},
                   {"controller": "none", "trajectory": "quintic"},
                   {"step": 1e-3}, {"integrator": "rk4", "rtol": 1e-6}]:
        with pytest.raises(denoc.ConflictError):
            denoc.simulate(ARM, **kwargs)


def test_too_large_runs_are_refused_up_front():
    start = time.perf_counter()
    with pytest.raises(denoc.TooLargeError) as e:
        denoc.simulate(ARM, duration=1e6, output_step=1e-6)
    assert e.value.unit == "bytes" and "output_step" in e.value.hint
    with pytest.raises(denoc.TooLargeError) as e:
        denoc.simulate(ARM, integrator="rk4", step=1e-9, duration=1e3)
    assert e.value.unit == "steps" and "step=" in e.value.hint
    assert time.perf_counter() - start < 1.0  # refused before any integration


def test_a_run_that_stops_early_is_a_simulation_error():
    with pytest.raises(denoc.SimulationError) as e:
        denoc.simulate(ARM, controller="none", rtol=1e-12, atol=1e-12, max_steps=5)
    assert 0.0 < e.value.time < 2.5 and e.value.reason == "step_budget"
    assert "5 integration steps" in e.value.cause


def test_torque_limits_saturate_unless_turned_off():
    kwargs = {"trajectory": "trapezoidal", "to": [3, 2, 2, 2, 2, 2], "move_time": 0.5}
    limited = denoc.simulate("ur5", **kwargs)
    effort = denoc.load("ur5").limits["effort"]
    assert "torque-saturation" in {e["kind"] for e in limited.events}
    assert (np.abs(limited["tau"]) <= effort + 1e-12).all()
    free = denoc.simulate("ur5", no_torque_limits=True, **kwargs)
    assert not free.events and (np.abs(free["tau"]).max(axis=0) > effort).any()


def test_pickle_round_trip(runs):
    for run in (runs["none"], runs["pid"]):
        back = pickle.loads(pickle.dumps(run))
        assert type(back) is denoc.Simulation
        for key in run:
            assert np.array_equal(back[key], run[key]), key
        assert back.summary() == run.summary()
        for k, v in run.metrics.items():
            if v is None or isinstance(v, dict):
                assert back.metrics[k] == v
            else:
                assert np.array_equal(back.metrics[k], v), k
        assert back.events == run.events and back.stats == run.stats
        assert str(back) == str(run) and back.to_csv() == run.to_csv() and back.source == run.source


def test_repr_html_has_a_table(runs):
    page = runs["pd"]._repr_html_()
    assert "<table>" in page and page.count("<tr>") == 1 + 3 and "joint3" in page
    assert "passed its lower limit" in runs["none"]._repr_html_()


def test_the_gil_is_released_while_integrating():
    done = threading.Event()
    ticks = []

    def long_run():
        denoc.simulate(ARM, integrator="rk4", step=2e-5, duration=2.5)
        done.set()

    worker = threading.Thread(target=long_run)
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    # the main thread kept running during the simulation: many ticks, no long gap
    span = ticks[-1] - ticks[0]
    assert len(ticks) > 20 and span > 0.05
    assert np.diff(ticks).max() < 0.5 * span


def test_the_documented_defaults_are_the_defaults(runs):
    import inspect

    defaults = {k: p.default for k, p in inspect.signature(denoc.simulate).parameters.items()
                if p.default is not inspect.Parameter.empty and p.default is not None}
    assert defaults["move_time"] == 2.0 and defaults["omega"] == 10.0 and defaults["zeta"] == 1.0
    spelled = denoc.simulate(ARM, **defaults)
    assert spelled.to_csv() == runs["pd"].to_csv()
