"""Bad rate-set names, files and temperatures give errors naming what is wrong."""

from importlib import resources

import numpy as np
import pytest
import yaml

from coolkit.rates import RateSet, RateSetError


def _write(tmp_path, data):
    path = tmp_path / "set.yaml"
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


def _kwh96_data():
    return yaml.safe_load((resources.files("coolkit") / "data" / "rates" / "kwh96.yaml").read_text())


def test_unknown_name_lists_available():
    with pytest.raises(RateSetError, match="not a built-in rate set.*kwh96"):
        RateSet.load("nosuchset")


def test_missing_file():
    with pytest.raises(RateSetError, match="cannot be read"):
        RateSet.load("/nonexistent/dir/set.yaml")


def test_user_file_equals_builtin(tmp_path):
    path = _write(tmp_path, _kwh96_data())
    user, builtin = RateSet.load(path), RateSet.load("kwh96")
    T = np.logspace(3, 8, 7)
    for name, v in builtin.coefficients(T).items():
        np.testing.assert_array_equal(user.coefficients(T)[name], v)


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda d: d.pop("processes"), "missing top-level key 'processes'"),
        (lambda d: d["processes"].pop("ci_HI"), "missing required processes: ci_HI"),
        (lambda d: d["processes"].__setitem__("ci_XX", d["processes"]["ci_HI"]), "entry 'ci_XX': unknown process"),
        (lambda d: d["processes"]["ci_HI"].__setitem__("form", "nope.nope"), "entry 'ci_HI': form='nope.nope' is unknown"),
        (lambda d: d["processes"]["ci_HI"]["params"].__setitem__("A", "abc"), "entry 'ci_HI', param 'A'"),
        (lambda d: d["processes"]["ci_HI"]["params"].__setitem__("Q", 1.0), "entry 'ci_HI': bad params"),
        (lambda d: d["processes"]["ci_HI"].__setitem__("T_range", [5, 1]), "entry 'ci_HI': T_range"),
        (lambda d: d["processes"]["ci_HI"].pop("reference"), "entry 'ci_HI': missing key 'reference'"),
        (lambda d: d["processes"]["ci_HI"].__setitem__("outside", "sometimes"), "entry 'ci_HI': outside="),
        (lambda d: d["processes"]["ci_HI"]["params"].__setitem__("A", -1.0), "entry 'ci_HI': evaluates to"),
        (lambda d: d["compton"].__setitem__("form", "x"), "entry 'compton'"),
    ],
)
def test_malformed_file_names_entry(tmp_path, mutate, message):
    data = _kwh96_data()
    mutate(data)
    path = _write(tmp_path, data)
    with pytest.raises(RateSetError, match=message) as info:
        RateSet.load(path)
    assert str(path) in str(info.value)


def test_not_yaml(tmp_path):
    with pytest.raises(RateSetError, match="not valid YAML"):
        RateSet.load(_write(tmp_path, "name: [unclosed"))


@pytest.mark.parametrize("bad", [np.nan, -1.0, 0.0, np.inf])
def test_bad_temperature(bad):
    with pytest.raises(ValueError, match=r"T\[1\]"):
        RateSet.load("kwh96").coefficients([1e4, bad])


def test_unknown_process():
    with pytest.raises(ValueError, match="process='foo'"):
        RateSet.load("kwh96").evaluate("foo", 1e4)
