"""elastocap: elastocapillary rise between two flexible sheets clamped at their tops.

Reproduces and extends Duprat, Aristoff & Stone (2011), J. Fluid Mech. 679, "Dynamics of
elastocapillary rise". The physics lives in this package; Snakemake lives in ``workflow/``.
"""

__version__ = "0.1.0"
