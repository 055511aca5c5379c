# An overlay, not a config of its own: given after another config file, it makes that config's runs leave
# committed records (report.run_rows; results/README.md, "Committed run rows"). That is how this
# repository's own default run is carried over several machine sessions, since results/ does not outlive
# the machine: each finished run's rows, run.json copy and value analysis are committed under
# paper_figs/default/ as it finishes, and later sessions train only the runs without them.
#   snakemake --cores 2 all --configfile config/config.yaml config/run-records.yaml
# Snakemake merges the second file into the first key by key, so everything else (name, report.previous)
# stays the default's. Without it, `snakemake --cores 2 table1` trains every run itself and ignores the
# committed records.
report:
  run_rows: true
