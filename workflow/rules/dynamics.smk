rule dynamics_simulate:
    output:
        parameters="results/dynamics/{case}/parameters.json",
        trajectory="results/dynamics/{case}/trajectory.parquet",
        profiles="results/dynamics/{case}/profiles.parquet",
        events="results/dynamics/{case}/events.csv",
        result="results/dynamics/{case}/result.json",
    params:
        run=case_run,
        code=script_code("dynamics_simulate.py"),
    log:
        "logs/dynamics/{case}/simulate.log",
    benchmark:
        "logs/benchmarks/dynamics_simulate/{case}.tsv"
    script:
        "../scripts/dynamics_simulate.py"


rule dynamics_contact_threshold:
    output:
        summary=report("results/tables/contact_threshold.csv", caption="../report/contact_threshold.rst",
                       category="Dynamics"),
        runs="results/tables/contact_threshold_runs.csv",
    params:
        threshold=canonical(config["dynamics"]["contact_threshold"]),
        map_B=canonical(config["dynamics"]["map"]["grid"]["B"]),
        solver=canonical(config["dynamics"]["solver"]),
        code=script_code("dynamics_contact_threshold.py"),
    log:
        "logs/dynamics/contact_threshold.log",
    benchmark:
        "logs/benchmarks/dynamics_contact_threshold.tsv"
    script:
        "../scripts/dynamics_contact_threshold.py"


MAP = config["dynamics"]["map"]
MAP_RUNS = {key: value for key, value in MAP.items() if key != "boundaries"}
MAP_CHUNKS = range(MAP["chunks"])
BOUNDARIES = MAP["boundaries"]
BOUNDARY_CHUNKS = range(BOUNDARIES["chunks"])


rule dynamics_map_chunk:
    output:
        "results/dynamics/map/chunk_{chunk}.parquet",
    params:
        map=canonical(MAP_RUNS),
        solver=canonical(config["dynamics"]["solver"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("dynamics_map_chunk.py"),
    log:
        "logs/dynamics/map/chunk_{chunk}.log",
    script:
        "../scripts/dynamics_map_chunk.py"


rule dynamics_map_merge:
    input:
        expand("results/dynamics/map/chunk_{chunk}.parquet", chunk=MAP_CHUNKS),
    output:
        map="results/dynamics/map.parquet",
        summary=report("results/tables/dynamic_map_summary.csv", caption="../report/dynamic_regime_map.rst",
                       category="Dynamics"),
    params:
        code=script_code("dynamics_map_merge.py"),
    log:
        "logs/dynamics/map/merge.log",
    script:
        "../scripts/dynamics_map_merge.py"


SCALING = config["dynamics"]["threshold_scaling"]
SCALING_JOBS = [f"{m['name']}_N{n}" for m in SCALING["models"] for n in SCALING["n_nodes"]]


def scaling_params(wildcards):
    model = next(m for m in SCALING["models"] if m["name"] == wildcards.model)
    return canonical({k: v for k, v in SCALING.items() if k not in ("models", "laws", "n_nodes")}
                     | {"model": model, "n_nodes": int(wildcards.n)})


rule dynamics_threshold_scaling_model:
    output:
        "results/dynamics/threshold_scaling/{model}_N{n}.csv",
    wildcard_constraints:
        n="[0-9]+",
    params:
        scaling=scaling_params,
        solver=canonical(config["dynamics"]["solver"]),
        code=script_code("dynamics_threshold_scaling_model.py"),
    log:
        "logs/dynamics/threshold_scaling/{model}_N{n}.log",
    benchmark:
        "logs/benchmarks/dynamics_threshold_scaling/{model}_N{n}.tsv"
    script:
        "../scripts/dynamics_threshold_scaling_model.py"


rule dynamics_threshold_scaling:
    input:
        expand("results/dynamics/threshold_scaling/{job}.csv", job=SCALING_JOBS),
    output:
        table=report("results/tables/threshold_scaling.csv", caption="../report/threshold_scaling.rst",
                     category="Dynamics"),
        laws="results/tables/threshold_scaling_laws.csv",
    params:
        laws=canonical(SCALING["laws"]),
        code=script_code("dynamics_threshold_scaling.py"),
    log:
        "logs/dynamics/threshold_scaling/merge.log",
    script:
        "../scripts/dynamics_threshold_scaling.py"


rule dynamics_boundaries_chunk:
    input:
        map="results/dynamics/map.parquet",
    output:
        crossings="results/dynamics/boundaries/chunk_{chunk}.csv",
        runs="results/dynamics/boundaries/runs_{chunk}.parquet",
    params:
        map=canonical(MAP_RUNS),
        boundaries=canonical(BOUNDARIES),
        solver=canonical(config["dynamics"]["solver"]),
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("dynamics_boundaries_chunk.py"),
    log:
        "logs/dynamics/boundaries/chunk_{chunk}.log",
    script:
        "../scripts/dynamics_boundaries_chunk.py"


rule dynamics_boundaries_merge:
    input:
        crossings=expand("results/dynamics/boundaries/chunk_{chunk}.csv", chunk=BOUNDARY_CHUNKS),
        runs=expand("results/dynamics/boundaries/runs_{chunk}.parquet", chunk=BOUNDARY_CHUNKS),
    output:
        crossings="results/dynamics/boundaries.csv",
        runs="results/dynamics/boundary_runs.parquet",
        against_statics="results/tables/dynamic_boundaries.csv",
        summary="results/tables/dynamic_boundaries_summary.csv",
    params:
        map=canonical(MAP_RUNS),
        boundaries=canonical(BOUNDARIES),
        allow_tensile=config["statics"]["allow_tensile"],
        code=script_code("dynamics_boundaries_merge.py"),
    log:
        "logs/dynamics/boundaries/merge.log",
    script:
        "../scripts/dynamics_boundaries_merge.py"
