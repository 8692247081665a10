"""Databases on a cluster engine: a Dask LocalCluster of two workers, and a Slurm job array's
commands run in a shell loop, each merged and equal to the database built in one process, byte for
byte."""

import subprocess

import pytest

import morph_dynamics as md
import morph_dynamics.cluster as mc
from conftest import data

GLIDER = data("examples/data/aircraft/swept_glider.json")


def test_dask_local_cluster_builds_the_whole_database():
    distributed = pytest.importorskip("dask.distributed")
    glider = md.Aircraft.from_file(GLIDER)
    whole = glider.database_shard(0, 1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster:
        with distributed.Client(cluster) as client:
            text = mc.database_file(glider, client, shards=5)
    assert text == whole
    db = glider.use_database(text)
    assert db["CL_alpha"].shape == tuple(len(v) for v in db.axes.values())


def test_job_array_commands_merge_to_the_whole_database(morph, tmp_path):
    script = f"""
set -euo pipefail
for i in 0 1 2 3; do
  "{morph}" database --aircraft "{GLIDER}" --shard "$i" --of 4 --out "{tmp_path}/shards/$i.csv"
done
"{morph}" merge "{tmp_path}"/shards/*.csv --out "{tmp_path}/database.csv"
"{morph}" database --aircraft "{GLIDER}" --out "{tmp_path}/whole.csv"
"""
    subprocess.run(["bash", "-c", script], check=True)
    merged = (tmp_path / "database.csv").read_text()
    assert merged == (tmp_path / "whole.csv").read_text()
    assert merged == md.Aircraft.from_file(GLIDER).database_shard(0, 1)
