# The confirmation of "Scale or reading" (REPRODUCTION.md): each reading that was large on the screen
# (pointmaze-large-stitch-v0) beside CGCIVL as configured on the other five point-maze rows, with the screen's
# steps (200k), sizes, seeds (6-8) and evaluation. An overlay on the screen's config, whose named variants and
# rule it inherits: a reading reproduces if on at least four of the five rows its mean is above A's by more
# than the larger of the two cells' seed standard deviations (rule confirmation; it refuses a reading that
# was not large on the screen, read from the screen's committed records).
#   snakemake --cores 2 confirmation --configfile config/scale_or_reading.yaml config/scale_or_reading_confirm.yaml
name: scale_or_reading_confirm
methods: [cgcivl]
datasets: [pointmaze-medium-navigate-v0, pointmaze-large-navigate-v0, pointmaze-giant-navigate-v0,
           pointmaze-medium-stitch-v0, pointmaze-giant-stitch-v0]
variants: [default, r2-tight, r1-expectile]
confirmation:
  screen_records: paper_figs/scale_or_reading   # the screen's committed runs, where each reading's class is read
  screen_dataset: pointmaze-large-stitch-v0
  readings: [r2-tight, r1-expectile]   # large on the screen (rule confirmation re-reads each class from the records)
  need: 4                 # rows of the five
