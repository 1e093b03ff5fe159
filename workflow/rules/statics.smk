rule statics_grid:
    output:
        "results/statics/grid.parquet",
    params:
        grid=canonical(config["statics"]["grid"]),
    log:
        "logs/statics/grid.log",
    script:
        "../scripts/statics_grid.py"
