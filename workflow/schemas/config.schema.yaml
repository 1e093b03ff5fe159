$schema: "https://json-schema.org/draft/2020-12/schema"
title: elastocap workflow configuration
description: >
  Names follow Duprat, Aristoff & Stone (2011): E the elastocapillary number, B the Bond number, k the
  dimensionless Tanner constant, Zm = zm/l, T = t/tau_ve. Dimensional inputs are SI units.
type: object
additionalProperties: false
$defs:
  positive:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e+12
  axis:
    type: object
    additionalProperties: false
    required: [min, max, n]
    properties:
      min: {$ref: "#/$defs/positive"}
      max: {$ref: "#/$defs/positive"}
      n: {type: integer, minimum: 1, maximum: 100000}
      spacing: {type: string, enum: [log, linear], default: log}
  fluid_name:
    type: string
    enum: [V10, V50, V100]
  case:
    type: object
    additionalProperties: false
    description: one dynamic run, given either dimensionally or dimensionlessly (not both)
    properties:
      dimensional:
        type: object
        additionalProperties: false
        required: [length, h0]
        properties:
          length: {$ref: "#/$defs/positive", description: sheet length l in m}
          h0: {$ref: "#/$defs/positive", description: half the clamped gap in m}
          stiffness: {$ref: "#/$defs/positive", default: 0.022, description: bending stiffness per unit width Bs in N m}
          fluid: {$ref: "#/$defs/fluid_name"}
          viscosity: {$ref: "#/$defs/positive", description: Pa s}
          density: {$ref: "#/$defs/positive", description: kg/m^3}
          surface_tension: {$ref: "#/$defs/positive", description: N/m}
          tanner_gamma: {type: number, minimum: 0, maximum: 1.0e+6, default: 60, description: Tanner's Gamma; 0 disables the dynamic contact angle}
      dimensionless:
        type: object
        additionalProperties: false
        required: [E, B]
        properties:
          E: {$ref: "#/$defs/positive"}
          B: {$ref: "#/$defs/positive"}
          k: {type: number, minimum: 0, maximum: 1.0e+6, description: Tanner constant k = Gamma h0 / (3 E l); 0 disables it}
          tanner_gamma: {type: number, minimum: 0, maximum: 1.0e+6}
          aspect: {$ref: "#/$defs/positive", description: h0 / l}
      contact: {type: string, enum: [sharp, film]}
      delta: {$ref: "#/$defs/positive", description: residual film thickness (film contact)}
      film_amplitude: {$ref: "#/$defs/positive", description: disjoining-pressure amplitude; default E}
      t_end: {$ref: "#/$defs/positive", description: end time in units of tau_ve}
      n_nodes: {type: integer, minimum: 8, maximum: 4000}
properties:
  statics:
    type: object
    additionalProperties: false
    default: {}
    properties:
      grid:
        type: object
        additionalProperties: false
        required: [E, B]
        properties:
          E: {$ref: "#/$defs/axis"}
          B: {$ref: "#/$defs/axis"}
      chunks: {type: integer, minimum: 1, maximum: 100000, default: 4}
      allow_tensile: {type: boolean, default: false, description: accept tensile tip/edge contact forces}
      collocation:
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_nodes: {type: integer, minimum: 4, maximum: 200, default: 8,
                    description: "Chebyshev nodes per region of the verifying collocation (the default of every statics
                      call, elastocap.statics.collocation.DEFAULT_NODES); the sharp wet-region solution is a
                      quintic, which any n >= 2 reproduces up to rounding"}
          tol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-2, default: 1.0e-11}
          threads: {type: integer, minimum: 1, maximum: 256, default: 1}
      agreement:
        type: object
        additionalProperties: false
        default: {}
        properties:
          zm: {type: number, exclusiveMinimum: 0, default: 1.0e-10}
          zc: {type: number, exclusiveMinimum: 0, default: 1.0e-9}
      examples:
        type: array
        default: [[7.2, 1.7], [12.0, 1.9], [192.0, 3.9]]
        items: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2}
      edge:
        type: object
        additionalProperties: false
        default: {}
        description: the upper edge of regime I, E_I(B), located by bisection in E on its own B axis
        properties:
          B: {$ref: "#/$defs/axis", default: {min: 1.05, max: 1000.0, n: 80, spacing: log}}
          E_range: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2, default: [1.0e-3, 1.0e+5]}
          fits:
            type: object
            default: {small_B: [1.1, 3.0], large_B: [100.0, 1000.0]}
            additionalProperties: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2}
      folds:
        type: object
        additionalProperties: false
        default: {}
        description: >
          results/tables/folds.csv (every fold of I, II, III at each B of the axis and of B_extra),
          fold_curves.csv, fold_points.csv (cusps, the lowest B of I + I + II coexistence) and
          coexistence_I_I_II.csv (its E interval at each B of the axis above that lowest B);
          elastocap.statics.folds
        properties:
          B: {$ref: "#/$defs/axis", default: {min: 1.0, max: 10.0, n: 91, spacing: log}}
          B_extra: {type: array, items: {$ref: "#/$defs/positive"}, default: [2.0, 5.0, 7.5, 10.0]}
          E_range: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2, default: [0.1, 1000.0]}
          curve_points: {type: integer, minimum: 10, maximum: 1000000, default: 4001,
                         description: zm samples of each fold and edge curve in fold_curves.csv}
          coexistence_bracket: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2,
                                default: [6.72, 6.8],
                                description: B with no and with I + I + II coexistence, bracketing its lowest B}
      branch_diagrams:
        type: object
        additionalProperties: false
        default: {}
        description: results/statics/branch_diagrams.parquet, every static branch of I, II, III against E
        properties:
          B: {type: array, items: {$ref: "#/$defs/positive"}, default: [2.0, 5.0, 7.5]}
          E_range: {type: array, items: {$ref: "#/$defs/positive"}, minItems: 2, maxItems: 2, default: [1.0, 300.0]}
          n_zm: {type: integer, minimum: 10, maximum: 1000000, default: 2001}
      conventions:
        type: object
        additionalProperties: false
        default: {}
        description: >
          results/tables/fig2_conventions.csv: the map under each admissibility convention of
          elastocap.statics.conventions and which reproduce the paper's three Fig. 2 statements; the
          grid needs a B row within 5 % of B = 2, where the statements are read
        properties:
          grid:
            type: object
            additionalProperties: false
            default: {}
            properties:
              E: {$ref: "#/$defs/axis", default: {min: 0.1, max: 1000.0, n: 400, spacing: log}}
              B: {$ref: "#/$defs/axis", default: {min: 1.0, max: 10.0, n: 46, spacing: linear}}
    required: [grid]
  dynamics:
    type: object
    additionalProperties: false
    default: {}
    properties:
      solver:
        type: object
        additionalProperties: false
        default: {}
        description: numerical settings of every dynamic run (elastocap.dynamics.options.SolverOptions) and the cases' default contact physics
        properties:
          n_nodes: {type: integer, minimum: 8, maximum: 4000, default: 81}
          rtol: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-6}
          t_end: {type: number, exclusiveMinimum: 0, maximum: 1.0e+20, default: 1.0e+15, description: safety bound in units of tau_ve; runs stop at a verified rest}
          zm0: {type: [number, "null"], exclusiveMinimum: 0, maximum: 0.05, default: null,
                description: "start height; null: 1e-3 where the early-time profile fits, lower for large E (model.md section 3.5)"}
          steady_tol: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 1.0e-6,
                       description: "at rest when T |dZm/dT| stays below this while T doubles"}
          max_steps: {type: integer, minimum: 1, maximum: 100000000, default: 200000}
          max_cpu_s: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6, default: 600.0,
                      description: CPU budget of one run in seconds (status max_cpu)}
          max_switches: {type: integer, minimum: 1, maximum: 100000, default: 40}
          h_max_rel: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.05,
                      description: largest step as a fraction of T}
          row_spacing_rel: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.05,
                            description: "largest gap between trajectory rows as a fraction of T (rows inside a longer step from the stepper's interpolant)"}
          profiles_per_decade: {type: integer, minimum: 1, maximum: 100, default: 4}
          contact: {type: string, enum: [sharp, film], default: film,
                    description: "the cases' default contact model (physics, elastocap.dynamics.contact_model)"}
          delta: {$ref: "#/$defs/positive", default: 1.0e-2,
                  description: "the cases' default film thickness in units of h0 (physics, elastocap.dynamics.contact_model)"}
          film_contact_factor: {type: number, exclusiveMinimum: 1, maximum: 100, default: 1.5,
                                description: film states count as touching where H <= this times delta}
          atol_rel: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-3,
                     description: "the stepper's absolute error tolerance as a fraction of rtol (atol = atol_rel rtol)"}
          max_order: {type: integer, minimum: 2, maximum: 5, default: 5,
                      description: highest order of the variable-order BDF stepper (2 is plain BDF2)}
          newton_tol: {type: number, minimum: 1.0e-14, maximum: 1.0e-6, default: 1.0e-10,
                       description: "a Newton iterate is accepted when every row's residual is below this relative
                         to the sum of the magnitudes of that row's terms"}
          stop_at_contact: {type: boolean, default: false,
                            description: "end a run at the first contact of the sheets (status contact_reached)"}
      contact_threshold:
        type: object
        additionalProperties: false
        default: {}
        description: >
          results/tables/contact_threshold.csv: E_c(B) of the sharp model, the E above which the run touches on
          the way, bisected in ln E on every B row of dynamics.map.grid (and extra_B), each run to rest
          (dynamics.solver.t_end is only a safety bound), Tanner with tanner_gamma and aspect = h0/l
        properties:
          enabled: {type: boolean, default: true}
          extra_B: {type: array, items: {$ref: "#/$defs/positive"}, default: [2.0, 4.0],
                    description: rows beside the map's B rows (B = 2 is the paper's Fig. 4(b) and 6 row)}
          aspect: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.0072, description: h0 / l (Fig. 4b)}
          tanner_gamma: {type: number, minimum: 0, maximum: 1.0e+6, default: 60}
          E_range:
            type: array
            items: {$ref: "#/$defs/positive"}
            minItems: 2
            maxItems: 2
            default: [5.0, 40.0]
            description: the first row's bracket, and the bounds of every row's search
          rel_tol: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-3,
                    description: bisection until E_above / E_below <= 1 + rel_tol}
          bracket_width: {type: number, exclusiveMinimum: 0, maximum: 10, default: 5.0e-3,
                          description: "each next row starts from the curve extrapolated from the rows done,
                            times (1 + bracket_width)^(-1, +1), widened until it holds"}
          n_nodes: {type: integer, minimum: 8, maximum: 4000, default: 41}
          rtol: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-6}
          h_max_rel: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.05,
                      description: "largest step of the bisection runs as a fraction of T (dynamics.solver.h_max_rel for these runs; 1 moved E_c at B = 2 by a time error)"}
          check:
            type: object
            additionalProperties: false
            default: {}
            description: the final bracket of the rows nearest these B values run again at n_nodes (check_status)
            properties:
              B: {type: array, items: {$ref: "#/$defs/positive"}, default: [1.2, 2.0, 8.0]}
              n_nodes: {type: integer, minimum: 8, maximum: 4000, default: 81}
      threshold_scaling:
        type: object
        additionalProperties: false
        default: {}
        description: >
          results/tables/threshold_scaling.csv: t*, tau_wait, min H(0) and the contact time against
          eps = (E - E_c) / E_c at fixed B, each model about its own threshold E_c (bisected, runs to rest), at
          every resolution of n_nodes; threshold_scaling_laws.csv: local exponents, plateaux and verdicts
        properties:
          enabled: {type: boolean, default: true}
          B: {$ref: "#/$defs/positive", default: 2.0}
          aspect: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.0072}
          tanner_gamma: {type: number, minimum: 0, maximum: 1.0e+6, default: 60}
          E_guess: {$ref: "#/$defs/positive", default: 11.85,
                    description: "each model's bisection starts from E_guess (1 + bracket_width)^(-1, +1)"}
          bracket_width: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.05}
          threshold_rel_tol: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 2.0e-6}
          eps:
            type: object
            additionalProperties: false
            default: {}
            description: "|eps| from min to max, n values evenly spaced in ln |eps|, on each side asked for"
            properties:
              min: {$ref: "#/$defs/positive", default: 1.0e-4}
              max: {$ref: "#/$defs/positive", default: 0.3}
              n: {type: integer, minimum: 2, maximum: 200, default: 9}
          n_nodes: {type: array, items: {type: integer, minimum: 8, maximum: 4000}, minItems: 1, default: [41, 81]}
          rtol: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-6}
          models:
            type: array
            minItems: 1
            default:
              - {name: sharp, contact: sharp, sides: [below, above]}
              - {name: film_1e-2, contact: film, delta: 1.0e-2, sides: [below, above]}
              - {name: film_1e-3, contact: film, delta: 1.0e-3, sides: [below, above]}
            items:
              type: object
              additionalProperties: false
              required: [name, contact, sides]
              properties:
                name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
                contact: {type: string, enum: [sharp, film]}
                delta: {$ref: "#/$defs/positive"}
                sides: {type: array, minItems: 1, uniqueItems: true, items: {type: string, enum: [below, above]}}
          laws:
            type: object
            additionalProperties: false
            default: {}
            properties:
              tolerance: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.05,
                          description: "a plateau: local exponents within this of their mean (local slopes within
                            this fraction, for a logarithm)"}
              min_points: {type: integer, minimum: 3, maximum: 100, default: 4}
      map:
        type: object
        additionalProperties: false
        description: >
          the dynamic regime map: one run to rest per (E, B) grid point, k = Gamma h0 / (3 E l) from
          tanner_gamma and aspect = h0 / l (or a fixed k), split into chunks jobs
        properties:
          enabled: {type: boolean, default: true}
          grid:
            type: object
            additionalProperties: false
            required: [E, B]
            default: {E: {min: 1.0, max: 300.0, n: 48, spacing: log}, B: {min: 1.2, max: 8.0, n: 32, spacing: log}}
            properties:
              E: {$ref: "#/$defs/axis"}
              B: {$ref: "#/$defs/axis"}
          aspect: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.0072, description: h0 / l}
          tanner_gamma: {type: number, minimum: 0, maximum: 1.0e+6, default: 60}
          k: {type: [number, "null"], minimum: 0, maximum: 1.0e+6, default: null,
              description: a fixed Tanner constant instead of tanner_gamma and aspect}
          contact: {type: string, enum: [sharp, film], default: film,
                    description: "the cases' default contact model (physics, elastocap.dynamics.contact_model)"}
          delta: {$ref: "#/$defs/positive", default: 1.0e-2,
                  description: "the cases' default film thickness in units of h0 (physics, elastocap.dynamics.contact_model)"}
          n_nodes: {type: integer, minimum: 8, maximum: 4000, default: 41}
          rtol: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-5,
                 description: "local error tolerance of the map's runs (final regimes and relations agree with 1e-6)"}
          h_max_rel: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 1.0,
                      description: "largest step of the map's and boundaries' runs as a fraction of T (dynamics.solver.h_max_rel for these runs; rows stay log-spaced by row_spacing_rel)"}
          chunks: {type: integer, minimum: 1, maximum: 100000, default: 16}
          boundaries:
            type: object
            additionalProperties: false
            default: {}
            description: >
              the map's boundaries traced: on every B row (and extra_B), each pair of neighbouring points whose
              outcome (contact, coalescence, final regime, relation to the statics) differs is bisected in ln E
              until the bracket is below rel_tol of E; B rows split into chunks jobs
            properties:
              enabled: {type: boolean, default: true}
              rel_tol: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.005,
                        description: "largest bracket (E_above - E_below) / E_boundary of a located crossing"}
              extra_B:
                type: array
                items: {$ref: "#/$defs/positive"}
                default: [2.0, 4.0]
                description: B rows traced beside the map's own (each runs the map's E axis first)
              chunks: {type: integer, minimum: 1, maximum: 100000, default: 8}
        default: {}
      tanner_sensitivity:
        type: object
        additionalProperties: false
        default: {}
        description: >
          the paper's "50 < Gamma < 70 give similar results": the listed cases and the contact threshold rerun
          at each Tanner Gamma (results/tables/tanner_sensitivity.csv; a case of dynamics.cases missing from
          the list is reported as not run)
        properties:
          enabled: {type: boolean, default: true}
          gammas:
            type: array
            items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
            minItems: 1
            uniqueItems: true
            default: [50.0, 60.0, 70.0]
          cases:
            type: array
            items: {type: string}
            uniqueItems: true
            default: [fig4a, fig4b, fig4c, fig6_touching]
          threshold: {type: boolean, default: true, description: also bisect dynamics.contact_threshold at each Gamma}
          check:
            type: [object, "null"]
            additionalProperties: false
            default: {n_nodes: 41, rtol: 1.0e-5}
            description: >
              a second resolution for every run of the study (its own run at each Gamma, the reference included),
              so that the outcome and the changes are reported at two resolutions; null to skip
            properties:
              n_nodes: {type: integer, minimum: 8, maximum: 4000}
              rtol: {type: number, exclusiveMinimum: 0, maximum: 0.1}
            required: [n_nodes, rtol]
      viscosity_collapse:
        type: object
        additionalProperties: false
        default: {}
        description: >
          the oils' collapse (paper Fig. 5): cases of dynamics.cases that differ only in the fluid compared at
          equal T, and rerun with the density of reference_fluid (a common B) (results/tables/viscosity_collapse.csv)
        properties:
          enabled: {type: boolean, default: true}
          reference_fluid: {$ref: "#/$defs/fluid_name", default: V100}
      cases:
        type: object
        default: {}
        propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
        additionalProperties: {$ref: "#/$defs/case"}
  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      t_star_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.99}
      t_prime_departure: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05}
      plateau_exponent: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05,
                         description: a plateau is where d ln Zm / d ln T stays below this}
      settled_exponent: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 1.0e-3,
                         description: a run is settled when its final local exponent is below this}
      exponent_smoothing: {type: number, minimum: 0, maximum: 10, default: 0.0}
      final_value: {type: string, enum: [last_row, equilibrium], default: last_row,
                    description: "t*: the final zm from the run's last row or from the matching static equilibrium"}
      contact_gap: {type: [number, "null"], minimum: 0, default: null,
                    description: "override: the tips count as touching when H(0) is below this (default: the
                      regime labels of the run, dynamics.solver.film_contact_factor for film runs)"}
      t_prime_t_min: {type: number, minimum: 0, default: 0.0}
      power_law_windows:
        type: object
        default: {}
        description: "override: a fixed window [T0, T1] (units of tau_ve) for a stage (early, wedge, late) of
          power_laws.csv instead of the plateau of n(T)"
        propertyNames: {enum: [early, wedge, late]}
        additionalProperties:
          type: array
          items: {$ref: "#/$defs/positive"}
          minItems: 2
          maxItems: 2
      fits:
        type: object
        default: {early: [1.0e-5, 1.0e-3], wedge: [1.0e-2, 1.0e-1], late: [0.3, 3.0]}
        description: fixed-window power-law fits [T0, T1] in units of tau_ve, per named law (the fit_* columns of
          dynamics_measures; the stage exponents of power_laws.csv come from n(T))
        additionalProperties:
          type: array
          items: {$ref: "#/$defs/positive"}
          minItems: 2
          maxItems: 2
  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      dpi: {type: integer, minimum: 30, maximum: 1200, default: 150}
      formats:
        type: array
        default: [png, pdf]
        minItems: 1
        uniqueItems: true
        items: {type: string, enum: [png, pdf, svg]}
      fig4_cases: {type: array, items: {type: string}, default: [fig4a, fig4b, fig4c], maxItems: 6}
      fig6_case: {type: string, default: fig4b}
      fig6_touching_case: {type: [string, "null"], default: null,
                           description: a case of dynamics.cases drawn beside fig6_case in Fig. 6 (one that touches)}
      family_h0: {$ref: "#/$defs/positive", default: 0.00018, description: "h0 (m) of the sheet-length family of Figs. 3a and 5"}
  robustness:
    type: object
    additionalProperties: false
    default: {}
    description: >
      the robustness sweep (elastocap.studies.robustness.RobustnessOptions; target `robustness`):
      n_points scrambled Sobol points over the documented input space (model.md section 3.8), each run with both
      contact models at the
      default numerics with a CPU budget, its end state checked against the statics
    properties:
      n_points: {type: integer, minimum: 1, maximum: 1000000, default: 512}
      seed: {type: integer, minimum: 0, default: 2011, description: seed of the Sobol scrambling}
      chunks: {type: integer, minimum: 1, maximum: 1000, default: 8}
      max_cpu_s: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5, default: 30.0,
                  description: CPU budget of each run in seconds (status max_cpu)}
      in_default_target: {type: boolean, default: false,
                          description: also build the sweep with the default target (snakemake -j2)}
required: [statics]
