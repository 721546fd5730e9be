//! Tests of the multi-blade transformation: dense cross-checks, isotropic rotors (exact ±Ω), Floquet against MBC, records, errors.

use faer::{Mat, MatRef, c64};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Channel, Experiments, Record};
use rotorsid_floquet::{
    FloquetParams, PeriodicLinearSystem, discretize_periodic, floquet_analysis, multiplier_distance,
};
use rotorsid_ident::{Group, IdentParams, identify, matrix_exp};
use std::f64::consts::TAU;

use crate::*;

fn max_abs_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    m
}

fn max_abs(a: MatRef<'_, f64>) -> f64 {
    max_abs_diff(a, Mat::<f64>::zeros(a.nrows(), a.ncols()).as_ref())
}

fn random_mat(rng: &mut ChaCha8Rng, r: usize, c: usize) -> Mat<f64> {
    Mat::from_fn(r, c, |_, _| rng.random_range(-1.0..1.0))
}

/// A partition of `n` entries with `n_dofs` DOFs on each of `nb` blades at
/// shuffled indices (so that nothing relies on a blade-major layout).
fn shuffled_partition(rng: &mut ChaCha8Rng, n: usize, nb: usize, n_dofs: usize) -> BladePartition {
    let mut idx: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = rng.random_range(0..=i);
        idx.swap(i, j);
    }
    let lists: Vec<Vec<usize>> = (0..nb)
        .map(|b| (0..n_dofs).map(|j| idx[b * n_dofs + j]).collect())
        .collect();
    BladePartition::new(n, &lists).unwrap()
}

/// The fast kernel against the dense formula `T⁻¹ (A T − Ṫ)` for B = 3, 4, 5,
/// shuffled layouts with fixed and blade entries in `q` and `w`, and
/// `Ω̇ ≠ 0`; also `T T⁻¹ = I` and `Ṫ` against a central difference of `T(t)`.
#[test]
fn fast_transform_equals_dense_formula_for_b_3_4_5() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for nb in [3usize, 4, 5] {
        let q = shuffled_partition(&mut rng, 2 + 2 * nb, nb, 2);
        let w = shuffled_partition(&mut rng, 1 + nb, nb, 1);
        let layout = StateLayout::new(q, w).unwrap();
        let n = layout.n_states();
        let a = random_mat(&mut rng, n, n);
        let motion = RotorMotion {
            azimuth: 0.83,
            speed: 1.3,
            acceleration: 0.4,
        };
        let tr = transformation(&layout, &motion);
        let ident = &tr.t * &tr.t_inv;
        let id_err = max_abs_diff(ident.as_ref(), Mat::<f64>::identity(n, n).as_ref());
        assert!(id_err < 1e-14, "B = {nb}: T T^-1 - I = {id_err:e}");
        // Ṫ by a central difference along ψ(t) = ψ0 + Ω t + Ω̇ t²/2, Ω(t) = Ω + Ω̇ t.
        let h = 1e-5;
        let at = |t: f64| {
            transformation(
                &layout,
                &RotorMotion {
                    azimuth: motion.azimuth + motion.speed * t + 0.5 * motion.acceleration * t * t,
                    speed: motion.speed + motion.acceleration * t,
                    acceleration: motion.acceleration,
                },
            )
            .t
        };
        let fd = (at(h) - at(-h)) * faer::Scale(1.0 / (2.0 * h));
        let fd_err = max_abs_diff(fd.as_ref(), tr.t_dot.as_ref());
        // Central difference: error ~ h² |T'''| ≈ 1e-10, round-off ~ 1e-16 / h = 1e-11.
        assert!(
            fd_err < 1e-8,
            "B = {nb}: Tdot vs finite difference {fd_err:e}"
        );
        let dense = &tr.t_inv * (&a * &tr.t - &tr.t_dot);
        let mut work = MbcWork::new(&layout);
        mbc_state_matrix(&layout, &mut work, &motion, a.as_ref());
        let err = max_abs_diff(work.result(), dense.as_ref());
        assert!(err < 1e-13, "B = {nb}: fast vs dense A_NR {err:e}");

        // B, C, D against the dense formulas.
        let pu = shuffled_partition(&mut rng, 1 + nb, nb, 1);
        let py = shuffled_partition(&mut rng, 2 + 2 * nb, nb, 2);
        let (nu, ny) = (pu.len(), py.len());
        let sys = LinearSystem {
            a: a.clone(),
            b: Some(random_mat(&mut rng, n, nu)),
            c: Some(random_mat(&mut rng, ny, n)),
            d: Some(random_mat(&mut rng, ny, nu)),
        };
        let t1 = |p: &BladePartition| {
            let l = StateLayout::new(BladePartition::blade_major(0, nb, 0).unwrap(), p.clone())
                .unwrap();
            transformation(&l, &motion)
        };
        let (tu, ty) = (t1(&pu), t1(&py));
        let sl = SystemLayout {
            states: layout.clone(),
            inputs: Some(pu),
            outputs: Some(py),
        };
        let out = mbc_system(&sl, &motion, &sys).unwrap();
        assert!(max_abs_diff(out.a.as_ref(), dense.as_ref()) < 1e-13);
        let b_dense = &tr.t_inv * sys.b.as_ref().unwrap() * &tu.t;
        let c_dense = &ty.t_inv * sys.c.as_ref().unwrap() * &tr.t;
        let d_dense = &ty.t_inv * sys.d.as_ref().unwrap() * &tu.t;
        assert!(max_abs_diff(out.b.unwrap().as_ref(), b_dense.as_ref()) < 1e-13);
        assert!(max_abs_diff(out.c.unwrap().as_ref(), c_dense.as_ref()) < 1e-13);
        assert!(max_abs_diff(out.d.unwrap().as_ref(), d_dense.as_ref()) < 1e-13);
    }
}

/// An isotropic rotor: `B` identical blades with `p` coupled DOFs each, a
/// fixed-frame hub `(x, y)` whirling on a stiffness, coupled to the blades'
/// first DOF through `cos ψ_b`, `sin ψ_b` (the projection of the hub motion on
/// a blade's direction), one inflow state per blade and one collective
/// inflow state. `eps` adds a gravity-like 1P stiffness `ε cos ψ_b` to each
/// blade's first DOF (periodic in the fixed frame for `ε ≠ 0`).
#[derive(Clone)]
struct Rotor {
    nb: usize,
    p: usize,
    hub: bool,
    inflow: bool,
    k_blade: Vec<f64>,
    c_blade: Vec<f64>,
    k_hub: f64,
    c_hub: f64,
    kappa: f64,
    gamma: f64,
    eps: f64,
    speed: f64,
}

impl Rotor {
    fn new(nb: usize, hub: bool, inflow: bool, eps: f64) -> Self {
        // Two blade DOFs ("flap" ≈ 1.8 rad/s, "edge" ≈ 3.1 rad/s), weakly coupled.
        Rotor {
            nb,
            p: 2,
            hub,
            inflow,
            k_blade: vec![3.24, 0.3, 0.3, 9.61],
            c_blade: vec![0.06, 0.01, 0.01, 0.05],
            k_hub: 4.0,
            c_hub: 0.08,
            kappa: 0.3,
            gamma: 0.4,
            eps,
            speed: 0.9,
        }
    }

    fn n_fixed(&self) -> usize {
        if self.hub { 2 } else { 0 }
    }
    fn nq(&self) -> usize {
        self.n_fixed() + self.nb * self.p
    }
    fn nw(&self) -> usize {
        if self.inflow { 1 + self.nb } else { 0 }
    }
    fn layout(&self) -> StateLayout {
        let q = BladePartition::blade_major(self.n_fixed(), self.nb, self.p).unwrap();
        let w = BladePartition::blade_major(
            usize::from(self.inflow),
            self.nb,
            usize::from(self.inflow),
        )
        .unwrap();
        StateLayout::new(q, w).unwrap()
    }
    fn labels(&self) -> LabelParams {
        LabelParams {
            q_dof_names: vec!["1st flap".into(), "1st edge".into()],
            w_dof_names: if self.inflow {
                vec!["inflow".into()]
            } else {
                vec![]
            },
            fixed_groups: if self.hub {
                vec![Group {
                    name: "hub whirl".into(),
                    states: vec![0, 1],
                }]
            } else {
                vec![]
            },
            real_tolerance: 1e-9,
        }
    }
    /// Rotating-frame `A(ψ)`, row-major.
    fn fill(&self, psi: f64, a: &mut [f64]) {
        let (nq, nw) = (self.nq(), self.nw());
        let n = 2 * nq + nw;
        a.iter_mut().for_each(|v| *v = 0.0);
        let mut set = |i: usize, j: usize, v: f64| a[i * n + j] += v;
        for i in 0..nq {
            set(i, nq + i, 1.0);
        }
        let nf = self.n_fixed();
        let blade = |b: usize, j: usize| nf + b * self.p + j;
        for b in 0..self.nb {
            let psi_b = psi + TAU * b as f64 / self.nb as f64;
            let (s, c) = psi_b.sin_cos();
            for i in 0..self.p {
                for j in 0..self.p {
                    set(nq + blade(b, i), blade(b, j), -self.k_blade[i * self.p + j]);
                    set(
                        nq + blade(b, i),
                        nq + blade(b, j),
                        -self.c_blade[i * self.p + j],
                    );
                }
            }
            set(nq + blade(b, 0), blade(b, 0), -self.eps * c);
            if self.hub {
                set(nq + blade(b, 0), 0, self.gamma * c);
                set(nq + blade(b, 0), 1, self.gamma * s);
                set(nq, blade(b, 0), self.kappa * c);
                set(nq + 1, blade(b, 0), self.kappa * s);
            }
            if self.inflow {
                let wb = 2 * nq + 1 + b;
                set(wb, wb, -2.0);
                set(wb, nq + blade(b, 0), 0.5);
                set(nq + blade(b, 0), wb, -0.2);
                set(2 * nq, blade(b, 0), 0.3);
            }
        }
        if self.hub {
            for i in 0..2 {
                set(nq + i, i, -self.k_hub);
                set(nq + i, nq + i, -self.c_hub);
            }
        }
        if self.inflow {
            set(2 * nq, 2 * nq, -1.5);
        }
    }
    fn a_at(&self, psi: f64) -> Mat<f64> {
        let n = 2 * self.nq() + self.nw();
        let mut buf = vec![0.0; n * n];
        self.fill(psi, &mut buf);
        MatRef::from_row_major_slice(&buf, n, n).to_owned()
    }
    fn a_nr(&self, psi: f64) -> Mat<f64> {
        let layout = self.layout();
        let mut work = MbcWork::new(&layout);
        mbc_state_matrix(
            &layout,
            &mut work,
            &RotorMotion::steady(psi, self.speed),
            self.a_at(psi).as_ref(),
        );
        work.result().to_owned()
    }
}

fn eigenvalues(a: MatRef<'_, f64>) -> Vec<c64> {
    a.eigenvalues().unwrap()
}

/// The fixed-frame model of an isotropic rotor is time-invariant: `A_NR(ψ)`
/// is the same at every azimuth to round-off, with and without the hub and
/// inflow couplings, for B = 3 and 4.
#[test]
fn isotropic_rotor_has_time_invariant_fixed_frame_model() {
    for nb in [3, 4] {
        for (hub, inflow) in [(false, false), (true, false), (true, true)] {
            let r = Rotor::new(nb, hub, inflow, 0.0);
            let a0 = r.a_nr(0.0);
            let scale = max_abs(a0.as_ref());
            for k in 1..12 {
                let psi = 0.37 + TAU * k as f64 / 12.0;
                let d = max_abs_diff(r.a_nr(psi).as_ref(), a0.as_ref());
                assert!(
                    d < 1e-12 * scale,
                    "B={nb} hub={hub} inflow={inflow} psi={psi}: {d:e}"
                );
            }
        }
    }
}

/// Without fixed-frame coupling every rotating-frame eigenvalue `λ` of one
/// blade appears in the fixed frame as the collective `λ` and the cyclic
/// pair `λ ± iΩ` (B = 3), exactly; the `+Ω` member whirls forward, the `−Ω`
/// member backward (the analytic whirl direction), and the labels say so.
#[test]
fn uncoupled_blades_give_rotating_frequencies_plus_minus_omega_and_whirl_labels() {
    let r = Rotor::new(3, false, false, 0.0);
    let om = r.speed;
    // One blade alone: [q, q̇] of 2 DOFs.
    let blade = Mat::<f64>::from_fn(4, 4, |i, j| match (i, j) {
        (i, j) if i < 2 && j == i + 2 => 1.0,
        (i, j) if i >= 2 && j < 2 => -r.k_blade[(i - 2) * 2 + j],
        (i, j) if i >= 2 && j >= 2 => -r.c_blade[(i - 2) * 2 + j - 2],
        _ => 0.0,
    });
    let lr = eigenvalues(blade.as_ref());
    let mut expected = lr.clone();
    for l in &lr {
        expected.push(l + c64::new(0.0, om));
        expected.push(l - c64::new(0.0, om));
    }
    let a_nr = r.a_nr(1.1);
    let got = eigenvalues(a_nr.as_ref());
    let d = multiplier_distance(&got, &expected).max(multiplier_distance(&expected, &got));
    assert!(
        d < 1e-12,
        "fixed-frame eigenvalues vs rotating +- i Omega: {d:e}"
    );

    let modes = fixed_frame_modes(&r.layout(), a_nr.as_ref(), &r.labels()).unwrap();
    assert_eq!(modes.modes.len(), 6);
    for l in lr.iter().filter(|l| l.im > 0.0) {
        let flap = l.im < 2.5;
        let name = if flap { "1st flap" } else { "1st edge" };
        let find = |im: f64| {
            modes
                .modes
                .iter()
                .min_by(|a, b| {
                    (a.mode.eigenvalue.im - im)
                        .abs()
                        .total_cmp(&(b.mode.eigenvalue.im - im).abs())
                })
                .unwrap()
        };
        let (coll, fw, bw) = (find(l.im), find(l.im + om), find(l.im - om));
        assert!((fw.mode.eigenvalue - (l + c64::new(0.0, om))).norm() < 1e-12);
        assert!((bw.mode.eigenvalue - (l - c64::new(0.0, om))).norm() < 1e-12);
        assert_eq!(coll.whirl, Whirl::Collective);
        assert_eq!(coll.label, format!("{name} collective"));
        assert_eq!(fw.whirl, Whirl::Forward(1));
        assert_eq!(fw.label, format!("{name} FW"));
        assert_eq!(bw.whirl, Whirl::Backward(1));
        assert_eq!(bw.label, format!("{name} BW"));
        // A pure whirl: direction ±1 to round-off; a collective has none.
        assert!(
            (fw.whirl_direction - 1.0).abs() < 1e-12,
            "{}",
            fw.whirl_direction
        );
        assert!(
            (bw.whirl_direction + 1.0).abs() < 1e-12,
            "{}",
            bw.whirl_direction
        );
        assert!(coll.whirl_direction.abs() < 1e-12);
        let total: f64 = fw.participation.iter().map(|p| p.share).sum();
        assert!((total - 1.0).abs() < 1e-12);
    }
}

fn floquet_params(n_azimuths: usize, steps: usize) -> FloquetMbcParams {
    FloquetMbcParams {
        n_azimuths,
        steps_per_sample: steps,
        floquet: FloquetParams {
            n_harmonics: 3,
            marginal_tolerance: 1e-9,
            keep_periodic_shapes: false,
        },
    }
}

/// `A(ψ)` of the rotating frame as a periodic system in time.
struct RotatingFrame(Rotor);
impl PeriodicLinearSystem for RotatingFrame {
    fn dim(&self) -> usize {
        2 * self.0.nq() + self.0.nw()
    }
    fn period(&self) -> f64 {
        TAU / self.0.speed
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        self.0.fill(self.0.speed * t, a);
    }
}

/// Isotropic rotor with hub and inflow: the Floquet principal exponents of
/// the fixed-frame system equal the MBC eigenvalues, and the rotating-frame
/// Floquet multipliers equal `e^{λT}` of the MBC eigenvalues (`T(ψ)` is
/// periodic, `A_NR` constant): both differences are the RK4 error of the
/// fundamental matrix, shrinking ~16× per step halving.
#[test]
fn isotropic_rotor_mbc_equals_floquet() {
    let r = Rotor::new(3, true, true, 0.0);
    let layout = r.layout();
    let period = TAU / r.speed;
    let exact: Vec<c64> = eigenvalues(r.a_nr(0.0).as_ref())
        .iter()
        .map(|l| (l * period).exp())
        .collect();
    let (mut fixed, mut rotating) = (Vec::new(), Vec::new());
    for steps in [8, 16] {
        let cmp = floquet_vs_mbc(
            &layout,
            r.speed,
            0.0,
            |psi, a| r.fill(psi, a),
            &r.labels(),
            &floquet_params(36, steps),
        )
        .unwrap();
        assert!(cmp.differences.len() == cmp.averaged.modes.len());
        for d in &cmp.differences {
            assert!(d.mac > 1.0 - 1e-6, "{}: MAC {}", d.label, d.mac);
        }
        fixed.push(
            cmp.differences
                .iter()
                .map(|d| d.relative_eigenvalue_difference)
                .fold(0.0, f64::max),
        );
        let mut rot = RotatingFrame(r.clone());
        let a_k = discretize_periodic(&mut rot, 36, steps).unwrap();
        let fl_rot =
            floquet_analysis(&a_k, period / 36.0, &floquet_params(36, steps).floquet).unwrap();
        rotating.push(multiplier_distance(&fl_rot.multipliers, &exact));
    }
    eprintln!(
        "fixed-frame Floquet vs MBC {fixed:?}, rotating-frame multipliers vs exp(lambda T) {rotating:?}"
    );
    for (what, d) in [("fixed", &fixed), ("rotating", &rotating)] {
        let ratio = d[0] / d[1];
        assert!(d[1] < 1e-6, "{what}: {:e}", d[1]);
        assert!(
            (12.0..20.0).contains(&ratio),
            "{what}: RK4 ratio {ratio} ({d:?})"
        );
    }
}

/// A gravity-like 1P stiffness `ε cos ψ_b` makes the fixed-frame system
/// periodic: the averaged MBC modes then differ from the exact Floquet ones,
/// and the difference vanishes as `ε²` (averaging keeps the first-order
/// effect exactly; the periodic part acts at second order).
#[test]
fn periodic_rotor_averaged_mbc_converges_to_floquet_as_eps_squared() {
    let mut worst = Vec::new();
    for eps in [0.4, 0.2, 0.1] {
        let r = Rotor::new(3, true, false, eps);
        let cmp = floquet_vs_mbc(
            &r.layout(),
            r.speed,
            0.0,
            |psi, a| r.fill(psi, a),
            &r.labels(),
            &floquet_params(36, 16),
        )
        .unwrap();
        let w = cmp
            .differences
            .iter()
            .map(|d| d.relative_eigenvalue_difference)
            .fold(0.0, f64::max);
        eprintln!("eps = {eps}: worst relative eigenvalue difference MBC vs Floquet {w:e}");
        for d in &cmp.differences {
            eprintln!(
                "  {:<22} f_MBC {:.6} Hz  f_Floquet {:.6} Hz  zeta {:.5} vs {:.5}  MAC {:.4}",
                d.label,
                d.mbc_frequency_hz,
                d.floquet_frequency_hz,
                d.mbc_damping_ratio,
                d.floquet_damping_ratio,
                d.mac
            );
        }
        // The average is no longer exact: the fixed-frame model is periodic.
        let lins: Vec<AzimuthLinearization> = (0..36)
            .map(|k| {
                let psi = TAU * k as f64 / 36.0;
                AzimuthLinearization {
                    motion: RotorMotion::steady(psi, r.speed),
                    system: LinearSystem {
                        a: r.a_at(psi),
                        b: None,
                        c: None,
                        d: None,
                    },
                }
            })
            .collect();
        let layout = SystemLayout {
            states: r.layout(),
            inputs: None,
            outputs: None,
        };
        let avg = average_mbc(&layout, &lins).unwrap();
        assert!(max_abs_diff(avg.system.a.as_ref(), cmp.averaged_matrix.as_ref()) < 1e-14);
        assert!(
            avg.periodicity > 0.1 * eps / 10.0,
            "periodicity {}",
            avg.periodicity
        );
        worst.push(w);
    }
    for k in 0..2 {
        let ratio = worst[k] / worst[k + 1];
        assert!(
            (3.0..5.0).contains(&ratio),
            "halving eps: ratio {ratio} ({worst:?})"
        );
    }
}

/// A rotor record: the exact free response of the isotropic rotor with hub,
/// `x(t) = T(ψ(t)) e^{A_NR t} z_0`, as blade and hub channels. The MBC record
/// recovers `z` and `ż` (rate groups), the inverse recovers the blade
/// channels, and a time-invariant identification of the MBC channels gives
/// the MBC eigenvalues.
#[test]
fn record_transform_recovers_mbc_states_inverts_exactly_and_identifies() {
    let r = Rotor::new(3, true, false, 0.0);
    let layout = r.layout();
    let n = layout.n_states();
    let a_nr = r.a_nr(0.0);
    let dt = 0.05;
    let a_d = matrix_exp((&a_nr * faer::Scale(dt)).as_ref());
    let n_samples = 1200;
    let psi0 = 0.3;
    let mut z = Mat::<f64>::from_fn(n, 1, |i, _| ((i * 7 + 3) % 5) as f64 * 0.1 - 0.2);
    let mut zs = Vec::with_capacity(n_samples * n);
    let mut xs = Vec::with_capacity(n_samples * (n + 2));
    for k in 0..n_samples {
        let psi = psi0 + r.speed * k as f64 * dt;
        let t = transformation(&layout, &RotorMotion::steady(psi, r.speed)).t;
        let x = &t * &z;
        xs.extend((0..n).map(|i| x[(i, 0)]));
        xs.push(psi);
        xs.push(r.speed);
        zs.extend((0..n).map(|i| z[(i, 0)]));
        z = &a_d * &z;
    }
    let names = ["x", "y", "f1", "e1", "f2", "e2", "f3", "e3"];
    let mut channels: Vec<Channel> = names.iter().map(|s| Channel::new(*s, "m")).collect();
    channels.extend(names.iter().map(|s| Channel::new(format!("d{s}"), "m/s")));
    channels.push(Channel::new("azimuth", "rad"));
    channels.push(Channel::new("speed", "rad/s"));
    let rec = Record::from_sample_major(channels, dt, 0.0, xs).unwrap();
    let groups = [
        BladeChannels::new("flap", &["f1", "f2", "f3"]),
        BladeChannels::new("edge", &["e1", "e2", "e3"]),
        BladeChannels::rate_of("dflap", &["df1", "df2", "df3"], "flap"),
        BladeChannels::rate_of("dedge", &["de1", "de2", "de3"], "edge"),
    ];
    let az = RecordAzimuth::Channels {
        azimuth: "azimuth".into(),
        speed: Some("speed".into()),
    };
    let mbc = mbc_record(&rec, &groups, &az).unwrap();
    // The MBC channel of each state of the layout (slot m of DOF j at q.index(m, j)).
    let q = layout.q();
    let mut zorder = vec!["x".to_string(), "y".to_string()];
    zorder.resize(q.len(), String::new());
    for (dof, g) in groups[..2].iter().enumerate() {
        for (m, name) in g.mbc_names().into_iter().enumerate() {
            zorder[q.index(m, dof)] = name;
        }
    }
    let mut order = zorder.clone();
    order.extend(zorder.iter().map(|s| format!("d{s}")));
    let state_names: Vec<&str> = order.iter().map(|s| s.as_str()).collect();
    let sel = mbc.select(&state_names).unwrap();
    let mut err = 0.0f64;
    for k in 0..n_samples {
        for i in 0..n {
            err = err.max((sel.sample(k)[i] - zs[k * n + i]).abs());
        }
    }
    assert!(
        err < 1e-12,
        "MBC record vs exact multi-blade states: {err:e}"
    );

    let back = blade_record(&mbc, &groups, &az).unwrap();
    let mut err = 0.0f64;
    for c in rec.channels() {
        let (a, b) = (
            rec.channel(&c.name).unwrap(),
            back.channel(&c.name).unwrap(),
        );
        for (x, y) in a.iter().zip(b.iter()) {
            err = err.max((x - y).abs());
        }
    }
    assert!(err < 1e-12, "inverse MBC record vs blade record: {err:e}");

    let model = identify(
        &Experiments::new(vec![sel]).unwrap(),
        &state_names,
        &IdentParams::standard(1e10),
    )
    .unwrap();
    let got: Vec<c64> = model.continuous.eigenvalues.clone();
    let exact = eigenvalues(a_nr.as_ref());
    let d = multiplier_distance(&got, &exact).max(multiplier_distance(&exact, &got));
    assert!(
        d < 1e-7,
        "identified vs exact fixed-frame eigenvalues: {d:e}"
    );
}

/// A pure forward whirl seen by the blades, `q_b = cos(ψ_b − ωt)`, is
/// `z_c = cos ωt`, `z_s = sin ωt`, `z_0 = 0` exactly (constant speed).
#[test]
fn record_of_a_forward_whirl_pattern_has_exact_cos_sin_channels() {
    let (om, w, dt) = (1.2, 0.7, 0.01);
    let mut vals = Vec::new();
    for k in 0..500 {
        let t = k as f64 * dt;
        for b in 0..3 {
            let psi_b = 0.4 + om * t + TAU * b as f64 / 3.0;
            vals.push((psi_b - w * t).cos());
        }
    }
    let ch = ["q1", "q2", "q3"].map(Channel::unitless).to_vec();
    let rec = Record::from_sample_major(ch, dt, 0.0, vals).unwrap();
    let az = RecordAzimuth::Constant {
        azimuth0: 0.4,
        speed: om,
    };
    let out = mbc_record(&rec, &[BladeChannels::new("q", &["q1", "q2", "q3"])], &az).unwrap();
    let names: Vec<&str> = out.channels().iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["q_coll", "q_cos", "q_sin"]);
    for k in 0..500 {
        let t = k as f64 * dt;
        let s = out.sample(k);
        assert!(s[0].abs() < 1e-14);
        assert!((s[1] - (w * t).cos()).abs() < 1e-14);
        assert!((s[2] - (w * t).sin()).abs() < 1e-14);
    }
}

#[test]
fn bad_layouts_records_and_matrices_are_typed_errors() {
    assert!(matches!(
        BladePartition::new(4, &[vec![0], vec![1]]),
        Err(Error::TooFewBlades { n_blades: 2 })
    ));
    assert!(matches!(
        BladePartition::new(4, &[vec![0], vec![1], vec![2, 3]]),
        Err(Error::BladeDofCount {
            blade: 2,
            expected: 1,
            found: 2
        })
    ));
    assert!(matches!(
        BladePartition::new(3, &[vec![0], vec![1], vec![5]]),
        Err(Error::IndexOutOfRange {
            blade: 2,
            index: 5,
            len: 3
        })
    ));
    assert!(matches!(
        BladePartition::new(3, &[vec![0], vec![1], vec![1]]),
        Err(Error::RepeatedIndex { index: 1 })
    ));
    let r = Rotor::new(3, false, false, 0.0);
    let sl = SystemLayout {
        states: r.layout(),
        inputs: None,
        outputs: None,
    };
    let bad = LinearSystem {
        a: Mat::<f64>::zeros(5, 5),
        b: None,
        c: None,
        d: None,
    };
    let e = mbc_system(&sl, &RotorMotion::steady(0.0, 1.0), &bad).unwrap_err();
    assert_eq!(e.to_string(), "A is 5x5, expected 12x12");
    let mut nan = r.a_at(0.0);
    nan[(3, 4)] = f64::NAN;
    let e = mbc_system(
        &sl,
        &RotorMotion::steady(0.0, 1.0),
        &LinearSystem {
            a: nan.clone(),
            b: Some(Mat::<f64>::zeros(12, 1)),
            c: None,
            d: None,
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "A",
                row: 3,
                col: 4
            }
        ),
        "{e}"
    );
    let e = mbc_system(
        &sl,
        &RotorMotion::steady(0.0, 1.0),
        &LinearSystem {
            a: r.a_at(0.0),
            b: Some(Mat::<f64>::zeros(12, 1)),
            c: None,
            d: None,
        },
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::MissingPartition { what: "inputs" }),
        "{e}"
    );
    assert!(matches!(
        average_mbc(&sl, &[]),
        Err(Error::NoLinearizations)
    ));

    let ch = ["q1", "q2", "q3", "dq1", "dq2", "dq3", "psi"]
        .map(Channel::unitless)
        .to_vec();
    let rec = Record::from_sample_major(ch, 0.1, 0.0, vec![0.0; 7 * 4]).unwrap();
    let az = RecordAzimuth::Channels {
        azimuth: "psi".into(),
        speed: None,
    };
    let e = mbc_record(&rec, &[BladeChannels::new("q", &["q1", "q2", "q4"])], &az).unwrap_err();
    assert!(e.to_string().contains("q4"), "{e}");
    let e = mbc_record(&rec, &[BladeChannels::new("q", &["q1", "q2"])], &az).unwrap_err();
    assert!(matches!(e, Error::TooFewBlades { n_blades: 2 }), "{e}");
    let groups = [
        BladeChannels::new("q", &["q1", "q2", "q3"]),
        BladeChannels::rate_of("dq", &["dq1", "dq2", "dq3"], "q"),
    ];
    let e = mbc_record(&rec, &groups, &az).unwrap_err();
    assert!(matches!(e, Error::MissingSpeed { .. }), "{e}");
    let groups = [
        BladeChannels::new("q", &["q1", "q2", "q3"]),
        BladeChannels::new("p", &["q1", "dq2", "dq3"]),
    ];
    let e = mbc_record(&rec, &groups, &az).unwrap_err();
    assert!(matches!(e, Error::ChannelTwice { .. }), "{e}");
    let labels = LabelParams {
        q_dof_names: vec!["flap".into()],
        ..r.labels()
    };
    let e = fixed_frame_modes(&r.layout(), r.a_nr(0.0).as_ref(), &labels).unwrap_err();
    assert!(
        matches!(
            e,
            Error::LabelCount {
                expected: 2,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
}

/// `record_shape_label` classifies shapes whose whirl is known from the
/// travelling-wave form (average.rs, "Whirl"): over `[z₀, z_c, z_s]` of a
/// group, `(0, 1, −i)` makes every blade `cos(ωt − ψ_b)`, a wave moving
/// with the rotation (forward), `(0, 1, i)` the backward one, `(1, 0, 0)`
/// the collective; a fixed-frame channel that dominates names the mode;
/// half a group is an error, not a guess.
#[test]
fn record_shape_label_names_the_whirl_of_known_shapes() {
    use rotorsid_ident::C64;
    let flap = BladeChannels::new("flap", &["f1", "f2", "f3"]);
    let channels: Vec<String> = ["flap_coll", "flap_cos", "flap_sin", "tower"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let z = |v: [(f64, f64); 4]| v.map(|(re, im)| C64::new(re, im)).to_vec();
    let label = |shape: Vec<C64>| {
        record_shape_label(&shape, &channels, std::slice::from_ref(&flap)).unwrap()
    };
    let fw = label(z([(0.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.01, 0.0)]));
    assert_eq!(
        (fw.label.as_str(), fw.whirl),
        ("flap FW", Whirl::Forward(1))
    );
    assert!(fw.whirl_direction > 0.99, "{fw:?}");
    let bw = label(z([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.01, 0.0)]));
    assert_eq!(
        (bw.label.as_str(), bw.whirl),
        ("flap BW", Whirl::Backward(1))
    );
    assert!(bw.whirl_direction < -0.99, "{bw:?}");
    let coll = label(z([(1.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.1, 0.0)]));
    assert_eq!(coll.label, "flap collective");
    let tower = label(z([(0.1, 0.0), (0.0, 0.0), (0.0, 0.0), (1.0, 0.0)]));
    assert_eq!(
        (tower.label.as_str(), tower.whirl),
        ("tower", Whirl::FixedFrame)
    );
    let part: Vec<String> = channels[..2].to_vec();
    let e = record_shape_label(&z([(1.0, 0.0); 4])[..2], &part, &[flap]).unwrap_err();
    assert!(
        matches!(&e, Error::MissingMbcChannel { channel, .. } if channel == "flap_sin"),
        "{e}"
    );
}
