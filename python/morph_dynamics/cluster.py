"""Databases on a Dask cluster: one task a shard, merged on the client.

The same script runs on a laptop's ``LocalCluster``, on Slurm or PBS through ``dask-jobqueue``, or
on Kubernetes through ``dask-kubernetes``: only the client changes.

>>> from dask.distributed import Client, LocalCluster              # doctest: +SKIP
>>> import morph_dynamics as md, morph_dynamics.cluster as mc     # doctest: +SKIP
>>> glider = md.Aircraft.from_file("swept_glider.json")          # doctest: +SKIP
>>> with Client(LocalCluster(n_workers=2, threads_per_worker=1)) as client:  # doctest: +SKIP
...     text = mc.database_file(glider, client, shards=8)
...     tables = glider.use_database(text)

The merged file is the one ``morph database`` (or ``Aircraft.database_shard(0, 1)``) writes whole,
byte for byte. Each task builds its shard with every thread of its worker (the library's own
parallelism), so give each worker one Dask thread and the machine's cores.
"""

from __future__ import annotations

from typing import List, Optional

from . import Aircraft, merge_shards


def _shard(definition: str, index: int, count: int, method: str) -> str:
    return Aircraft.from_json(definition).database_shard(index, count, method)


def database_file(aircraft: Aircraft, client, shards: Optional[int] = None, method: str = "vlm") -> str:
    """The whole database file of ``aircraft``, built as ``shards`` Dask tasks on ``client``
    (default: two a worker) and merged on the client."""
    if shards is None:
        shards = 2 * max(len(client.scheduler_info().get("workers", {})), 1)
    if shards < 1:
        raise ValueError(f"shards = {shards}: at least one")
    definition = aircraft.to_json()
    futures = [client.submit(_shard, definition, i, shards, method, pure=False) for i in range(shards)]
    texts: List[str] = client.gather(futures)
    return merge_shards(texts)
