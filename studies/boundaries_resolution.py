"""The dynamic map's boundaries on chosen B rows at two resolutions (n_nodes), side by side.

    PYTHONPATH=. python studies/boundaries_resolution.py --B 1.2 2 4 8 --nodes 41 81 --out boundaries_41_81.csv

Each row runs the map's E axis (config/config.yaml ``dynamics.map``) and traces its crossings
(``elastocap.studies.boundaries``) at each n_nodes; the crossings are paired by kind and order on the row, and
the relative difference of E_boundary printed with the run counts and CPU of each resolution.
"""

from __future__ import annotations

import argparse
import time

import pandas as pd
import yaml

from elastocap.studies.boundaries import trace_rows
from elastocap.studies.dynamic_map import map_options


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--B", type=float, nargs="+", default=[1.2, 2.0, 4.0, 8.0])
    ap.add_argument("--nodes", type=int, nargs="+", default=[41, 81])
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--out", default="boundaries_resolution.csv")
    args = ap.parse_args()
    config = yaml.safe_load(open(args.config))
    cfg = config["dynamics"]["map"]
    tables = []
    for B in args.B:
        for n in args.nodes:
            c = {**cfg, "n_nodes": n}
            start = time.process_time()
            crossings, runs = trace_rows([B], c, map_options(c, config["dynamics"]["solver"]),
                                         rel_tol=cfg["boundaries"]["rel_tol"])
            crossings["rank"] = crossings.groupby("kind").cumcount()
            crossings["n_nodes"] = n
            crossings["row_runs"], crossings["row_cpu_s"] = len(runs), runs["cpu_s"].sum()
            print(f"n_nodes {n} B {B}: {len(crossings)} crossings, {len(runs)} runs, "
                  f"{runs['cpu_s'].sum():.1f} s run CPU ({time.process_time() - start:.1f} s)", flush=True)
            print(crossings.drop(columns=["reason"]).to_string(), flush=True)
            tables.append(crossings)
            pd.concat(tables, ignore_index=True).to_csv(args.out, index=False)
    table = pd.concat(tables, ignore_index=True)
    if len(args.nodes) < 2:
        return
    lo, hi = (table[table["n_nodes"] == n].set_index(["B", "kind", "rank"]) for n in args.nodes)
    both = lo[["E_boundary", "outcome_below", "outcome_above", "status"]].join(
        hi[["E_boundary", "outcome_below", "outcome_above", "status"]], how="outer", lsuffix=f"_{args.nodes[0]}",
        rsuffix=f"_{args.nodes[1]}")
    both["rel_diff"] = both[f"E_boundary_{args.nodes[1]}"] / both[f"E_boundary_{args.nodes[0]}"] - 1
    with pd.option_context("display.width", 250, "display.max_columns", 20, "display.max_rows", 200):
        print(both)


if __name__ == "__main__":
    main()
