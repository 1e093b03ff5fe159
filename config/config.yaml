# Full reproduction of Duprat, Aristoff & Stone (2011). Every key is described in
# workflow/schemas/config.schema.yaml; dimensional values are SI (m, N m, Pa s, kg/m^3, N/m).
statics:
  grid:                     # 400 x 300 = 120,000 (E, B) pairs, as in the paper's Fig. 2
    E: {min: 0.1, max: 1000.0, n: 400, spacing: log}
    B: {min: 1.0, max: 10.0, n: 300, spacing: log}
  chunks: 4
  allow_tensile: false
  examples: [[7.2, 1.7], [12.0, 1.9], [192.0, 3.9]]

dynamics:
  solver:
    n_nodes: 81
    rtol: 1.0e-6
    t_end: 1.0e+15          # a safety bound: every run stops at a verified rest long before
    zm0: null               # 1e-3 where the early-time profile fits (every default case), lower for large E
    contact: film           # the paper's experiments keep a liquid film between touching sheets
    delta: 1.0e-2           # film thickness in units of h0 (1.8 um for h0 = 0.18 mm)
  map:                      # the dynamic regime map: 48 x 32 runs to rest, film model, Tanner with h0/l = 0.0072
    grid:
      E: {min: 1.0, max: 300.0, n: 48, spacing: log}
      B: {min: 1.2, max: 8.0, n: 32, spacing: log}
    aspect: 0.0072
    tanner_gamma: 60.0
    contact: film
    delta: 1.0e-2
    n_nodes: 41             # statuses and final regimes agree with 81 nodes (README)
    rtol: 1.0e-5            # final regimes and relations agree with 1e-6 (README)
    h_max_rel: 1.0          # steps as long as the error allows on the way to rest (rows stay 5 % apart in T)
    chunks: 16
    boundaries:             # every outcome change between neighbours bisected in ln E to 0.5 % of E
      rel_tol: 0.005
      extra_B: [2.0, 4.0]   # with the map's 1.2 and 8: the rows the README compares with the statics
      chunks: 8
  tanner_sensitivity:       # "50 < Gamma < 70 give similar results" (paper section 3): reruns at each Gamma
    gammas: [50.0, 60.0, 70.0]
    cases: [fig4a, fig4b, fig4c, fig6_touching]
    threshold: true         # and the contact threshold above at each Gamma
    check: {n_nodes: 41, rtol: 1.0e-5}
  viscosity_collapse: {reference_fluid: V100}   # the oils rerun at V100's density (a common B)
  cases:
    # Fig. 4: h0 = 0.18 mm, V100, glass sheets (Bs = 0.022 N m)
    fig4a: {dimensional: {length: 0.022, h0: 0.00018, fluid: V100}}
    fig4b: {dimensional: {length: 0.025, h0: 0.00018, fluid: V100}}
    fig4c: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}}
    # the viscosity trio at l = 25 mm (Fig. 5's collapse); V100 at 25 mm is fig4b
    V10_l25: {dimensional: {length: 0.025, h0: 0.00018, fluid: V10}}
    V50_l25: {dimensional: {length: 0.025, h0: 0.00018, fluid: V50}}
    # the family of sheet lengths at h0 = 0.18 mm (Figs. 3 and 5)
    V100_l10: {dimensional: {length: 0.010, h0: 0.00018, fluid: V100}}
    V100_l15: {dimensional: {length: 0.015, h0: 0.00018, fluid: V100}}
    V100_l20: {dimensional: {length: 0.020, h0: 0.00018, fluid: V100}}
    V100_l30: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}}
    V100_l40: {dimensional: {length: 0.040, h0: 0.00018, fluid: V100}}
    V100_l50: {dimensional: {length: 0.050, h0: 0.00018, fluid: V100}}
    # V10 and V50 at three more lengths for Fig. 3(a)
    V10_l15: {dimensional: {length: 0.015, h0: 0.00018, fluid: V10}}
    V10_l20: {dimensional: {length: 0.020, h0: 0.00018, fluid: V10}}
    V10_l30: {dimensional: {length: 0.030, h0: 0.00018, fluid: V10}}
    V50_l15: {dimensional: {length: 0.015, h0: 0.00018, fluid: V50}}
    V50_l20: {dimensional: {length: 0.020, h0: 0.00018, fluid: V50}}
    V50_l30: {dimensional: {length: 0.030, h0: 0.00018, fluid: V50}}
    # the paper's regime-III example of Fig. 2
    fig2_III: {dimensionless: {E: 192.0, B: 3.9, tanner_gamma: 60.0, aspect: 0.0072}}
    # the film thickness towards the sharp limit (delta -> 0) for the touching Fig. 4(c) case, and the
    # sharp idealisation itself for the touching cases
    fig4c_film_3e-3: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, delta: 3.0e-3}
    fig4c_film_1e-3: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, delta: 1.0e-3}
    fig4c_film_3e-4: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, delta: 3.0e-4}
    fig4c_film_3e-2: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, delta: 3.0e-2}
    fig4c_film_1e-1: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, delta: 1.0e-1}
    fig4c_film_3e-1: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, delta: 3.0e-1}
    fig4c_sharp: {dimensional: {length: 0.035, h0: 0.00018, fluid: V100}, contact: sharp}
    # the paper's other touching cases over the film thickness (effective film thickness, film_thickness.csv)
    V100_l30_film_3e-2: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}, delta: 3.0e-2}
    V100_l30_film_1e-1: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}, delta: 1.0e-1}
    V100_l30_film_3e-1: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}, delta: 3.0e-1}
    V100_l30_film_3e-3: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}, delta: 3.0e-3}
    V100_l30_film_1e-3: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}, delta: 1.0e-3}
    V100_l40_film_3e-2: {dimensional: {length: 0.040, h0: 0.00018, fluid: V100}, delta: 3.0e-2}
    V100_l40_film_1e-1: {dimensional: {length: 0.040, h0: 0.00018, fluid: V100}, delta: 1.0e-1}
    V100_l40_film_3e-1: {dimensional: {length: 0.040, h0: 0.00018, fluid: V100}, delta: 3.0e-1}
    V100_l40_film_3e-3: {dimensional: {length: 0.040, h0: 0.00018, fluid: V100}, delta: 3.0e-3}
    V100_l40_film_1e-3: {dimensional: {length: 0.040, h0: 0.00018, fluid: V100}, delta: 1.0e-3}
    V100_l50_film_3e-2: {dimensional: {length: 0.050, h0: 0.00018, fluid: V100}, delta: 3.0e-2}
    V100_l50_film_1e-1: {dimensional: {length: 0.050, h0: 0.00018, fluid: V100}, delta: 1.0e-1}
    V100_l50_film_3e-1: {dimensional: {length: 0.050, h0: 0.00018, fluid: V100}, delta: 3.0e-1}
    V100_l50_film_3e-3: {dimensional: {length: 0.050, h0: 0.00018, fluid: V100}, delta: 3.0e-3}
    V100_l50_film_1e-3: {dimensional: {length: 0.050, h0: 0.00018, fluid: V100}, delta: 1.0e-3}
    # the Fig. 6 case moved just above the computed contact threshold at B = 2 (E = 11.88), so that it touches
    fig6_touching: {dimensionless: {E: 12.0, B: 2.0, tanner_gamma: 60.0, aspect: 0.0072}}
    V100_l30_sharp: {dimensional: {length: 0.030, h0: 0.00018, fluid: V100}, contact: sharp}
    fig4b_sharp: {dimensional: {length: 0.025, h0: 0.00018, fluid: V100}, contact: sharp}

analysis:
  t_star_fraction: 0.99
  t_prime_departure: 0.05
  plateau_exponent: 0.05

figures:
  fig6_touching_case: fig6_touching
  dpi: 150
  formats: [png, pdf]

robustness:                 # `snakemake -j2 robustness`: 512 Sobol points over the input space, each with both contact models
  n_points: 512
  seed: 2011
  chunks: 8
  max_cpu_s: 30.0           # each run's CPU budget (status max_cpu); the slowest run that ends otherwise: 1.8 s
  in_default_target: false
