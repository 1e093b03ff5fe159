#!/usr/bin/env bash
# Stand-in for sbatch: run the job script given as the last argument in the background and print an id.
set -euo pipefail
jobscript="${@: -1}"
mkdir -p logs/cluster
log="logs/cluster/$(basename "$jobscript").log"
nohup bash "$jobscript" >"$log" 2>&1 &
echo "$!"
