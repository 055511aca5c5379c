# An overlay, not a config of its own: given after another config file, it makes that config's reports read
# the committed records under paper_figs/<name>/ for every run not under results/ whose records stand for it
# (cgcivl/records.py), so only the runs without them are trained:
#   snakemake --cores 2 all --configfile config/config.yaml config/records.yaml
#   python -m cgcivl.records export --configfile config/config.yaml config/records.yaml   # after runs finish
# Snakemake merges the second file into the first key by key, so everything else (name, report.previous)
# stays the first config's. Without it, `snakemake --cores 2 table1` trains every run itself.
report:
  records: true
