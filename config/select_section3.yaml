# Overlay on config/select.yaml: the Section 3 table of pointmaze-large-stitch-v0 re-measured
# with CGCIVL's chosen open choices (now its defaults in config/agents.yaml) beside GCIVL, on Table 1's
# seed 0, at the default scale, with no task evaluated, on the selection runs' pairs and ground truth:
#   snakemake --cores 2 --configfile config/select.yaml config/select_section3.yaml -- \
#     results/select/analysis/{gcivl,cgcivl}/pointmaze-large-stitch-v0/default/seed0/section3.csv
methods: [gcivl, cgcivl]
datasets: [pointmaze-large-stitch-v0]
variants: [default]
seeds: [0]
