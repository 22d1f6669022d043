# Snakemake 7.21 profile (its built-in Slurm executor): every pack and every member of the study
# is one Slurm job; merging, comparing and the report run where Snakemake runs (docs/study.md).
# Use: pipelines/paper-study.sh ... --slurm   (or snakemake --profile pipelines/study/slurm ...);
# pipelines/accuracy-cost.sh --slurm uses it too (its packs and runs are the jobs).
# Name your partition and account on the command line, e.g.
#   pipelines/paper-study.sh --preset fast --members 4 --out DIR --slurm -- \
#     --default-resources slurm_partition=compute slurm_account=myproject
# A job's cores (--cpus-per-task) are the rule's threads; its wall time and memory are the pack
# and member rules' resources in pipelines/study/Snakefile: change one with e.g.
#   --set-resources member:runtime=1440
# Snakemake polls Slurm every 30 s (--max-status-checks-per-second above 1 is lowered to that).
# A member that hits its wall-time limit is rerun by the next invocation of the same command.
slurm: true
jobs: 64
latency-wait: 60
rerun-incomplete: true
