"""The ``coolkit`` command line.

Every sub-command validates its options and reports bad input as a one-line
error with a non-zero exit status (no traceback).
"""

from __future__ import annotations

import csv
import io
import json
import sys

import click
import numpy as np

from . import __version__
from .rates import PROCESSES, RateSet, available


def _float_list(value: str, name: str) -> np.ndarray:
    try:
        values = np.array([float(v) for v in value.split(",") if v.strip()])
    except ValueError:
        raise click.BadParameter(f"{value!r} is not a comma-separated list of numbers", param_hint=name) from None
    if values.size == 0:
        raise click.BadParameter("give at least one value", param_hint=name)
    return values


def _emit(rows: list[dict], fmt: str, output) -> None:
    """Write rows (list of dicts with the same keys) as table, csv or json."""
    if fmt == "json":
        output.write(json.dumps(rows, indent=2) + "\n")
        return
    keys = list(rows[0])
    if fmt == "csv":
        writer = csv.DictWriter(output, fieldnames=keys, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
        return
    cells = [[_fmt(r[k]) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    output.write("  ".join(k.ljust(w) for k, w in zip(keys, widths)).rstrip() + "\n")
    for c in cells:
        output.write("  ".join(v.ljust(w) for v, w in zip(c, widths)).rstrip() + "\n")


def _fmt(v) -> str:
    return f"{v:.6g}" if isinstance(v, float) else str(v)


class _Group(click.Group):
    """Turns ValueError from the library into a clean CLI error."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except ValueError as exc:
            raise click.ClickException(str(exc)) from None


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="coolkit")
def main():
    """coolkit: heating, cooling and ionization of primordial (H, He) gas.

    \b
    Typical uses:
      coolkit rates list                       # the published rate sets
      coolkit rates show kwh96 --T 1e4,1e6     # every coefficient, with units

    Run any sub-command with --help for its options.
    """


@main.group(cls=_Group)
def rates():
    """Inspect the published rate sets (kwh96, hg97, abel97, or your own YAML file)."""


@rates.command("list")
def rates_list():
    """List the built-in rate sets with their references."""
    rows = []
    for name in available():
        rs = RateSet.load(name)
        rows.append({"name": name, "cases": "/".join(rs.cases_available), "reference": rs.reference})
    _emit(rows, "table", sys.stdout)


@rates.command("show")
@click.argument("rate_set", metavar="SET")
@click.option("--T", "temperatures", default="1e4,1e5,1e6", show_default=True,
              help="Comma-separated temperatures [K].")
@click.option("--case", type=click.Choice(["A", "B"]), default=None,
              help="Recombination case (default: the set's own).")
@click.option("--format", "fmt", type=click.Choice(["table", "csv", "json"]), default="table", show_default=True)
@click.option("-o", "--output", type=click.File("w"), default="-", help="Output file (default: stdout).")
def rates_show(rate_set, temperatures, case, fmt, output):
    """Every coefficient of SET (a built-in name or a YAML path) at the given temperatures.

    One row per process and temperature, with its units and reference.
    Compton is shown per free electron at z = 0 (negative = heating).

    \b
    Example:
      coolkit rates show kwh96 --T 1e4,1e5,1e6 --format csv
    """
    T = _float_list(temperatures, "--T")
    rs = RateSet.load(rate_set, case=case)
    values = rs.coefficients(T)
    rows = []
    for name, v in values.items():
        p = PROCESSES[name]
        for Ti, vi in zip(T, v):
            rows.append({"process": name, "T_K": float(Ti), "value": float(vi), "units": p.units,
                         "multiplies": " ".join(f"n_{d}" for d in p.densities), "reference": rs.entries[name].reference})
    for Ti, vi in zip(T, rs.compton(T, 0.0)):
        rows.append({"process": "compton", "T_K": float(Ti), "value": float(vi), "units": "erg s^-1",
                     "multiplies": "n_e", "reference": rs.compton_reference})
    if fmt == "table":
        click.echo(f"# {rs.title} (case {rs.case}): {rs.reference}", file=output)
    _emit(rows, fmt, output)
