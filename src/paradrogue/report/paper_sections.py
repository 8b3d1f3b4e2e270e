"""Report sections that reproduce the paper's studies, one builder per study."""

from __future__ import annotations

import numpy as np

from .. import paper
from ..plots import new_figure
from ..units import FT_M, G0_MPS2
from .context import Context, make_figure
from .model import Claim, Section


def _struts(n: int) -> str:
    return f"{n} strut" + ("" if n == 1 else "s")

def aero_section(ctx: Context) -> Section:
    """Tables 2-5 and the trim the linear model gives (moment-unit evidence)."""
    from ..aero.linear import LinearAero, trim_alpha_deg_estimate
    from ..atmosphere import flight_condition
    from ..figure_io import new_figure
    from ..mass import drogue_mass_properties
    from ..units import LBF_N

    fc = flight_condition(paper.WIND_TUNNEL_KIAS, 0.0)
    aero = LinearAero.from_paper(2)
    u0 = np.full(4, paper.U0_DEG)
    loads = aero.loads(fc.qbar_Pa, u0, paper.ALPHA0_DEG, 0.0)
    drag_lbf = -loads.force_body_N[0] / LBF_N
    d = drogue_mass_properties()
    w_moment = d.mass_kg * G0_MPS2 * (-d.cg_body_m[0])
    alpha_trim = trim_alpha_deg_estimate(aero, fc.qbar_Pa, w_moment)
    ctx.config["aero"] = {"model": "linear", "struts": 2, "airspeed_kias": fc.airspeed_kias,
                          "altitude_m": fc.altitude_m}
    lo, hi = paper.DRAG_RANGE_LBF
    claims = [
        Claim("drag_at_trim", "The low-speed drogue produces 300-800 lb of drag (90-130 KIAS)",
              "Sec. II", "300-800 lbf", f"{drag_lbf:.0f} lbf at 125 KIAS, trim",
              "Eq. 1 with Tables 2-5; drag rows times cos(alpha - alpha_0) and cos(beta) "
              "(Eqs. 5-6)",
              bool(lo <= drag_lbf <= hi), {"drag_lbf": drag_lbf}),
        Claim("trim_alpha", "The drogue tends to trim at 2.0 deg angle of attack",
              "Sec. III.A", "2.0 deg", f"{alpha_trim:.2f} deg (drogue alone, pitch balance)",
              "moment coefficients read as ft^3 (docs/conventions.md; the in*ft^2 reading "
              "would give about 51 deg); c.g. 18.5 in aft; holds within 1 deg",
              bool(abs(alpha_trim - paper.ALPHA0_DEG) <= 1.0), {"alpha_trim_deg": alpha_trim}),
    ]
    holes = paper.TABLE1_HOLES
    fig, axes = new_figure(1, 2, figsize=(10, 3.6))
    for j, lab in ((0, "u1 (starboard)"), (1, "u2 (top)"), (3, "u4 (bottom)")):
        cy, cl = [], []
        for ang in paper.TABLE1_SEPARATION_DEG:
            u = u0.copy()
            u[j] = ang
            c = aero.coefficients(u, paper.ALPHA0_DEG, 0.0)
            cy.append(c[1])
            cl.append(c[2])
        axes[0].plot(holes, cy, marker="o", label=lab)
        axes[1].plot(holes, cl, marker="o", label=lab)
    for ax, t in zip(axes, ("C_Y [ft^2]", "C_L [ft^2] (positive down)"), strict=True):
        ax.set_xlabel("strut hole")
        ax.set_ylabel(t)
        ax.grid(True)
        ax.legend()
    fig.suptitle("Linear model (Eq. 1): side and lift coefficient against hole, 125 KIAS")
    return Section(
        "aero", "Aerodynamic model",
        text="Eq. 1 with Tables 2-5 at the wind-tunnel condition (125 KIAS, sea level).",
        numbers={"qbar_Pa": fc.qbar_Pa, "true_airspeed_mps": fc.true_airspeed_mps,
                 "drag_at_trim_lbf": drag_lbf, "alpha_trim_deg": alpha_trim,
                 "drogue_mass_kg": d.mass_kg},
        claims=claims,
        figures=[make_figure("aero_coefficients", "Side and lift coefficients, linear model",
                             fig)],
    )



def fit_section(ctx: Context) -> Section:
    """Synthetic wind tunnel -> 42-parameter least-squares fit (Eqs. 2-7) -> Tables 2-5."""
    from ..aero import windtunnel
    from ..aero.fit import PARAM_NAMES, fit, paper_parameters

    seed = ctx.seed("wind_tunnel", windtunnel.DEFAULT_SEED)
    data = windtunnel.generate(seed=seed)
    res = fit(data)
    truth = paper_parameters()
    names = list(PARAM_NAMES)
    # largest deviation among the control and slope parameters the paper's text relies on
    key = ["C_Yu1", "C_Lu2", "C_Lu4", "C_pmu2", "C_ymu1", "C_Ybeta", "C_ymbeta", "C_pmalpha"]
    dev = {k: res.x[names.index(k)] - truth[names.index(k)] for k in key if k in names}
    q = res.quality()
    rel = {ax: q[ax]["rel_rms"] for ax in q}
    ctx.config["wind_tunnel"] = {"seed": seed, "rows": len(data), "synthetic": True}
    claims = [
        Claim("fit_quality_forces", "The linearised fit agrees with the data to about 5% on "
              "drag, side force, lift and yaw; pitch about 15%", "Sec. III.A",
              "~5% (D, Y, L, yaw), ~15% (pitch)",
              ", ".join(f"{a} {100 * rel[a]:.1f}%" for a in ("C_D", "C_Y", "C_L", "C_ym",
                                                             "C_pm")),
              "SYNTHETIC wind-tunnel data (the real data are not public): Tables 2-5 plus the "
              "nonlinearities the paper describes and noise; relative RMS residual per axis",
              bool(max(rel[a] for a in ("C_D", "C_Y", "C_L", "C_ym")) < 0.10
                   and rel["C_pm"] < 0.30), {"rel_rms": rel}),
    ]
    return Section(
        "fit", "",
        text="The wind-tunnel data of the paper are not public. A synthetic data set that "
             "follows the paper's test matrix is generated from a documented truth model "
             "(Tables 2-5 plus the nonlinearities the paper describes, plus noise) and fitted "
             "with the 42-parameter least squares of Eqs. 2-7, with actuator-1 data reflected "
             "to actuator 3. The round trip checks the fit, not the paper's data.",
        numbers={"rows": len(data), "reflected_rows": res.n_reflected,
                 "fit_minus_table": dev, "rel_rms_residual": rel,
                 "drag_trim_sum_ft2": res.drag_trim_sum},
        claims=claims,
    )


def catenary_section(ctx: Context) -> Section:
    """The natural catenary (all actuators at hole 9) and its convergence with hose links."""
    from ..dynamics.trim import natural_catenary

    links = (1, 5, 20) if ctx.quick else (1, 2, 5, 10, 20, 50)
    cats = {n: natural_catenary(n_links=n) for n in links}
    c1 = cats[1]
    ctx.config["catenary"] = {"airspeed_kias": 125.0, "altitude_m": 0.0, "hose": "full",
                              "links": list(links)}
    fig, ax = new_figure(figsize=(8, 3.6))
    for n, c in cats.items():
        nodes = np.vstack([np.zeros(3), c.node_ned_m])
        ax.plot(nodes[:, 0], nodes[:, 2], marker="o" if n < 10 else None, ms=3,
                label=f"{n} link(s)")
    ax.invert_yaxis()
    ax.set(xlabel="north [m]", ylabel="down [m]", title="Natural catenary, 125 KIAS")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    summ = c1.summary()
    numbers = {"hose_angle_deg (1 link)": summ["hose_angle_deg"], "alpha_deg": summ["alpha_deg"],
               "drag_N": summ["drag_N"], "tension_tanker_N": summ["tension_N"]}
    for n, c in cats.items():
        numbers[f"drogue_position_ned_m ({n} link{'' if n == 1 else 's'})"] = c.joint_ned_m
    return Section("catenary", "", numbers=numbers,
                   text="Static equilibrium with all struts at hole 9, frictionless ball joint in "
                        "pitch and yaw, hose full of fuel, sea level.",
                   figures=[make_figure("catenary", "Natural catenary for several hose "
                                        "discretisations", fig)])


def envelope_section(ctx: Context) -> Section:
    """Reachable envelope (Figs. 8-9): 1, 2, 3 struts with the linear model, and the table.

    The Fig. 8 and three-strut verdicts use the widest honest reading of the paper's sweep:
    the continuous optimum over every strut angle within the holes the paper tested (1-9),
    which contains the paper's sweep and every combination of its levels
    (docs/envelope.md, "Three readings"); the whole travel (holes 1-12) is reported beside
    it, not judged, since the paper's sweep stopped at hole 9."""
    from ..plots.envelope import envelope_figure
    from ..studies.envelope import envelope, envelope_vs_airspeed
    from ..studies.envelope_optimal import optimal_envelope

    cases = [(2, "linear"), (3, "linear"), (2, "table")]
    if not ctx.quick:
        cases += [(1, "linear"), (1, "table"), (3, "table")]
    envs = {c: envelope(struts=c[0], aero=c[1]) for c in cases}
    # the continuous optimum: linear aero (smooth, 0.1-0.5 s each; a table lookup's kinks
    # make its search slow and its optimality residual meaningless, docs/envelope.md)
    opt9 = {c: optimal_envelope(n_directions=72, holes=(1, 9), struts=c[0], aero=c[1])
            for c in cases if c[1] == "linear"}
    opt12 = {c: optimal_envelope(n_directions=72, holes=(1, 12), struts=c[0], aero=c[1])
             for c in cases if c[1] == "linear"}
    numbers: dict = {}
    figs = []
    for (n, a), env in envs.items():
        d = env.to_dict()
        numbers[f"{_struts(n)}, {a}"] = {k: d[k] for k in ("east_min_m", "east_max_m",
                                                        "down_min_m", "down_max_m")}
        if (n, a) in opt9:
            numbers[f"{n} struts, {a}, continuous optimum holes 1-9"] = opt9[(n, a)].extents()
            numbers[f"{n} struts, {a}, continuous optimum holes 1-12 (beyond the paper)"] = (
                opt12[(n, a)].extents())
        if (n, a) in ((2, "linear"), (3, "linear"), (2, "table")):
            o = [opt9[(n, a)]] if (n, a) in opt9 else None
            figs.append(make_figure(f"envelope_{n}struts_{a}",
                                    f"Steady-state positions, {_struts(n)}, {a} aerodynamics "
                                    f"(cf. Fig. {8 if a == 'linear' else 9})"
                                    + ("; dashed: the continuous optimum, holes 1-9" if o
                                       else ""),
                                    envelope_figure([env], optimal=o)))
    speeds = (90.0, 110.0, 130.0) if ctx.quick else (90.0, 100.0, 110.0, 120.0, 130.0)
    figs.append(make_figure("envelope_vs_airspeed", "Envelope against airspeed, 2 struts",
                            envelope_figure(envelope_vs_airspeed(speeds))))

    def half(env, axis):
        v = env.east_m if axis == "east" else env.down_m
        return 0.5 * (v.max() - v.min())

    e2, t2 = envs[(2, "linear")], envs[(2, "table")]

    def extents(env):
        """Port, starboard, up and down reach [m] (all positive) of a grid envelope."""
        return np.array([-env.east_m.min(), env.east_m.max(), -env.down_m.min(),
                         env.down_m.max()])

    def opt_extents(o):
        x = o.extents()
        return np.array([x["port_m"], x["starboard_m"], x["up_m"], x["down_m"]])

    def envelope_claim(key, claim, where, lateral_m, vertical_m, case, assumptions):
        ours = opt_extents(opt9[case])
        sweep = extents(envs[case])
        whole = opt_extents(opt12[case])
        want = np.array([lateral_m, lateral_m, vertical_m, vertical_m])
        rel = ours / want - 1.0
        return Claim(
            key, claim, where, f"+/-{lateral_m:g} m lateral, +/-{vertical_m:g} m vertical",
            f"port {ours[0]:.2f}, starboard {ours[1]:.2f}, up {ours[2]:.2f}, down "
            f"{ours[3]:.2f} m (continuous optimum, every strut within holes 1-9; the paper's "
            f"sweep alone: up {sweep[2]:.2f}, down {sweep[3]:.2f}, lateral {sweep[1]:.2f} m; "
            f"the whole travel, holes 1-12, not judged: lateral {whole[1]:.2f}, up "
            f"{whole[2]:.2f}, down {whole[3]:.2f} m)",
            assumptions + "; reading: the widest honest one, the continuous optimum over the "
            "strut angles within the holes the paper tested (1-9), 72 directions (it contains "
            "the paper's sweep and all combinations of its levels); holds if each of the four "
            "reaches is within 20% of the paper's rounded 'about' figure",
            bool(np.all(np.abs(rel) <= 0.20)),
            {"reach_port_stbd_up_down_m": ours, "rel_diff": rel,
             "paper_sweep_port_stbd_up_down_m": sweep,
             "whole_travel_port_stbd_up_down_m": whole, "reading": "continuous optimum, holes "
             "1-9"})

    claims = [
        envelope_claim("envelope_2", "Two struts hold the drogue about +/-2 m laterally and "
                       "+/-1.5 m vertically from the natural catenary", "Fig. 8, Sec. V",
                       2.0, 1.5, (2, "linear"), "statics with a 1-link hose, linear aero, sea "
                       "level, 125 KIAS"),
        envelope_claim("envelope_3", "Three struts: about +/-3 m lateral and +/-2 m vertical",
                       "Sec. III.B", 3.0, 2.0, (3, "linear"), "Table 3 x 1.38, otherwise as "
                       "above"),
        Claim("envelope_table", "The table-lookup aerodynamics give nearly the same envelope",
              "Fig. 9", "nearly the same as Fig. 8",
              f"east half-range {half(t2, 'east'):.2f} m vs {half(e2, 'east'):.2f} m, down "
              f"{half(t2, 'down'):.2f} m vs {half(e2, 'down'):.2f} m",
              "table built from the SYNTHETIC wind-tunnel data set; the paper's sweep for both "
              "(a like-for-like comparison); holds if both half-ranges are within 25% of the "
              "linear model's",
              bool(abs(half(t2, "east") / half(e2, "east") - 1) < 0.25
                   and abs(half(t2, "down") / half(e2, "down") - 1) < 0.25)),
    ]
    ctx.config["envelope"] = {"cases": [list(c) for c in cases], "airspeeds": list(speeds),
                              "verdict_reading": "continuous optimum, holes 1-9, 72 directions",
                              "also_reported": ["paper sweep", "continuous optimum, holes 1-12"]}
    return Section("envelope", "", numbers=numbers, claims=claims, figures=figs)


def turbulence_section(ctx: Context) -> Section:
    """Dryden turbulence: sample statistics against the analytic spectra."""
    from scipy.signal import welch

    from ..atmosphere import flight_condition
    from ..disturbances.dryden import dryden_parameters, generate_gusts, velocity_psd
    from ..plots.disturbances import turbulence_psd_figure

    seed = ctx.seed("turbulence_statistics", 2026)
    fc = flight_condition(125.0, 2600.0 * FT_M)
    params = dryden_parameters("moderate", "8785c", altitude_m=fc.altitude_m,
                               airspeed_tas_mps=fc.true_airspeed_mps)
    dt = 0.025
    duration = 2000.0 if ctx.quick else 20000.0
    g = generate_gusts(params, duration_s=duration, dt_s=dt, seed=seed)
    x = g.gust_ned_mps
    sig = x.std(axis=0)
    f, pxx = welch(x, fs=1 / dt, nperseg=4096, axis=0)
    model = velocity_psd(params, 2 * np.pi * f) * 2 * np.pi  # per rad/s -> per Hz
    band = (f > 0.02) & (f < 2.0)
    ratio = np.mean(pxx[band] / model[band], axis=0)
    rel_sig = sig / np.array(params.sigma_mps) - 1
    ctx.config["turbulence"] = {"spec": "8785c", "intensity": "moderate",
                                "altitude_m": fc.altitude_m, "dt_s": dt,
                                "duration_s": duration}
    n_eff = duration / (2 * max(params.filter_length_m) / fc.true_airspeed_mps)
    tol = 4.0 / np.sqrt(n_eff)  # ~4 sigma of a variance estimate with n_eff independent spans
    fig = turbulence_psd_figure(f, pxx, model, "Moderate turbulence, 125 KIAS, 2,600 ft")
    gust_frac = float(np.mean(np.linalg.norm(x, axis=1) > 5.0))
    return Section(
        "turbulence", "",
        numbers={"sigma_model_mps": params.sigma_mps, "sigma_sample_mps": sig,
                 "scale_length_m": params.scale_length_m,
                 "welch_over_model_0.02_2Hz": ratio,
                 "fraction_of_time_gust_above_5_mps": gust_frac},
        claims=[Claim("dryden_statistics", "Dryden (DFRC) turbulence model, moderate, 125 KIAS",
                      "Sec. IV", "shaping-filter spectra of the standard",
                      "sigma errors " + ", ".join(f"{100 * r:+.1f}%" for r in rel_sig),
                      f"MIL-F-8785C form, 2,600 ft, exact discretisation; tolerance "
                      f"{100 * tol:.0f}% from the record length",
                      bool(np.all(np.abs(rel_sig) < tol)), {"rel_sigma_error": rel_sig}),
                Claim("gusts_above_5", "Gusts in excess of 5 m/s occur frequently at this "
                      "setting (moderate, 125 KIAS)", "Sec. IV", "frequent",
                      f"|gust| > 5 m/s {100 * gust_frac:.1f}% of the time",
                      "altitude 2,600 ft (not given in the paper); 'frequently' read as "
                      "more than 5% of the time", bool(gust_frac > 0.05),
                      {"fraction": gust_frac})],
        figures=[make_figure("turbulence_psd", "Welch PSD of the generated gusts against the "
                             "analytic Dryden spectra", fig)],
    )


def forebody_section(ctx: Context) -> Section:
    """The receiver approach and the induced wind at the drogue (Fig. 11)."""
    from ..atmosphere import flight_condition
    from ..disturbances.forebody import forebody_for_drogue
    from ..dynamics.trim import natural_joint_position_ned_m
    from ..plots.disturbances import bow_wave_figure

    # the altitude of the closed-loop scenarios and of `paradrogue bow-wave` (66.87 m/s TAS)
    alt_m = 2600.0 * FT_M
    fc = flight_condition(125.0, alt_m)
    target = natural_joint_position_ned_m(125.0, alt_m)
    model = forebody_for_drogue(target, fc.true_airspeed_mps)
    ctx.config["forebody"] = {"airspeed_kias": 125.0, "altitude_m": alt_m, "shape": "line",
                              "closure_ft_s": 3.0}
    t = np.arange(0.0, 20.0 + 1e-9, 0.1)
    wind = model.induced_wind_ned_mps(t, target)
    tip = model.approach.probe_tip_ned_m(t)
    k = int(np.argmax(np.linalg.norm(wind, axis=1)))
    up_stbd = bool(wind[k, 1] > 0 and wind[k, 2] < 0)
    return Section(
        "forebody", "",
        text="Potential-flow substitute (line-source nose of an F/A-18-class receiver) for the "
             "paper's non-public CFD table; the probe tip closes on the drogue at 3 ft/s.",
        numbers={"peak_induced_wind_ned_mps": wind[k], "peak_time_s": t[k],
                 "arrival_time_s": model.approach.arrival_time_s},
        claims=[Claim("forebody_direction", "The forebody induces a wind that pushes the drogue "
                      "up and to starboard", "Fig. 11, Sec. IV", "up and to starboard",
                      f"peak N,E,D = {wind[k, 0]:+.2f}, {wind[k, 1]:+.2f}, {wind[k, 2]:+.2f} "
                      "m/s", "line-source nose, probe 0.9 m starboard and 0.6 m above the apex",
                      up_stbd, {"peak_ned_mps": wind[k]})],
        figures=[make_figure("bow_wave", "Probe-tip path and induced wind at the drogue "
                             "(cf. Fig. 11)", bow_wave_figure(t, tip - target, wind))],
    )


def power_section(ctx: Context) -> Section:
    """Strut loads and actuator power (Sec. II.D)."""
    from ..control.loads import StrutLoadModel

    m = StrutLoadModel()
    rows = m.power_table((10.0, 25.0, 50.0))
    ours = {r["rate_deg_s"]: r["power_per_actuator_W"] for r in rows}
    text = ", ".join(f"{r:g} deg/s: {p:.1f} W" for r, p in ours.items())
    paper_w = paper.ACTUATOR_POWER_W
    rel = max(abs(ours[r] / paper_w[r] - 1) for r in paper_w)
    return Section(
        "power", "", numbers={"power_W": ours, "peak_quadrant_load_lbf":
                              m.peak_quadrant_load_lbf(), "neutral_deg": m.neutral_deg},
        claims=[Claim("power", "Power for 10, 25, 50 deg/s: 14, 34, 68 W", "Sec. II.D",
                      "14, 34, 68 W", text, "linear strut load, 120 lbf per quadrant; 3 in of "
                      "cable for the full stroke ('a few inches'), efficiency 1; per "
                      "actuator; holds within 20%",
                      bool(rel < 0.2), {"power_W": ours, "max_rel_diff": rel})])


def worst_case_section(ctx: Context) -> Section:
    """Fig. 12: the worst case with and without the LQR, over several turbulence seeds."""
    from ..plots.closed_loop import error_with_without_control
    from ..scenarios.run import prepare, resolve_scenario, simulate_prepared
    from ..studies.closed_loop import metrics

    sc = resolve_scenario("worst-case")
    first = ctx.seed("worst_case", 1)
    seeds = range(first, first + (3 if ctx.quick else 10))
    on, off, figs = [], [], None
    for s in seeds:
        r_on, _ = simulate_prepared(prepare(sc, s, True))
        r_off, _ = simulate_prepared(prepare(sc, s, False))
        on.append(metrics(r_on))
        off.append(metrics(r_off))
        if figs is None:
            figs = error_with_without_control(r_off, r_on, title=f"worst case, seed {s} "
                                              "(cf. Fig. 12)")
    peak_off = float(np.median([m["max_error_m"] for m in off]))
    after_on = float(np.median([m["max_error_after_5s_m"] for m in on]))
    hold = float(np.mean([m["max_error_after_5s_m"] <= 0.05 for m in on]))
    sat = float(np.median([m["saturated_fraction"] for m in on]))
    n = len(on)
    ctx.config["worst_case"] = {"scenario": "worst-case", "seeds": list(seeds)}
    # is 5 cm physically reachable here? the clairvoyant bound (beyond the paper; shared with
    # the station-keeping section): the smallest max error after 5 s of any command sequence
    from ..studies import station_keeping as sk
    from ..studies.bound import seeds_not_converged

    b_seeds = tuple(range(first, first + (1 if ctx.quick else 6)))
    bound = sk.bound_runs("worst-case", b_seeds, minimax=True)
    b_max = [x["max_error_after_5s_m"] for x in bound]
    b_hold = sum(v <= 0.05 for v in b_max)
    b_bad = seeds_not_converged([{"seed": s, "converged": x["converged"]}
                                 for s, x in zip(b_seeds, bound, strict=True)])
    reach = (f"; physically reachable? the clairvoyant bound (perfect foresight of the gusts "
             f"and the receiver, within the travel) holds 5 cm on {b_hold} of {len(b_max)} "
             f"seeds (median {float(np.median(b_max)):.3f} m"
             + (f"; NOT converged on seeds {b_bad}: upper estimates" if b_bad else "") + ")")
    claims = [
        Claim("worst_uncontrolled", "Moderate wind and the receiver forebody may generate 4 m "
              "of drogue motion without control", "Fig. 12 left", "about 4 m",
              f"median {peak_off:.2f} m over {n} seeds", "ball-joint error from the natural "
              "catenary, east-down; gusts at the drogue; holds within a factor 2",
              bool(2.0 <= peak_off <= 8.0), {"median_max_error_m": peak_off}),
        Claim("worst_controlled", "The LQR drives the error within +/-5 cm within 5 s",
              "Fig. 12 right", "<= 0.05 m after 5 s",
              f"median {after_on:.3f} m after 5 s; {100 * hold:.0f} % of seeds hold; "
              f"commands saturated {100 * sat:.0f} % of the time" + reach,
              "paper weights (Eqs. 32-33) unchanged, free-drogue design, ideal actuators, "
              "10 Hz ZOH (docs/closed_loop.md)", bool(hold == 1.0),
              {"median_max_error_after_5s_m": after_on, "hold_fraction": hold,
               "bound_max_error_after_5s_m": b_max, "bound_seeds": list(b_seeds)}),
    ]
    return Section("worst_case", "", text="1 m initial vertical offset, moderate turbulence at "
                   "125 KIAS (2600 ft), the F-18 approach, ideal actuators, 20 s.",
                   numbers={"median_max_error_uncontrolled_m": peak_off,
                            "median_max_error_after_5s_controlled_m": after_on,
                            "median_saturated_fraction": sat},
                   claims=claims,
                   figures=[make_figure("fig12", "Error without and with control", figs)])


def bandwidth_section(ctx: Context) -> Section:
    """Actuator bandwidth: bandwidth-10/25/50 and the smallest rate holding the worst case."""
    from ..plots.closed_loop import bandwidth_study
    from ..studies.bandwidth import paper_cases, rate_sweep

    first = ctx.seed("bandwidth", 1)
    seeds = tuple(range(first, first + (3 if ctx.quick else 8)))
    rates = (5.0, 15.0, 50.0) if ctx.quick else (5.0, 10.0, 15.0, 20.0, 25.0, 35.0, 50.0, 100.0)
    cases = paper_cases(seeds)
    sweep = rate_sweep("worst-case", rates, seeds)
    c10 = cases[0]
    small = sweep["smallest_holding_rate_deg_s"]
    rows = [dict(r, case="light + forebody") for r in cases] + \
        [dict(r, case="worst case") for r in sweep["rows"]]
    claims = [
        Claim("bandwidth_10", "With 10 deg/s (0.7 Hz) actuators the error settles within 5 cm "
              "for light turbulence plus the forebody, more slowly", "Sec. IV",
              "within 5 cm", f"median {c10['median_max_error_after_5s_m']:.3f} m after 5 s; "
              f"{100 * c10['hold_fraction']:.0f} % of {len(seeds)} seeds hold",
              "lag-aware LQR (12 states, paper weights), lag and rate limit in the plant",
              bool(c10["hold_fraction"] == 1.0), {"cases": cases}),
        Claim("smallest_rate", "Rate limits of 15 deg/s were sufficient for the worst case",
              "Sec. V", "15 deg/s", "none of " + ", ".join(f"{r:g}" for r in rates)
              + " deg/s" if small is None else f"{small:g} deg/s",
              "holds = every seed within 5 cm after 5 s; bandwidth paired with the rate as "
              "in the paper; 15 deg/s suffices iff the worst case holds at a rate <= 15",
              bool(small is not None and small <= 15.0),
              {"smallest_holding_rate_deg_s": small,
               "smallest_rate_matching_ideal_deg_s":
                   sweep["smallest_rate_matching_ideal_deg_s"]}),
    ]
    return Section("bandwidth", "", numbers={
        "smallest_holding_rate_deg_s": small,
        "smallest_rate_matching_ideal_deg_s": sweep["smallest_rate_matching_ideal_deg_s"],
        "ideal_median_max_error_after_5s_m": sweep["ideal"]["median_max_error_after_5s_m"]},
        claims=claims,
        figures=[make_figure("bandwidth", "Error after 5 s against the rate limit",
                             bandwidth_study(rows))])
