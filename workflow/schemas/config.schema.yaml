$schema: "https://json-schema.org/draft/2020-12/schema"
title: cgcivl run configuration
description: >
  One scale of the pipeline (smoke, default, paper). Validated before any job starts, by the Snakefile
  (snakemake.utils.validate) and by `python -m cgcivl.plan`. Hyperparameters per method and dataset are
  not set here but in config/agents.yaml and config/per_dataset.yaml; `overrides` scales them.
type: object
additionalProperties: false
required: [name, methods, datasets, seeds, data, run, eval]
properties:
  name:
    description: outputs go to results/<name>/ and paper_figs/<name>/
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
  methods:
    description: methods to train
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]}
  datasets:
    description: datasets to generate and train on
    type: array
    minItems: 1
    uniqueItems: true
    items:
      enum:
        - pointmaze-medium-navigate-v0
        - pointmaze-large-navigate-v0
        - pointmaze-giant-navigate-v0
        - pointmaze-medium-stitch-v0
        - pointmaze-large-stitch-v0
        - pointmaze-giant-stitch-v0
        - antmaze-medium-navigate-v0
        - antmaze-large-navigate-v0
        - antmaze-giant-navigate-v0
        - antmaze-medium-stitch-v0
        - antmaze-large-stitch-v0
        - antmaze-giant-stitch-v0
        - humanoidmaze-medium-navigate-v0
        - humanoidmaze-large-navigate-v0
        - humanoidmaze-giant-navigate-v0
        - humanoidmaze-medium-stitch-v0
        - humanoidmaze-large-stitch-v0
        - humanoidmaze-giant-stitch-v0
        - cube-single-play-v0
        - cube-double-play-v0
        - cube-triple-play-v0
        - cube-quadruple-play-v0
        - scene-play-v0
        - puzzle-3x3-play-v0
        - puzzle-4x4-play-v0
        - puzzle-4x5-play-v0
        - puzzle-4x6-play-v0
  variants:
    description: "`default` is the paper's main setting; ablations name theirs"
    type: array
    minItems: 1
    uniqueItems: true
    # `default`, or parts joined by '_': nohf, noqd (CGCIVL's ablations), alpha<x> (Eq. 4's alpha, GCIVL,
    # HIQL, CGCIVL), eta<x> (CGCIVL's penalty coefficient); checked by cgcivl.config.parse_variant
    items: {type: string, minLength: 1}
    default: [default]
  named_variants:
    description: >
      variants this config defines by name: hyperparameter overrides for the methods listed (e.g. the
      candidates of a selection grid); a name can be combined with the built-in parts by '_'
    type: object
    default: {}
    propertyNames: {pattern: "^[a-z][a-z0-9-]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [methods, overrides]
      properties:
        methods: {type: array, minItems: 1, uniqueItems: true, items: {enum: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]}}
        overrides: {$ref: "#/$defs/hyperparameters"}
        method_overrides:
          description: per method, overrides applied after `overrides` (e.g. network sizes that differ by method)
          type: object
          propertyNames: {enum: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]}
          additionalProperties: {$ref: "#/$defs/hyperparameters"}
        seeds:
          description: the seeds this variant runs, of the config's (default all)
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: integer, minimum: 0}
        description: {type: string}
  seeds:
    description: training seeds; each is one cell per method x dataset x variant
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 0}
  data:
    type: object
    additionalProperties: false
    required: [episode_scale, seed]
    properties:
      episode_scale:
        description: >
          fraction of OGBench's training episodes to collect (1.0 = the protocol's full size); at least one
          training and one validation episode are always collected
        type: number
        exclusiveMinimum: 0
        maximum: 1
      seed:
        description: seed of dataset collection (one dataset per config, shared by all training seeds)
        type: integer
        minimum: 0
      official_dir:
        description: >
          a directory of OGBench's own <dataset>.npz and <dataset>-val.npz (downloaded elsewhere); datasets
          found there are validated and used as they are (episode_scale does not apply), others generated
        type: [string, "null"]
        default: null
  run:
    type: object
    additionalProperties: false
    required: [log_interval, eval_interval]
    properties:
      log_interval:
        description: gradient steps per compiled chunk; training metrics are averaged over a chunk
        type: integer
        minimum: 1
      eval_interval:
        description: gradient steps between evaluations; a multiple of log_interval
        type: integer
        minimum: 1
      checkpoint_interval:
        description: >
          gradient steps between training checkpoints (a multiple of log_interval; null: at every
          evaluation); a job killed and started again resumes from its last checkpoint
        type: [integer, "null"]
        minimum: 1
        default: null
      vmap_seeds:
        description: >
          train all seeds of a cell in one job, vmapped over seeds (faster where the device has room:
          measured in BENCHMARKS.md); per-seed files as with one job per seed, equal to float precision
        type: boolean
        default: false
      compile_cache:
        description: >
          keep XLA's compiled programs in results/<name>/jax_cache, so a job whose update was compiled
          before (another seed, a re-run) loads it instead of compiling again; the same executable, so
          the same numbers
        type: boolean
        default: true
      pin_cores:
        description: >
          pin each training job to `train_threads` cores no other training job holds (cgcivl.cores; a job
          finding none free runs unpinned): XLA otherwise spreads every job over all cores, and jobs side
          by side slow each other (BENCHMARKS.md)
        type: boolean
        default: false
      train_threads:
        description: CPU threads per training job (XLA intra-op threads)
        type: integer
        minimum: 1
        default: 1
      dataset_threads:
        description: worker processes per dataset job (collection runs in independently seeded chunks)
        type: integer
        minimum: 1
        default: 2
      evaluate:
        description: >
          play the evaluation tasks at every eval_interval (false: train only, eval.parquet holds no rows
          and no success is computed; for runs that choose open settings by value accuracy alone)
        type: boolean
        default: true
      progress:
        description: show a progress bar with steps/s on stderr
        type: boolean
        default: true
  eval:
    type: object
    additionalProperties: false
    required: [tasks, final_evals]
    properties:
      tasks:
        description: OGBench evaluation task ids
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 5}
      final_evals:
        description: >
          a run's final success is the mean over its last `final_evals` evaluations (OGBench: the last 3,
          at 800k, 900k and 1M steps)
        type: integer
        minimum: 1
      max_episode_steps:
        description: >
          end every evaluation episode after this many steps instead of at the task's own limit (null:
          the task's limit, OGBench's protocol). For a scale that only checks that the pipeline runs
          (smoke): an untrained policy plays every episode to the limit, and that is most of such a run's
          time. Such a run's success is not comparable with OGBench's; the tables' captions state the limit
        type: [integer, "null"]
        minimum: 1
        default: null
  overrides:
    description: >
      hyperparameter overrides on top of OGBench's defaults and per-dataset flags: `all` applies to every
      method that has the key, `<method>` to that method only
    type: object
    additionalProperties: false
    default: {}
    properties:
      all: {$ref: "#/$defs/hyperparameters"}
      gcbc: {$ref: "#/$defs/hyperparameters"}
      gcivl: {$ref: "#/$defs/hyperparameters"}
      gciql: {$ref: "#/$defs/hyperparameters"}
      qrl: {$ref: "#/$defs/hyperparameters"}
      crl: {$ref: "#/$defs/hyperparameters"}
      hiql: {$ref: "#/$defs/hyperparameters"}
      cgcivl: {$ref: "#/$defs/hyperparameters"}
  restrict:
    description: >
      run only the cells of these methods, datasets, variants and seeds (each optional), e.g.
      `--config restrict="{methods: [gcivl], seeds: [0]}"`; tables mark the rest "not run"
    type: [object, "null"]
    additionalProperties: false
    default: null
    properties:
      methods: {type: array, minItems: 1, items: {type: string}}
      datasets: {type: array, minItems: 1, items: {type: string}}
      variants: {type: array, minItems: 1, items: {type: string}}
      seeds:
        description: a list, or a mapping method -> list (each method's seeds, e.g. the runs a cut kept)
        oneOf:
          - {type: array, minItems: 1, items: {type: [integer, string]}}
          - type: object
            minProperties: 1
            additionalProperties: {type: array, minItems: 1, items: {type: [integer, string]}}
  figures:
    description: >
      the sweeps behind the paper's figures (each figure's training cells are planned by its rule);
      `seeds` defaults to the config's seeds
    type: object
    additionalProperties: false
    default: {}
    properties:
      seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
      fig1:
        description: success vs alpha (Eq. 4) of one method
        type: object
        additionalProperties: false
        required: [method, datasets, alphas]
        properties:
          method: {enum: [gcivl, hiql, cgcivl]}
          datasets: {$ref: "#/$defs/datasets"}
          alphas: {$ref: "#/$defs/probabilities"}
      fig3:
        description: value heatmaps with policy arrows over a point maze, for one goal
        type: object
        additionalProperties: false
        required: [dataset, variant, methods, seed, task]
        properties:
          dataset: {type: string, pattern: "^pointmaze-"}
          variant: {type: string, minLength: 1}
          methods: {type: array, minItems: 1, items: {enum: [gcivl, gciql, qrl, crl, hiql, cgcivl]}}
          seed: {type: integer, minimum: 0}
          task: {type: integer, minimum: 1, maximum: 5}
          points_per_cell: {type: integer, minimum: 1, default: 4}
      fig4:
        description: CGCIVL learning curves for several alpha
        type: object
        additionalProperties: false
        required: [datasets, alphas]
        properties:
          datasets: {$ref: "#/$defs/datasets"}
          alphas: {$ref: "#/$defs/probabilities"}
      fig5:
        description: CGCIVL learning curves for several penalty coefficients eta
        type: object
        additionalProperties: false
        required: [datasets, etas]
        properties:
          datasets: {$ref: "#/$defs/datasets"}
          etas: {type: array, minItems: 1, uniqueItems: true, items: {type: number, minimum: 0}}
      fig6:
        description: CGCIVL vs w/o HF vs w/o QD learning curves
        type: object
        additionalProperties: false
        required: [datasets]
        properties:
          datasets: {$ref: "#/$defs/datasets"}
      curves:
        description: >
          success vs gradient steps of every method of the config (default variant, Table 1's seeds, not
          figures.seeds), the mean over seeds and each seed, a panel per dataset (rule curves)
        type: object
        additionalProperties: false
        required: [datasets]
        properties:
          datasets: {$ref: "#/$defs/datasets"}
  report:
    description: what rule all renders beyond Table 1, the figures and runs.csv
    type: object
    additionalProperties: false
    default: {}
    properties:
      records:
        description: >
          reports read a run's committed records (paper_figs/<name>/runs/..., written by
          `python -m cgcivl.records export`) in place of its files under results/ where the run is not there
          and its records stand for it (their config hash is the cell's); a run without standing records is
          trained (cgcivl/records.py)
        type: boolean
        default: false
      previous:
        description: >
          an earlier Table 1 (a committed table1.csv of this pipeline, e.g. a run of older code) that rule
          reproduction sets beside this one, cell by cell, under the label given
        type: object
        additionalProperties: false
        required: [table1, label]
        properties:
          table1: {type: string, minLength: 1}
          label: {type: string, minLength: 1}
  analysis:
    description: "Section 3 value analysis (rules pair_truth, value_analysis): how many pairs, drawn how"
    type: object
    additionalProperties: false
    default: {}
    properties:
      sources: {type: integer, minimum: 1, default: 200}
      goals_per_source: {type: integer, minimum: 2, default: 32}
      seed: {type: integer, minimum: 0, default: 0}
      floor_margin:
        description: a value counts as below the discount floor when it is more than this below it
        type: number
        minimum: 0
        default: 5.0
      tie_steps:
        description: >
          advantage signs leave out a pair (s, g) and step x whose true distances D(s, g) and D(x, g) differ
          by less than this many steps (a near-tie, inside the truth's resolution)
        type: number
        minimum: 0
        default: 1.0
      report_seeds:
        description: >
          seeds whose Table 1 runs rule section3_report gathers into paper_figs/<name>/section3.{csv,md}
          (the value error per pair class of each method's run; empty: no report)
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: []
      report_datasets:
        description: >
          the datasets of those runs (Section 3 analyses large-stitch); empty: every dataset of the config
        type: array
        uniqueItems: true
        items: {type: string, minLength: 1}
        default: []
  exact:
    description: "the exact small problem of CGCIVL's mechanism (rule exact_problem, cgcivl.analysis.exact)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      steps: {type: integer, minimum: 1, default: 6000}
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [0, 1, 2]
      variants:
        description: the variants of cgcivl.analysis.exact.VARIANTS trained (default all); td_alone is needed
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}
  screen:
    description: >
      the rule of a declared screen (rule screen, cgcivl.report.screen): a reading's effect is its mean success
      minus the baseline variant's, a scale cell's minus scale_baseline's of the same method and seeds; an
      effect of at least `large` points is large, under `none` no effect (in a confirmation overlay: the
      screen's rule, which the confirmation is read by)
    type: object
    additionalProperties: false
    required: [baseline, readings, scale_baseline, scale, method, large, none]
    properties:
      baseline: {type: string}
      readings: {type: array, items: {type: string}}
      scale_baseline: {type: string}
      scale: {type: array, items: {type: string}}
      method: {enum: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]}
      large: {type: number, exclusiveMinimum: 0}
      none: {type: number, exclusiveMinimum: 0}
  confirmation:
    description: >
      a declared confirmation (rule confirmation, cgcivl.report.screen), an overlay on a screen's config whose
      `screen` rule it inherits: each of `readings`, large for the screen's method on `screen_dataset` in the
      screen's committed records under `screen_records`, reproduces if on at least `need` of this config's
      datasets its mean success is above the screen's baseline's by more than the larger of the two seed stds
    type: object
    additionalProperties: false
    required: [screen_records, screen_dataset, readings, need]
    properties:
      screen_records: {type: string}
      screen_dataset: {type: string}
      readings: {type: array, minItems: 1, uniqueItems: true, items: {type: string}}
      need: {type: integer, minimum: 1}
  selection:
    description: >
      the criterion of rule selection (cgcivl.analysis.selection): candidates pass when at most
      max_below_floor of all pairs lie more than analysis.floor_margin below the discount floor and, with at least
      min_unconnected unconnected pairs, those are not over-estimated on average; the lowest mean |error|
      on in-trajectory and connected pairs wins
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_below_floor: {type: number, minimum: 0, maximum: 1, default: 0.01}
      min_unconnected: {type: integer, minimum: 1, default: 10}
  experts:
    description: >
      overrides of the low-level SAC experts' settings (config/experts.yaml) per kind, for the ant and
      humanoid mazes; the paper scale uses OGBench's settings unchanged
    type: object
    additionalProperties: false
    default: {}
    properties:
      ant: {$ref: "#/$defs/expert"}
      humanoid: {$ref: "#/$defs/expert"}
$defs:
  datasets:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "-v0$"}
  probabilities:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, minimum: 0, maximum: 1}
  expert:
    type: object
    additionalProperties: false
    properties:
      train_steps: {type: integer, minimum: 1}
      seed_steps: {type: integer, minimum: 0}
      update_every: {type: integer, minimum: 1}
      lr: {type: number, exclusiveMinimum: 0}
      batch_size: {type: integer, minimum: 1}
      actor_hidden_dims: {$ref: "#/$defs/hidden_dims"}
      critic_hidden_dims: {$ref: "#/$defs/hidden_dims"}
      critic_layer_norm: {type: boolean}
      q_aggregation: {enum: [min, mean]}
      discount: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      tau: {type: number, exclusiveMinimum: 0, maximum: 1}
      target_entropy_multiplier: {type: number}
      backup_entropy: {type: boolean}
      init_temperature: {type: number, exclusiveMinimum: 0}
      buffer_size: {type: integer, minimum: 1}
      env_steps_per_chunk: {type: integer, minimum: 1}
      log_interval: {type: integer, minimum: 1}
      seed: {type: integer, minimum: 0}
      gate:
        type: object
        additionalProperties: false
        properties:
          directions: {type: integer, minimum: 1}
          steps: {type: integer, minimum: 1}
          min_speed: {type: number}
          smoke:
            type: boolean
            description: >
              a smoke gate: measures and records the velocities and passes whatever they are, for CI-sized
              experts that cannot walk; the gate's record and every dataset collected with it say so
  hidden_dims:
    type: array
    minItems: 1
    items: {type: integer, minimum: 1}
  probability:
    type: number
    minimum: 0
    maximum: 1
  hyperparameters:
    type: object
    additionalProperties: false
    properties:
      train_steps: {type: integer, minimum: 1}
      batch_size: {type: integer, minimum: 1}
      lr: {type: number, exclusiveMinimum: 0}
      discount: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      tau: {type: number, exclusiveMinimum: 0, maximum: 1}
      expectile: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      alpha: {type: number, minimum: 0}
      layer_norm: {type: boolean}
      const_std: {type: boolean}
      gc_negative: {type: boolean}
      value_hidden_dims: {$ref: "#/$defs/hidden_dims"}
      actor_hidden_dims: {$ref: "#/$defs/hidden_dims"}
      value_p_curgoal: {$ref: "#/$defs/probability"}
      value_p_trajgoal: {$ref: "#/$defs/probability"}
      value_p_randomgoal: {$ref: "#/$defs/probability"}
      value_geom_sample: {type: boolean}
      actor_p_curgoal: {$ref: "#/$defs/probability"}
      actor_p_trajgoal: {$ref: "#/$defs/probability"}
      actor_p_randomgoal: {$ref: "#/$defs/probability"}
      actor_geom_sample: {type: boolean}
      eval_episodes: {type: integer, minimum: 1}
      actor_loss: {enum: [ddpgbc, awr]}
      actor_log_q: {type: boolean}
      latent_dim: {type: integer, minimum: 1}
      iqe_dim_per_component: {type: integer, minimum: 1}
      quasimetric_type: {enum: [iqe]}
      eps: {type: number, exclusiveMinimum: 0}
      rep_dim: {type: integer, minimum: 1}
      subgoal_steps: {type: integer, minimum: 1}
      high_alpha: {type: number, minimum: 0}
      low_alpha: {type: number, minimum: 0}
      low_actor_rep_grad: {type: boolean}
      goal_alpha: {$ref: "#/$defs/probability"}
      distill_alpha: {$ref: "#/$defs/probability"}
      distill_geom_sample: {type: boolean}
      eta: {type: number, minimum: 0}
      rho: {type: number, minimum: 0}
      penalty_phi: {enum: [softplus, linear, convex_distance]}
      penalty_phi_scale: {type: number, exclusiveMinimum: 0}
      penalty_phi_offset: {type: number}
      distill_mask_low: {type: [number, "null"]}
      distill_mask_high: {type: [number, "null"]}
      policy_value: {enum: [theta_v, theta_d]}
      dist_value: {enum: [neg_distance, discounted]}
      distill_form: {enum: [regression, constrained]}
      distill_eps: {type: number, exclusiveMinimum: 0}
      split_by_trajectory: {type: boolean}
      td_bootstrap: {enum: [target, theta_d]}
      flat_alpha: {type: number, minimum: 0}
      hierarchical: {type: boolean}
      quasimetric_distillation: {type: boolean}
