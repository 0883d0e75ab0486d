"""Reliability suite: counts what was exercised and prints it at the end of the run.

Every property test calls ``tally("property:<name>")`` once per hypothesis
example; bad-input tests ``tally("bad-input:<area>")`` once per rejected
input; fault-injection tests ``tally("fault:<kind>")`` once per injected
fault. The summary is printed after the run (``pytest -s`` not needed) and,
if ``COOLKIT_RELIABILITY_COUNTS`` names a file, written there as JSON.
"""

from __future__ import annotations

import json
import os

import pytest
import rel_helpers

# Hypothesis settings are per test (rel_helpers.rel_settings), never a global
# profile: collecting this folder must not change the settings of other tests.


@pytest.fixture(scope="session")
def tally():
    return rel_helpers.tally


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    counts = rel_helpers.COUNTS
    if not counts:
        return
    tr = terminalreporter
    tr.section("coolkit reliability counts")
    groups: dict[str, dict[str, int]] = {}
    for key, n in sorted(counts.items()):
        kind, _, name = key.partition(":")
        groups.setdefault(kind, {})[name] = n
    for kind, items in groups.items():
        tr.write_line(f"{kind}: {len(items)} distinct, {sum(items.values())} cases")
        for name, n in items.items():
            tr.write_line(f"    {name:48s} {n:6d}")
    path = os.environ.get("COOLKIT_RELIABILITY_COUNTS")
    if path:
        with open(path, "w") as fh:
            json.dump({"counts": dict(sorted(counts.items())),
                       "totals": {k: sum(v.values()) for k, v in groups.items()},
                       "distinct": {k: len(v) for k, v in groups.items()}}, fh, indent=2)
