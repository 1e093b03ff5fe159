"""elastocap: elastocapillary rise between two flexible sheets clamped at their tops.

Reproduces and extends Duprat, Aristoff & Stone (2011), J. Fluid Mech. 679, "Dynamics of elastocapillary
rise". The physics lives in this package; Snakemake lives in ``workflow/``; the equations are in
``docs/model.md``.

The public API, the same functions the command line runs (``python -m elastocap params | equilibria |
simulate``), each in a module of its own and re-exported here:

* :func:`parameters` (``elastocap.params``): a dimensional set-up -> E, B, G, k and the scales (model.md
  section 1);
* :func:`equilibria` (``elastocap.statics.api``): every admissible static branch at one (E, B), a DataFrame
  (model.md section 2);
* :func:`simulate` (``elastocap.dynamics.api``): one dynamic run, a :class:`SimulationResult` (model.md
  section 3).

``import elastocap`` loads none of the solvers (CasADi, scipy, pandas) and none of its own modules: each name
is imported on first access, and the functions import their solvers when called.
"""

__version__ = "0.1.0"

__all__ = ["parameters", "equilibria", "simulate", "Dimensionless", "SimulationResult", "RunStatus",
           "SolverOptions"]

_HOME = {
    "parameters": "elastocap.params",
    "equilibria": "elastocap.statics.api",
    "simulate": "elastocap.dynamics.api",
    "Dimensionless": "elastocap.params",
    "SimulationResult": "elastocap.dynamics.simulate",
    "RunStatus": "elastocap.dynamics.status",
    "SolverOptions": "elastocap.dynamics.options",
}
"""Each public name and the module it lives in."""


def __getattr__(name):
    if name in _HOME:
        import importlib

        return getattr(importlib.import_module(_HOME[name]), name)
    raise AttributeError(f"module 'elastocap' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_HOME))
