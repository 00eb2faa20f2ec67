"""`quick_init`: the same construction as the dataclass's own ``__init__``, still frozen, refused where it cannot be."""

import dataclasses
import pickle

import numpy as np
import pytest

from methods.quick_init import quick_init


def _pair():
    def make():
        @dataclasses.dataclass(frozen=True, slots=True)
        class Sample:
            a: float
            b: np.ndarray
            c: int = 3
            d: dict = dataclasses.field(default_factory=dict)

        return Sample

    return make(), quick_init(make())


def _fields(obj) -> dict:
    return {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}


def test_the_same_fields_defaults_and_factories_as_the_dataclass_init():
    plain, quick = _pair()
    b = np.arange(3.0)
    for args, kwargs in (((1.0, b), {}), ((1.0, b, 5), {}), ((1.0,), {"b": b, "d": {"x": 1}})):
        ref, got = _fields(plain(*args, **kwargs)), _fields(quick(*args, **kwargs))
        assert list(got) == list(ref) == ["a", "b", "c", "d"]
        assert all(got[k] is ref[k] for k in "abc") and got["d"] == ref["d"]
        assert (got["d"] is ref["d"]) == ("d" in kwargs)  # a given value is kept, a default is made
    assert quick(1.0, b).d is not quick(1.0, b).d  # a fresh default per instance
    assert not hasattr(quick(1.0, b), "__dict__")  # slots only: reads stay specialised
    with pytest.raises(TypeError):
        quick(1.0)  # b is required
    with pytest.raises(TypeError):
        quick(1.0, b, 3, {}, 9)


def test_stays_frozen_hashable_and_picklable():
    from methods.robot_state import Pose2D

    pose = Pose2D(1.0, 2.0, 0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        pose.x = 3.0
    assert pose == Pose2D(1.0, 2.0, 0.5) and hash(pose) == hash(Pose2D(1.0, 2.0, 0.5))
    assert pickle.loads(pickle.dumps(pose)) == pose
    assert dataclasses.replace(pose, x=4.0) == Pose2D(4.0, 2.0, 0.5)


def test_refuses_what_it_cannot_do():
    @dataclasses.dataclass
    class Mutable:
        a: float

    @dataclasses.dataclass(frozen=True)
    class Unslotted:
        a: float

    @dataclasses.dataclass(frozen=True, slots=True)
    class Checked:
        a: float

        def __post_init__(self) -> None:
            pass

    @dataclasses.dataclass(frozen=True, slots=True)
    class Derived:
        a: float
        b: float = dataclasses.field(init=False, default=0.0)

    refused = (
        (Mutable, "frozen dataclass"), (Unslotted, "slots=True"), (Checked, "__post_init__"), (Derived, "positional"),
    )
    for cls, words in refused:
        with pytest.raises(TypeError, match=words):
            quick_init(cls)
