"""The sling kinds, one class each, behind the :class:`~slung_mj.model.sling.base.SlingModel` interface.

A new sling kind is one class in one file here, registered in :data:`SLING_KINDS`, and a choice in
``config.Sling.kind``.
"""
from __future__ import annotations

from ...config import Config
from ..load import LoadModel
from .base import SlingBase, SlingModel
from .chain import ChainSling, chain_timestep
from .tendon import ElasticSling, RigidSling, TendonSling

#: ``sling.kind`` -> its class
SLING_KINDS: dict[str, type[SlingBase]] = {"rigid": RigidSling, "elastic": ElasticSling, "chain": ChainSling}


def make_sling(config: Config, load: LoadModel | None) -> SlingBase | None:
    """The sling model of ``config`` carrying ``load``; None when there is no load."""
    if load is None:
        return None
    return SLING_KINDS[config.sling.kind](config, load)


__all__ = ["SlingModel", "SlingBase", "SLING_KINDS", "make_sling", "RigidSling", "ElasticSling", "TendonSling",
           "ChainSling", "chain_timestep"]
