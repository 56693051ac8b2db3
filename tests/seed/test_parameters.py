"""derivations.seed.parameters: the stated values, and T_L inferred from printed zeros."""
import math

import pytest
import sympy as sp

from derivations.seed.parameters import infer_T_L, seed_parameters
from derivations.core.symbols import T
from derivations.seed.symbols import K, T_L


def test_K_is_the_unrounded_value():
    assert abs(float(seed_parameters()[K]) - 0.3**2 * math.sqrt(2)) < 1e-16


def test_T_L_inference_brackets_one_second():
    ledger, rows = infer_T_L(["0.95238", "0.952381"])
    assert all(lo < 1.0 < hi for _, lo, hi in rows)
    assert rows[1][2] - rows[1][1] < rows[0][2] - rows[0][1]  # more digits, narrower interval
    assert seed_parameters()[T_L] == 1
    # a zero the seed did not print would not bracket 1 s
    _, (row,) = infer_T_L(["0.95300"])
    assert not row[1] < 1.0 < row[2]


def test_the_values_are_case1s_configuration(monkeypatch):
    from derivations.seed.sources import builtin_configuration

    case1 = builtin_configuration("case1")
    values = seed_parameters()
    assert set(values) == set(case1.values) and values[T] == case1.values[T]
    assert values[K] != case1.values[K] and float(values[K]) == float(case1.values[K])  # K: nearest double


def test_a_case_that_disagrees_on_a_parameter_is_refused(monkeypatch):
    import dataclasses

    import derivations.seed.parameters as parameters
    from derivations.core.errors import InputError
    from derivations.seed.sources import builtin_configuration

    def altered(name):
        cfg = builtin_configuration(name)
        if name != "case3":
            return cfg
        rk = dataclasses.replace(cfg.parameters["RK"], value=sp.Rational(127, 1000))
        return dataclasses.replace(cfg, parameters={**cfg.parameters, "RK": rk})

    monkeypatch.setattr(parameters, "builtin_configuration", altered)
    parameters._values.cache_clear()
    try:
        with pytest.raises(InputError, match=r"case3.*parameters\.RK\.value: 127/1000 differs from case1"):
            seed_parameters()
    finally:
        parameters._values.cache_clear()


def test_the_printed_zeros_are_read_from_the_registry(monkeypatch, tmp_path):
    import derivations.seed.parameters as parameters

    assert parameters.printed_controller_zeros() == ["0.95238", "0.952381"]
    text = (parameters.REGISTRY_DIR / "cases_1_3.toml").read_text()
    (tmp_path / "cases_1_3.toml").write_text(text.replace('printed = "(z - 0.952381)"', 'printed = "(z - 0.95300)"'))
    monkeypatch.setattr(parameters, "REGISTRY_DIR", tmp_path)
    _, rows = infer_T_L()
    assert [r[0] for r in rows] == ["0.95238", "0.95300"] and not rows[1][1] < 1.0 < rows[1][2]


def test_the_values_table_prints_the_shortest_decimal_of_each_double():
    from derivations.checks.registry import load_registry
    from derivations.seed.contents import _parameters_section
    from derivations.seed.sources import REGISTRY_DIR

    printed = {v["value"] for v in _parameters_section(load_registry(REGISTRY_DIR / "cases_1_3.toml")).data["values"]}
    assert "0.05" in printed and "-0.3" in printed          # T and Z_w as a reader writes them
    assert all(float(p) in {float(v) for v in seed_parameters().values()} for p in printed)
    assert not any(len(p) > 19 for p in printed)             # no 0.050000000000000003
