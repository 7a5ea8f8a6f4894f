"""Per-map caches of derived grids: a height map is frozen, so what is computed from it once
(feature maps, dilations, slopes) is looked up afterwards."""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import TypeVar

from roughdog.terrain.heightmap import HeightMap

T = TypeVar("T")
CACHE_SIZE = 8  # entries kept per cache, the oldest dropped first


def per_map(cache: dict, hm: HeightMap, key: Hashable, compute: Callable[[], T]) -> T:
    """`compute()` for (hm, key), remembered in `cache` while `hm` is the same object."""
    slot = (id(hm), key)
    hit = cache.get(slot)
    if hit is not None and hit[0] is hm:
        return hit[1]
    value = compute()
    if len(cache) >= CACHE_SIZE:
        cache.pop(next(iter(cache)))
    cache[slot] = (hm, value)
    return value


__all__ = ["CACHE_SIZE", "per_map"]
