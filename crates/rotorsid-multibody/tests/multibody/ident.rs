//! Cross-check with the identification: the modes of a small-amplitude
//! simulated free decay, identified by rotorsid-ident, against the exact
//! modes of the linearization.

use std::f64::consts::TAU;

use rotorsid_capture::{Channel, Experiments, Recorder};
use rotorsid_ident::{C64, IdentParams, PairParams, identify, pair_modes};
use rotorsid_integrate::{Rk4Params, Rk4Work, rk4_integrate};
use rotorsid_multibody::*;

use crate::common::*;

/// RK4's amplification factor `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24` of
/// `ẋ = λ x` over one step, `z = λ h`.
fn rk4_factor(z: C64) -> C64 {
    let one = C64::new(1.0, 0.0);
    one + z * (one + z * (C64::new(0.5, 0.0) + z * (C64::new(1.0 / 6.0, 0.0) + z / 24.0)))
}

/// The reference 15-DOF super-element blade (3 elements, 40 m, Ω = 1.7 rad/s,
/// no gravity, no dampers) is released from a small deflection exciting all
/// of its 15 modes (0.76–75 Hz, flap, lag and torsion), each with
/// amplitude 1e-6 rad in its largest hinge angle and its own phase, and
/// integrated with RK4 at 0.5 ms for 10 s, `[q, q̇]` captured at 2 kHz.
/// `identify` on the 30 states must return the 15 modes of the exact
/// linearization (`linearize` + `modes` at q = 0, an equilibrium by symmetry).
///
/// What the identification sees is RK4's own discrete map, eigenvalues
/// `R(λh)` of the exact `λ = iω`, i.e. the continuous eigenvalue
/// `λ_RK4 = ln R(iωh)/h`: frequency error `−(ωh)⁴/120` relative and damping
/// `ζ_RK4 ≈ (ωh)⁵/144` (the energy loss `(ωh)⁶/72` per step). At the top mode
/// (75 Hz, ωh = 0.236) these are −2.6e-5 and 5.1e-6. Beyond them, only the
/// nonlinearity of the decay separates the identified modes from
/// `λ_RK4`: the quadratic velocity terms of the fast modes drive the slow
/// ones, an effect proportional to the amplitude (measured: 5.8e-7 in
/// frequency and 5.4e-7 in ζ at the 0.9 Hz lag mode for 1e-6 rad, 100×
/// those for 1e-4 rad, 1/100 for 1e-8 rad).
///
/// Asserted for all 15 modes: pairing by MAC and frequency with MAC > 0.999;
/// frequency within 0.1 % of the exact one (the criterion; actual
/// ≤ 2.6e-5, the RK4 phase error) and within 1e-5 of `λ_RK4` (twenty times
/// the amplitude effect); exact damping |ζ| < 1e-10 (undamped; finite
/// differences of the linearization give ~1e-13); identified ζ within 2e-6
/// of ζ_RK4 (four times the amplitude effect). For the two highest modes
/// ζ_RK4 (3.6e-6, 5.1e-6) dominates and must be matched to 5 % (actual ≤ 0.03 %).
#[test]
fn identified_free_decay_matches_linearization() {
    let model = rotorsid_multibody::superelement::uniform_reference_blade(3)
        .unwrap()
        .0;
    let n = model.n_dof();
    assert_eq!(n, 15);
    let ns = 2 * n;
    let mut data = Data::new(&model);
    let x_eq = vec![0.0; ns];
    let mut f_eq = vec![0.0; ns];
    second_order_derivative(&model, &mut data, 0.0, &x_eq, &mut f_eq);
    assert!(max_abs(&f_eq) < 1e-9, "q = 0 is not an equilibrium");
    let a = linearize(
        &model,
        &mut data,
        0.0,
        &x_eq,
        &LinearizeParams::second_order(1e-3),
        |_, _| {},
    );
    let exact = modes(&a, ns, n).unwrap();
    assert_eq!(exact.len(), n, "15 oscillatory modes");

    // Initial state Re Σ_k c_k [φ_k; λ_k φ_k], |c_k| = 1e-6 rad.
    let amp = 1e-6;
    let mut x = vec![0.0; ns];
    for (k, m) in exact.iter().enumerate() {
        let lam = C64::new(m.eigenvalue.0, m.eigenvalue.1);
        let c = C64::new((0.7 * k as f64).cos(), (0.7 * k as f64).sin()) * amp;
        for i in 0..n {
            let phi = C64::new(m.shape[i].0, m.shape[i].1) * c;
            x[i] += phi.re;
            x[n + i] += (lam * phi).re;
        }
    }

    let (dt, steps) = (5e-4, 20_000);
    let names: Vec<String> = (0..n)
        .map(|i| format!("q{i}"))
        .chain((0..n).map(|i| format!("qdot{i}")))
        .collect();
    let channels = names
        .iter()
        .enumerate()
        .map(|(i, s)| Channel::new(s.clone(), if i < n { "rad" } else { "rad/s" }))
        .collect();
    let mut recorder = Recorder::new(channels, dt, 0.0, steps + 1).unwrap();
    let mut sim = Sim::new(&model, StateForm::SecondOrder);
    let mut work = Rk4Work::new(ns);
    rk4_integrate(
        &mut sim,
        &mut work,
        &Rk4Params {
            dt,
            n_steps: steps,
            observe_every: 1,
            bound: Some(1.0),
        },
        0.0,
        &mut x,
        |_, _, t, x| recorder.push(t, x),
    )
    .unwrap();
    let experiments = Experiments::new(vec![recorder.finish().unwrap()]).unwrap();
    let states: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut params = IdentParams::standard(1e6);
    params.displacements = Some(names[..n].to_vec());
    let id = identify(&experiments, &states, &params).unwrap();
    assert_eq!(id.modal.modes.len(), n, "15 identified oscillatory modes");

    // Pair on the hinge-angle part of the shapes.
    let as_ident = |f: f64, zeta: f64, lam: C64, shape: Vec<C64>| rotorsid_ident::Mode {
        eigenvalue: lam,
        frequency_hz: f,
        damped_frequency_hz: lam.im / TAU,
        damping_ratio: zeta,
        shape,
        dominant_state: 0,
        label: String::new(),
        participation: Vec::new(),
    };
    let exact_i: Vec<_> = exact
        .iter()
        .map(|m| {
            let shape = m.shape.iter().map(|&(re, im)| C64::new(re, im)).collect();
            let lam = C64::new(m.eigenvalue.0, m.eigenvalue.1);
            as_ident(m.frequency_hz, m.damping_ratio, lam, shape)
        })
        .collect();
    let ident_i: Vec<_> = id
        .modal
        .modes
        .iter()
        .map(|m| {
            as_ident(
                m.frequency_hz,
                m.damping_ratio,
                m.eigenvalue,
                m.shape[..n].to_vec(),
            )
        })
        .collect();
    let pairs = pair_modes(
        &exact_i,
        &ident_i,
        &PairParams {
            frequency_weight: 1.0,
        },
    );
    assert_eq!(pairs.len(), n);
    let (mut worst_f, mut worst_rk4, mut worst_z) = (0.0_f64, 0.0_f64, 0.0_f64);
    for p in &pairs {
        let (e, m) = (&exact[p.a], &id.modal.modes[p.b]);
        let lam_rk4 = rk4_factor(C64::new(e.eigenvalue.0, e.eigenvalue.1) * dt).ln() / dt;
        let f_rk4 = lam_rk4.norm() / TAU;
        let zeta_rk4 = -lam_rk4.re / lam_rk4.norm();
        let df = m.frequency_hz / e.frequency_hz - 1.0;
        let df_rk4 = m.frequency_hz / f_rk4 - 1.0;
        let dz = m.damping_ratio - zeta_rk4;
        eprintln!(
            "{:8.4} Hz: MAC {:.8}, f {df:+.2e} vs exact, {df_rk4:+.2e} vs RK4; \
             ζ {:.3e} (RK4 {zeta_rk4:.3e})",
            e.frequency_hz, p.mac, m.damping_ratio
        );
        assert!(p.mac > 0.999, "{} Hz: MAC {}", e.frequency_hz, p.mac);
        assert!(
            df.abs() < 1e-3,
            "{} Hz: frequency {df:e} off",
            e.frequency_hz
        );
        assert!(
            df_rk4.abs() < 1e-5,
            "{} Hz: {df_rk4:e} off RK4's",
            e.frequency_hz
        );
        assert!(e.damping_ratio.abs() < 1e-10, "exact ζ {}", e.damping_ratio);
        assert!(
            dz.abs() < 2e-6,
            "{} Hz: ζ {} vs RK4's {zeta_rk4}",
            e.frequency_hz,
            m.damping_ratio
        );
        if e.frequency_hz > 60.0 {
            assert!(
                dz.abs() < 0.05 * zeta_rk4,
                "{} Hz: ζ {}",
                e.frequency_hz,
                m.damping_ratio
            );
        }
        worst_f = worst_f.max(df.abs());
        worst_rk4 = worst_rk4.max(df_rk4.abs());
        worst_z = worst_z.max(dz.abs());
    }
    eprintln!(
        "identified vs exact: worst frequency {worst_f:.2e} (vs RK4's eigenvalues {worst_rk4:.2e}), \
         worst ζ − ζ_RK4 {worst_z:.2e}"
    );
}
