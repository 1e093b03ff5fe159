"""One validation, two faces (model.md section 3.8): the Python API and the command line accept and refuse the same
inputs with the same message naming the argument; a refusal is immediate; no valid input raises."""

import contextlib
import io
import math
import re
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import elastocap
from elastocap import cli, inputs
from elastocap.model import CONTACT_MODELS

FLAGS = {"E": "--E", "B": "--B", "k": "--k", "delta": "--delta", "zm0": "--zm0", "n_nodes": "--n-nodes",
         "rtol": "--rtol", "steady_tol": "--steady-tol", "t_end": "--t-end", "max_steps": "--max-steps",
         "max_cpu_s": "--max-cpu-s"}
BASE = {"E": 11.4, "B": 2.0, "k": 0.0126}
SETTINGS = ("zm0", "n_nodes", "rtol", "steady_tol", "t_end", "max_steps", "max_cpu_s")


def any_number(domain):
    """Values around and far from a domain: inside, at and beyond its ends, zero, negative, non-finite."""
    lo, hi = domain.lo, domain.hi
    if domain.integer:
        return st.one_of(st.integers(int(lo) - 5, int(lo) + 5), st.integers(int(hi) - 5, int(hi) + 5),
                         st.integers(-10**9, 10**9))
    near = [st.floats(lo * 0.5, lo * 2.0) if lo > 0 else st.floats(-1.0, 1.0),
            st.floats(hi * 0.5, hi * 2.0)]
    return st.one_of(*near, st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0.0, -0.0, -1.0]))


def cli_refusal(argv):
    """The message the CLI's `simulate` prints for argv (exit 2), or None where it accepts the arguments."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            args = cli.build_parser().parse_args(["simulate", *argv, "--out", "x.csv"])
        except SystemExit as exc:
            assert exc.code == 2
            return err.getvalue()
    try:
        cli.simulate_arguments(args)
    except (TypeError, ValueError) as exc:
        return str(exc)
    return None


def api_refusal(kwargs):
    try:
        inputs.check_run(kwargs["E"], kwargs["B"], kwargs["k"], kwargs.get("contact", "film"), kwargs.get("delta"),
                         None, {k: v for k, v in kwargs.items() if k in SETTINGS})
    except (TypeError, ValueError) as exc:
        return str(exc)
    return None


def argv_of(kwargs):
    out = []
    for name, value in kwargs.items():
        if name == "contact":
            out += ["--contact", value]
        else:
            # the --flag=value form: argparse reads a separate "-1e+16" as an option, not a value
            out.append(f"{FLAGS[name]}={repr(value) if isinstance(value, float) else value}")
    return out


@st.composite
def one_argument_changed(draw):
    name = draw(st.sampled_from(sorted(FLAGS)))
    value = draw(any_number(inputs.DYNAMICS[name]))
    return name, {**BASE, name: value}


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(one_argument_changed())
def test_api_and_cli_agree_on_every_input(case):
    name, kwargs = case
    api, line = api_refusal(kwargs), cli_refusal(argv_of(kwargs))
    assert (api is None) == (line is None), (kwargs, api, line)
    if api is not None:
        assert api in line, (api, line)
        assert re.search(rf"\b{re.escape(name)}\b", api), api
        assert inputs.DYNAMICS[name].describe() in api or "rigid height" in api


@settings(max_examples=150, deadline=None)
@given(one_argument_changed())
def test_an_invalid_input_is_refused_naming_it_within_a_second(case):
    name, kwargs = case
    if api_refusal(kwargs) is None:
        return
    start = time.monotonic()
    with pytest.raises((TypeError, ValueError), match=rf"\b{re.escape(name)}\b"):
        elastocap.simulate(**kwargs)
    assert time.monotonic() - start < 1.0


@pytest.mark.parametrize("name, value, error", [
    ("E", "11", TypeError), ("E", True, TypeError), ("E", None, TypeError), ("k", "0.01", TypeError),
    ("n_nodes", 81.0, TypeError), ("E", math.inf, ValueError), ("E", -1.0, ValueError), ("E", math.nan, ValueError),
    ("k", -1.0, ValueError), ("rtol", 0.0, ValueError), ("n_nodes", 3, ValueError), ("B", 0.0, ValueError)])
def test_mistyped_and_out_of_domain_arguments_are_refused_by_the_api(name, value, error):
    kwargs = {**BASE, name: value}
    with pytest.raises(error, match=rf"\b{name}\b"):
        elastocap.simulate(**kwargs)


def test_tanner_and_film_choices_are_the_same_in_both_faces():
    with pytest.raises(TypeError, match="k is required"):
        elastocap.simulate(11.4, 2.0)
    assert "one of the arguments --k --gamma --no-tanner is required" in cli_refusal(["--E", "11.4", "--B", "2"])
    with pytest.raises(ValueError, match="delta is a film-model parameter"):
        elastocap.simulate(11.4, 2.0, k=0.01, contact="sharp", delta=0.01)
    assert "delta is a film-model parameter" in cli_refusal(["--E", "11.4", "--B", "2", "--k", "0.01", "--contact",
                                                             "sharp", "--delta", "0.01"])


@settings(max_examples=20, deadline=None)
@given(E=st.floats(1e-6, 1e4), B=st.floats(1e-3, 50.0), k=st.one_of(st.just(0.0), st.floats(1e-6, 10.0)),
       delta=st.floats(1e-5, 0.3), contact=st.sampled_from(CONTACT_MODELS))
def test_no_valid_input_raises(E, B, k, delta, contact):
    """Valid inputs start a run and end it with a status (here after a few steps), never an exception."""
    film = {"delta": delta} if contact == "film" else {}
    assert api_refusal({"E": E, "B": B, "k": k, "contact": contact, **film}) is None
    run = elastocap.simulate(E, B, k=k, contact=contact, n_nodes=21, max_steps=3, profile_times=[], **film)
    assert isinstance(run.status, elastocap.RunStatus) and run.message


@settings(max_examples=100, deadline=None)
@given(name=st.sampled_from(["E", "B"]), value=st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                                                       st.floats(1e7, 1e9)))
def test_equilibria_api_and_cli_agree(name, value):
    argv = {"E": "12", "B": "1.9", name: repr(value)}
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            cli.build_parser().parse_args(["equilibria", f"--E={argv['E']}", f"--B={argv['B']}"])
            line = None
        except SystemExit as exc:
            assert exc.code == 2
            line = err.getvalue()
    try:
        inputs.STATICS[name].check(value)
        api = None
    except ValueError as exc:
        api = str(exc)
    assert (api is None) == (line is None), (name, value, api, line)
    if api is not None:
        assert api in line
        start = time.monotonic()
        with pytest.raises(ValueError, match=rf"\b{name}\b"):
            elastocap.equilibria(**{"E": 12.0, "B": 1.9, name: value})
        assert time.monotonic() - start < 1.0


def test_the_domain_table_of_model_md_is_the_code_s():
    from conftest import ROOT

    text = (ROOT / "docs" / "model.md").read_text()
    for domains in (inputs.DYNAMICS, inputs.STATICS, inputs.SETUP):
        for name, allowed, meaning in inputs.table(domains):
            assert f"| `{name}` | {allowed} | {meaning} |" in text, name


@pytest.mark.parametrize("amplitude, error", [(0.05 * 11.4, ValueError), (20 * 11.4, ValueError),
                                              (math.nan, ValueError), ("11.4", TypeError), (True, TypeError)])
def test_the_film_amplitude_is_refused_outside_a_tenth_to_ten_times_E(amplitude, error):
    with pytest.raises(error, match=r"\bfilm_amplitude\b"):
        elastocap.simulate(11.4, 2.0, k=0.0126, film_amplitude=amplitude)
    assert api_refusal_with_amplitude(11.4 * 0.1) is None and api_refusal_with_amplitude(11.4 * 10) is None


def api_refusal_with_amplitude(amplitude):
    try:
        inputs.check_run(11.4, 2.0, 0.0126, "film", None, amplitude, {})
    except (TypeError, ValueError) as exc:
        return str(exc)
    return None
