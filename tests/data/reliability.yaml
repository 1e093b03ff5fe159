# Tiny configuration for tests/test_reliability.py: a 12 x 10 grid in 2 chunks, one short rigid case,
# a short regime-I edge and small figures, so that a whole run takes seconds.
statics:
  grid:
    E: {min: 0.1, max: 1000.0, n: 12, spacing: log}
    B: {min: 1.0, max: 10.0, n: 10, spacing: log}
  chunks: 2
  edge:
    B: {min: 1.05, max: 1000.0, n: 8, spacing: log}

dynamics:
  solver:
    rtol: 1.0e-5
  map:
    grid:
      E: {min: 3.0, max: 30.0, n: 2, spacing: log}
      B: {min: 2.0, max: 2.0, n: 1, spacing: log}
    n_nodes: 21
    chunks: 2
  cases:
    rigid: {dimensionless: {E: 0.001, B: 2.0, k: 0.0}, n_nodes: 21}

figures:
  dpi: 40
  formats: [png]
  fig4_cases: [rigid]
  fig6_case: rigid
