"""Reproducibility: same recipe -> bitwise identical table; serial == distributed; rebuild from provenance.

* The same recipe built twice (in this process and in fresh ``coolkit``
  processes, in different directories) gives byte-identical HDF5 files.
* A serial build and a dask.distributed build on 2 worker processes (grid
  cut into several chunks) give identical arrays and identical files.
* ``coolkit table info`` prints a ``rebuild`` command; running it gives a
  table with the same checksum and data; the stored recipe alone
  (``coolkit table info FILE --recipe``) rebuilds the table anywhere.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import pytest

from coolkit.tables import CoolingTable, build_table, builder, parse_recipe

from rel_helpers import coolkit_cmd, file_sha256, small_recipe_text, tables_equal, tally

ENV = {**os.environ, "PYTHONWARNINGS": "ignore"}


def run(args, cwd, shell=False):
    cmd = args if shell else coolkit_cmd() + args
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=300, env=ENV, shell=shell)
    assert p.returncode == 0, (args, p.stderr)
    return p.stdout


def test_same_recipe_bitwise_identical_across_runs(tmp_path):
    text = small_recipe_text(n_T=61, n_nH=5, z=(0.0, 2.0, 4.0))
    paths = []
    for k in range(2):
        d = tmp_path / f"run{k}"
        d.mkdir()
        (d / "recipe.toml").write_text(text)
        run(["table", "build", "recipe.toml", "-o", "t.h5", "--no-progress"], cwd=d)
        paths.append(d / "t.h5")
        tally("reproducibility:CLI build in a fresh process")
    # and in this process, with the command the CLI records
    rec = parse_recipe(text)
    for k in range(2):
        tab = build_table(rec, command="coolkit table build recipe.toml -o t.h5", progress=False)
        out = tmp_path / f"inproc{k}" / "t.h5"
        out.parent.mkdir()
        tab.save(out)
        paths.append(out)
        tally("reproducibility:in-process build")
    digests = {file_sha256(p) for p in paths}
    assert len(digests) == 1, digests
    a, b = CoolingTable.load(paths[0]), CoolingTable.load(paths[-1])
    assert tables_equal(a, b)


def test_serial_and_distributed_builds_identical(tmp_path, monkeypatch):
    pytest.importorskip("dask.distributed")
    rec = parse_recipe(small_recipe_text(n_T=41, n_nH=7, z=(0.0, 1.0, 3.0)))
    monkeypatch.setattr(builder, "CHUNK_CELLS", 2 * 41)  # 2 n_H rows per chunk: 4 chunks per z, 12 in all
    assert len(builder.chunks(rec)) == 12
    serial = build_table(rec, command="c", progress=False)
    distributed = build_table(rec, command="c", progress=False, workers=2)
    tally("reproducibility:serial vs 2-worker dask build")
    assert tables_equal(serial, distributed)
    serial.save(tmp_path / "serial.h5")
    distributed.save(tmp_path / "dask.h5")
    assert file_sha256(tmp_path / "serial.h5") == file_sha256(tmp_path / "dask.h5")


def _info(path, cwd):
    return json.loads(run(["table", "info", str(path), "--format", "json"], cwd=cwd))


def test_info_rebuild_command_reproduces_preset_table(tmp_path):
    run(["table", "build", "--preset", "cie", "-o", "cie.h5", "--no-progress"], cwd=tmp_path)
    info = _info("cie.h5", tmp_path)
    assert info["rebuild"].startswith("coolkit table build")
    shutil.move(tmp_path / "cie.h5", tmp_path / "original.h5")
    run(info["rebuild"], cwd=tmp_path, shell=True)
    tally("reproducibility:rebuild from table info")
    assert file_sha256(tmp_path / "cie.h5") == file_sha256(tmp_path / "original.h5")


def test_info_rebuild_command_reproduces_recipe_table(tmp_path):
    (tmp_path / "r.toml").write_text(small_recipe_text())
    run(["table", "build", "r.toml", "-o", "t.h5", "--no-progress"], cwd=tmp_path)
    info = _info("t.h5", tmp_path)
    for key in ("rates", "uvb", "X", "coolkit_version", "checksum", "schema", "rebuild"):
        assert info[key] not in (None, ""), key
    shutil.move(tmp_path / "t.h5", tmp_path / "original.h5")
    run(info["rebuild"], cwd=tmp_path, shell=True)
    tally("reproducibility:rebuild from table info")
    assert file_sha256(tmp_path / "t.h5") == file_sha256(tmp_path / "original.h5")


def test_stored_recipe_rebuilds_table_anywhere(tmp_path):
    """Everything needed is in the file: its stored recipe rebuilds the same data in an empty directory."""
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "r.toml").write_text(small_recipe_text())
    run(["table", "build", "r.toml", "-o", "t.h5", "--no-progress"], cwd=tmp_path / "a")
    fresh = tmp_path / "b"
    fresh.mkdir()
    shutil.copy(tmp_path / "a" / "t.h5", fresh / "t.h5")
    (fresh / "recipe.toml").write_text(run(["table", "info", "t.h5", "--recipe"], cwd=fresh))
    run(["table", "build", "recipe.toml", "-o", "rebuilt.h5", "--no-progress"], cwd=fresh)
    tally("reproducibility:rebuild from stored recipe")
    a, b = CoolingTable.load(fresh / "t.h5"), CoolingTable.load(fresh / "rebuilt.h5")
    assert a.checksum == b.checksum and a.attrs["recipe"] == b.attrs["recipe"]


@pytest.mark.xfail(strict=True, reason=(
    "BUG: for a table built from a recipe file, `coolkit table info` shows `coolkit table build r.toml -o t.h5`, "
    "which depends on r.toml still existing unchanged in the original working directory: run next to the table "
    "alone it fails, and after the recipe file is edited it silently builds a different table"))
def test_info_rebuild_command_is_self_contained(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "r.toml").write_text(small_recipe_text())
    run(["table", "build", "r.toml", "-o", "t.h5", "--no-progress"], cwd=tmp_path / "a")
    original = CoolingTable.load(tmp_path / "a" / "t.h5")
    rebuild = _info("t.h5", tmp_path / "a")["rebuild"]
    # the recipe file is edited after the build (e.g. the user tries another grid) ...
    (tmp_path / "a" / "r.toml").write_text(small_recipe_text(n_T=21))
    # ... and the table is handed to a colleague, who runs the rebuild command next to it
    fresh = tmp_path / "b"
    fresh.mkdir()
    shutil.copy(tmp_path / "a" / "t.h5", fresh / "t.h5")
    for where in (tmp_path / "a", fresh):
        tally("reproducibility:rebuild from table info")
        p = subprocess.run(rebuild, cwd=where, shell=True, capture_output=True, text=True, env=ENV, timeout=300)
        assert p.returncode == 0, p.stderr
        assert CoolingTable.load(where / "t.h5").checksum == original.checksum
