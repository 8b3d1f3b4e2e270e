"""Natural modes of the N-link hose-drogue (studies.finer_hose) against closed forms and the
nonlinear simulator."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from paradrogue.dynamics.integrate import run, state_derivative
from paradrogue.dynamics.plant import PlantConfig, build_plant
from paradrogue.dynamics.records import DiagView
from paradrogue.dynamics.trim import natural_catenary
from paradrogue.studies import finer_hose as fh


def test_n1_mode_is_the_compound_pendulum():
    """Verifies the linearised stuck-joint model at N = 1 (one link + the real drogue with its
    c.g. offset and inertia, hanging in vacuum): both planes' frequency equals the compound
    pendulum sqrt(m g l_cg / I_pin) / 2 pi built by hand from the rod and drogue properties,
    to 1e-7 relative (central differences with h = 1e-6: error ~1e-10), and is undamped."""
    plant = build_plant(PlantConfig(n_links=1, aero_model="none", hose_aero_on=False))
    modes = fh.modes_of(fh.linearise_stuck(plant, fh.hanging_rest_state(plant)))
    assert len(modes) == 2
    for plane in ("vertical", "lateral"):
        m = next(m for m in modes if m.plane == plane)
        assert m.frequency_hz == pytest.approx(fh.compound_pendulum_hz(plant, plane), rel=1e-7)
        assert abs(m.damping_ratio) < 1e-6


def test_chain_modes_converge_to_the_continuous_hanging_chain():
    """Verifies mode convergence with N against a closed form: links in vacuum with the drogue
    reduced to a point tip mass approach the continuous heavy chain with a tip mass
    (J0(zL) Y2(z0) - Y0(zL) J2(z0) = 0). The first three in-plane frequencies' errors fall
    monotonically with N at second order (chord approximation of the curve), and 40 links
    are within 0.2 % (mode 3) and 1e-4 (mode 1)."""
    ref = None
    errs = []
    ns = (5, 10, 20, 40)
    for n in ns:
        plant = fh.vacuum_point_mass_plant(n)
        if ref is None:
            pp = plant.param
            length = pp("link_length_m") * n
            ref = np.array(fh.hanging_chain_hz(length, pp("link_mass_kg") / pp("link_length_m"),
                                               pp("drogue_mass_kg"), pp("gravity_mps2"), 3))
        ms = fh.modes_of(fh.linearise_stuck(plant, fh.hanging_rest_state(plant)))
        f = np.array([m.frequency_hz for m in ms if m.plane == "vertical"][:3])
        errs.append(np.abs(f / ref - 1.0))
    errs = np.array(errs)  # (len(ns), 3)
    assert np.all(np.diff(errs, axis=0) < 0.0), errs
    order = np.log(errs[:-1] / errs[1:]) / np.log(2.0)
    assert np.all(order[:, 1:] > 1.7), order  # modes 2, 3 (mode 1's error is ~1e-6 already)
    assert errs[-1, 0] < 1e-4 and errs[-1, 2] < 2e-3, errs[-1]


@pytest.mark.parametrize("n_links", [1, 5])
def test_flight_linearisation_predicts_the_nonlinear_free_response(n_links):
    """Verifies the in-flight linearisation (drogue and hose aerodynamics, 125 KIAS, stuck
    joint) against the nonlinear simulator: every link tilted 3 mrad in both planes about the
    natural catenary, the ball-joint east/down motion over 15 s (RK4, dt = 0.025 s, stick-slip
    joint that stays stuck) matches C expm(A t) x0 within 0.5 % of its peak (the neglected
    terms are of the order of the 3 mrad amplitude)."""
    plant = fh.flight_plant(n_links)
    x0 = fh.rest_state(plant, natural_catenary(n_links=n_links))
    a = fh.linearise_stuck(plant, x0)
    m = 2 * n_links
    u = x0[plant.layout.u_act]

    def joint(v):
        x = fh.state_at(plant, x0, v[:m].reshape(n_links, 2), v[m:].reshape(n_links, 2))
        return DiagView(state_derivative(plant, 0.0, x, u, "stick")[1]).joint_ned_m

    h = 1e-6
    c = np.column_stack([(joint(h * e) - joint(-h * e)) / (2 * h) for e in np.eye(2 * m)])
    v0 = np.zeros(2 * m)
    v0[:m] = 0.003
    xs = fh.state_at(plant, x0, v0[:m].reshape(n_links, 2), v0[m:].reshape(n_links, 2))
    raw = run(plant, xs, 15.0, 0.025)
    assert raw.mode.max() == 0  # the joint never slipped
    sim = DiagView(raw.diag).joint_ned_m - joint(np.zeros(2 * m))
    lin = np.array([c @ (expm(a * t) @ v0) for t in raw.t_s])
    for k in (1, 2):
        assert np.max(np.abs(sim[:, k] - lin[:, k])) < 5e-3 * np.max(np.abs(lin[:, k]))


def test_flight_modes_converge_with_links():
    """Verifies that the in-flight fundamental modes (both planes) and the second vertical
    mode converge as the hose is refined: the difference to 40 links falls monotonically for
    N = 2, 5, 10, 20 and is below 1 % at N = 20."""
    def key(n):
        ms, _ = fh.flight_modes(n)
        vert = [m.frequency_hz for m in ms if m.plane == "vertical"]
        lat = [m.frequency_hz for m in ms if m.plane == "lateral"]
        return np.array([vert[0], lat[0]] + ([vert[1]] if n > 1 else []))

    ref = key(40)
    errs = np.array([np.abs(key(n) / ref - 1.0) for n in (2, 5, 10, 20)])
    assert np.all(np.diff(errs, axis=0) < 0.0), errs
    assert np.all(errs[-1] < 0.01), errs[-1]
