"""The config groups' schemas in Hydra's ConfigStore, each derived from its choice's settings dataclass.

The YAML files in ``conf/`` hold every value; a schema holds the types (and the defaults of
optional keys, None), so a value of the wrong type (``dt_s=abc``) or a key the choice does not
have fails at composition with the key's name. Ranges are checked by the settings themselves
(`bench.trial_builder.parse_config`). One dataclass per choice, so the types are written once.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from bench.registry import schema_of
from bench.trial_settings import RobotSettings, TrialSettings

#: Schema name in the YAML defaults lists -> (group, choice) whose settings it holds.
SCHEMA_NAMES = {
    "png_schema": ("method", "png"),
    "rrt_schema": ("method", "rrt"),
    "mpc_schema": ("method", "mpc"),
    "sync_schema": ("sync", "stop_and_sync"),
    "speed_scaling_schema": ("sync", "speed_scaling"),
    "proxsuite_schema": ("ik", "proxsuite"),
    "slsqp_schema": ("ik", "slsqp"),
    "kinematic_schema": ("sim", "kinematic"),
    "pybullet_schema": ("sim", "pybullet"),
    "hardware_schema": ("sim", "hardware"),
    "planner_schema": ("planner", "prm"),
}


#: The ``robot`` group's schema (one class: the primary config's node and the group's entry).
RobotSchema = schema_of(RobotSettings, "RobotSchema")


def _trial_schema() -> type:
    """The primary config: the trial-wide keys (`TrialSettings`) and one node per group."""
    own = schema_of(TrialSettings, "TrialOwnSchema", with_name=False)

    @dataclass
    class TrialSchema(own):  # type: ignore[valid-type, misc]
        robot: Any = field(default_factory=RobotSchema)
        scenario: Any = MISSING
        planner: Any = MISSING
        method: Any = MISSING
        sync: Any = MISSING
        ik: Any = MISSING
        sim: Any = MISSING
        hardware: Any = None
        conditions: Any = None
        tuning: Any = None  # experiment=tune_*: the study's own settings (bench/tuning)

    return TrialSchema


@functools.cache
def register_schemas() -> None:
    """Store every schema under the names the YAML defaults lists refer to."""
    from bench.group_registries import REGISTRIES
    from methods.conditions import ConditionSettings
    from methods.planning.config_schema import ScenarioSchema

    cs = ConfigStore.instance()
    cs.store(name="trial_schema", node=_trial_schema())
    cs.store(group="conditions", name="conditions_schema", node=schema_of(ConditionSettings, with_name=False))
    cs.store(group="robot", name="robot_schema", node=RobotSchema)
    cs.store(group="scenario", name="scenario_schema", node=ScenarioSchema)
    for schema_name, (group, choice) in SCHEMA_NAMES.items():
        settings = REGISTRIES[group].choices[choice].settings
        cs.store(group=group, name=schema_name, node=schema_of(settings, f"{choice.title()}Schema"))
