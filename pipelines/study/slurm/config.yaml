# Snakemake 7.21 profile: every pack and member of the study is one Slurm job (snakemake --slurm).
# Use: pipelines/paper-study.sh ... --slurm   (or snakemake --profile pipelines/study/slurm ...)
# Set your partition and account with --default-resources on the command line, e.g.
#   pipelines/paper-study.sh --preset fast --members 4 --out DIR --slurm -- \
#     --default-resources slurm_partition=compute slurm_account=myproject runtime=720
# A member that hits its wall-time limit is rerun by the next invocation of the same command.
slurm: true
jobs: 64
latency-wait: 60
rerun-incomplete: true
default-resources:
  - runtime=720
  - mem_mb=4000
