"""Robot description files shipped with the harness (URDF with primitive shapes)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["urdf_path"]

#: File name of the TurtleBot3 Waffle Pi + OpenMANIPULATOR-X description.
URDF_NAME = "turtlebot3_waffle_pi_omx.urdf"


def urdf_path() -> Path:
    """Return the absolute path of the TurtleBot3 Waffle Pi + OpenMANIPULATOR-X URDF.

    The root link is ``base_footprint``; the rod attaches at ``end_effector_link``.
    """
    return Path(__file__).resolve().parent / URDF_NAME
