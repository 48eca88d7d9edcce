"""The example configs shipped inside the package (``slingstab example NAME``).

They are byte-identical copies of the repository's ``configs/`` (a test holds
them so), installed as package data so that a ``pip install`` without a
checkout can run the main job.
"""
from __future__ import annotations

from importlib import resources

NAMES = ("paper", "ch54", "general-b", "thrust-lag")


def text(name: str) -> str:
    """The YAML text of the shipped example ``name`` (one of :data:`NAMES`)."""
    if name not in NAMES:
        raise ValueError(f"unknown example {name!r}; one of {', '.join(NAMES)}")
    return resources.files("slingstab").joinpath("configs", f"{name}.yaml").read_text(encoding="utf-8")
