STATICS_CHUNKS = range(config["statics"]["chunks"])


rule statics_grid:
    output:
        "results/statics/grid.parquet",
    params:
        grid=canonical(config["statics"]["grid"]),
        code=script_code("statics_grid.py"),
    log:
        "logs/statics/grid.log",
    script:
        "../scripts/statics_grid.py"


rule statics_chunk:
    input:
        "results/statics/grid.parquet",
    output:
        equilibria="results/statics/chunks/{chunk}.equilibria.parquet",
        regime_map="results/statics/chunks/{chunk}.map.parquet",
    params:
        solver=statics_solver(),
        chunks=config["statics"]["chunks"],
        code=script_code("statics_chunk.py"),
    threads: config["statics"]["collocation"]["threads"]
    log:
        "logs/statics/chunk_{chunk}.log",
    script:
        "../scripts/statics_chunk.py"


rule statics_merge:
    input:
        equilibria=expand("results/statics/chunks/{chunk}.equilibria.parquet", chunk=STATICS_CHUNKS),
        regime_map=expand("results/statics/chunks/{chunk}.map.parquet", chunk=STATICS_CHUNKS),
    output:
        equilibria="results/statics/equilibria.parquet",
        regime_map="results/statics/regime_map.parquet",
        summary="results/tables/statics_summary.csv",
    params:
        code=script_code("statics_merge.py"),
    log:
        "logs/statics/merge.log",
    script:
        "../scripts/statics_merge.py"


rule statics_examples:
    output:
        "results/statics/example_profiles.parquet",
    params:
        examples=config["statics"]["examples"],
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("statics_examples.py"),
    log:
        "logs/statics/examples.log",
    script:
        "../scripts/statics_examples.py"


rule statics_edge:
    output:
        edge="results/tables/regime_I_edge.csv",
        exponents="results/tables/regime_I_edge_exponents.csv",
    params:
        edge=canonical(config["statics"]["edge"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("statics_edge.py"),
    log:
        "logs/statics/edge.log",
    script:
        "../scripts/statics_edge.py"


rule statics_other_convention:
    input:
        "results/statics/grid.parquet",
    output:
        equilibria="results/statics/other_convention/equilibria.parquet",
        regime_map="results/statics/other_convention/regime_map.parquet",
    params:
        solver=canonical(statics_solver() | {"allow_tensile": not config["statics"]["allow_tensile"]}),
        chunks=1,
        code=script_code("statics_chunk.py"),
    threads: config["statics"]["collocation"]["threads"]
    log:
        "logs/statics/other_convention.log",
    script:
        "../scripts/statics_chunk.py"


rule statics_conventions:
    output:
        "results/tables/fig2_conventions.csv",
    params:
        conventions=canonical(config["statics"]["conventions"]),
        code=script_code("statics_conventions.py"),
    log:
        "logs/statics/conventions.log",
    script:
        "../scripts/statics_conventions.py"


rule statics_folds:
    output:
        folds="results/tables/folds.csv",
        curves="results/tables/fold_curves.csv",
        points="results/tables/fold_points.csv",
        coexistence="results/tables/coexistence_I_I_II.csv",
    params:
        folds=canonical(config["statics"]["folds"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("statics_folds.py"),
    log:
        "logs/statics/folds.log",
    script:
        "../scripts/statics_folds.py"


rule statics_branch_diagrams:
    output:
        "results/statics/branch_diagrams.parquet",
    params:
        diagrams=canonical(config["statics"]["branch_diagrams"]),
        code=script_code("statics_branch_diagrams.py"),
    log:
        "logs/statics/branch_diagrams.log",
    script:
        "../scripts/statics_branch_diagrams.py"
