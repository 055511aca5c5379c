import csv
import io as _io

import pytest
import yaml

from cgcivl import config as C
from cgcivl import plan
from conftest import REPO


def smoke():
    return yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())


@pytest.mark.parametrize("name", ["config.yaml", "smoke.yaml", "paper.yaml", "long.yaml", "scale_or_reading.yaml"])
def test_every_config_file_is_valid(name):
    cfg = C.load(REPO / "config" / name)
    assert C.cells(cfg)


def rejected(cfg) -> str:
    with pytest.raises(C.ConfigError) as err:
        C.load(cfg)
    return str(err.value)


def test_unknown_top_level_key_is_named():
    cfg = smoke()
    cfg["trian"] = {}
    assert "'trian' was unexpected" in rejected(cfg)


def test_unknown_method_names_value_and_allowed():
    cfg = smoke()
    cfg["methods"] = ["gcivl", "sac"]
    msg = rejected(cfg)
    assert "methods.1" in msg and "'sac' is not one of ['gcbc', 'gcivl', 'gciql', 'qrl', 'crl', 'hiql', 'cgcivl']" in msg


def test_unknown_dataset_lists_allowed():
    cfg = smoke()
    cfg["datasets"] = ["pointmaze-tiny-navigate-v0"]
    msg = rejected(cfg)
    assert "datasets.0" in msg and "pointmaze-medium-navigate-v0" in msg


@pytest.mark.parametrize("key, value, where", [
    ("train_steps", -5, "overrides.all.train_steps"),
    ("eval_episodes", 0, "overrides.all.eval_episodes"),
    ("discount", 1.5, "overrides.all.discount"),
    ("value_p_trajgoal", 1.2, "overrides.all.value_p_trajgoal"),
    ("learning_rate", 0.1, "overrides.all"),
])
def test_out_of_range_hyperparameters(key, value, where):
    cfg = smoke()
    cfg["overrides"]["all"][key] = value
    assert where in rejected(cfg)


def test_empty_seed_list():
    cfg = smoke()
    cfg["seeds"] = []
    assert "seeds" in rejected(cfg)


def test_eval_interval_must_divide():
    cfg = smoke()
    cfg["run"]["eval_interval"] = 300
    assert "run.eval_interval=300 must be a multiple of run.log_interval=250" in rejected(cfg)


def test_goal_probabilities_must_sum_to_one():
    cfg = smoke()
    cfg["overrides"]["gcivl"] = {"value_p_curgoal": 0.5}
    assert "must sum to 1" in rejected(cfg)


def test_layering_order():
    cfg = smoke()
    cfg["overrides"]["gcivl"] = {"alpha": 3.0}
    cfg = C.load(cfg)
    navigate = C.resolve(cfg, C.Cell("gcivl", "pointmaze-medium-navigate-v0", "default", 0))
    stitch = C.resolve(cfg, C.Cell("gcivl", "pointmaze-medium-stitch-v0", "default", 0))
    assert navigate["alpha"] == 3.0                      # method override beats per-dataset flag
    assert navigate["value_hidden_dims"] == [64, 64]     # `all` beats OGBench's default
    assert navigate["actor_p_trajgoal"] == 1.0 and stitch["actor_p_trajgoal"] == 0.5  # per-dataset flag
    assert navigate["expectile"] == 0.9                  # OGBench default untouched
    paper = C.load(REPO / "config" / "paper.yaml")
    giant = C.resolve(paper, C.Cell("gcivl", "pointmaze-giant-stitch-v0", "default", 0))
    assert giant["discount"] == 0.995 and giant["train_steps"] == 1_000_000 and giant["batch_size"] == 1024


def test_dataset_protocol_scales_episodes():
    cfg = C.load(smoke())
    proto = C.dataset_protocol(cfg, "pointmaze-medium-stitch-v0")
    assert proto["num_train_episodes"] == 50 and proto["num_val_episodes"] == 5
    assert proto["max_episode_steps"] == 201 and proto["action_noise"] == 0.5
    paper = C.load(REPO / "config" / "paper.yaml")
    assert C.dataset_protocol(paper, "pointmaze-giant-navigate-v0")["num_train_episodes"] == 500


def test_plan_prints_every_cell(capsys):
    assert plan.main(["--configfile", str(REPO / "config" / "smoke.yaml")]) == 0
    rows = list(csv.DictReader(_io.StringIO(capsys.readouterr().out)))
    assert len(rows) == 7 * 2 * 2 + 2 * 2 * 2  # + nohf and noqd for CGCIVL
    assert list(rows[0])[:5] == ["method", "dataset", "variant", "seed", "train_steps"]
    assert {"batch_size", "value_hidden_dims", "value_p_randomgoal", "actor_p_trajgoal"} <= set(rows[0])
    gcivl = next(r for r in rows if r["method"] == "gcivl")
    assert gcivl["value_hidden_dims"] == "[64, 64]" and gcivl["train_steps"] == "500"
    gcbc = next(r for r in rows if r["method"] == "gcbc")
    assert gcbc["value_hidden_dims"] == "" and gcbc["actor_hidden_dims"] == "[64, 64]"  # GCBC has no value net


def test_plan_reports_bad_config(tmp_path, capsys):
    cfg = smoke()
    cfg["methods"] = ["nope"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    assert plan.main(["--configfile", str(bad)]) == 2
    assert "'nope' is not one of" in capsys.readouterr().err


def test_paper_scale_plans_every_cell_with_the_papers_steps():
    cfg = C.load("config/paper.yaml")
    cells = C.cells(cfg)
    assert len(cells) == 7 * 27 * 8 and len({c.dataset for c in cells}) == 27
    steps = {(c.method, c.dataset): C.resolve(cfg, c)["train_steps"] for c in cells if c.seed == 0}
    longer = {("cgcivl", "antmaze-giant-stitch-v0"): 2_000_000, ("cgcivl", "humanoidmaze-giant-navigate-v0"): 3_000_000,
              ("cgcivl", "humanoidmaze-giant-stitch-v0"): 3_000_000}
    for key, n in steps.items():
        assert n == longer.get(key, 1_000_000), key
    fig_cells = set(C.all_cells(cfg)) - set(cells)
    assert {c.variant for c in fig_cells} >= {"alpha0.1", "eta0", "eta1", "nohf", "noqd"}


def test_restrict_seeds_per_method_keeps_each_methods_own_seeds():
    cfg = C.load("config/long.yaml")
    cfg["restrict"] = {"seeds": {"gcivl": [0, 1, 2], "hiql": ["0", "1"], "qrl": [0]}}  # --config passes strings
    C.check_semantics(cfg)
    kept = {(c.method, c.seed) for c in C.cells(cfg)}
    assert kept == {("gcivl", 0), ("gcivl", 1), ("gcivl", 2), ("hiql", 0), ("hiql", 1), ("qrl", 0)}  # no cgcivl
    for bad, message in (({"dqn": [0]}, "methods \\['dqn'\\] not in"), ({"qrl": [7]}, "\\[7\\] not in"),
                         ({"qrl": ["x"]}, "restrict.seeds.qrl: \\['x'\\] are not")):
        cfg["restrict"] = {"seeds": bad}
        with pytest.raises(C.ConfigError, match=message):
            C.check_semantics(cfg)


def test_restrict_datasets_cuts_each_figures_panels_to_the_kept_datasets():
    """A render restricted to the datasets that have finished draws those panels of each figure (the
    curves of every Table 1 row, the sweeps' kept rows) and trains nothing of the others."""
    cfg = C.load("config/config.yaml")
    cfg["restrict"] = {"datasets": ["pointmaze-medium-navigate-v0", "pointmaze-large-stitch-v0"]}
    assert C.figure_spec(cfg, "curves")["datasets"] == ["pointmaze-medium-navigate-v0", "pointmaze-large-stitch-v0"]
    assert C.figure_spec(cfg, "fig4")["datasets"] == ["pointmaze-large-stitch-v0"]
    assert {c.dataset for c in C.figure_cells(cfg, "fig4")} == {"pointmaze-large-stitch-v0"}
    assert C.figure_spec(cfg, "fig4")["alphas"] == cfg["figures"]["fig4"]["alphas"]  # the rest as configured
    assert len(cfg["figures"]["fig4"]["datasets"]) == 2  # the config itself is not changed
    del cfg["restrict"]
    assert C.figure_spec(cfg, "curves")["datasets"] == cfg["figures"]["curves"]["datasets"]


def test_a_sweep_point_with_table1s_hyperparameters_reads_table1s_run():
    """Fig. 4's alpha 0.9 on a navigate dataset and 0.5 on a stitch one, and Fig. 5's eta 0.01, are CGCIVL's
    configured values there: those points read Table 1's runs and are not trained a second time."""
    cfg = C.load("config/config.yaml")
    ln, ls = "pointmaze-large-navigate-v0", "pointmaze-large-stitch-v0"
    same = {("fig4", ln, "alpha0.9"), ("fig4", ls, "alpha0.5"), ("fig5", ln, "eta0.01"), ("fig5", ls, "eta0.01")}
    for fig in ("fig1", "fig3", "fig4", "fig5", "fig6"):
        for cell, run in zip(C.figure_cells(cfg, fig), C.figure_runs(cfg, fig), strict=True):
            if (fig, cell.dataset, cell.variant) in same:
                assert run == C.Cell(cell.method, cell.dataset, "default", cell.seed), cell
                assert C.resolve(cfg, cell) == C.resolve(cfg, run)
            else:
                assert run == cell, cell
    runs = C.all_cells(cfg)
    assert len(runs) == len(set(runs)) == 126 + 24 + 2 + (24 - 6) + (18 - 6) + 24  # fig1, 3, 4, 5, 6's own
    assert not {(c.method, c.dataset, c.variant) for c in runs} & {("cgcivl", d, v) for _, d, v in same}
    cfg["overrides"]["cgcivl"] = {"goal_alpha": 0.3}  # no longer the sweep's value: the point trains
    assert C.Cell("cgcivl", ln, "alpha0.9", 0) in C.figure_runs(cfg, "fig4")


def test_long_scale_is_the_papers_steps_on_the_large_stitch_row():
    cfg = C.load("config/long.yaml")
    cells = C.cells(cfg)
    assert {(c.method, c.seed) for c in cells} == {(m, s) for m in ("cgcivl", "gcivl", "hiql", "qrl") for s in (0, 1, 2)}
    assert {c.dataset for c in cells} == {"pointmaze-large-stitch-v0"}
    default = C.load("config/config.yaml")
    for cell in cells:
        hp, short = C.resolve(cfg, cell), C.resolve(default, cell)
        assert hp["train_steps"] == 1_000_000 and hp["eval_interval"] == 100_000 and hp["eval_episodes"] == 20
        assert hp["final_evals"] == 3  # 800k, 900k, 1M
        same = {k for k in hp if k not in ("train_steps", "eval_interval", "eval_episodes", "final_evals")}
        assert {k: hp[k] for k in same} == {k: short[k] for k in same}  # the default scale's sizes otherwise
    assert C.figure_cells(cfg, "curves") == cells and C.all_cells(cfg) == cells
    assert C.report_cells(cfg) == [c for c in cells if c.seed == 0]


def test_report_cells_skip_methods_without_a_value():
    cfg = smoke()
    assert C.report_cells(cfg) == []
    cfg["analysis"] = {"report_seeds": [1]}
    picked = C.report_cells(cfg)
    assert picked and {c.seed for c in picked} == {1} and not {"gcbc", "crl"} & {c.method for c in picked}
    assert {c.dataset for c in picked} == set(cfg["datasets"])  # no report_datasets: every dataset
    cfg["analysis"]["report_datasets"] = [cfg["datasets"][1]]
    assert C.report_cells(cfg) == [c for c in picked if c.dataset == cfg["datasets"][1]]
    cfg["analysis"]["report_datasets"] = ["pointmaze-medium-stich-v0"]
    with pytest.raises(C.ConfigError, match=r"analysis.report_datasets: \['pointmaze-medium-stich-v0'\] not in"):
        C.check_semantics(cfg)


@pytest.mark.parametrize("variant, said", [
    ("alpha1.5", "alpha=1.5 outside [0, 1]"),
    ("eta-1", "unknown part 'eta-1'"),
    ("nohq", "unknown part 'nohq'"),
    ("alpha0.50", "write the part 'alpha0.50' as 'alpha0.5'"),  # one folder per cell
])
def test_bad_variants_name_the_value_and_what_is_allowed(variant, said):
    cfg = smoke()
    cfg["variants"] = ["default", variant]
    assert said in rejected(cfg)


def test_a_sweep_point_is_the_same_variant_built_from_data_or_named():
    point = C.sweep_point("eta", 1.0)
    assert (point.name, point.methods, point.overrides) == ("eta1", frozenset({"cgcivl"}), {"eta": 1.0})
    assert C.parse_variant("eta1") == point and C.parse_variant("noqd_eta1").overrides == {
        "quasimetric_distillation": False, "eta": 1.0}
    cfg = C.load(smoke())
    fig5 = {c.variant for c in C.figure_cells(cfg, "fig5")}
    assert fig5 == {C.sweep_point("eta", e).name for e in cfg["figures"]["fig5"]["etas"]}
    eta_of = {point.name: eta for point, eta in zip(C.figure_variants(cfg, "fig5"), cfg["figures"]["fig5"]["etas"])}
    assert {c.variant: C.resolve(cfg, c)["eta"] for c in C.figure_cells(cfg, "fig5")} == eta_of


@pytest.mark.parametrize("name", ["smoke", "config", "paper", "long", "families", "mechanism", "scale_or_reading"])
def test_every_planned_variant_parses_back_from_its_name(name):
    """What lets a cell carry only its variant's name: every variant a config plans, its figures' sweep
    points included, is the Variant its name parses to."""
    from cgcivl.config.variants import figure_variants

    cfg = C.load(REPO / "config" / f"{name}.yaml")
    planned = [C.parse_variant(v, cfg) for v in cfg["variants"]]
    planned += [v for fig in cfg.get("figures") or {} for v in figure_variants(cfg, fig)]
    assert planned and all(C.parse_variant(v.name, cfg) == v for v in planned)


def test_a_named_variant_sets_keys_per_method_and_runs_its_own_seeds():
    """`method_overrides` after the variant's common overrides, per method; `seeds` a subset of the config's
    (the scale-or-reading screen's paper-size cells: networks that differ by method, one seed)."""
    cfg = smoke()
    cfg["methods"] = ["hiql", "cgcivl"]
    cfg["named_variants"] = {"wide": {"methods": ["hiql", "cgcivl"], "seeds": [cfg["seeds"][0]],
                                      "overrides": {"value_hidden_dims": [32, 32], "actor_hidden_dims": [8]},
                                      "method_overrides": {"cgcivl": {"actor_hidden_dims": [16, 16], "latent_dim": 4}}}}
    cfg["variants"] = ["default", "wide"]
    cfg = C.load(cfg)
    wide = [c for c in C.cells(cfg) if c.variant == "wide"]
    assert {c.seed for c in wide} == {cfg["seeds"][0]} and {c.method for c in wide} == {"hiql", "cgcivl"}
    hp = {c.method: C.resolve(cfg, c) for c in wide}
    assert hp["hiql"]["actor_hidden_dims"] == [8] and hp["cgcivl"]["actor_hidden_dims"] == [16, 16]
    assert hp["hiql"]["value_hidden_dims"] == hp["cgcivl"]["value_hidden_dims"] == [32, 32]
    assert hp["cgcivl"]["latent_dim"] == 4 and "latent_dim" not in hp["hiql"]
    assert len([c for c in C.cells(cfg) if c.variant == "default"]) == 2 * len(cfg["datasets"]) * len(cfg["seeds"])
    bad = dict(cfg, named_variants={"wide": {**cfg["named_variants"]["wide"], "method_overrides": {"hiql": {"latent_dim": 4}}}})
    assert "named_variants.wide.method_overrides.hiql: ['latent_dim'] are not hyperparameters of hiql" in rejected(bad)
    bad = dict(cfg, named_variants={"wide": {**cfg["named_variants"]["wide"], "seeds": [99]}})
    assert "named_variants.wide.seeds: [99] not in the config's seeds" in rejected(bad)


def test_the_screens_rule_names_the_configs_own_variants():
    cfg = yaml.safe_load((REPO / "config" / "scale_or_reading.yaml").read_text())
    cfg["screen"]["readings"] = [*cfg["screen"]["readings"], "r9-unknown"]
    assert "screen: variants ['r9-unknown'] not in the config's variants" in rejected(cfg)
    cfg = yaml.safe_load((REPO / "config" / "scale_or_reading.yaml").read_text())
    cfg["screen"].update(large=5.0, none=10.0)
    assert "screen: none=10 above large=5" in rejected(cfg)



def test_a_confirmation_overlay_needs_the_screens_rule_held_out_rows_and_its_readings():
    from snakemake.utils import update_config

    def confirmation(**block):
        cfg = yaml.safe_load((REPO / "config" / "scale_or_reading.yaml").read_text())
        update_config(cfg, {"name": "c", "methods": ["cgcivl"], "variants": ["default", "r2-tight"],
                            "datasets": ["pointmaze-medium-navigate-v0", "pointmaze-giant-stitch-v0"],
                            "confirmation": {"screen_records": "paper_figs/scale_or_reading", "need": 2,
                                             "screen_dataset": "pointmaze-large-stitch-v0", "readings": ["r2-tight"],
                                             **block}})
        return cfg
    C.check_semantics(C.validate_schema(confirmation()))  # the screen's other variants need not run here
    assert "confirmation: variants ['r1-expectile'] not in the config's variants" in rejected(
        confirmation(readings=["r2-tight", "r1-expectile"]))
    assert "the screen's dataset 'pointmaze-giant-stitch-v0' is among the rows" in rejected(
        confirmation(screen_dataset="pointmaze-giant-stitch-v0"))
    assert "confirmation.need: 3 above the 2 rows" in rejected(confirmation(need=3))
    without_screen = confirmation()
    del without_screen["screen"]
    assert "confirmation: no `screen` block" in rejected(without_screen)

def test_figure_sweep_values_are_checked():
    cfg = smoke()
    cfg["figures"]["fig4"]["alphas"] = [0.5, 1.5]
    assert "figures.fig4.alphas" in rejected(cfg)
    cfg = smoke()
    cfg["figures"]["fig6"]["datasets"] = ["pointmaze-tiny-stitch-v0"]
    assert "unknown dataset 'pointmaze-tiny-stitch-v0'" in rejected(cfg)



def test_learning_curves_read_table1_seeds_and_sweeps_the_figure_seeds():
    cfg = smoke()  # seeds [0, 1], figures.seeds [0]
    assert {c.seed for c in C.figure_cells(cfg, "curves")} == {0, 1}
    assert set(C.figure_cells(cfg, "curves")) <= set(C.cells(cfg))  # nothing trained for the curves alone
    assert {c.seed for c in C.figure_cells(cfg, "fig4")} == {0}


def test_describe_says_what_runs_a_caption_covers():
    cfg = C.load(REPO / "config" / "smoke.yaml")
    text = C.describe(cfg, C.cells(cfg))
    assert text.startswith("smoke scale: 7 methods, 2 datasets, 3 variants, seeds 0, 1 (36 runs); ")
    assert "500 gradient steps, batch 256, 2 episodes per task" in text and text.endswith("a run's number is its last evaluation")
    long = C.load(REPO / "config" / "long.yaml")
    assert "1,000,000 gradient steps" in C.describe(long, C.cells(long))
    one = C.describe(cfg, [C.Cell("gcivl", "pointmaze-medium-stitch-v0", "default", 0)])
    assert "1 method, 1 dataset, 1 variant, seed 0 (1 run)" in one
    cut = " (episodes end at 200 steps, not at OGBench's limit)"  # smoke's eval.max_episode_steps
    assert f"tasks 1, 2, 3, 4, 5{cut}, value MLP 64x64 and actor MLP 64x64; a run's" in one
    # GCBC has no value network: only the actor's width
    gcbc = C.describe(cfg, [C.Cell("gcbc", "pointmaze-medium-stitch-v0", "default", 0)])
    assert f"tasks 1, 2, 3, 4, 5{cut}, actor MLP 64x64; a run's" in gcbc
    default = C.load(REPO / "config" / "config.yaml")
    assert "tasks 1, 2, 3, 4, 5, value MLP" in C.describe(default, C.cells(default))  # the tasks' own limit
    # cells whose steps differ give the range
    cfg["overrides"]["gcivl"] = {"train_steps": 900}
    assert "500-900 gradient steps" in C.describe(cfg, C.cells(cfg))


def test_a_configured_expert_is_checked_before_any_work_even_if_no_dataset_needs_it():
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    cfg["experts"]["humanoid"]["log_interval"] = 500  # the humanoid collects 40 env steps per chunk
    with pytest.raises(C.ConfigError, match="experts.humanoid: log_interval 500 must be a multiple of env_steps_per_chunk 40"):
        C.load(cfg)


def test_an_evaluation_cap_is_a_hyperparameter_only_where_one_is_set():
    """eval.max_episode_steps: absent from a cell's hyperparameters (and so from its config hash, which the
    committed records carry) at the tasks' own limit; set, it enters both, so capped runs are other runs."""
    cfg = C.load(REPO / "config" / "config.yaml")
    cell = C.cells(cfg)[0]
    uncapped = C.resolve(cfg, cell)
    assert cfg["eval"]["max_episode_steps"] is None and "eval_max_episode_steps" not in uncapped
    cfg["eval"]["max_episode_steps"] = 300
    capped = C.resolve(cfg, cell)
    assert capped["eval_max_episode_steps"] == 300 and C.config_hash(capped) != C.config_hash(uncapped)
    bad = smoke()
    bad["eval"]["max_episode_steps"] = 0
    assert "eval.max_episode_steps" in rejected(bad) and "0 is less than the minimum of 1" in rejected(bad)
