"""Report sections beyond the paper: this project's own studies (rows keyed ``beyond_*``,
no verdict)."""

from __future__ import annotations

from .context import Context, make_figure
from .model import Claim, Section


def hose_lqr_section(ctx: Context) -> Section:
    """Beyond the paper: the hose-aware LQR (lqr-hose) on the worst case and the bandwidth
    cases. Its rows are not the paper's claims (holds = None); the paper's 5 cm and 15 deg/s
    are the yardsticks."""
    from ..figure_io import new_figure
    from ..scenarios.run import prepare, resolve_scenario, simulate_prepared
    from ..studies import hose_lqr

    first = ctx.seed("hose_lqr", 1)
    seeds = tuple(range(first, first + (3 if ctx.quick else 6)))
    rates = (5.0, 15.0, 50.0) if ctx.quick else (5.0, 10.0, 15.0, 20.0, 25.0, 35.0, 50.0,
                                                    100.0)
    scales = (0.2, 1.0) if ctx.quick else (0.05, 0.1, 0.2, 0.3, 0.5, 1.0)
    wc = hose_lqr.worst_case(seeds)
    bw = hose_lqr.bandwidth_cases(seeds)
    sweep = hose_lqr.rate_sweep(rates, seeds)
    auth = hose_lqr.authority(seeds)
    ts = hose_lqr.turbulence_scale_sweep(scales, seeds)
    ctx.config["hose_lqr"] = {"scenario": hose_lqr.HOSE_SCENARIO, "seeds": list(seeds),
                              "rates_deg_s": list(rates), "turbulence_scales": list(scales)}
    h, p = wc["hose"], wc["paper"]
    na = "not a claim of the paper"
    small = sweep["smallest_holding_rate_deg_s"]
    claims = [
        Claim("beyond_hose_worst_case", "Beyond the paper: hose-aware LQR in the worst case",
              na, "yardstick: <= 0.05 m after 5 s",
              f"median {h['median_max_error_after_5s_m']:.3f} m after 5 s (paper's design "
              f"{p['median_max_error_after_5s_m']:.3f} m, no control "
              f"{wc['no_control']['median_max_error_after_5s_m']:.2f} m); "
              f"{100 * h['hold_fraction']:.0f} % of {len(seeds)} seeds hold; saturated "
              f"{100 * h['median_saturated_fraction']:.0f} % of the time",
              "design on the linearised N = 1 hose-drogue (stuck joint), Bryson weights, "
              "integral action with anti-windup, ideal actuators", None,
              {"hose": h, "paper": p}),
        Claim("beyond_hose_authority", "Beyond the paper: strut authority against the gusts",
              na, "-", f"static reach {auth['min_reach_m']:.2f} m (full travel) against a "
              f"gust-only excursion of {min(auth['gust_only_max_error_m']):.2f}-"
              f"{max(auth['gust_only_max_error_m']):.2f} m; the hose design holds 5 cm up "
              f"to {ts['largest_holding_scale']} x the moderate record",
              "linearised statics of the stuck hose-drogue; gusts at the drogue", None,
              {"reach_m": auth["reach_m"], "largest_holding_scale":
               ts["largest_holding_scale"]}),
        Claim("beyond_hose_bandwidth", "Beyond the paper: lag-aware hose LQR, bandwidth "
              "cases", na, "yardstick: within 5 cm",
              "; ".join(f"{r['case']}: {r['hose_lag']['median_max_error_after_5s_m']:.3f} m "
                        f"(paper's design {r['paper_lag']['median_max_error_after_5s_m']:.3f})"
                        for r in bw),
              "design input = command lead over the actuator, weighted by the rate limit",
              None, {"cases": bw}),
        Claim("beyond_hose_smallest_rate", "Beyond the paper: smallest rate holding the "
              "worst case with the hose LQR", na, "yardstick: 15 deg/s",
              "none of " + ", ".join(f"{r:g}" for r in rates) + " deg/s" if small is None
              else f"{small:g} deg/s", "holds = every seed within 5 cm after 5 s", None,
              {"smallest_holding_rate_deg_s": small}),
    ]
    sc = resolve_scenario(hose_lqr.HOSE_SCENARIO)
    fig, ax = new_figure(figsize=(8, 3.4))
    for design, lab in (("lqr-paper", "paper's design (Eqs. 32-33)"),
                        ("lqr-hose", "hose-aware design (beyond the paper)")):
        r, _ = simulate_prepared(prepare(hose_lqr.with_design(sc, design), seeds[0]))
        ax.plot(r.t_s, r["error_m"], label=lab)
    ax.axhline(0.05, color="k", ls=":", label="5 cm")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("|e| ball joint [m]")
    ax.set_title(f"worst case, seed {seeds[0]}")
    ax.grid(True)
    ax.legend()
    text = ("Beyond the paper, not its claims. An LQR designed on the project's own hose-drogue "
            "(N = 1, ball joint stuck as it stays in the plant), linearised about the natural "
            "catenary, with Bryson weights (5 cm, 7.24 deg of travel) and integral action "
            "(docs/closed_loop.md, 'Beyond the paper: a hose-aware design').\n\n"
            "It beats the paper's design in every case, and without turbulence it holds the "
            "worst case's offset and forebody within 5 cm, but in moderate turbulence the "
            "gusts push the drogue further than the struts can move it statically: the "
            "commands saturate and 5 cm is out of reach.")
    return Section("hose_lqr", "", text=text, numbers={
        "median_max_error_after_5s_hose_m": h["median_max_error_after_5s_m"],
        "median_max_error_after_5s_paper_design_m": p["median_max_error_after_5s_m"],
        "static_reach_m": auth["reach_m"],
        "largest_holding_turbulence_scale": ts["largest_holding_scale"],
        "smallest_holding_rate_deg_s": small,
        "position_gain_deg_per_m": auth["position_gain_deg_per_m"]},
        claims=claims, figures=[make_figure("hose_lqr", "Worst case: the paper's design and "
                                            "the hose-aware design (beyond the paper)", fig)])


def finer_hose_section(ctx: Context) -> Section:
    """Beyond the paper: N hose links instead of the single rigid link (studies.finer_hose)."""
    from ..plots.beyond import hose_study_figure
    from ..studies.finer_hose import hose_study

    first = ctx.seed("finer_hose", 1)
    links = (1, 5, 20) if ctx.quick else (1, 2, 5, 10, 20)
    cl_links = (1, 20) if ctx.quick else (1, 5, 20)
    seeds = tuple(range(first, first + (1 if ctx.quick else 5)))
    st = hose_study(links, cl_links, seeds)
    ctx.config["finer_hose"] = {"links": list(links), "closed_loop_links": list(cl_links),
                                "seeds": list(seeds), "scenario": "worst-case"}
    m = {r["links"]: r for r in st["modes"]}
    lo, hi = m[links[0]], m[links[-1]]
    band = hi["n_modes_1_to_2.8_hz"]
    cl = {(r["design"], r["links"]): r for r in st["closed_loop"] if "unavailable" not in r}
    cl_txt = "; ".join(f"{d} N = {n}: {r['median_max_error_after_5s_m']:.2f} m"
                       for (d, n), r in cl.items())
    claims = [
        Claim("beyond_finer_hose_modes", "Beyond the paper: the rigid-hose (second-order) model's "
              "dominant mode against a finer hose", "Sec. I (Eichler; Hansen et al.)",
              "Eichler 1.0-2.8 Hz hose resonances; Hansen et al. lower, second-order dominant",
              f"N = {links[0]}: vertical {lo['vertical_hz']:.3f} Hz (zeta "
              f"{lo['vertical_damping']:.2f}), lateral {lo['lateral_hz']:.3f} Hz; N = "
              f"{links[-1]}: {hi['vertical_hz']:.3f} Hz ({hi['vertical_damping']:.2f}), "
              f"{hi['lateral_hz']:.3f} Hz; {band} higher modes in 1.0-2.8 Hz",
              "linearised simulator RHS about the natural catenary, stuck joint, 125 KIAS, "
              "sea level, inextensible links (no hose elasticity, unlike Eichler)", None,
              {"modes": st["modes"]}),
        Claim("beyond_finer_hose_worst_case", "Beyond the paper: the worst case with a finer hose",
              "Fig. 12 setting", "(not in the paper)",
              f"median max error after 5 s: {cl_txt}",
              f"seeds {seeds[0]}..{seeds[-1]}; lqr-hose at N > 1 runs its N = 1 design",
              None, {"closed_loop": st["closed_loop"]}),
    ]
    s0, s1 = st["statics"][0], st["statics"][-1]
    numbers = {
        f"joint_down_m (N = {s0['links']} / {s1['links']})": [s0["joint_down_m"],
                                                             s1["joint_down_m"]],
        f"reach port/stbd/up/down m (N = {s1['links']})": [
            s1["reach_port_m"], s1["reach_starboard_m"], s1["reach_up_m"], s1["reach_down_m"]],
        f"reach port/stbd/up/down m (N = {s0['links']})": [
            s0["reach_port_m"], s0["reach_starboard_m"], s0["reach_up_m"], s0["reach_down_m"]],
    }
    text = ("Beyond the paper, not its claims. The single rigid hose link is replaced by N "
            "links: natural catenary and envelope (statics), the open-loop modes about the "
            "catenary with the ball joint stuck (central-difference linearisation of the "
            "simulator's right-hand side, checked against the compound pendulum, the "
            "continuous hanging chain and the nonlinear free response), and the worst case "
            "in closed loop (docs/beyond.md).")
    return Section("finer_hose", "", text=text, numbers=numbers, claims=claims,
                   figures=[make_figure("finer_hose", "Modes and worst case against the "
                                        "number of hose links", hose_study_figure(st))])


def robustness_section(ctx: Context) -> Section:
    """Beyond the paper: Monte Carlo over plant uncertainty the controller does not know."""
    import tempfile

    from ..plots.beyond import robustness_figure
    from ..studies import pool
    from ..studies.robustness import DEFAULT_CAMPAIGNS, robustness

    n = 24 if ctx.quick else 200
    with tempfile.TemporaryDirectory(prefix="paradrogue-report-robustness-") as tmp:
        # the report's executor (its pool, or Dask); none installed (one worker): serially
        # in one worker process
        res = robustness(None, n, tmp, workers=None if pool.installed() is not None else 1)
    ctx.config["robustness"] = {"campaigns": list(DEFAULT_CAMPAIGNS), "runs": n,
                                "roots": {r["name"]: r["root_entropy"] for r in res}}
    claims = []
    numbers: dict = {}
    for r in res:
        d, h = r["distribution"], r["hold"]
        top = [x for x in r["sensitivity"] if x["spearman_rho"] is not None][:3]
        rank = ", ".join(f"{x['parameter']} {x['spearman_rho']:+.2f} (p = {x['p_value']:.2g})"
                         for x in top)
        claims.append(Claim(
            f"beyond_robustness_{r['name']}", f"Beyond the paper: robustness, {r['name']} "
            f"({r['scenario']})", "Sec. IV setting", "(not in the paper; its Sec. IV leaves "
            "robustness to future work)",
            f"P(hold 5 cm after 5 s) = {h['probability']:.2f} [{h['ci95'][0]:.2f}, "
            f"{h['ci95'][1]:.2f}]; max error after 5 s median {d['median']:.3f} m "
            f"[{r['median_interval_m'][0]:.3f}, {r['median_interval_m'][1]:.3f}], p95 "
            f"{d['p95']:.2f} m; top rank correlations: {rank}",
            f"{r['n_runs']} runs, {r['n_failed']} failed; campaign file "
            f"campaign/examples/{r['name']}.toml", None,
            {"hold": h, "distribution": d, "sensitivity": r["sensitivity"]}))
        numbers[r["name"]] = {"p_hold": h["probability"], "median_m": d["median"],
                              "p95_m": d["p95"], "max_m": d["max"]}
    text = ("Beyond the paper, not its claims. Each run draws a plant the controller does not "
            "know (drogue mass +/-15 %, aerodynamic force, moment and control-derivative "
            "scales, actuator lag and rate), a receiver approach and a turbulence scale; the "
            "regulator keeps its nominal design. Spearman rank correlation of each parameter "
            "with the max error after 5 s ranks the sensitivities (docs/beyond.md).")
    return Section("robustness", "", text=text, numbers=numbers, claims=claims,
                   figures=[make_figure("robustness", "Error after 5 s and sensitivities",
                                        robustness_figure(res))])


def estimation_section(ctx: Context) -> Section:
    """Beyond the paper: realistic sensors and a steady-state Kalman filter in the loop
    (studies.estimation); the paper assumes perfect measurements (holds = None)."""
    from ..plots.estimation import estimation_figure
    from ..studies.estimation import DEFAULT_SIGMAS_M, estimation_study

    first = ctx.seed("estimation", 1)
    seeds = tuple(range(first, first + (1 if ctx.quick else 3)))
    sigmas = (0.0, 0.02, 0.10) if ctx.quick else DEFAULT_SIGMAS_M
    res = estimation_study(sigmas, seeds, variants=not ctx.quick)
    ctx.config["estimation"] = {"seeds": list(seeds), "sigmas_m": list(sigmas),
                                "sensor_defaults": res["defaults"]}
    na = "not in the paper (Sec. IV: perfect measurements)"

    def at(sw, sigma):
        return next(r for r in sw["rows"] if abs(r["position_sigma_m"] - sigma) < 1e-12)

    def med(r):
        return r["median_max_error_after_5s_m"]

    big = max(sigmas)
    claims = [
        Claim("beyond_estimation_rtk", "Beyond the paper: RTK-grade position sensing (2 cm) "
              "and a steady-state filter in the loop", "Sec. III.C (DGPS proposed)", na,
              "; ".join(f"{sw['case']} {sw['design']}: {med(at(sw, 0.02)):.3f} m (perfect "
                        f"{med(sw['perfect']):.3f} m)" for sw in res["sweeps"]),
              "median max error after 5 s over seeds; velocity from the filter; gyro and "
              "air data at their defaults (docs/estimation.md)", None,
              {"sweeps": [{"case": sw["case"], "design": sw["design"],
                           "perfect_m": med(sw["perfect"]), "rtk_m": med(at(sw, 0.02))}
                          for sw in res["sweeps"]]}),
        Claim("beyond_estimation_noisy", f"Beyond the paper: {100 * big:g} cm position noise",
              "Sec. III.C", na,
              "; ".join(f"{sw['case']} {sw['design']}: {med(at(sw, big)):.2f} m"
                        for sw in res["sweeps"]), "as above", None,
              {"sigma_m": big, "errors_m": [med(at(sw, big)) for sw in res["sweeps"]]}),
        Claim("beyond_estimation_filter", "Beyond the paper: realised vs predicted "
              "estimation error at 2 cm", "-", na,
              "; ".join(f"{sw['case']} {sw['design']}: "
                        f"{100 * at(sw, 0.02)['median_rms_estimation_error_m']:.1f} cm vs "
                        f"{100 * at(sw, 0.02)['filter_position_sigma_m']:.1f} cm"
                        for sw in res["sweeps"]),
              "rms of the controller's position input minus the truth after 5 s, per axis; "
              "the filter's white-acceleration model (q = 0.3 m^2/s^3)", None, {}),
    ]
    text = ("Beyond the paper, not its claims. The paper assumes perfect measurements; here "
            "the ball joint's relative position is measured with RTK-like noise (optionally "
            "a Gauss-Markov bias and latency), the rates by a MEMS gyro, alpha and beta with "
            "noise, and a steady-state Kalman filter (constant-velocity model per axis) gives "
            "the controller its position and velocity (docs/estimation.md). With 2 cm both "
            "designs keep their perfect-measurement error with ideal actuators; the filtered "
            "velocity's noise drives rate-limited struts, and from 5 cm every loop degrades.")
    numbers = {f"{sw['case']}/{sw['design']}": {
        "perfect_m": med(sw["perfect"]),
        **{f"{100 * r['position_sigma_m']:g}cm_m": med(r) for r in sw["rows"]}}
        for sw in res["sweeps"]}
    return Section("estimation", "", text=text, numbers=numbers, claims=claims,
                   figures=[make_figure("estimation", "Error after 5 s against the position "
                                        "sensor's noise", estimation_figure(res))])


def station_keeping_section(ctx: Context) -> Section:
    """Beyond the paper: every controller against the clairvoyant bound per case:
    the table of medians, the gap per seed, the error against the turbulence scale, the
    preview study and the lag-mismatch robustness of MPC and lqr-ff."""
    from ..plots.beyond import station_keeping_scale
    from ..studies import station_keeping as sk
    from ..studies.bound import seeds_not_converged
    from .model import Table

    first = ctx.seed("station_keeping", 1)
    seeds = tuple(range(first, first + (1 if ctx.quick else 6)))
    cases = ("worst-case", "bandwidth-50") if ctx.quick else tuple(sk.CASES)
    bound_cases = ("worst-case",) if ctx.quick else tuple(sk.CASES)
    scales = (0.25, 1.0) if ctx.quick else (0.1, 0.25, 0.5, 0.75, 1.0, 1.5)
    lag_seeds = tuple(range(first, first + (4 if ctx.quick else 20)))
    lag_factors = (0.5, 1.5) if ctx.quick else (0.5, 0.75, 1.0, 1.25, 1.5)
    # the bound's minimax variant for the worst case (the Fig. 12 verdict), the QP elsewhere
    # (its max an upper estimate); about 4 min on 2 cores
    leads = (1.5,) if ctx.quick else (1.0, 1.5, 2.0, 3.0)
    dist_seeds = tuple(range(first, first + (8 if ctx.quick else 50)))
    with sk.shared_runs():  # a run asked for by two of the studies is made once
        rows = sk.station_keeping_table(seeds, cases, minimax_cases=("worst-case",),
                                        bound_cases=bound_cases)
        # the QP bound at every scale on the first two seeds
        sweep = sk.turbulence_scale_sweep(scales, seeds, with_bound=not ctx.quick,
                                          bound_seeds=seeds[:2], minimax=False)
        preview = sk.preview_study(seeds=seeds)
        # when were the worst case's misses decided? (about 1 min)
        committed = sk.committed_study("worst-case",
                                       ("mpc",) if ctx.quick else ("mpc", "lqr-ff"),
                                       seeds, leads)
        lag = sk.lag_mismatch_sweep(lag_factors, lag_seeds)
        # do the verdicts hold beyond the six seeds? MPC and lqr-ff on 50 (about 1 min)
        dist = sk.seed_distribution(cases, dist_seeds, sample_size=len(seeds))
    ctx.config["station_keeping"] = {"seeds": list(seeds), "cases": list(cases),
                                     "distribution_seeds": list(dist_seeds),
                                     "bound_cases": list(bound_cases),
                                     "turbulence_scales": list(scales),
                                     "lag_mismatch_seeds": list(lag_seeds),
                                     "committed_leads_s": list(leads),
                                     "lag_factors": list(lag_factors)}

    def cell(d):
        return f"{d['median_rms_error_after_5s_m']:.3f} / {d['median_max_error_after_5s_m']:.3f}"

    def target(r):
        t_rms, t_max = r["target_rms_m"], r["target_max_m"]
        return (f"{t_rms:g}" if t_rms is not None else "-") + " / " + \
            (f"{t_max:g}" if t_max is not None else "-")

    def bound_cell(b):  # a seed whose optimiser did not converge gives no bound: say so
        bad = seeds_not_converged(b["per_seed"])
        return cell(b) + (f" (NOT converged on seed{'s' if len(bad) > 1 else ''} "
                          f"{', '.join(map(str, bad))}: upper estimates)" if bad else "")

    table_rows = []
    for r in rows:
        b = r["bound"]
        table_rows.append([r["case"], r["paper_claim"], target(r),
                           bound_cell(b) if b else "not computed",
                           *(cell(r["designs"][f]) for f in sk.DESIGN_FAMILIES), r["verdict"]])
    tab = Table(f"Station keeping: medians over seeds {seeds[0]}-{seeds[-1]} of the per-seed "
                "RMS / max of |e| after 5 s [m]; the bound's max is its minimax variant's for "
                "the worst case, elsewhere the RMS-optimal sequence's (an upper estimate)",
                ["case", "paper's claim", "target RMS / max", "clairvoyant bound",
                 "paper's LQR", "hose LQR", "MPC", "lqr-ff (fast)", "verdict (best design)"],
                table_rows)
    gap_rows = []
    for r in rows:
        if r.get("gap_rms_m"):
            for f in sk.DESIGN_FAMILIES:
                gap_rows.append([r["case"], f] + [f"{g:+.3f}" for g in r["gap_rms_m"][f]])
    tables = [tab]
    if gap_rows:
        tables.append(Table("RMS after 5 s minus the bound's, per seed [m] (a negative gap "
                            "beyond the replay tolerance would mean the bound is not "
                            "optimal)", ["case", "design"] + [f"seed {s}" for s in seeds],
                            gap_rows))
    tables.append(Table("MPC with gust foresight (worst case): medians RMS / max after 5 s [m]",
                        ["preview", "RMS / max"],
                        [[f"{p['preview_s']:g} s", cell(p)] for p in preview]))
    com_rows = []
    for c in committed:
        for i, p in enumerate(c["leads_s"]):
            med = c["median_committed_max_m"][i]
            com_rows.append([c["design"], f"{c['median_max_error_after_5s_m']:.3f}",
                             f"{p:g} s", ", ".join(f"{r['leads'][i]['committed_max_m']:.3f}"
                                                  for r in c["per_seed"]),
                             f"{med:.3f}", "within" if med <= c["target_max_m"] else
                             "above: no continuation found"])
    tables.append(Table(
        "When were the worst case's misses decided? From the design's own state p s before "
        "its largest error after 5 s, the smallest max error [m] over the rest of that "
        "episode that any command sequence reaches with the gusts and the receiver known "
        "in advance (the bound's optimiser from that state; a local optimum, "
        f"studies.station_keeping.committed_error); target max "
        f"{sk.TARGETS['worst-case'][1]:g} m",
        ["design", "own median max", "p", "committed max per seed", "median",
         "against the target"], com_rows))
    tables.append(Table(f"Plant lag x factor (design lag nominal), bandwidth-25, "
                        f"{len(lag_seeds)} seeds: P(hold 5 cm after 5 s) [95 % Wilson] and "
                        "median max error after 5 s [95 % bootstrap]",
                        ["design", "lag factor", "P(hold)", "median max [m]"],
                        [[x["design"], f"{x['lag_factor']:g}",
                          f"{x['hold_probability']:.2f} [{x['hold_interval'][0]:.2f}, "
                          f"{x['hold_interval'][1]:.2f}]",
                          f"{x['median_max_error_after_5s_m']:.3f} "
                          f"[{x['median_interval_m'][0]:.3f}, {x['median_interval_m'][1]:.3f}]"]
                         for x in lag["rows"]]))

    def dist_cell(d, key):
        lo, hi = d[f"median_{key}_interval"]
        tgt = d["target_rms_m" if key.startswith("rms") else "target_max_m"]
        c = f"{d[f'median_{key}']:.3f} [{lo:.3f}, {hi:.3f}]"
        if tgt is None:
            return c
        return (c + f" ({'met' if d[f'median_{key}'] <= tgt else 'missed'}; "
                f"P{len(seeds)} {d[f'p_sample_median_misses_{key}']:.2f})")

    k_seeds = f"{len(seeds)} seed{'s' if len(seeds) > 1 else ''}"
    tables.append(Table(
        f"The verdicts over seeds {dist_seeds[0]}-{dist_seeds[-1]}: median [bootstrap 95 %] "
        f"of the per-seed RMS and max after 5 s [m]; P{len(seeds)} = the chance that the "
        f"median of {k_seeds} drawn from these misses the target (how unusual a miss on "
        f"{k_seeds} is)",
        ["case", "design", "target RMS / max", "median RMS", "median max"],
        [[d["case"], d["design"], target(d), dist_cell(d, "rms_error_after_5s_m"),
          dist_cell(d, "max_error_after_5s_m")] for d in dist]))
    wc = next(r for r in rows if r["case"] == "worst-case")
    na = "not a claim of the paper"
    claims = []
    if wc["bound"] is not None:
        b = wc["bound"]
        reach = b["median_max_error_after_5s_m"] <= 0.05
        holds_b = sum(x["max"] <= 0.05 for x in b["per_seed"])
        claims.append(Claim(
            "beyond_worst_case_bound", "Beyond the paper: is 5 cm physically reachable in the "
            "worst case (moderate turbulence)?", "Fig. 12 (the bound)",
            "yardstick: <= 0.05 m after 5 s",
            f"clairvoyant bound median RMS {b['median_rms_error_after_5s_m']:.3f} m, max "
            f"{b['median_max_error_after_5s_m']:.3f} m"
            + (f" (NOT converged on seeds {seeds_not_converged(b['per_seed'])}: upper "
               "estimates)" if seeds_not_converged(b["per_seed"]) else "")
            + f"; {holds_b} of {len(seeds)} seeds reach "
            f"5 cm with foresight ({'reachable' if reach else 'not reachable'} in the median)"
            f"; best causal design ({wc['best_design']}): "
            f"{cell(wc['designs'][wc['best_design']])} m",
            "open-loop commands optimised with the whole gust and forebody record known, "
            "replayed in the nonlinear plant", None, {"bound": b}))
    for r in rows:
        best = r["best_design"]
        claims.append(Claim(
            f"beyond_station_keeping_{r['case']}", f"Beyond the paper: station keeping, "
            f"{r['case']}", na, f"target {target(r)} m", f"{best}: {cell(r['designs'][best])} m"
            + (f"; bound {bound_cell(r['bound'])} m" if r["bound"] else ""),
            r["paper_claim"] + "; RMS / max of |e| after 5 s, medians over seeds", None,
            {"row": r}))
    fig = station_keeping_scale(sweep)
    text = ("Beyond the paper (docs/closed_loop.md). Every design of the project against the "
            "clairvoyant bound: the smallest error an open-loop command sequence reaches "
            "within the actuators' travel, lag and rate with the whole gust and forebody "
            "record known in advance (a Gauss-Newton sequence of convex programs on the "
            "nonlinear plant, replayed in it). No causal controller can beat it, so the gap "
            "to it is what better control could still buy, and a target above it is "
            "physically out of reach. MPC is the constraint-aware linear MPC (hard travel "
            "and rate constraints), lqr-ff the compiled hose LQR with the gust feed-forward.")
    return Section("station_keeping", "", text=text, numbers={
        "seeds": list(seeds), "distribution": dist, "committed": committed}, claims=claims,
        tables=tables,
        figures=[make_figure("station_keeping_scale", "Error after 5 s against the "
                             "turbulence scale (worst case)", fig)])


def physics_options_section(ctx: Context) -> Section:
    """Beyond the paper: the fine hose, the joint friction's normal force, the
    drogue's roll and the roll-aware allocation, each against the default."""
    from ..studies import physics_options as po
    from .model import Table

    first = ctx.seed("physics_options", 1)
    seeds = tuple(range(first, first + (2 if ctx.quick else 6)))
    links = (1, 50) if ctx.quick else (1, 20, 50)
    fine = po.fine_hose_rows(links, seeds[:3])
    elastic = po.elastic_hose_rows(20, seeds[:3])
    fric = po.joint_friction_rows(seeds, ("lqr-paper",) if ctx.quick else ("lqr-paper", "mpc"))
    roll = po.roll_rows(("lqr-hose", "lqr-paper") if ctx.quick else po.ROLL_DESIGNS)
    twist = po.roll_moment_summary()
    ctx.config["physics_options"] = {"seeds": list(seeds), "links": list(links),
                                     "scenarios": ["worst-case", "offset-hold-rolled"],
                                     "elastic_hose": {"links": 20, "seeds": list(seeds[:3]),
                                                      "axial_stiffness_N":
                                                          elastic[1]["axial_stiffness_N"]}}
    aware = {r["design"]: r for r in roll if r["roll_aware"]}
    unaware = {r["design"]: r for r in roll if not r["roll_aware"]}
    best = aware["lqr-hose"]
    n50 = next(r for r in fine if r["links"] == 50)
    claims = [
        Claim("beyond_fine_hose_50", "Beyond the paper: a 50-link hose in the worst case",
              "Fig. 12 setting", "(not in the paper)",
              f"runs at dt = 0.025 s with {n50['substeps']} RK4 substeps; median max error "
              f"after 5 s {n50['median_max_error_after_5s_m']:.3f} m (N = 1: "
              f"{fine[0]['median_max_error_after_5s_m']:.3f} m)",
              f"paper LQR, seeds {seeds[0]}..{seeds[min(2, len(seeds) - 1)]}, inextensible "
              "links, substeps from the hose's highest mode (docs/dynamics.md)", None,
              {"rows": fine}),
        Claim("beyond_elastic_hose", "Beyond the paper: an elastic hose (axial EA) in the "
              "worst case", "Fig. 12 setting", "(not in the paper: a rigid hose)",
              f"N = 20, {elastic[1]['hose']}: median max error after 5 s "
              f"{elastic[1]['median_max_error_after_5s_m']:.3f} m against "
              f"{elastic[0]['median_max_error_after_5s_m']:.3f} m rigid (largest per-seed "
              f"change {elastic[1]['max_abs_change_of_max_error_m'] * 1e3:.1f} mm); axial "
              f"fundamental {elastic[1]['axial_fundamental_Hz']:.2f} Hz",
              f"paper LQR (designed on the rigid N = 1 model), seeds {seeds[0]}.."
              f"{seeds[min(2, len(seeds) - 1)]}, EA an estimate (dynamics/hose_axial.py), no "
              f"axial damping, {elastic[1]['substeps']} RK4 substeps from the axial mode",
              None, {"rows": elastic}),
        Claim("beyond_drogue_roll", "Beyond the paper: the drogue rolled 45 deg holds 1 m east",
              "Sec. V (roll-dependent effectiveness left to future work)",
              "(not in the paper)",
              f"roll-aware hose LQR {best['max_error_after_5s_m']:.3f} m max after 5 s "
              f"(unaware {unaware['lqr-hose']['max_error_after_5s_m']:.3f} m; paper LQR "
              f"unaware {unaware['lqr-paper']['max_error_after_5s_m']:.2f} m, aware "
              f"{aware['lqr-paper']['max_error_after_5s_m']:.3f} m)",
              "builtin offset-hold-rolled, no turbulence, commands and measurements rotated "
              "by the measured twist (control/roll.py)",
              best["max_error_after_5s_m"] <= 0.05, {"rows": roll}),
        Claim("beyond_roll_twist", "Beyond the paper: does the table-lookup envelope twist "
              "(Fig. 9)?", "Fig. 9", "a twist attributed to the rolling moment",
              f"no: the stuck joint carries at most {twist['table']['max_Nm']:.1f} N m "
              f"(table) / {twist['linear']['max_Nm']:.1f} N m (Eq. 1) of rolling moment, "
              f"against M_s = {twist['static_limit_Nm']:.1f} N m",
              "paper sweep, 2 struts, 1 link; roll free, the estimated hose torsion "
              f"({twist['torsion_Nm_rad']} N m/rad) would need "
              f"{twist['table']['roll_needed_by_torsion_rad']:.0f} rad", None, twist),
    ]
    tables = [
        Table("Worst case: ball-joint friction from the preload (paper) or the joint load "
              f"(seeds {seeds[0]}-{seeds[-1]}, medians)",
              ["design", "normal force", "max error after 5 s [m]", "slip fraction",
               "largest slip fraction"],
              [[r["design"], r["normal_force"], f"{r['median_max_error_after_5s_m']:.3f}",
                f"{r['median_slip_fraction']:.3f}", f"{r['max_slip_fraction']:.3f}"]
               for r in fric]),
        Table("offset-hold-rolled (45 deg roll, 1 m east): max error after 5 s [m] (final roll "
              "[deg], slip fraction)", ["design", "roll-unaware", "roll-aware"],
              [[d, f"{unaware[d]['max_error_after_5s_m']:.3f} ({unaware[d]['final_roll_deg']:.1f}, "
                f"{unaware[d]['slip_fraction']:.2f})",
                f"{aware[d]['max_error_after_5s_m']:.3f} ({aware[d]['final_roll_deg']:.1f}, "
                f"{aware[d]['slip_fraction']:.2f})"] for d in aware]),
        Table(f"Worst case, rigid against elastic hose (N = 20, paper LQR, seeds "
              f"{seeds[0]}-{seeds[min(2, len(seeds) - 1)]}, medians; axial modes of the "
              "straight hose, the highest sets the RK4 substeps)",
              ["hose", "RK4 substeps", "max error after 5 s [m]", "RMS after 5 s [m]",
               "axial fundamental [Hz]", "highest axial mode [rad/s]",
               "integration wall time [s]"],
              [[r["hose"], str(r["substeps"]), f"{r['median_max_error_after_5s_m']:.3f}",
                f"{r['median_rms_error_after_5s_m']:.3f}",
                f"{r['axial_fundamental_Hz']:.2f}" if "axial_fundamental_Hz" in r else "-",
                f"{r['axial_highest_rad_s']:.0f}" if "axial_highest_rad_s" in r else "-",
                f"{r['median_wall_s']:.2f}"] for r in elastic]),
        Table("Worst case against the number of hose links (paper LQR, medians)",
              ["links", "RK4 substeps", "max error after 5 s [m]", "RMS after 5 s [m]",
               "integration wall time [s]"],
              [[str(r["links"]), str(r["substeps"]), f"{r['median_max_error_after_5s_m']:.3f}",
                f"{r['median_rms_error_after_5s_m']:.3f}", f"{r['median_wall_s']:.2f}"]
               for r in fine]),
    ]
    text = ("Beyond the paper. The options each number used are in the tables: "
            "the defaults are the paper's (preload friction, roll held by the stuck joint, "
            "one link, rigid inextensible hose links); docs/dynamics.md explains each option "
            "and its verification.")
    return Section("physics_options", "", text=text, claims=claims, tables=tables)


def receiver_section(ctx: Context) -> Section:
    """Beyond the paper: probe capture per drogue mode, contact impact, avoidance
    (studies.capture; docs/receiver.md). A reduced, paired run of the ``capture`` campaign."""
    import numpy as np

    from ..capture import default_geometry
    from ..figure_io import new_figure, tight_layout
    from ..plots.receiver import contact_response
    from ..studies import capture as cs

    first = ctx.seed("receiver", 1)
    n = 6 if ctx.quick else 30
    seeds = tuple(range(first, first + n))
    st = cs.capture_study(seeds)
    con = cs.contact_study()
    fc = cs.fast_closure_study()
    ctx.config["receiver"] = {"scenario": "capture", "seeds": list(seeds),
                              "runs_per_cell": n, "modes": list(cs.MODES),
                              "turbulence": list(cs.TURBULENCE)}
    g = default_geometry()
    na = "not a claim of the paper (it has no numbers for capture)"
    cells = {(c["receiver_mode"], c["turbulence_intensity"]): c for c in st["capture"]["cells"]}

    def _p(c):
        lo, hi = c["ci95"]
        return f"{c['n_captured']}/{c['n']} ({lo:.2f}-{hi:.2f})"

    claims = [
        Claim(f"beyond_capture_{turb}", f"Beyond the paper: P(capture), {turb} turbulence",
              na, f"capture radius {g.capture_m:.3f} m (Table 7 shroud)",
              "; ".join(f"{m}: {_p(cells[(m, turb)])}" for m in cs.MODES),
              f"{n} paired seeds per cell (same turbulence and receiver error in every mode); "
              "receiver error 0.10 m per axis, 3 s (assumed); Wilson 95 % intervals", None,
              {m: {k: v for k, v in cells[(m, turb)].items()} for m in cs.MODES})
        for turb in cs.TURBULENCE]
    cm = con["summary"]
    claims.append(Claim(
        "beyond_contact", "Beyond the paper: contact impact (probe latches, pushes 2 m)", na,
        "-", f"closure {cm['closure_mps']:.2f} m/s, peak contact force "
        f"{cm.get('contact_peak_force_N', float('nan')):.0f} N, hose tension "
        f"{cm.get('hose_tension_before_contact_N', float('nan')):.0f} -> "
        f"{cm.get('hose_tension_min_after_contact_N', float('nan')):.0f} N (slack)"
        if cm["captured"] else "the probe was not captured", "penalty latch 5e4 N/m, "
        "1.3e3 N s/m; no reel take-up, no whip; 20 links", None,
        {k: cm.get(k) for k in ("closure_mps", "contact_peak_force_N",
                                "hose_tension_before_contact_N",
                                "hose_tension_min_after_contact_N",
                                "joint_max_forward_after_contact_m")}))
    fa, fo = fc["avoid"]["summary"], fc["off"]["summary"]
    claims.append(Claim(
        "beyond_avoidance", "Beyond the paper: getting out of the way of a 3 m/s closure", na,
        "limit 1.5 m/s (Ren et al.)",
        f"smallest probe-to-rim distance {fa['min_probe_rim_distance_m']:.2f} m with "
        f"avoidance (detected at {fa['avoid_time_s']:.1f} s; rim clearance "
        f"{fa['rim_clearance_m']:.2f} m) against {fo['min_probe_rim_distance_m']:.2f} m "
        f"without (the probe enters the coupling at {fo['closure_mps']:.1f} m/s)"
        if fa.get("avoid_time_s") is not None else "avoidance not triggered",
        "full strut authority away from the probe; lqr-hose; light turbulence", None,
        {"avoid": {k: fa.get(k) for k in ("min_probe_rim_distance_m", "rim_clearance_m",
                                          "avoid_time_s")},
         "off": {k: fo.get(k) for k in ("min_probe_rim_distance_m", "rim_clearance_m",
                                        "closure_mps")}}))
    fig, axes = new_figure(1, 2, figsize=(10, 3.6))
    for k, turb in enumerate(cs.TURBULENCE):
        for m in cs.MODES:
            x = np.sort(cs.miss_distances(st, m, turb))
            axes[k].step(x, np.arange(1, x.size + 1) / x.size, where="post", label=m)
        axes[k].axvline(g.capture_m, color="g", ls="--", lw=0.8, label="capture radius")
        axes[k].axvline(g.rim_radius_m, color="r", ls="--", lw=0.8, label="canopy rim")
        axes[k].set_xlabel("miss distance at the throat plane [m]")
        axes[k].set_title(f"{turb} turbulence, {n} seeds")
        axes[k].set_xlim(0.0, 1.0)
        axes[k].grid(True)
    axes[0].set_ylabel("fraction of runs")
    axes[0].legend(fontsize=8)
    tight_layout(fig)
    fig2 = contact_response(con["result"])
    fig3, ax3 = new_figure(figsize=(8, 3.2))
    for mode, lab in (("avoid", "avoidance"), ("off", "station keeping only")):
        r = fc[mode]["result"]
        ax3.plot(r.t_s, r["probe_rim_distance_m"], label=lab)
    ax3.set_xlabel("time [s]")
    ax3.set_ylabel("probe tip to canopy rim [m]")
    ax3.set_title("fast closure (3 m/s)")
    ax3.grid(True)
    ax3.legend()
    text = ("Beyond the paper, which names these uses of a controllable drogue but gives no "
            "numbers for any of them (docs/receiver.md; every value below is an assumption "
            "with its source there). The probe follows the worst case's F-18 approach plus "
            "the receiver's own station-keeping error (0.10 m per axis, 3 s correlation); a "
            "capture is a crossing of the coupling-throat plane within the throat radius "
            f"({g.capture_m:.3f} m, Table 7's shroud), a rim strike one within the canopy "
            f"rim ({g.rim_radius_m:.3f} m). Modes: no control (struts at trim), station "
            "keeping (lqr-hose) and tracking (the same law moving the drogue toward the "
            f"measured probe in the last 4 s). Reduced run: {n} paired seeds per cell "
            f"({len(st['rows'])} runs); the campaign `capture` is the full version.")
    return Section("receiver", "", text=text, numbers={
        "p_capture": {f"{m}/{t}": c["p_capture"] for (m, t), c in cells.items()},
        "runs_per_cell": n}, claims=claims, figures=[
        make_figure("capture_miss", "Miss distance at the coupling throat per drogue mode "
                    "(beyond the paper)", fig),
        make_figure("contact_response", "Contact impact: latched probe pushing the drogue "
                    "and hose forward 2 m (beyond the paper)", fig2),
        make_figure("fast_closure", "Fast closure: probe-to-rim distance with and without "
                    "avoidance (beyond the paper)", fig3)])
