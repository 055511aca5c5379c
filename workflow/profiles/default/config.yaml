# Used automatically by Snakemake (workflow/profiles/default): a 2-core, 24 GB machine.
cores: 2
resources:
  mem_mb: 22000
default-resources:
  mem_mb: 2000
  runtime: 60
rerun-incomplete: true
show-failed-logs: true
