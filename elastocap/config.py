"""The workflow configuration: checks with messages that name the key, and the values derived from it.

The JSON Schema (workflow/schemas/config.schema.yaml) describes every key; `check_config` applies it and
the checks a schema cannot express (min <= max, one form per dynamic case, a complete fluid), returning
one message per problem, each starting with the dotted key it is about: an unknown key with the known one it
is closest to, and no message about a name the user never wrote when a typo explains it.

Snakemake reads a config file with PyYAML, which follows YAML 1.1: there ``1e-5`` (no dot) and ``1.0e5`` (no
sign in the exponent) are strings, not numbers. `check_config` converts such a string, in place, where the
schema wants a number: a string that YAML 1.2 reads as a float (`coerce_numbers`).
"""

from __future__ import annotations

import math
import re

import numpy as np
import yaml

from . import params
from .dynamics.contact_model import DEFAULT_CONTACT, DEFAULT_DELTA
from .dynamics.options import SolverOptions
from .grids import chunk_bounds, grid_axis, grid_points  # noqa: F401 (chunk_bounds, grid_points: former home)
from .sections import closest, unknown_key_message
from .statics.exact import MAX_STATICS_E

MAX_GRID_POINTS = 10**8
FIGURE_CASES = {"fig4_cases": ["fig4a", "fig4b", "fig4c"], "fig6_case": "fig4b"}


def load_schema(path) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def _key(path) -> str:
    return ".".join(str(p) for p in path) or "<top level>"


def _nonfinite(node, path=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _nonfinite(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _nonfinite(v, (*path, i))
    elif isinstance(node, float) and not math.isfinite(node):
        yield f"{_key(path)}: {node!r} is not a finite number"


YAML12_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
"""A float in the YAML 1.2 core schema (``1e-5``, ``1.0e5``, ``-.5``, ``3``); YAML 1.1, which PyYAML and so
Snakemake follow, reads the first two as strings."""


def _as_number(text: str, types):
    """``text`` as the number a YAML 1.2 reader would give, if the schema's ``types`` want one and YAML 1.1 reads
    it as a string, else None. A string that YAML 1.1 itself reads as a number ("0.1") was quoted in the file, so
    it is left for the schema to refuse."""
    types = {types} if isinstance(types, str) else set(types)
    if not YAML12_FLOAT.fullmatch(text.strip()) or not isinstance(yaml.safe_load(text), str):
        return None
    value = float(text)
    if "number" in types:
        return value
    if "integer" in types and math.isfinite(value) and value.is_integer():
        return int(value)
    return None


def coerce_numbers(config, schema) -> list[str]:
    """Replace, in ``config`` itself, each string that YAML 1.2 reads as a number and YAML 1.1 as a string
    (``1e-5``, ``1.0e5``) where the schema wants a number (or an integer, if it is one); return the dotted keys
    replaced. Other strings (a quoted "0.1") are left for the schema to refuse."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    replaced = []
    for error in list(validator.iter_errors(config)):
        path = list(error.absolute_path)
        if error.validator != "type" or not isinstance(error.instance, str) or not path:
            continue
        value = _as_number(error.instance, error.validator_value)
        if value is None:
            continue
        parent = config
        for part in path[:-1]:
            parent = parent[part]
        parent[path[-1]] = value
        replaced.append(_key(path))
    return replaced


def _unknown_keys(config, schema):
    """(path of the mapping, unknown key, the closest known key or None) for every key the schema does not know."""
    import jsonschema

    for error in jsonschema.Draft202012Validator(schema).iter_errors(config):
        if error.validator == "additionalProperties" and isinstance(error.instance, dict) \
                and error.validator_value is False:
            allowed = sorted(error.schema.get("properties", {}))
            for extra in sorted(set(error.instance) - set(allowed), key=str):
                yield tuple(error.absolute_path), extra, closest(extra, allowed)


def _schema_errors(config, schema, unknown):
    import jsonschema

    validator = jsonschema.Draft202012Validator(schema)
    for error in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        path = list(error.absolute_path)
        if error.validator == "additionalProperties" and isinstance(error.instance, dict) \
                and error.validator_value is False:
            for where, extra, close in unknown:
                if where == tuple(path):
                    yield unknown_key_message(_key([*path, extra]), close)
            continue
        if error.validator == "required":
            missing = [k for k in error.validator_value if isinstance(error.instance, dict) and k not in error.instance]
            if missing and all((tuple(path), k) in {(w, c) for w, _, c in unknown} for k in missing):
                continue  # a misspelt key, reported above with the name it should have
        yield f"{_key(path)}: {error.message}"


def _axis_errors(axis, path):
    if not isinstance(axis, dict):
        return
    lo, hi = axis.get("min"), axis.get("max")
    if isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and lo > hi:
        yield f"{_key(path)}: min ({lo}) is greater than max ({hi})"
    if path[-1] == "E" and isinstance(hi, (int, float)) and hi > MAX_STATICS_E:
        yield f"{_key(path)}.max: {hi} is above the largest supported E ({MAX_STATICS_E:g})"


def _case_errors(name, case):
    path = ("dynamics", "cases", name)
    forms = [f for f in ("dimensional", "dimensionless") if f in case]
    if len(forms) == 2:
        yield f"{_key(path)}: give either 'dimensional' or 'dimensionless', not both"
        return
    if not forms:
        yield f"{_key(path)}: needs a 'dimensional' or a 'dimensionless' block"
        return
    block = case[forms[0]]
    if forms[0] == "dimensional":
        props = ("viscosity", "density", "surface_tension")
        given = [p for p in props if p in block]
        if "fluid" in block and given:
            yield f"{_key((*path, 'dimensional'))}: give 'fluid' or {', '.join(props)}, not both"
        elif "fluid" not in block and len(given) != len(props):
            missing = [p for p in props if p not in block]
            yield f"{_key((*path, 'dimensional'))}: needs 'fluid' or all of {', '.join(props)} (missing {', '.join(missing)})"
    else:
        if "k" in block and ("tanner_gamma" in block or "aspect" in block):
            yield f"{_key((*path, 'dimensionless'))}: give 'k' or 'tanner_gamma' with 'aspect', not both"
        elif "k" not in block and ("tanner_gamma" in block) != ("aspect" in block):
            yield f"{_key((*path, 'dimensionless'))}: 'tanner_gamma' and 'aspect' go together"
        elif "k" not in block and "tanner_gamma" not in block:
            yield f"{_key((*path, 'dimensionless'))}: needs 'k' (0 for no dynamic contact angle) or 'tanner_gamma' with 'aspect'"


def _conventions_errors(statics):
    """statics.conventions.grid: ordered axes and a B row where elastocap.statics.conventions reads the paper's
    statements."""
    from .statics.conventions import B_ROW_RTOL, PAPER

    conventions = statics.get("conventions", {}) if isinstance(statics, dict) else {}
    grid = conventions.get("grid", {}) if isinstance(conventions, dict) else {}
    if not isinstance(grid, dict):
        return
    path = ("statics", "conventions", "grid")
    for axis in ("E", "B"):
        yield from _axis_errors(grid.get(axis), (*path, axis))
    try:
        B = grid_axis(grid["B"])
    except (KeyError, TypeError, ValueError):
        return
    if B.size and np.min(np.abs(B / PAPER["B"] - 1.0)) > B_ROW_RTOL:
        yield (f"{_key((*path, 'B'))}: no value within {B_ROW_RTOL:.0%} of B = {PAPER['B']:g}, where the paper's "
               f"Fig. 2 statements are read (nearest {B[np.argmin(np.abs(np.log(B / PAPER['B'])))]:.4g})")


def _scaling_errors(scaling):
    """dynamics.threshold_scaling: an eps ladder that rises, model names that name one model each."""
    if not isinstance(scaling, dict):
        return []
    errors = []
    eps = scaling.get("eps", {})
    lo, hi = (eps.get("min"), eps.get("max")) if isinstance(eps, dict) else (None, None)
    if isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and not lo < hi:
        errors.append(f"dynamics.threshold_scaling.eps: min ({lo}) must be below max ({hi})")
    models = scaling.get("models", [])
    names = [m.get("name") for m in models if isinstance(m, dict)] if isinstance(models, list) else []
    twice = sorted({n for n in names if isinstance(n, str) and names.count(n) > 1})
    if twice:
        errors.append(f"dynamics.threshold_scaling.models: the name(s) {', '.join(twice)} appear more than once")
    return errors


def check_config(config, schema) -> list[str]:
    """Every problem with `config`, one message each, naming the offending key; [] when it is valid."""
    if not isinstance(config, dict):
        return ["<top level>: the configuration must be a mapping"]
    coerce_numbers(config, schema)
    errors = list(_nonfinite(config))
    if errors:
        return errors
    unknown = list(_unknown_keys(config, schema))
    errors = list(_schema_errors(config, schema, unknown))
    grid = config.get("statics", {}).get("grid", {}) if isinstance(config.get("statics"), dict) else {}
    if isinstance(grid, dict):
        for axis in ("E", "B"):
            errors += _axis_errors(grid.get(axis), ("statics", "grid", axis))
        try:
            n = grid["E"]["n"] * grid["B"]["n"]
            if n > MAX_GRID_POINTS:
                errors.append(f"statics.grid: {n} points is more than the supported {MAX_GRID_POINTS}")
        except (KeyError, TypeError):
            pass
    errors += _conventions_errors(config.get("statics"))
    dynamics = config.get("dynamics", {}) if isinstance(config.get("dynamics"), dict) else {}
    threshold = dynamics.get("contact_threshold", {})
    E_range = threshold.get("E_range") if isinstance(threshold, dict) else None
    if isinstance(E_range, list) and len(E_range) == 2 and all(isinstance(v, (int, float)) for v in E_range) \
            and not E_range[0] < E_range[1]:
        errors.append(f"dynamics.contact_threshold.E_range: the lower end ({E_range[0]}) must be below the "
                      f"upper ({E_range[1]})")
    errors += _scaling_errors(dynamics.get("threshold_scaling", {}))
    cases = dynamics.get("cases", {})
    if isinstance(cases, dict):
        for name, case in cases.items():
            if isinstance(case, dict):
                errors += _case_errors(name, case)
        errors += _figure_case_errors(config, cases, unknown)
    return errors


def _figure_case_errors(config, cases, unknown):
    """figures.fig4_cases, fig6_case and fig6_touching_case name dynamic cases. A name the user wrote that is not
    a case is reported by name; a default the user never wrote gets one message for its key, and none at all
    when an unknown key beside it (a misspelt ``figures`` or ``fig4_cases``) is the real error."""
    if not cases:
        return []
    known = ", ".join(sorted(map(str, cases)))
    written = config.get("figures") if isinstance(config.get("figures"), dict) else None
    figures = written or {}
    errors = []
    for name, default in (*FIGURE_CASES.items(), ("fig6_touching_case", None)):
        key = f"figures.{name}"
        if name in figures:
            value = figures[name]
            names = value if isinstance(value, list) else [value]
            errors += [f"{key}: {c!r} is not one of dynamics.cases ({known})" for c in names
                       if isinstance(c, str) and c not in cases]
            continue
        missing = [c for c in (default if isinstance(default, list) else [default] if default else [])
                   if c not in cases]
        beside = ("figures",) if written is not None else ()
        if not missing or any(where == beside for where, _, _ in unknown):
            continue
        errors.append(f"{key}: not set, and its default ({', '.join(default if isinstance(default, list) else [default])}) "
                      f"names {', '.join(missing)}, not among dynamics.cases ({known}): set {key} to cases defined there")
    return errors


def resolve_case(case: dict, solver: dict) -> tuple[dict, SolverOptions]:
    """One dynamic case as the numbers a run needs: (the physical case, its complete ``SolverOptions``).

    The physical case is E, B, G, k, the contact model (``contact``, ``delta``, ``film_amplitude``: the case's,
    else ``solver``'s, else ``dynamics.contact_model``'s; ``delta`` and ``film_amplitude`` are None for sharp
    runs) and the scales if known. The options are ``solver`` (the
    ``dynamics.solver`` section) with the case's own ``t_end`` and ``n_nodes``, built here once; a setting
    neither gives takes its default (``elastocap.dynamics.options.DEFAULT_SOLVER``).

    Dimensional cases go through `elastocap.params.parameters`; a dimensionless case has k given, or
    k = Gamma h0 / (3 E l) from tanner_gamma and aspect = h0/l.
    """
    options = SolverOptions.from_section({**solver, **{key: case[key] for key in ("t_end", "n_nodes") if key in case}})
    contact = case.get("contact", solver.get("contact", DEFAULT_CONTACT))
    is_film = contact == "film"
    run = {
        "contact": contact,
        "delta": case.get("delta", solver.get("delta", DEFAULT_DELTA)) if is_film else None,
        "film_amplitude": case.get("film_amplitude") if is_film else None,
    }
    if "dimensional" in case:
        d = dict(case["dimensional"])
        fluid = params.resolve_fluid(d.get("fluid"), d.get("viscosity"), d.get("density"), d.get("surface_tension"))
        dims = params.parameters(d["length"], d["h0"], stiffness=d.get("stiffness"), fluid=fluid,
                          tanner_gamma=d.get("tanner_gamma"))
        run.update(dims.as_dict())
        run.update(fluid=d.get("fluid"), viscosity=fluid.viscosity)
    else:
        d = case["dimensionless"]
        k = d["k"] if "k" in d else params.tanner_constant(d["E"], d["aspect"], d["tanner_gamma"])
        run.update(E=float(d["E"]), B=float(d["B"]), G=float(d["E"] * d["B"]), k=float(k))
    return run, options
