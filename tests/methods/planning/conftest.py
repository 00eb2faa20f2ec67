"""Load the shipped ``scenario`` and ``planner`` groups the way a trial gets them: composed with their schema."""

import copy

import pytest

from bench.plan_benchmark import load_group, planner_settings  # the one composer of a group with its schema


@pytest.fixture(scope="session")
def conf_group():
    cache: dict[tuple[str, str], dict] = {}

    def load(group: str, name: str):
        """A scenario as a plain dict (tests change it); a planner as its checked settings (frozen)."""
        if (group, name) not in cache:
            cache[(group, name)] = planner_settings(name) if group == "planner" else load_group(group, name)
        return copy.deepcopy(cache[(group, name)])

    return load
