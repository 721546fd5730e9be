//! Validation of the rotor: its Jacobian against central differences of the
//! whole rotor, the isotropic rotor's fixed-frame eigenvalues against the
//! rotating ones ± iΩ, MBC against Floquet, and the collective modes against
//! the single blade with the same induction.

use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::{OperatingPoint, Wake};
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};
use rotorsid_blade::Blade;
use rotorsid_integrate::{System, jacobian_central};
use rotorsid_mbc::{FloquetMbcParams, floquet_vs_mbc};
use rotorsid_rotor::{
    RotorModel, RotorParams, RotorSystem, Whirl, fixed_frame_matrix, linearize_rotor, rotor_modes,
};

fn nm80_at(wind: f64) -> (Blade, OperatingPoint) {
    let b = catalogue::nm80().unwrap();
    let s = b.schedule.at(&b.aero, wind).unwrap();
    let op = OperatingPoint::axial(wind, s.point.rotor_speed, s.point.pitch);
    (b, op)
}

fn params(wake: Wake, n_elements: usize) -> RotorParams {
    RotorParams {
        coupling: CouplingParams::reference(wake),
        structure: StructureParams {
            n_elements,
            ..StructureParams::REFERENCE
        },
        steady: SteadyParams::TIGHT,
        n_azimuths: 1,
    }
}

const OYE: Wake = Wake::DynamicInflow(DynamicInflowModel::Oye);

/// The assembled Jacobian (blocks of the single blades' Richardson
/// Jacobians, the inflow rows averaged) equals plain central differences of
/// the whole rotor derivative, with the shared inflow state. Central
/// differences at relative step 1e-6 carry a truncation error of order
/// h² |f‴| and a rounding error of order ε |f| / h: about 1e-6 of the
/// largest entry here (stiff torsion rows ~1e5 1/s² per rad).
#[test]
fn assembled_jacobian_equals_central_differences_of_the_rotor() {
    let (b, op) = nm80_at(10.0);
    let p = params(OYE, 2);
    let model = RotorModel::new(&b, op, p.coupling, p.structure).unwrap();
    let steady = model.steady_state(&p.steady).unwrap();
    let lin = linearize_rotor(&model, &steady).unwrap();
    let mut sys = RotorSystem::new(&model, &steady);
    let fd = jacobian_central(&mut sys, 0.0, &steady.x, 1e-6);
    let big = lin.a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = lin
        .a
        .iter()
        .zip(&fd)
        .fold(0.0f64, |m, (a, f)| m.max((a - f).abs()));
    assert!(worst < 1e-6 * big, "|A − A_fd| = {worst:e}, |A| = {big:e}");
    // the inflow rows do see every blade: ∂ẇ/∂q_k ≠ 0 for each k
    let ns = model.state_dim();
    let (nb, n) = (model.n_blades(), model.n_blade_dof());
    let w_row = 2 * nb * n;
    for k in 0..nb {
        let row = &lin.a[w_row * ns + k * n..w_row * ns + (k + 1) * n];
        assert!(
            row.iter().any(|v| v.abs() > 1e-6),
            "blade {k} does not drive the inflow"
        );
    }
}

/// The symmetric steady state is an equilibrium of the rotor: every rate
/// vanishes to the single blade's Newton tolerance (1e-6 N m on forces of
/// ~1e5 N m, so ~1e-9 in accelerations; inflow rates to the induction tolerance).
#[test]
fn the_symmetric_steady_state_is_an_equilibrium_of_the_rotor() {
    let (b, op) = nm80_at(13.0);
    let p = params(OYE, 3);
    let model = RotorModel::new(&b, op, p.coupling, p.structure).unwrap();
    let steady = model.steady_state(&p.steady).unwrap();
    let mut sys = RotorSystem::new(&model, &steady);
    let mut dx = vec![0.0; model.state_dim()];
    sys.derivative(0.0, &steady.x, &mut dx);
    let worst = dx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst < 1e-6, "max |ẋ| = {worst:e} at the steady state");
}

/// An isotropic rotor without periodic terms (frozen wake: the blades meet
/// only at the prescribed hub): each rotating-frame eigenvalue λ of the
/// blade appears in the fixed frame as the collective λ and the cyclic pair
/// λ − iΩ (BW) and λ + iΩ (FW), to solver precision, labelled by the
/// blade's family; the MBC average over azimuths is exact (periodicity at
/// round-off).
#[test]
fn isotropic_rotor_fixed_frame_eigenvalues_are_the_rotating_ones_plus_minus_i_omega() {
    let (b, op) = nm80_at(10.0);
    let mut p = params(Wake::Frozen, 3);
    p.n_azimuths = 4;
    let r = rotor_modes(&b, op, &p).unwrap();
    assert!(r.periodicity < 1e-10, "periodicity {:e}", r.periodicity);
    let omega = r.speed;
    for rm in r.rotating.iter().filter(|m| m.eigenvalue.1 > 0.0).take(5) {
        let (re, im) = rm.eigenvalue;
        let scale = (re * re + im * im).sqrt();
        let family = match rm.label.as_str() {
            "1st lag" => "1st edge".to_string(),
            "2nd lag" => "2nd edge".to_string(),
            l => l.to_string(),
        };
        for (whirl, shift) in [
            (Whirl::Collective, 0.0),
            (Whirl::Backward(1), -omega),
            (Whirl::Forward(1), omega),
        ] {
            let want = (re, im + shift);
            let m = r
                .modes
                .iter()
                .filter(|m| m.whirl == whirl)
                .min_by(|a, b| {
                    let d = |m: &rotorsid_rotor::RotorMode| {
                        (m.eigenvalue.0 - want.0).hypot(m.eigenvalue.1 - want.1.abs())
                    };
                    d(a).total_cmp(&d(b))
                })
                .unwrap();
            // a backward pair below Ω turns into a forward one of conjugate sign
            if want.1 < 0.0 {
                continue;
            }
            let err = (m.eigenvalue.0 - want.0).hypot(m.eigenvalue.1 - want.1);
            assert!(
                err < 1e-8 * scale,
                "{} {whirl:?}: λ = {:?}, want {want:?} (error {err:e})",
                rm.label,
                m.eigenvalue
            );
            assert_eq!(m.label, format!("{family} {}", whirl.tag()));
        }
    }
}

/// With a dynamic wake of uniform induction, the collective modes move the
/// rotor's inflow exactly as the single blade moves its own (its momentum
/// balance is that of B blades loaded alike): they equal the single blade's
/// modes with the same dynamic inflow. The cyclic modes leave the rotor's
/// mean loads unchanged, so they do not feel the inflow: they are the
/// frozen-wake single blade's eigenvalues ± iΩ.
#[test]
fn collective_modes_feel_the_shared_inflow_and_cyclic_modes_do_not() {
    let (b, op) = nm80_at(10.0);
    let p = params(OYE, 3);
    let r = rotor_modes(&b, op, &p).unwrap();
    let single = |wake| {
        let m = AeroelasticModel::reference(&b, op, wake).unwrap();
        let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
        linearize(&m, &st).unwrap().modes
    };
    let oscillatory = |modes: Vec<rotorsid_aeroelastic::linear::ExactMode>| {
        modes
            .into_iter()
            .filter(|m| m.eigenvalue.1 > 0.0)
            .collect::<Vec<_>>()
    };
    let (dynamic, frozen) = (oscillatory(single(OYE)), oscillatory(single(Wake::Frozen)));
    let near = |want: (f64, f64), whirl: Whirl| {
        r.modes
            .iter()
            .filter(|m| m.whirl == whirl)
            .map(|m| (m.eigenvalue.0 - want.0).hypot(m.eigenvalue.1 - want.1))
            .fold(f64::INFINITY, f64::min)
    };
    for k in 0..3 {
        let (d, f) = (&dynamic[k], &frozen[k]);
        assert_eq!(d.label, f.label);
        let scale = d.eigenvalue.0.hypot(d.eigenvalue.1);
        // the same frozen-induction blade, linearized twice: to solver precision
        let tol = 1e-7 * scale;
        assert!(
            near(d.eigenvalue, Whirl::Collective) < tol,
            "{} collective",
            d.label
        );
        let fw = (f.eigenvalue.0, f.eigenvalue.1 + r.speed);
        assert!(near(fw, Whirl::Forward(1)) < tol, "{} FW", f.label);
    }
    // and the inflow moves the 1st flap far more than the tolerance, so the
    // collective check tells the shared inflow from a frozen one
    let (d, f) = (dynamic[0].eigenvalue, frozen[0].eigenvalue);
    let shift = (d.0 - f.0).hypot(d.1 - f.1);
    let tol = 1e-7 * d.0.hypot(d.1);
    assert!(
        shift > 100.0 * tol,
        "inflow moves the 1st flap by only {shift:e} 1/s"
    );
}

/// For the isotropic rotor the fixed-frame system is time-invariant, so the
/// exact Floquet analysis of `A_NR(ψ)` has the multipliers `e^{λT}` of the
/// MBC eigenvalues λ. With the blades meeting only at the prescribed hub,
/// the collective, BW and FW modes of one family differ by exactly `±iΩ`, so
/// their multipliers coincide (`e^{±iΩT} = 1`): Floquet theory sees one
/// triple multiplier there, and it is MBC that separates the three modes.
/// The rotor's rotating-frame `A(ψ)` is checked to be azimuth-independent at
/// three azimuths (1e-9 of its largest entry, the linearization's
/// precision), and the Floquet side runs on it; RK4 at 72 × 40 steps per
/// revolution gives the multipliers of the modes below 3 Hz to 1e-6
/// (phase error ~ N (ω dt)⁵ / 120 with ω dt < 0.04).
#[test]
fn mbc_equals_floquet_for_the_isotropic_rotor() {
    let (b, op) = nm80_at(7.0);
    let p = params(Wake::Frozen, 1);
    let model = RotorModel::new(&b, op, p.coupling, p.structure).unwrap();
    let steady = model.steady_state(&p.steady).unwrap();
    let a0 = linearize_rotor(&model, &steady).unwrap();
    let big = a0.a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for psi in [0.7, 2.1, 4.0] {
        let ak = linearize_rotor(&model.at_azimuth(psi).unwrap(), &steady).unwrap();
        let d =
            ak.a.iter()
                .zip(&a0.a)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(d < 1e-9 * big, "A(ψ = {psi}) differs from A(0) by {d:e}");
    }
    let layout = model.state_layout();
    let n = model.n_blade_dof();
    let labels = rotorsid_mbc::LabelParams {
        q_dof_names: (0..n).map(|j| model.blades[0].layout.dof_name(j)).collect(),
        w_dof_names: vec![],
        fixed_groups: vec![],
        real_tolerance: 1e-9,
    };
    let fp = FloquetMbcParams {
        n_azimuths: 72,
        steps_per_sample: 40,
        floquet: rotorsid_floquet::FloquetParams {
            n_harmonics: 3,
            marginal_tolerance: 1e-9,
            keep_periodic_shapes: false,
        },
    };
    let cmp = floquet_vs_mbc(
        &layout,
        model.rotor_speed(),
        0.0,
        |_, a| a.copy_from_slice(&a0.a),
        &labels,
        &fp,
    )
    .unwrap();
    let period = std::f64::consts::TAU / model.rotor_speed();
    let multipliers = &cmp.floquet.multipliers;
    let mut checked = 0;
    for m in cmp
        .averaged
        .modes
        .iter()
        .filter(|m| m.mode.frequency_hz < 3.0)
    {
        let lt = m.mode.eigenvalue * period;
        let want =
            rotorsid_floquet::faer::c64::new(lt.re.exp() * lt.im.cos(), lt.re.exp() * lt.im.sin());
        let near: Vec<f64> = multipliers.iter().map(|z| (z - want).norm()).collect();
        let best = near.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-6,
            "{}: e^(λT) = {want:?} has no Floquet multiplier within {best:e}",
            m.label
        );
        // the family's collective, BW and FW share the multiplier (and conjugates)
        let same = near.iter().filter(|&&d| d < 1e-6).count();
        assert!(
            same >= 3,
            "{}: {same} multipliers at e^(λT), expected the triple",
            m.label
        );
        checked += 1;
    }
    assert!(checked >= 6, "only {checked} modes below 3 Hz compared");
    // the averaged matrix of the comparison is the rotor's own A_NR
    let anr = fixed_frame_matrix(&layout, &a0);
    let ns = model.state_dim();
    let d = (0..ns * ns)
        .map(|k| (anr[(k / ns, k % ns)] - cmp.averaged_matrix[(k / ns, k % ns)]).abs())
        .fold(0.0f64, f64::max);
    assert!(
        d < 1e-9 * big,
        "A_NR differs from the Floquet side's average by {d:e}"
    );
}

/// The parked NREL 5-MW rotor (structure alone, 0 rpm, rigid tower) against
/// the FAST column of Jonkman et al. 2009, Table 9-1
/// (data/nrel5mw/turbine_facts.md): the asymmetric blade modes couple only
/// weakly to the tower's yaw and pitch, so they are the blade's and must
/// agree within 3 % (the frequency tolerance; measured 0.2–2.3 %);
/// the collective flap modes push the
/// tower and drivetrain, which this rotor does not have: coupled with those
/// lower modes (0.32 Hz tower, 0.62 Hz drivetrain) they sit higher in FAST,
/// so ours must be below the published ones.
#[test]
fn parked_nrel5mw_rotor_against_the_published_full_system_frequencies() {
    let b = catalogue::nrel5mw().unwrap();
    let mut p = params(Wake::Frozen, 3);
    p.coupling.aerodynamics = false;
    let r = rotor_modes(&b, OperatingPoint::axial(0.0, 0.0, 0.0), &p).unwrap();
    let nearest = |f: f64| {
        r.modes
            .iter()
            .map(|m| m.frequency_hz)
            .min_by(|a, c| (a - f).abs().total_cmp(&(c - f).abs()))
            .unwrap()
    };
    // (mode, FAST [Hz]) of Table 9-1
    for (mode, fast) in [
        ("1st asymmetric flap, yaw", 0.6664),
        ("1st asymmetric flap, pitch", 0.6675),
        ("1st asymmetric edge, pitch", 1.0793),
        ("1st asymmetric edge, yaw", 1.0898),
        ("2nd asymmetric flap, yaw", 1.9337),
        ("2nd asymmetric flap, pitch", 1.9223),
    ] {
        let ours = nearest(fast);
        assert!(
            (ours / fast - 1.0).abs() < 0.03,
            "{mode}: {ours} Hz against FAST {fast} Hz"
        );
    }
    let coll = |family: &str| {
        r.modes
            .iter()
            .filter(|m| m.family == family)
            .map(|m| m.frequency_hz)
            .fold(f64::INFINITY, f64::min)
    };
    assert!(coll("1st flap") < 0.6993, "1st flap {}", coll("1st flap"));
    assert!(coll("2nd flap") < 2.0205, "2nd flap {}", coll("2nd flap"));
}
