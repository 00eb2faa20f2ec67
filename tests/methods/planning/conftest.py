"""Load the shipped ``scenario`` and ``planner`` groups the way a trial gets them: composed with their schema."""

import copy

import pytest

from bench.plan_benchmark import load_group  # the one composer of a group with its schema


@pytest.fixture(scope="session")
def conf_group():
    cache: dict[tuple[str, str], dict] = {}

    def load(group: str, name: str) -> dict:
        if (group, name) not in cache:
            cache[(group, name)] = load_group(group, name)
        return copy.deepcopy(cache[(group, name)])

    return load
