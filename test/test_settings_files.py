"""Settings files are laid over the package's config/ files key by key: a file holds only what it
changes, a full copy changes nothing, and a key the package's file lacks is an error naming it
and the file. The shipped paper settings change exactly the bounds and costs they say."""
import re
from dataclasses import fields

import pytest
import yaml

from treadgait_ros.errors import InputError
from treadgait_ros.models.paths import SWITCH_WIDTH
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.settings import config_dir, layered_parameters
from treadgait_ros.studies.study_settings import load_study_settings

GAIT = ("gait.yaml", "treadgait_gait")


def _write(path, node, values):
    path.write_text(yaml.safe_dump({node: {"ros__parameters": values}}))
    return path


def _changed(settings, default) -> set:
    return {f.name for f in fields(settings) if getattr(settings, f.name) != getattr(default, f.name)}


def test_a_partial_file_changes_only_its_keys(tmp_path):
    path = _write(tmp_path / "mine.yaml", "treadgait_gait",
                  {"cost": {"metabolic_energy": 0.2}, "bounds": {"knee_angle_r": [-90.0, 0.0]}, "intervals": 30})
    default = load_gait_settings()
    settings = load_gait_settings(layered_parameters(path, *GAIT))
    assert _changed(settings, default) == {"cost_weights", "bounds", "intervals"}
    assert settings.cost_weights == {**default.cost_weights, "metabolic_energy": 0.2}
    assert settings.bounds == {**default.bounds, "knee_angle_r": (-90.0, 0.0)}
    assert settings.intervals == 30


def test_several_files_are_laid_in_order_the_last_on_top(tmp_path):
    first = _write(tmp_path / "first.yaml", "treadgait_gait",
                   {"cost": {"metabolic_energy": 0.2}, "intervals": 30})
    second = _write(tmp_path / "second.yaml", "treadgait_gait",
                    {"intervals": 40, "step_time_bounds": [0.39, 0.41]})
    settings = load_gait_settings(layered_parameters([first, second], *GAIT))
    assert settings.intervals == 40
    assert settings.cost_weights["metabolic_energy"] == 0.2
    assert settings.step_time_bounds == (0.39, 0.41)
    assert load_gait_settings(layered_parameters([second, first], *GAIT)).intervals == 30
    assert load_gait_settings(layered_parameters([], *GAIT)) == load_gait_settings()


def test_the_cli_takes_config_more_than_once(tmp_path):
    from treadgait_ros.cli.main import build_parser
    extra = _write(tmp_path / "bounds.yaml", "treadgait_gait", {"step_time_bounds": [0.39, 0.41]})
    args = build_parser().parse_args(["predict", "--belt-speed", "1.8", "--out", str(tmp_path / "o"),
                                      "--config", "paper_gait.yaml", "--config", str(extra)])
    settings = load_gait_settings(layered_parameters(args.config, *GAIT))
    assert settings.step_time_bounds == (0.39, 0.41) and settings.cost_weights["metabolic_energy"] == 0.0


def test_a_full_copy_changes_nothing(tmp_path):
    path = tmp_path / "copy.yaml"
    path.write_text((config_dir() / "gait.yaml").read_text())
    assert _changed(load_gait_settings(layered_parameters(path, *GAIT)), load_gait_settings()) == set()


@pytest.mark.parametrize("values, message", [
    ({"cost": {"metabolic": 0.1}}, "mine.yaml.cost: unknown setting 'metabolic' (known: effort, "),
    ({"intervalls": 30}, "mine.yaml: unknown setting 'intervalls'"),
    ({"strategy": {"warm_coarse": 10}}, "mine.yaml.strategy: unknown setting 'warm_coarse'"),
])
def test_an_unknown_key_names_itself_and_the_file(tmp_path, values, message):
    path = _write(tmp_path / "mine.yaml", "treadgait_gait", values)
    with pytest.raises(InputError, match=re.escape(message)):
        layered_parameters(path, *GAIT)


@pytest.mark.parametrize("name", ["settings.bounds", "my.joints"])
def test_a_file_named_like_a_free_mapping_still_refuses_unknown_keys(tmp_path, name):
    path = _write(tmp_path / name, "treadgait_gait", {"intervalls": 30})
    with pytest.raises(InputError, match=re.escape(f"{name}: unknown setting 'intervalls'")):
        layered_parameters(path, *GAIT)


def test_a_file_without_the_node_is_refused(tmp_path):
    path = _write(tmp_path / "mine.yaml", "treadgait_study", {"intervals": 30})
    with pytest.raises(InputError, match=re.escape("no 'treadgait_gait: ros__parameters:' section")):
        layered_parameters(path, *GAIT)


def test_a_partial_study_file(tmp_path):
    path = _write(tmp_path / "study.yaml", "treadgait_study", {"belt_speeds": [1.0, 1.2, 1.4]})
    study = load_study_settings(layered_parameters(path, "study.yaml", "treadgait_study"))
    assert tuple(study.belt_speeds) == (1.0, 1.2, 1.4)
    assert study.step_time_bounds == load_study_settings().step_time_bounds


def test_the_paper_settings_change_bounds_costs_trunk_limits_and_ramps(tmp_path, monkeypatch):
    """Named as they are in config/, from any folder: the paper's problem (Moco's example's bounds,
    effort alone) beside the defaults' anatomical ranges and richer cost."""
    monkeypatch.chdir(tmp_path)
    default = load_gait_settings()
    settings = load_gait_settings(layered_parameters("paper_gait.yaml", *GAIT))
    assert settings == load_gait_settings(layered_parameters(config_dir() / "paper_gait.yaml", *GAIT))
    assert _changed(settings, default) == {"bounds", "cost_weights", "trunk_limits", "conditional_switch_width",
                                           "acceptable_tolerance", "warm_coarse_intervals", "coarse_stall_iterations",
                                           "trunk_speed_exponent", "model_edits"}
    assert settings.model_edits == () and settings.read_edits() is None   # the bundled model, as the paper's
    assert [f.name for f in default.model_edits] == ["model_edits_compliant_tendons.yaml", "model_edits_heel_pads.yaml"]
    assert all(f.parent == config_dir() for f in default.model_edits)   # found in config/ from any folder
    assert default.bounds["knee_angle_r"] == (-135.0, 0.0) and default.bounds["hip_flexion_l"] == (-30.0, 120.0)
    assert settings.bounds["knee_angle_r"] == (-50.0, 0.0) and settings.bounds["hip_flexion_l"] == (-10.0, 60.0)
    assert settings.bounds["lumbar"] == default.bounds["lumbar"]
    assert default.cost_weights == {**settings.cost_weights, "metabolic_energy": 0.1, "trunk_stability": 1.0,
                                    "joint_acceleration": 2e-5}
    assert [term for term, weight in settings.cost_weights.items() if weight] == ["effort"]
    assert default.trunk_limits == pytest.approx((0.25 * 9.80665, 0.25 * 9.80665))
    assert default.trunk_speed_exponent == 2.0 and default.trunk_reference_speed == 1.2
    assert settings.conditional_switch_width == SWITCH_WIDTH


@pytest.mark.parametrize("value", [["metabolic"], "metabolic_energy"])
def test_convexified_costs_must_name_cost_terms(tmp_path, value):
    path = _write(tmp_path / "mine.yaml", "treadgait_gait", {"strategy": {"convexified_costs": value}})
    with pytest.raises(InputError, match=re.escape("strategy.convexified_costs must list cost terms (effort, ")):
        load_gait_settings(layered_parameters(path, *GAIT))
