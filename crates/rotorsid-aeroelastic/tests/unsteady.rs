//! Unsteady attached-flow section aerodynamics in the coupled blade: the
//! steady state is the quasi-steady one to the bit, the chord pitch rate is
//! the derivative of the section angle, the torsion modes get the strip
//! theory's pitch damping, and the fast-lag limit is the lag-free model;
//! single induction feedback is one blade of B.

use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::unsteady::Params;
use rotorsid_aero::{InductionFeedback, InductionLayout, OperatingPoint, Wake};
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::linear::{ExactMode, Linearization, linearize};
use rotorsid_aeroelastic::steady::{SteadyParams, SteadyState, steady_state};
use rotorsid_aeroelastic::system::{
    AeroelasticModel, AeroelasticSystem, CouplingParams, StructureParams,
};
use rotorsid_blade::Blade;
use rotorsid_integrate::System;

fn model(b: &Blade, u: f64, unsteady: Option<Params>) -> AeroelasticModel {
    let s = b.schedule.at(&b.aero, u).unwrap();
    let op = OperatingPoint::axial(u, s.point.rotor_speed, s.point.pitch);
    let mut c = CouplingParams::reference(Wake::Frozen);
    c.unsteady = unsteady;
    AeroelasticModel::new(b, op, c, StructureParams::REFERENCE).unwrap()
}

fn solve(m: &AeroelasticModel) -> (SteadyState, Linearization) {
    let s = steady_state(m, &SteadyParams::TIGHT).unwrap();
    let l = linearize(m, &s).unwrap();
    (s, l)
}

fn mode<'a>(l: &'a Linearization, label: &str) -> &'a ExactMode {
    l.modes.iter().find(|m| m.label == label).unwrap()
}

#[test]
fn unsteady_steady_state_is_the_quasi_steady_one_to_the_bit() {
    let b = catalogue::nm80().unwrap();
    let off = model(&b, 13.0, None);
    let on = model(&b, 13.0, Some(Params::jones()));
    let so = steady_state(&off, &SteadyParams::TIGHT).unwrap();
    let su = steady_state(&on, &SteadyParams::TIGHT).unwrap();
    assert_eq!(so.q, su.q);
    assert_eq!(so.induction, su.induction);
    assert_eq!(so.a_prime, su.a_prime);
    assert_eq!(so.blade_thrust, su.blade_thrust);
    let nx = off.state_dim();
    assert_eq!(on.state_dim(), nx + 2 * on.aero.n_sections());
    assert_eq!(&su.x[..nx], &so.x[..]);
    // at rest the lag states do not move and the loads are the polar's
    let mut fo = vec![0.0; nx];
    let mut fu = vec![0.0; on.state_dim()];
    AeroelasticSystem::new(&off, &so.induction, &so.a_prime).derivative(0.0, &so.x, &mut fo);
    AeroelasticSystem::new(&on, &su.induction, &su.a_prime).derivative(0.0, &su.x, &mut fu);
    assert_eq!(&fu[..nx], &fo[..]);
    assert!(fu[nx..].iter().all(|&v| v == 0.0), "{:?}", &fu[nx..]);
}

#[test]
fn pitch_rate_is_the_rate_of_the_section_angle() {
    let b = catalogue::nm80().unwrap();
    let m = model(&b, 13.0, Some(Params::jones()));
    let s = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let n = m.n_dof();
    // a deflected state moving in every hinge (flap and lag rates tilt the
    // span axis, so θ̇ is not the torsion rates' sum alone)
    let mut x = s.x.clone();
    for i in 0..n {
        x[i] += 0.02 * ((i as f64) * 0.7).sin();
        x[n + i] = 0.3 * ((i as f64) * 1.3 + 0.4).cos();
    }
    let mut sys = AeroelasticSystem::new(&m, &s.induction, &s.a_prime);
    let mut f = vec![0.0; m.state_dim()];
    sys.derivative(0.0, &x, &mut f);
    let rates = sys.pitch_rates().to_vec();
    let h = 1e-6;
    let theta = |sys: &mut AeroelasticSystem<'_>, sign: f64, f: &mut [f64]| {
        let mut y = x.clone();
        for i in 0..n {
            y[i] += sign * h * x[n + i];
        }
        sys.derivative(0.0, &y, f);
        sys.aero
            .sections
            .iter()
            .map(|s| s.theta)
            .collect::<Vec<_>>()
    };
    let tp = theta(&mut sys, 1.0, &mut f);
    let tm = theta(&mut sys, -1.0, &mut f);
    let mut moving = 0;
    for i in 0..rates.len() {
        let fd = (tp[i] - tm[i]) / (2.0 * h);
        // central difference: O(h²) truncation, 1e-16/h round-off on θ ~ 0.3 rad
        assert!(
            (-rates[i] - fd).abs() < 1e-7 * fd.abs().max(1.0),
            "section {i}: q = {} against −dθ/dt = {}",
            rates[i],
            -fd
        );
        if fd.abs() > 1e-3 {
            moving += 1;
        }
    }
    assert!(moving > rates.len() / 2, "only {moving} sections pitch");
}

/// The 1st torsion mode's damping from the unsteady terms against strip
/// theory: about the quarter chord Theodorsen's circulatory moment vanishes
/// at every reduced frequency, and the non-circulatory moment of a pitch
/// rate q is −πρb³W q (b = c/2), here −(π/16)ρWc³(1 + cos α) q (the chord
/// frame's turning enters ẇ as qW cos α). Integrated over the span with the
/// mode's section pitch rates it is a modal damping φᴴCφ, ζ = φᴴCφ/(2ωφᴴMφ).
#[test]
fn torsion_mode_gets_the_strip_theory_pitch_damping() {
    let b = catalogue::nm80().unwrap();
    let off = model(&b, 13.0, None);
    let on = model(&b, 13.0, Some(Params::jones()));
    let (_, lo) = solve(&off);
    let (su, lu) = solve(&on);
    let t_off = mode(&lo, "1st torsion");
    let t_on = mode(&lu, "1st torsion");
    let dz = t_on.damping_ratio - t_off.damping_ratio;
    // the strip estimate with the unsteady model's mode shape
    let n = on.n_dof();
    let rho = on.aero.spec().air_density;
    let mut sys = AeroelasticSystem::new(&on, &su.induction, &su.a_prime);
    let mut f = vec![0.0; on.state_dim()];
    let mut c_modal = 0.0;
    let mut m_modal = 0.0;
    for part in 0..2 {
        let v: Vec<f64> = t_on
            .shape
            .iter()
            .map(|z| if part == 0 { z.0 } else { z.1 })
            .collect();
        let mut x = su.x.clone();
        x[n..2 * n].copy_from_slice(&v);
        sys.derivative(0.0, &x, &mut f);
        for (i, sec) in on.aero.sections().iter().enumerate() {
            let s = &sys.aero.sections[i];
            let q = sys.pitch_rates()[i];
            let c3 = sec.chord.powi(3);
            c_modal += sec.span_weight
                * std::f64::consts::PI
                * rho
                * s.relative_speed
                * c3
                * (1.0 + s.alpha.cos())
                / 16.0
                * q
                * q;
        }
        rotorsid_multibody::update_mass_matrix(&on.structure, &mut sys.mb);
        let mm = sys.mb.mass_matrix();
        for i in 0..n {
            for j in 0..n {
                m_modal += v[i] * mm[i * n + j] * v[j];
            }
        }
    }
    let omega = 2.0 * std::f64::consts::PI * t_on.frequency_hz;
    let estimate = c_modal / (2.0 * omega * m_modal);
    eprintln!(
        "1st torsion: ζ off {:.5} %, on {:.5} %, Δζ {:.5} %, strip estimate {:.5} %, f {:.4} → {:.4} Hz",
        100.0 * t_off.damping_ratio,
        100.0 * t_on.damping_ratio,
        100.0 * dz,
        100.0 * estimate,
        t_off.frequency_hz,
        t_on.frequency_hz
    );
    assert!(estimate > 0.0 && dz > 0.0);
    assert!(
        (dz - estimate).abs() < 0.2 * estimate,
        "Δζ {dz} vs {estimate}"
    );
}

/// As the lag poles bᵢ grow the circulatory lift follows α₃/₄ at once, and
/// the structural eigenvalues tend to those of the lag-free model
/// (A₁ = A₂ = 0: polar at α₃/₄ plus the non-circulatory terms), the error
/// falling as 1/bᵢ (first order: the lag's phase ~ ω c/(2W bᵢ)).
#[test]
fn fast_lag_limit_is_the_lag_free_linearization() {
    let b = catalogue::nm80().unwrap();
    let jones = Params::jones();
    let free = Params {
        a1: 0.0,
        a2: 0.0,
        ..jones
    };
    let (_, l0) = solve(&model(&b, 13.0, Some(free)));
    let error = |scale: f64| {
        let p = Params {
            b1: jones.b1 * scale,
            b2: jones.b2 * scale,
            ..jones
        };
        let (_, l) = solve(&model(&b, 13.0, Some(p)));
        ["1st flap", "1st lag", "2nd flap", "2nd lag", "1st torsion"]
            .iter()
            .map(|label| {
                let (a, e) = (mode(&l, label).eigenvalue, mode(&l0, label).eigenvalue);
                (a.0 - e.0).hypot(a.1 - e.1) / e.0.hypot(e.1)
            })
            .collect::<Vec<_>>()
    };
    let e1 = error(200.0);
    let e2 = error(400.0);
    let (_, jl) = solve(&model(&b, 13.0, Some(jones)));
    let base: Vec<f64> = ["1st flap", "1st lag", "2nd flap", "2nd lag", "1st torsion"]
        .iter()
        .map(|label| {
            let (a, e) = (mode(&jl, label).eigenvalue, mode(&l0, label).eigenvalue);
            (a.0 - e.0).hypot(a.1 - e.1) / e.0.hypot(e.1)
        })
        .collect();
    eprintln!("relative eigenvalue distance: Jones {base:?}, b×200 {e1:?}, b×400 {e2:?}");
    for k in 0..5 {
        // first order in 1/b: halving the lag halves the distance (±10 %)
        assert!(e1[k] < 0.05 * base[k], "mode {k}: {} vs {}", e1[k], base[k]);
        let ratio = e1[k] / e2[k];
        assert!((ratio - 2.0).abs() < 0.2, "mode {k}: ratio {ratio}");
    }
}

fn feedback_model(
    b: &Blade,
    u: f64,
    wake: Wake,
    layout: InductionLayout,
    f: InductionFeedback,
) -> AeroelasticModel {
    let s = b.schedule.at(&b.aero, u).unwrap();
    let op = OperatingPoint::axial(u, s.point.rotor_speed, s.point.pitch);
    let mut c = CouplingParams::reference(wake);
    c.induction = layout;
    c.feedback = f;
    AeroelasticModel::new(b, op, c, StructureParams::REFERENCE).unwrap()
}

/// Single feedback: only this blade's load change drives the induction, so
/// ∂(ȧ)/∂(q, q̇) is 1/B of collective feedback's at the steady state (the
/// Pitt–Peters right-hand side is linear in the rotor thrust; the other
/// blades' (B − 1)·T₀ has no derivative; per annulus the thrust coefficient
/// and loss factor are the blades' mean), and the 1st flap damping lies
/// between the frozen wake's and collective dynamic inflow's.
#[test]
fn single_feedback_is_one_blade_of_b_and_damps_between_frozen_and_collective() {
    let b = catalogue::nm80().unwrap();
    let nb = b.aero.spec().n_blades as f64;
    let dynamic = Wake::DynamicInflow(DynamicInflowModel::PittPeters);
    for layout in [InductionLayout::Uniform, InductionLayout::Annular] {
        let zeta = |wake, f| {
            let m = feedback_model(&b, 7.0, wake, layout, f);
            let (s, l) = solve(&m);
            (m, s, l)
        };
        let (_, _, lf) = zeta(Wake::Frozen, InductionFeedback::Collective);
        let (mc, sc, lc) = zeta(dynamic, InductionFeedback::Collective);
        let (ms, ss, ls) = zeta(dynamic, InductionFeedback::Single);
        // the steady state does not depend on the feedback
        assert_eq!(sc.x, ss.x);
        let (zf, zc, zs) = (
            mode(&lf, "1st flap").damping_ratio,
            mode(&lc, "1st flap").damping_ratio,
            mode(&ls, "1st flap").damping_ratio,
        );
        eprintln!("{layout:?}: 1st flap ζ frozen {zf:.5}, single {zs:.5}, collective {zc:.5}");
        assert!(
            (zs - zf) * (zs - zc) < 0.0,
            "{zs} not between {zf} and {zc}"
        );
        let n = mc.n_dof();
        let ns = mc.state_dim();
        assert_eq!(ms.state_dim(), ns);
        let mut driven = 0;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 2 * n..ns {
            let row = |a: &[f64]| a[i * ns..i * ns + 2 * n].to_vec();
            let (rc, rs) = (row(&lc.a), row(&ls.a));
            let scale = rc.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if scale == 0.0 {
                // an annulus no moving section loads (the clamped root piece)
                assert!(rs.iter().all(|&v| v == 0.0), "row {i}: {rs:?}");
                continue;
            }
            driven += 1;
            for j in 0..2 * n {
                num += (rs[j] - rc[j] / nb).powi(2);
                den += (rc[j] / nb).powi(2);
            }
            for j in 0..2 * n {
                // Richardson-extrapolated central differences: truncation O(h⁴),
                // round-off ~1e-16/h of the row scale
                assert!(
                    (rs[j] - rc[j] / nb).abs() < 1e-7 * scale,
                    "{layout:?} row {i} col {j}: single {} vs collective/B {}",
                    rs[j],
                    rc[j] / nb
                );
            }
        }
        assert!(
            2 * driven > ns - 2 * n,
            "{driven} of {} inflow rows driven",
            ns - 2 * n
        );
        let rel = (num / den).sqrt();
        eprintln!("{layout:?}: |A_s − A_c/B|/|A_c/B| = {rel:e}");
        assert!(rel < 1e-8, "{layout:?}: {rel}");
    }
}
