# A 2-core, 24 GB machine, used when named: `snakemake --profile workflow/profiles/default table1`. Snakemake
# does not pick it up on its own (its automatic workflow profile is profiles/default beside the Snakefile,
# and would override a cluster profile's keys), so README's commands say what they need without it.
cores: 2
resources:
  mem_mb: 22000
default-resources:
  mem_mb: 2000
  runtime: 60
rerun-incomplete: true
show-failed-logs: true
