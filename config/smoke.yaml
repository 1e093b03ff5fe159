# CI smoke run: a 20 x 15 grid and two short dynamic runs; finishes in well under two minutes on 2 cores.
statics:
  grid:
    E: {min: 0.1, max: 1000.0, n: 20, spacing: log}
    B: {min: 1.0, max: 10.0, n: 15, spacing: log}
  chunks: 2
  conventions:              # B = 2 is a node of this axis (the statements are read there)
    grid:
      E: {min: 0.1, max: 1000.0, n: 40, spacing: log}
      B: {min: 1.0, max: 10.0, n: 10, spacing: linear}
  folds: {B: {min: 1.0, max: 10.0, n: 11, spacing: log}, curve_points: 401}
  branch_diagrams: {n_zm: 201}

dynamics:
  solver:
    n_nodes: 41
    rtol: 1.0e-5
  contact_threshold: {extra_B: [2.0], E_range: [5.0, 40.0], rel_tol: 0.1, bracket_width: 0.1, n_nodes: 21,
                      rtol: 1.0e-5, check: {B: [2.0], n_nodes: 41}}
  threshold_scaling:
    n_nodes: [21]
    rtol: 1.0e-5
    threshold_rel_tol: 1.0e-2
    eps: {min: 0.01, max: 0.3, n: 2}
    models:
      - {name: sharp, contact: sharp, sides: [below]}
      - {name: film_1e-2, contact: film, delta: 1.0e-2, sides: [above]}
  tanner_sensitivity: {check: null}   # the smoke's solver is already at the check resolution
  map:                      # one B row across the film contact threshold: one boundary (contact) traced
    grid:
      E: {min: 8.0, max: 16.0, n: 2, spacing: log}
      B: {min: 2.0, max: 2.0, n: 1, spacing: log}
    n_nodes: 21
    chunks: 2
    boundaries: {rel_tol: 0.02, extra_B: [], chunks: 1}
  cases:
    fig4a: {dimensional: {length: 0.022, h0: 0.00018, fluid: V100}}
    rigid: {dimensionless: {E: 0.001, B: 2.0, k: 0.0}}

figures:
  dpi: 60
  formats: [png]
  fig4_cases: [fig4a]
  fig6_case: fig4a

robustness: {n_points: 4, chunks: 1, max_cpu_s: 30.0, in_default_target: true}   # 4 of the sweep's points, 8 runs
