"""The Dask build of a large database against the in-process parallel build, side by side in one
run: the swept glider with twist and camber as fourth and fifth morph parameters, seven values
each (`glider_7x5.json`, 16 807 nodes). In-process: `Aircraft.database_shard(0, 1)`, the library's
own parallel loop on every core. Dask: a `LocalCluster` of 2 worker processes (one Dask thread and
one solver thread each, `RAYON_NUM_THREADS=1`, so two solves at a time as in-process), the grid
in `--shards` tasks, merged on the client; timed from submission to the merged file, the cluster
already started (its start-up is printed apart). Checks that both files are the same, byte for
byte.

    python python/benches/cluster.py [--aircraft FILE] [--shards N]
"""

import argparse
import pathlib
import time

from dask.distributed import Client, LocalCluster

import morph_dynamics as md
import morph_dynamics.cluster as mc

HERE = pathlib.Path(__file__).resolve().parent


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--aircraft", default=str(HERE / "glider_7x5.json"))
    parser.add_argument("--shards", type=int, default=16)
    args = parser.parse_args()
    aircraft = md.Aircraft.from_file(args.aircraft)

    t = time.perf_counter()
    whole = aircraft.database_shard(0, 1)
    in_process = time.perf_counter() - t
    nodes = len(whole.splitlines()) - 7

    t = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, env={"RAYON_NUM_THREADS": "1"})
    client = Client(cluster)
    client.run(lambda: __import__("morph_dynamics"))
    start_up = time.perf_counter() - t
    t = time.perf_counter()
    text = mc.database_file(aircraft, client, shards=args.shards)
    dask = time.perf_counter() - t
    client.close()
    cluster.close()

    assert text == whole, "the Dask build differs from the in-process one"
    print(f"{nodes} nodes: in-process {in_process:.2f} s, Dask ({args.shards} shards, 2 workers) {dask:.2f} s, "
          f"ratio {dask / in_process:.3f}; cluster start-up {start_up:.2f} s; files identical")


if __name__ == "__main__":
    main()
