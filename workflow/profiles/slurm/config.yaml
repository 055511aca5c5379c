# Snakemake profile for a SLURM cluster with GPUs (snakemake-executor-plugin-slurm, in environment.lock):
#   snakemake --profile workflow/profiles/slurm all --configfile config/paper.yaml
# Edit the partition names (and add slurm_account if your cluster wants one) before the first run.
# Snakemake runs on the login node and submits one SLURM job per rule instance; the jobs use the same
# virtual environment (install CUDA jax into it for the GPUs, README "Run on a SLURM cluster").
executor: slurm
jobs: 200                  # SLURM jobs in flight at once
retries: 2                 # a preempted or node-failed job is submitted again; training resumes from its checkpoint
latency-wait: 120          # shared file systems show outputs late
rerun-incomplete: true
keep-going: true           # one failed cell does not stop the other cells
max-status-checks-per-second: 1
default-resources:
  slurm_partition: cpu     # dataset generation, evaluation maps, tables and figures
  mem_mb: 8000
  runtime: 60              # minutes
set-resources:
  train:
    slurm_partition: gpu
    gpu: 1
    mem_mb: 32000          # a paper-size job with the largest dataset (puzzle-4x6, 5M steps) in memory
                           # (runtime: the rule's, 12 h per million steps)
  expert:
    slurm_partition: gpu
    gpu: 1
    mem_mb: 16000
    runtime: 2880
  dataset:
    mem_mb: 16000
    runtime: 720           # CPUs: the rule's threads (run.dataset_threads)
