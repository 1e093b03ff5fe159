# A stand-in cluster for testing the cluster path without one: every job goes through
# snakemake-executor-plugin-cluster-generic to a submit script that runs it on this machine.
executor: cluster-generic
cluster-generic-submit-cmd: "profiles/local-cluster/submit.sh"
jobs: 2
latency-wait: 10
rerun-incomplete: true
