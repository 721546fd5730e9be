//! Steady BEM and section loads: ideal rotor, momentum consistency, NREL 5-MW
//! reference numbers, uniform against annular, hand-computed loads, robustness.

use std::f64::consts::PI;

use rotorsid_aero::momentum::thrust_coefficient;
use rotorsid_aero::{
    AxialInduction, BladeInput, Data, Error, InductionLayout, InductionModel, Interpolation,
    LoadFrame, LoadParams, Model, OperatingPoint, Polar, RotorBuilder, RotorSpec, RotorSummary,
    SectionAirfoil, SectionSpec, SolveParams, bem_solve, blade_frame, blade_loads, builtin,
};

/// The steady solve with tight tolerances, Prandtl tip and hub losses both on
/// or both off; these rotors always converge (an error fails the test).
fn solve(
    model: &Model,
    data: &mut Data,
    op: &OperatingPoint,
    induction: impl Into<InductionModel>,
    losses: bool,
) -> RotorSummary {
    bem_solve(
        model,
        data,
        op,
        &SolveParams::tight(induction, losses, losses),
    )
    .unwrap()
}

/// A thin airfoil without drag: cl = π sin 2α (2πα for small α), cd = cm = 0, on a 1° grid.
fn inviscid_polar() -> Polar {
    let alpha: Vec<f64> = (-180..=180).map(|d| (d as f64).to_radians()).collect();
    let cl = alpha.iter().map(|a| PI * (2.0 * a).sin()).collect();
    let n = alpha.len();
    Polar::new("inviscid", alpha, cl, vec![0.0; n], vec![0.0; n]).unwrap()
}

/// A rotor designed for a = 1/3 everywhere at tip-speed ratio `tsr` with
/// wake rotation (cd = 0, no losses): for each r, a′ from the orthogonality
/// a(1 − a) = a′(1 + a′) λ_r², tan φ = (1 − a)/((1 + a′) λ_r), σ′ cl cos φ =
/// 4 sin²φ · a/(1 − a), chord from σ′ at cl(6°), twist θ = φ − 6°.
fn ideal_rotor(tsr: f64, n: usize) -> Model {
    let (r_tip, r_hub, b) = (50.0, 1.0, 3usize);
    let a = 1.0 / 3.0;
    let alpha_d = 6f64.to_radians();
    let cl_d = PI * (2.0 * alpha_d).sin();
    let mut builder = RotorBuilder::new(
        RotorSpec {
            n_blades: b,
            hub_radius: r_hub,
            tip_radius: r_tip,
            cone: 0.0,
            tilt: 0.0,
            air_density: 1.225,
            hub_height: None,
        },
        Interpolation::Linear,
    )
    .airfoil(inviscid_polar());
    for i in 0..n {
        let r = r_hub + (r_tip - r_hub) * i as f64 / (n - 1) as f64;
        let lr = tsr * r / r_tip;
        let ap = 0.5 * (-1.0 + (1.0 + 4.0 * a * (1.0 - a) / (lr * lr)).sqrt());
        let phi = ((1.0 - a) / ((1.0 + ap) * lr)).atan();
        let sigma = 4.0 * phi.sin().powi(2) * a / (1.0 - a) / (cl_d * phi.cos());
        builder = builder.section(SectionSpec {
            radius: r,
            chord: sigma * 2.0 * PI * r / b as f64,
            twist: phi - alpha_d,
            airfoil: SectionAirfoil::Index(0),
            aero_centre: 0.25,
            load_point: 0.25,
        });
    }
    builder.build().unwrap()
}

/// The ideal rotor's C_P with a = 1/3 and the orthogonality a′, by the same
/// trapezoidal rule: C_P = (8/λ²) ∫ a′(1 − a) x³ dx over the local speed ratio x.
fn ideal_cp(tsr: f64, n: usize) -> f64 {
    let a = 1.0 / 3.0;
    let (x0, x1) = (tsr / 50.0, tsr);
    let g = |x: f64| {
        let ap = 0.5 * (-1.0 + (1.0 + 4.0 * a * (1.0 - a) / (x * x)).sqrt());
        ap * (1.0 - a) * x.powi(3)
    };
    let h = (x1 - x0) / (n - 1) as f64;
    let mut s = 0.5 * (g(x0) + g(x1));
    for i in 1..n - 1 {
        s += g(x0 + h * i as f64);
    }
    8.0 / (tsr * tsr) * s * h
}

fn op_tsr(model: &Model, wind: f64, tsr: f64, pitch: f64) -> OperatingPoint {
    OperatingPoint::axial(wind, tsr * wind / model.tip_radius(), pitch)
}

/// Load parameters in the blade frame, with both tip and hub losses on or off.
fn blade_frame_params(losses: bool) -> LoadParams {
    LoadParams {
        tip_loss: losses,
        hub_loss: losses,
        drag_in_induction: true,
        frame: LoadFrame::Blade,
    }
}
#[test]
fn ideal_rotor_has_a_one_third_and_cp_tending_to_betz() {
    let betz = 16.0 / 27.0;
    let mut last_gap = f64::INFINITY;
    for tsr in [6.0, 10.0, 20.0] {
        let n = 120;
        let model = ideal_rotor(tsr, n);
        let mut data = Data::new(&model);
        let op = op_tsr(&model, 10.0, tsr, 0.0);
        let s = solve(&model, &mut data, &op, InductionLayout::Annular, false);
        for (i, st) in data.sections.iter().enumerate() {
            // the design is an exact BEM solution: a = 1/3 to the φ tolerance
            assert!(
                (st.a - 1.0 / 3.0).abs() < 1e-8,
                "TSR {tsr}, section {i}: a = {}",
                st.a
            );
        }
        // same quadrature of the analytic ideal rotor: equal to the trapezoid
        // error of the loads' r-dependence (relative 1e-4 at 120 sections)
        let exact = ideal_cp(tsr, n);
        assert!(
            (s.cp - exact).abs() < 1e-4 * exact,
            "TSR {tsr}: C_P {} vs ideal {exact}",
            s.cp
        );
        let gap = betz - s.cp;
        assert!(
            gap > 0.0 && gap < last_gap,
            "C_P approaches 16/27 from below"
        );
        last_gap = gap;
        // uniform induction on the same rotor: the rotor balance gives the same a,
        // short only by the hub hole (r_hub/R)² = 4e-4 in C_T
        let su = solve(&model, &mut data, &op, InductionLayout::Uniform, false);
        assert!(
            (su.axial_induction - 1.0 / 3.0).abs() < 1e-3,
            "uniform a = {}",
            su.axial_induction
        );
    }
    // at TSR 20 wake rotation costs under 0.5 %: C_P within 0.5 % of Betz
    assert!(last_gap < 0.005 * betz, "gap at TSR 20: {last_gap}");
}

#[test]
fn ideal_rotor_optimum_over_pitch_is_at_a_one_third() {
    let tsr = 12.0;
    let model = ideal_rotor(tsr, 80);
    let mut data = Data::new(&model);
    let params = SolveParams::tight(InductionLayout::Annular, false, false);
    let mut best = (0.0, 0.0, 0.0);
    for k in -20..=20 {
        let pitch = (0.1 * k as f64).to_radians();
        let s = bem_solve(
            &model,
            &mut data,
            &op_tsr(&model, 10.0, tsr, pitch),
            &params,
        )
        .unwrap();
        if s.cp > best.0 {
            best = (s.cp, pitch, s.axial_induction);
        }
    }
    // the pitch grid is 0.1°, i.e. about 0.005 in a
    assert!(
        best.1.abs() < 0.15f64.to_radians(),
        "optimum at pitch {}°",
        best.1.to_degrees()
    );
    assert!(
        (best.2 - 1.0 / 3.0).abs() < 0.01,
        "a at the optimum = {}",
        best.2
    );
    assert!((best.0 - 16.0 / 27.0).abs() < 0.01, "C_P max = {}", best.0);
}

#[test]
fn every_annular_solution_satisfies_momentum_and_reproduces_itself_through_blade_loads() {
    // with drag in the induction (Ning's c_n, c_t) and without it (AeroDyn's
    // AIDrag = TIDrag = False): the steady solve and the coupling's
    // quasi-steady induction use the same momentum balance either way
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    let mut check = Data::new(&model);
    for (wind, tsr, pitch, drag) in [
        (8.0, 7.55, 0.0, true),
        (11.4, 7.0, 0.0, true),
        (5.0, 11.0, -2.0, true),
        (18.0, 4.2, 14.0, true),
        (8.0, 7.55, 0.0, false),
        (18.0, 4.2, 14.0, false),
    ] {
        let op = op_tsr(&model, wind, tsr, f64::to_radians(pitch));
        let solve_params =
            SolveParams::tight(InductionLayout::Annular, true, true).with_drag_in_induction(drag);
        let s = bem_solve(&model, &mut data, &op, &solve_params).unwrap();
        assert_eq!(s.sections_without_root, 0);
        let a: Vec<f64> = data.sections.iter().map(|x| x.a).collect();
        let ap: Vec<f64> = data.sections.iter().map(|x| x.a_prime).collect();
        let input = BladeInput::new(&model, 0.0);
        let params = LoadParams {
            drag_in_induction: drag,
            ..blade_frame_params(true)
        };
        let t = blade_loads(
            &model,
            &mut check,
            &op,
            &input,
            AxialInduction::PerSection(&a),
            &ap,
            &params,
        );
        // two code paths, one state: loads agree to round-off and every annulus
        // is in momentum balance (a_qs = a, a′_qs = a′), to the φ tolerance
        for (i, (st, ck)) in data.sections.iter().zip(&check.sections).enumerate() {
            if st.loss_factor < 1e-3 {
                continue; // hub or tip node itself, F floored
            }
            assert!(
                (ck.a_qs - st.a).abs() < 1e-7,
                "case {wind}/{tsr}/{pitch}/{drag}, section {i}: a_qs {} vs a {}",
                ck.a_qs,
                st.a
            );
            assert!(
                (ck.a_prime_qs - st.a_prime).abs() < 1e-7 * (1.0 + st.a_prime.abs()),
                "section {i}: a'_qs {} vs a' {}",
                ck.a_prime_qs,
                st.a_prime
            );
            for c in 0..3 {
                assert!((ck.force[c] - st.force[c]).abs() < 1e-9 * (1.0 + st.force[c].abs()));
            }
        }
        assert!((3.0 * t.thrust - s.thrust).abs() < 1e-9 * s.thrust.abs());
        assert!((3.0 * t.power - s.power).abs() < 1e-9 * s.power.abs().max(1.0));
    }
}

#[test]
fn every_uniform_solution_satisfies_the_rotor_momentum_balance() {
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    for (wind, tsr, pitch) in [(8.0, 7.55, 0.0), (11.4, 7.0, 0.0), (18.0, 4.2, 14.0)] {
        let op = op_tsr(&model, wind, tsr, f64::to_radians(pitch));
        let s = solve(&model, &mut data, &op, InductionLayout::Uniform, false);
        assert!(
            (s.ct - thrust_coefficient(s.axial_induction, 1.0)).abs() < 1e-8,
            "C_T {} vs 4a(1-a) at a = {}",
            s.ct,
            s.axial_induction
        );
        assert!(data.sections.iter().all(|x| x.a == s.axial_induction));
        // blade_loads with the same state gives back a_qs = a
        let a_prime: Vec<f64> = data.sections.iter().map(|x| x.a_prime).collect();
        let mut check = Data::new(&model);
        let params = blade_frame_params(false);
        let t = blade_loads(
            &model,
            &mut check,
            &op,
            &BladeInput::new(&model, 0.0),
            AxialInduction::Uniform(s.axial_induction),
            &a_prime,
            &params,
        );
        assert!((t.a_qs_uniform - s.axial_induction).abs() < 1e-8);
    }
}

#[test]
fn nrel5mw_peak_power_coefficient_near_0482_at_tsr_755() {
    // Jonkman et al. 2009: C_P,max = 0.482 at λ = 7.55, pitch 0 (FAST/AeroDyn).
    // Measured here: 0.488 at λ ≈ 7.7, 0.4877 at 7.55. Tolerance 0.01 on C_P
    // (2 %) and 0.4 on λ: AeroDyn's element quadrature and its treatment of
    // the end nodes differ from our trapezoidal sum over the 19 nodes, and the
    // C_P curve is flat at its peak (C_P(7.55) is within 0.001 of the maximum).
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    let params = SolveParams::tight(InductionLayout::Annular, true, true);
    let mut best = (0.0, 0.0);
    for k in 0..=60 {
        let tsr = 6.0 + 0.05 * k as f64;
        let s = bem_solve(&model, &mut data, &op_tsr(&model, 8.0, tsr, 0.0), &params).unwrap();
        if s.cp > best.0 {
            best = (s.cp, tsr);
        }
    }
    assert!(
        (best.0 - 0.482).abs() < 0.01,
        "peak C_P = {} at TSR {}",
        best.0,
        best.1
    );
    assert!((best.1 - 7.55).abs() < 0.4, "peak at TSR {}", best.1);
    let at = bem_solve(&model, &mut data, &op_tsr(&model, 8.0, 7.55, 0.0), &params).unwrap();
    assert!(best.0 - at.cp < 0.002, "C_P(7.55) = {}", at.cp);
}

#[test]
fn nrel5mw_reaches_rated_power_near_11_4_m_s_at_12_1_rpm() {
    // Rated: 5 MW electric, 5.296610 MW mechanical (turbine_facts.md) at 11.4 m/s,
    // 12.1 rpm, pitch 0. Measured here: 5.46 MW aerodynamic at 11.4 m/s; the
    // 5.2966 MW level is crossed near 11.28 m/s. Tolerances: 5 % on power and
    // ±0.3 m/s on the crossing (the C_P difference above, 1 %, is 0.3 % in speed).
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    let params = SolveParams::tight(InductionLayout::Annular, true, true);
    let omega = 12.1 * PI / 30.0;
    let p = |data: &mut Data, u: f64| {
        bem_solve(&model, data, &OperatingPoint::axial(u, omega, 0.0), &params)
            .unwrap()
            .power
    };
    let rated = 5.296_61e6;
    let p114 = p(&mut data, 11.4);
    assert!(
        (p114 - rated).abs() < 0.05 * rated,
        "P(11.4 m/s) = {p114} W"
    );
    // the wind speed where P crosses the rated mechanical power (bisection)
    let (mut lo, mut hi) = (9.0, 13.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if p(&mut data, mid) < rated {
            lo = mid
        } else {
            hi = mid
        }
    }
    assert!((lo - 11.4).abs() < 0.3, "rated power reached at {lo} m/s");
}

#[test]
fn uniform_a_is_close_to_the_area_weighted_annular_a_which_is_larger_outboard() {
    // The reference study: WOBBE's constant a is about the mean of the
    // distributed a of the other tools, which is larger outboard.
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    // λ from 5 to the optimum 7.55 (the reference study's range: λ ≤ 7.6).
    // Above it the outboard annuli enter Buhl's region (a → 0.5 at λ = 9.5) and
    // the uniform a falls below the mean (measured 0.359 against 0.377).
    for (wind, tsr) in [(8.0, 7.55), (10.0, 6.0), (8.0, 5.0)] {
        let op = op_tsr(&model, wind, tsr, 0.0);
        // same momentum theory both ways (no losses): the means differ only
        // because mean(4a(1 − a)) ≠ 4ā(1 − ā) (≈ var(a)/(1 − 2ā) in a) and a′
        // enters differently; measured ≤ 1.2 %. Tolerance 3 % of a.
        let u = solve(&model, &mut data, &op, InductionLayout::Uniform, false);
        let an = solve(&model, &mut data, &op, InductionLayout::Annular, false);
        assert!(
            (u.axial_induction - an.axial_induction).abs() < 0.03 * an.axial_induction,
            "λ {tsr}: uniform {} vs annular mean {}",
            u.axial_induction,
            an.axial_induction
        );
        // with Prandtl losses the annular a (at the blade) rises outboard; the
        // annulus mean of a·F matches the uniform a (measured 0.3 % at λ = 7.55; tolerance 3 %)
        let an = solve(&model, &mut data, &op, InductionLayout::Annular, true);
        let (mut num, mut den) = (0.0, 0.0);
        for (sec, st) in model.sections().iter().zip(&data.sections) {
            num += st.a * st.loss_factor * sec.radius * sec.span_weight;
            den += sec.radius * sec.span_weight;
        }
        assert!(
            (u.axial_induction - num / den).abs() < 0.03 * u.axial_induction,
            "λ {tsr}: uniform {} vs mean aF {}",
            u.axial_induction,
            num / den
        );
        let r_tip = model.tip_radius();
        for (sec, st) in model.sections().iter().zip(&data.sections) {
            if sec.radius > 0.75 * r_tip {
                assert!(
                    st.a > u.axial_induction,
                    "λ {tsr}: r = {}: annular a {} <= uniform {}",
                    sec.radius,
                    st.a,
                    u.axial_induction
                );
            }
        }
        assert!(an.axial_induction > u.axial_induction);
    }
}

fn one_section_rotor(polar: Polar, load_point: f64) -> Model {
    RotorBuilder::new(
        RotorSpec {
            n_blades: 3,
            hub_radius: 1.0,
            tip_radius: 20.0,
            cone: 0.0,
            tilt: 0.0,
            air_density: 1.2,
            hub_height: None,
        },
        Interpolation::Linear,
    )
    .airfoil(polar)
    .section(SectionSpec {
        radius: 10.0,
        chord: 2.0,
        twist: 3f64.to_radians(),
        airfoil: SectionAirfoil::Index(0),
        aero_centre: 0.25,
        load_point,
    })
    .span_weights(vec![1.0])
    .build()
    .unwrap()
}

#[test]
fn section_loads_match_a_hand_computed_case() {
    // Constant coefficients cl = 0.8, cd = 0.02, cm = −0.05 (a table flat in α).
    let polar = Polar::new(
        "flat",
        vec![-PI, PI],
        vec![0.8, 0.8],
        vec![0.02, 0.02],
        vec![-0.05, -0.05],
    )
    .unwrap();
    let model = one_section_rotor(polar, 0.40);
    let mut data = Data::new(&model);
    // V = 10 m/s, Ω = 2 rad/s, pitch 1°, a = 0.3, a′ = 0.01, torsion 0.5°,
    // structural velocity ẏ = 0.4 m/s (towards the leading edge), ż = 1.5 m/s (downwind)
    let op = OperatingPoint::axial(10.0, 2.0, 1f64.to_radians());
    let mut input = BladeInput::new(&model, 0.3);
    input.torsion[0] = 0.5f64.to_radians();
    input.velocity[0] = [0.0, 0.4, 1.5];
    let params = blade_frame_params(false);
    let t = blade_loads(
        &model,
        &mut data,
        &op,
        &input,
        AxialInduction::Uniform(0.3),
        &[0.01],
        &params,
    );
    // by hand: U_n = 10·0.7 − 1.5 = 5.5; U_t = 20·1.01 + 0.4 = 20.6;
    // W² = 5.5² + 20.6² = 454.61; q = ½·1.2·454.61 = 272.766
    // sin φ = 5.5/√454.61, cos φ = 20.6/√454.61
    let w = 454.61f64.sqrt();
    let (s, c) = (5.5 / w, 20.6 / w);
    let q = 272.766;
    let fy = q * 2.0 * (0.8 * s - 0.02 * c);
    let fz = q * 2.0 * (0.8 * c + 0.02 * s);
    // θ = 3° + 1° + 0.5° = 4.5°; the AC (0.25 c) lies 0.15 c = 0.3 m ahead of the
    // load point (0.40 c), towards the leading edge (cos θ, −sin θ):
    // M = q c² cm + r_y f_z − r_z f_y (lift ahead of the axis pitches nose up)
    let th = 4.5f64.to_radians();
    let (ry, rz) = (0.3 * th.cos(), -0.3 * th.sin());
    let mx = q * 4.0 * -0.05 + ry * fz - rz * fy;
    let st = data.sections[0];
    assert!((st.relative_speed - w).abs() < 1e-12);
    assert!((st.alpha - ((5.5f64).atan2(20.6) - th)).abs() < 1e-14);
    assert!(
        (st.force[1] - fy).abs() < 1e-9 * fy.abs(),
        "{} vs {fy}",
        st.force[1]
    );
    assert!(
        (st.force[2] - fz).abs() < 1e-9 * fz.abs(),
        "{} vs {fz}",
        st.force[2]
    );
    assert!(
        (st.moment[0] - mx).abs() < 1e-9 * mx.abs(),
        "{} vs {mx}",
        st.moment[0]
    );
    assert!((t.thrust - fz).abs() < 1e-9 * fz && (t.torque - 10.0 * fy).abs() < 1e-9 * fy.abs());
    // the chord frame holds the same vector, turned by θ
    let paramc = LoadParams {
        frame: LoadFrame::Chord,
        ..params
    };
    blade_loads(
        &model,
        &mut data,
        &op,
        &input,
        AxialInduction::Uniform(0.3),
        &[0.01],
        &paramc,
    );
    let fc = data.sections[0].force;
    assert!((fc[1] - (th.cos() * fy - th.sin() * fz)).abs() < 1e-9 * fz);
    assert!((fc[1].hypot(fc[2]) - fy.hypot(fz)).abs() < 1e-9 * fz);
}

#[test]
fn section_motion_downwind_is_damped_in_attached_flow() {
    // aerodynamic damping: moving downwind lowers α and the thrust force, so
    // ∂f_z/∂ż < 0; quasi-steady thin-airfoil estimate ∂f_z/∂ż ≈ −½ρ c W cl_α cos φ (here
    // ±25 % for drag and the cos φ factors)
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let mut data = Data::new(&model);
    let op = OperatingPoint::axial(8.0, 7.55 * 8.0 / 63.0, 0.0);
    solve(&model, &mut data, &op, InductionLayout::Annular, true);
    let a: Vec<f64> = data.sections.iter().map(|x| x.a).collect();
    let ap: Vec<f64> = data.sections.iter().map(|x| x.a_prime).collect();
    let params = blade_frame_params(true);
    let mut input = BladeInput::new(&model, 0.0);
    let i = 14; // r = 50.2 m, NACA64, attached
    let h = 1e-3;
    let mut f = [0.0; 2];
    for (k, v) in [h, -h].into_iter().enumerate() {
        input.velocity[i] = [0.0, 0.0, v];
        blade_loads(
            &model,
            &mut data,
            &op,
            &input,
            AxialInduction::PerSection(&a),
            &ap,
            &params,
        );
        f[k] = data.sections[i].force[2];
    }
    let dfdz = (f[0] - f[1]) / (2.0 * h);
    let st = data.sections[i];
    let estimate =
        -0.5 * 1.225 * model.sections()[i].chord * st.relative_speed * 2.0 * PI * st.phi.cos();
    assert!(dfdz < 0.0, "no damping: {dfdz}");
    assert!(
        (dfdz / estimate - 1.0).abs() < 0.25,
        "{dfdz} vs thin-airfoil {estimate}"
    );
}

#[test]
fn zero_wind_and_zero_rotation_give_finite_results() {
    let model = builtin::nrel5mw(Interpolation::Smooth).unwrap();
    let mut data = Data::new(&model);
    for (wind, omega) in [(0.0, 1.2), (10.0, 0.0), (0.0, 0.0)] {
        for ind in [
            InductionModel::Momentum(InductionLayout::Annular),
            InductionModel::Momentum(InductionLayout::Uniform),
            InductionModel::Frozen,
        ] {
            let op = OperatingPoint::axial(wind, omega, 0.0);
            let s = solve(&model, &mut data, &op, ind, true);
            for x in [s.thrust, s.torque, s.power, s.cp, s.ct, s.axial_induction] {
                assert!(x.is_finite(), "{wind} m/s, {omega} rad/s, {ind:?}: {s:?}");
            }
            assert!(data.sections.iter().all(|st| {
                st.force.iter().chain(&st.moment).all(|v| v.is_finite()) && st.alpha.is_finite()
            }));
        }
        let a = vec![0.0; model.n_sections()];
        let params = LoadParams {
            tip_loss: true,
            hub_loss: true,
            drag_in_induction: true,
            frame: LoadFrame::Chord,
        };
        let t = blade_loads(
            &model,
            &mut data,
            &OperatingPoint::axial(wind, omega, 0.0),
            &BladeInput::new(&model, 0.0),
            AxialInduction::PerSection(&a),
            &a,
            &params,
        );
        assert!(t.thrust.is_finite() && t.power.is_finite() && t.a_qs_uniform.is_finite());
        assert!(
            data.sections
                .iter()
                .all(|st| st.a_qs.is_finite() && st.a_prime_qs.is_finite())
        );
    }
    // parked rotor in wind: pure drag-like loads, zero power
    let s = bem_solve(
        &model,
        &mut data,
        &OperatingPoint::axial(10.0, 0.0, 0.0),
        &SolveParams::tight(InductionLayout::Annular, true, true),
    )
    .unwrap();
    assert_eq!(s.power, 0.0);
    // Finite but absurd speeds overflow ½ρW²c: an error, never a NaN result
    // (the annular solve must refuse them as out of range).
    for (wind, omega) in [(1e300, 1.0), (8.0, 1e300)] {
        let op = OperatingPoint::axial(wind, omega, 0.0);
        for ind in [InductionLayout::Annular, InductionLayout::Uniform] {
            match bem_solve(&model, &mut data, &op, &SolveParams::tight(ind, true, true)) {
                Err(Error::InvalidParams(m)) => assert!(m.contains("out of range"), "{m}"),
                // the uniform rotor balance may already fail, with its residual
                Err(Error::UniformNotConverged { .. }) => {}
                Err(e) => panic!("{e}"),
                Ok(s) => assert!(s.power.is_finite() && s.cp.is_finite() && s.ct.is_finite()),
            }
        }
    }
}

#[test]
fn robust_over_tip_speed_ratios_1_to_15_and_pitch_minus_5_to_90() {
    let models = [
        builtin::nrel5mw(Interpolation::Linear).unwrap(),
        builtin::nm80(Interpolation::Linear).unwrap(),
    ];
    let mut n_cases = 0;
    for model in &models {
        let mut data = Data::new(model);
        for tsr in 1..=15 {
            for pitch in [
                -5.0, 0.0, 2.0, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 90.0,
            ] {
                let op = op_tsr(model, 10.0, tsr as f64, f64::to_radians(pitch));
                let s = bem_solve(
                    model,
                    &mut data,
                    &op,
                    &SolveParams::tight(InductionLayout::Annular, true, true),
                )
                .unwrap();
                assert_eq!(s.sections_without_root, 0, "TSR {tsr}, pitch {pitch}");
                assert!(s.cp.is_finite() && s.ct.is_finite() && s.cp < 16.0 / 27.0);
                assert!(data.sections.iter().all(|x| x.a.is_finite()
                    && x.a_prime.is_finite()
                    && x.force.iter().all(|f| f.is_finite())));
                match bem_solve(
                    model,
                    &mut data,
                    &op,
                    &SolveParams::tight(InductionLayout::Uniform, true, true),
                ) {
                    Ok(u) => assert!(u.cp.is_finite() && u.axial_induction.is_finite()),
                    Err(Error::UniformNotConverged { residual, .. }) => {
                        assert!(residual.is_finite())
                    }
                    Err(e) => panic!("{e}"),
                }
                n_cases += 1;
            }
        }
    }
    assert_eq!(n_cases, 2 * 15 * 11);
}

#[test]
fn yaw_and_shear_change_the_inflow_as_the_frames_say() {
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    // blade frame is orthonormal and right-handed at any azimuth and cone
    for (psi, cone) in [(0.0, 0.0), (1.0, 0.1), (4.0, -0.05)] {
        let f = blade_frame(psi, cone);
        let cross = [
            f.x[1] * f.y[2] - f.x[2] * f.y[1],
            f.x[2] * f.y[0] - f.x[0] * f.y[2],
            f.x[0] * f.y[1] - f.x[1] * f.y[0],
        ];
        for k in 0..3 {
            assert!((cross[k] - f.z[k]).abs() < 1e-15);
        }
    }
    let mut op = OperatingPoint::axial(10.0, 1.0, 0.0);
    op.shear_exponent = 0.2;
    let up = rotorsid_aero::free_stream_in_blade_frame(&model, &op, &blade_frame(0.0, 0.0), 60.0);
    let down = rotorsid_aero::free_stream_in_blade_frame(&model, &op, &blade_frame(PI, 0.0), 60.0);
    assert!((up[2] - 10.0 * (150.0f64 / 90.0).powf(0.2)).abs() < 1e-12);
    assert!((down[2] - 10.0 * (30.0f64 / 90.0).powf(0.2)).abs() < 1e-12);
    // yaw 30°: the blade pointing up (y_B = −y_H) sees the lateral component −V sin γ
    let mut op = OperatingPoint::axial(10.0, 1.0, 0.0);
    op.yaw = 30f64.to_radians();
    let v = rotorsid_aero::free_stream_in_blade_frame(&model, &op, &blade_frame(0.0, 0.0), 30.0);
    assert!((v[2] - 10.0 * op.yaw.cos()).abs() < 1e-12 && (v[1] + 5.0).abs() < 1e-12);
    // a yawed rotor makes less power than the aligned one
    let mut data = Data::new(&model);
    let params = SolveParams::tight(InductionLayout::Annular, true, true);
    op.rotor_speed = 7.55 * 10.0 / 63.0;
    let yawed = bem_solve(&model, &mut data, &op, &params).unwrap();
    let aligned = bem_solve(
        &model,
        &mut data,
        &OperatingPoint::axial(10.0, op.rotor_speed, 0.0),
        &params,
    )
    .unwrap();
    assert!(yawed.power < aligned.power);
}

#[test]
fn nm80_built_in_rotor_is_near_the_estimated_schedule() {
    // facts.md estimate (lift.m polars, ρ = 1.225, ±2° on pitch): 10 m/s, 17.24 rpm,
    // pitch 0.1° → 1.55 MW, 225 kN, mean a 0.27. Our stand-in FFA-W3 polars and
    // ρ = 1.25 differ from that model: accept 20 % on power and thrust.
    let model = builtin::nm80(Interpolation::Linear).unwrap();
    assert_eq!(model.n_sections(), 23);
    let mut data = Data::new(&model);
    let op = OperatingPoint::axial(10.0, 17.24 * PI / 30.0, 0.1f64.to_radians());
    let s = solve(&model, &mut data, &op, InductionLayout::Annular, true);
    assert!(
        (s.power / 1.55e6 - 1.0).abs() < 0.2,
        "P = {} MW",
        s.power / 1e6
    );
    assert!(
        (s.thrust / 225e3 - 1.0).abs() < 0.2,
        "T = {} kN",
        s.thrust / 1e3
    );
}

/// `blade_loads_selected` with one selected section gives, bit for bit, the
/// loads, totals and that section's quasi-steady induction of `blade_loads`,
/// and NaN induction elsewhere (so a stale value cannot be used unnoticed).
#[test]
fn selected_section_induction_leaves_the_loads_unchanged_bit_for_bit() {
    use rotorsid_aero::{SectionInduction, blade_loads_selected};
    let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let n = model.n_sections();
    let op = OperatingPoint::axial(9.0, 1.1, 2f64.to_radians());
    let mut input = BladeInput::new(&model, 0.7);
    for i in 0..n {
        input.torsion[i] = 0.01 * (i as f64).sin();
        input.velocity[i] = [0.0, 0.3 * (i as f64 * 0.7).cos(), -0.5 + 0.1 * i as f64];
    }
    let a_prime: Vec<f64> = (0..n).map(|i| 0.002 * i as f64).collect();
    let params = blade_frame_params(true);
    let mut all = Data::new(&model);
    let t_all = blade_loads(
        &model,
        &mut all,
        &op,
        &input,
        AxialInduction::Uniform(0.28),
        &a_prime,
        &params,
    );
    let k = n / 2;
    let mut one = Data::new(&model);
    let t_one = blade_loads_selected(
        &model,
        &mut one,
        &op,
        &input,
        AxialInduction::Uniform(0.28),
        &a_prime,
        &params,
        SectionInduction::Only(k),
    );
    assert_eq!(t_all, t_one);
    for i in 0..n {
        let (a, o) = (&all.sections[i], &one.sections[i]);
        assert_eq!(
            (a.force, a.moment, a.alpha, a.cl),
            (o.force, o.moment, o.alpha, o.cl)
        );
        if i == k {
            assert_eq!(a, o);
        } else {
            assert!(o.a_qs.is_nan() && o.a_prime_qs.is_nan() && o.loss_factor.is_nan());
            assert!(a.a_qs.is_finite() && a.a_prime_qs.is_finite());
        }
    }
}

/// OpenFAST's steady operating points of the NREL 5-MW from one of the CSV
/// files in `data/nrel5mw/` (each names its source and settings):
/// (wind [m/s], rotor speed [rpm], pitch [deg], thrust [N], torque [N m]).
fn openfast_points(text: &str) -> Vec<[f64; 5]> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3] * 1e3, v[4] * 1e3]
        })
        .collect()
}

/// Our steady C_P and C_T of the NREL 5-MW against OpenFAST's at its operating
/// points, both normalized alike (½ρπR²V³, ½ρπR²V², R = 63 m, V the hub-height
/// wind): (wind, C_P ours, C_P OpenFAST, C_T ours, C_T OpenFAST).
fn against_openfast(model: &Model, params: &SolveParams, text: &str) -> Vec<[f64; 5]> {
    let mut data = Data::new(model);
    let q_area = 0.5 * model.spec().air_density * model.rotor_area();
    openfast_points(text)
        .into_iter()
        .map(|[v, rpm, pitch, thrust, torque]| {
            let omega = rpm * PI / 30.0;
            let op = OperatingPoint::axial(v, omega, pitch.to_radians());
            let s = bem_solve(model, &mut data, &op, params).unwrap();
            let cp_of = torque * omega / (q_area * v * v * v);
            let ct_of = thrust / (q_area * v * v);
            [v, s.cp, cp_of, s.ct, ct_of]
        })
        .collect()
}

/// Issue 16's like-for-like target: with OpenFAST's settings (the published
/// 2.5° upwind precone and 5° tilt, azimuth-averaged; annular BEM with tip
/// loss, no hub loss, drag out of the induction as `AIDrag = TIDrag = False`;
/// steady cubic polars) C_P and C_T within 3 % of OpenFAST's steady operating
/// points below rated (6, 8, 10 m/s) and within 6 % above (14, 18 m/s, at
/// OpenFAST's rotor speed and pitch). Measured: C_P +1.3 … +2.4 %, C_T +1.0 …
/// +4.4 % (docs/validation.md has the table and the causes of what remains).
#[test]
fn nrel5mw_like_for_like_steady_bem_meets_openfasts_operating_points() {
    let model = builtin::nrel5mw_published(Interpolation::Smooth).unwrap();
    let params =
        SolveParams::tight(InductionLayout::Annular, true, false).with_drag_in_induction(false);
    let text = include_str!("../../../data/nrel5mw/openfast_operating_points.csv");
    let rows = against_openfast(&model, &params, text);
    assert_eq!(rows.len(), 5);
    for [v, cp, cp_of, ct, ct_of] in rows {
        let target = if v < 11.4 { 0.03 } else { 0.06 };
        let (dp, dt) = (cp / cp_of - 1.0, ct / ct_of - 1.0);
        eprintln!(
            "{v:4.1} m/s: C_P {cp:.4} / {cp_of:.4} ({:+.2} %), C_T {ct:.4} / {ct_of:.4} ({:+.2} %)",
            100.0 * dp,
            100.0 * dt
        );
        assert!(
            dp.abs() < target && dt.abs() < target,
            "{v} m/s: C_P {cp} against {cp_of}, C_T {ct} against {ct_of} (target {target})"
        );
    }
}

/// Leaving drag out of the induction changes nothing for a drag-free polar
/// (bit for bit: the same expressions with c_d = 0) and moves the solution
/// of a real one: it is a switch of the momentum balance, not of the loads.
#[test]
fn drag_in_induction_only_acts_through_the_drag() {
    let base = builtin::nrel5mw(Interpolation::Linear).unwrap();
    let op = op_tsr(&base, 8.0, 7.55, 0.0);
    let on = SolveParams::tight(InductionLayout::Annular, true, true);
    let off = on.with_drag_in_induction(false);
    let mut data = Data::new(&base);
    let real_on = bem_solve(&base, &mut data, &op, &on).unwrap();
    let real_off = bem_solve(&base, &mut data, &op, &off).unwrap();
    assert!(
        (real_on.thrust / real_off.thrust - 1.0).abs() > 1e-4,
        "{real_on:?} {real_off:?}"
    );
    // the same rotor with every polar's drag set to 0
    let mut b = RotorBuilder::new(*base.spec(), Interpolation::Linear);
    for p in builtin::nrel5mw_polars().unwrap() {
        let zero = vec![0.0; p.alpha().len()];
        let polar = Polar::new(
            p.name(),
            p.alpha().to_vec(),
            p.cl().to_vec(),
            zero,
            p.cm().to_vec(),
        );
        b = b.airfoil(polar.unwrap());
    }
    for sec in base.sections() {
        b = b.section(sec.spec());
    }
    let no_drag = b.build().unwrap();
    let mut data = Data::new(&no_drag);
    let a = bem_solve(&no_drag, &mut data, &op, &on).unwrap();
    let b = bem_solve(&no_drag, &mut data, &op, &off).unwrap();
    assert_eq!(a, b);
}
