"""Response figures and metrics of the report (derivations.report.response_figures): data, plots, section."""
import csv
import io

import numpy as np
import pytest

from derivations.report import response_figures as RF
from derivations.responses import fidelity as F

from tests.hybrid_cache import configuration, model, scaled, translation


def test_frequency_data_is_eq17_per_alias():
    m = model("case2")
    w = np.array([0.1, 1.0, 10.0])
    d = RF.frequency_data(m, w, aliases=2)
    r = m.response(w, 2)
    assert sorted(d["alias_db"]) == [-2, -1, 1, 2]
    assert np.allclose(d["fundamental_db"], 20 * np.log10(np.abs(r.fundamental)))
    assert np.allclose(d["alias_db"][-2], 20 * np.log10(np.abs(r.alias(-2))))
    # unwrapped from ~0 at low b, and equal to the principal angle modulo 360
    assert abs(d["phase_deg"][0]) < 180
    diff = (d["phase_deg"] - np.angle(r.fundamental, deg=True)) / 360
    assert np.allclose(diff, np.round(diff))


def test_frequency_plot_draws_the_fundamental_and_each_alias():
    d = RF.frequency_data(model("case1"), RF.frequency_grid(0.05, points=50), aliases=2)
    fig = RF.frequency_plot(d, "t")
    amp, ph = fig.axes
    assert len(amp.get_lines()) == 1 + 4 and len(ph.get_lines()) == 1
    assert np.array_equal(amp.get_lines()[0].get_ydata(), d["fundamental_db"])


def test_sinusoid_data_matches_the_phantom_sampler_and_plot_has_two_curves():
    cfg, m = configuration("case3"), model("case3")
    d = RF.sinusoid_data(cfg, m, 1.0, periods=1.0, N=4)
    assert d["t"][1] == pytest.approx(m.T / 4) and d["t"][-1] >= 2 * np.pi
    # at frame starts the held output equals the amplitude/phase of the fundamental and aliases summed
    from derivations.responses.intersample import intersample_model
    assert np.allclose(d["outputs"][0], intersample_model(cfg, 4, hybrid=m).sinusoid(1.0, d["t"]))
    fig = RF.sinusoid_plot(d, "t")
    assert [len(ax.get_lines()) for ax in fig.axes] == [1, 1]


def test_sinusoids_at_several_b_share_one_grid_and_a_column_each():
    cfg, m = configuration("case3"), model("case3")
    d = RF.sinusoid_data(cfg, m, (1.0, 10.0), periods=1.0, N=4)
    from derivations.responses.intersample import intersample_model
    assert np.allclose(d["outputs"][1], intersample_model(cfg, 4, hybrid=m).sinusoid(10.0, d["t"]))
    fig = RF.sinusoid_plot(d, "t", ("y_c", "y"))
    assert len(fig.axes) == 4 and fig.axes[0].get_ylabel() == "$y_c = \\sin(bt)$"
    header, columns = RF.sinusoid_columns(d)
    assert header == ["t_s", "input_b1", "output_b1", "input_b10", "output_b10"] and len(columns) == 5


def test_a_users_names_reach_the_figures_and_captions():
    # issue 21: a configuration whose closed loop is y/y_c must not get the seed's d/d_c
    cfg, m = configuration("double_integrator"), model("double_integrator")
    data, artifacts = RF.system_data(cfg, m, translation("double_integrator"), cfg.title, "u")
    captions = " ".join(f["caption"].source for f in data["figures"])
    assert "d/d_c" not in captions and "d_c" not in captions and f"${cfg.names['Y']}/{cfg.names['YC']}$" in captions
    svg = next(a for a in artifacts if a.name == "figures/u_frequency.svg").data.decode()
    assert "D/DC" not in svg and "Y/YC" not in svg


def test_the_amplitude_axis_holds_every_finite_alias_level():
    # issue 21: Fig. 14 clipped its aliases below -257 dB though its CSV holds them
    d = RF.frequency_data(model("case1"), RF.frequency_grid(0.05), aliases=2)
    amp = RF.frequency_plot(d, "t").axes[0]
    levels = np.concatenate([d["fundamental_db"], *d["alias_db"].values()])
    assert amp.get_ylim()[0] <= np.min(levels[np.isfinite(levels)])


def test_overlay_data_and_plot_one_curve_per_case():
    models = {k: model(k) for k in ("case1", "case2", "case3")}
    d = RF.overlay_data(models, np.array([0.1, 1.0]))
    assert list(d["curves"]) == ["case1", "case2", "case3"]
    assert np.allclose(d["curves"]["case2"][0], 20 * np.log10(np.abs(model("case2").response([0.1, 1.0]).fundamental)))
    fig = RF.overlay_plot(d, "t")
    assert [len(ax.get_lines()) for ax in fig.axes] == [3, 3]
    header, columns = RF.overlay_columns(d)
    assert header == ["omega_rad_s", "curve1_db", "curve1_phase_deg", "curve2_db", "curve2_phase_deg",
                      "curve3_db", "curve3_phase_deg"] and len(columns) == len(header)


def test_figure_with_csv_is_deterministic_and_the_csv_round_trips():
    d = RF.frequency_data(model("case2"), np.array([0.1, 1.0]), aliases=1)
    header, columns = RF.frequency_columns(d)
    one = RF.figure_with_csv(RF.frequency_plot(d, "t"), "x", header, columns, "c")
    two = RF.figure_with_csv(RF.frequency_plot(d, "t"), "x", header, columns, "c")
    assert [a.name for a in one[1]] == ["figures/x.pdf", "figures/x.svg", "figures/x.csv"]
    assert [a.data for a in one[1]] == [a.data for a in two[1]]
    rows = list(csv.reader(io.StringIO(one[1][2].data.decode())))
    assert rows[0] == header and float(rows[2][1]) == d["fundamental_db"][1]


def test_bandwidth_is_3_db_below_the_low_frequency_level():
    m = model("pi_euler")
    b = RF.bandwidth(m)
    low = 20 * np.log10(abs(m.response([1e-4 * np.pi / m.T]).fundamental[0]))
    assert 20 * np.log10(abs(m.response([b]).fundamental[0])) <= low - 3 + 1e-9
    assert 20 * np.log10(abs(m.response([b * 0.99]).fundamental[0])) > low - 3


def test_metrics_rows_come_from_the_fidelity_module():
    cfg, tr, m = configuration("case2"), translation("case2"), model("case2")
    out = RF.metrics_data(cfg, m, tr, [0.3], reference=model("case1"), reference_label="Case 1")
    assert out["stable"] and out["values"]["largest_pole"] == F.stability(cfg, tr).largest
    assert out["values"]["attenuation_db"][0.3] == pytest.approx(F.alias_attenuation(m, [0.3]).attenuation_db[0])
    assert out["values"]["excess_delay_s"] == pytest.approx(F.effective_delay(m, model("case1")).delay)
    # the excess delay is negative, a lead: the limits do not judge it, and the text says why
    assert out["values"]["excess_delay_s"] < 0 and out["standards"]["applies"]
    assert {r["verdict"] for r in out["standards"]["rows"]} == {"not judged: a lead, not a delay"}
    assert "stands in here for the transport-delay (latency) test" in out["standards"]["text"].plain
    assert "A lead is not a delay" in out["standards"]["text"].plain
    assert [r["loop"] for r in out["margins"]] == ["G"]
    alone = RF.metrics_data(cfg, m, tr, [0.3])
    assert alone["reference"] == "no reference given" and "mismatch" not in alone
    # issue 21: without a reference Part 60 does not apply (its delay is the one the simulator adds)
    assert not alone["standards"]["applies"] and alone["standards"]["rows"] == []
    assert "do not apply" in alone["standards"]["text"].plain
    other = RF.metrics_data(cfg, m, tr, [0.3], reference=model("case3"), reference_label="Case 3", simulated=False)
    assert not other["standards"]["applies"] and "another implementation" in other["standards"]["text"].plain


def test_unstable_loop_gets_poles_and_no_figures():
    cfg, tr = scaled("case3", 100)
    from derivations.responses.hybrid import hybrid_model
    m = hybrid_model(cfg, translation=tr)
    data, artifacts = RF.system_data(cfg, m, tr, "x100", "u")
    assert artifacts == [] and data["figures"] == []
    assert not data["metrics"]["stable"] and data["metrics"]["outside"]
    assert "aliases" not in data["metrics"] and "delay" not in data["metrics"]


def test_response_section_of_a_user_configuration():
    sec = RF.response_section(configuration("pi_euler"), translation("pi_euler"))
    assert sec.key == "responses" and sec.template == "responses"
    names = sorted(a.name for a in sec.artifacts)
    assert names == sorted(f"figures/responses_{k}.{e}" for k in ("frequency", "sinusoid")
                           for e in ("pdf", "svg", "csv"))
    (system,) = sec.data["systems"]
    assert system["metrics"]["reference"] == "no reference given" and system["hold"] == "plant"


def test_a_configuration_without_a_closed_loop_gets_a_note_not_a_failure(tmp_path):
    import dataclasses
    cfg = configuration("pi_euler")
    open_only = dataclasses.replace(cfg, transfer={k: w for k, w in cfg.transfer.items() if w.cut is not None})
    sec = RF.response_section(open_only, translation("pi_euler"))
    assert sec.data["systems"] == [] and sec.artifacts == []
    assert len(sec.data["notes"]) == 1 and "no closed loop" in sec.data["notes"][0]


def test_the_pole_list_pairs_conjugates_and_counts_the_poles_at_the_origin():
    from derivations.report.response_figures import ORIGIN, pole_list

    poles = [0.999917, 0.998813 - 0.002167j, 0.998813 + 0.002167j, 0.185 + 0.3j, 0.185 - 0.3j,
             0.0, -1e-9, 1e-8j, -1e-8j, 0.002275]
    shown = pole_list(poles, "z")
    assert shown[:2] == ["0.999917 (|z| = 0.999917)", "0.998813 ± 0.002167j (|z| = 0.998815)"]
    assert shown[-1] == f"4 at the origin (|z| < {ORIGIN:.7f})"
    assert len(shown) == 5                                  # 10 poles: two pairs, two real, four at 0
    # every pole is accounted for: a pair twice, the origin's count, the rest once
    counted = sum(2 if "±" in q else int(q.split()[0]) if "origin" in q else 1 for q in shown)
    assert counted == len(poles)
    # a complex pole without its conjugate (not a real system's) is shown as it is, not paired
    assert pole_list([0.5 + 0.1j], "p") == ["0.500000 + 0.100000j (|p| = 0.509902)"]
