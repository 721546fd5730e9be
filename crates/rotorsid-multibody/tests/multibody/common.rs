//! Shared model factories and helpers for the multibody tests.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_multibody::{BodySpec, Hub, Joint, Model, ModelBuilder};

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

pub fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.2 && n < 1.0 {
            return v / n;
        }
    }
}

pub fn vec3(rng: &mut ChaCha8Rng, s: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-s..s),
        rng.random_range(-s..s),
        rng.random_range(-s..s),
    )
}

/// A random valid inertia tensor (principal moments obeying the triangle inequality).
pub fn inertia(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let a: f64 = rng.random_range(0.05..0.5);
    let b: f64 = rng.random_range(0.05..0.5);
    let c = rng.random_range((a - b).abs() + 0.01..a + b);
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(unit(rng)), rng.random_range(0.0..3.0));
    let d = Matrix3::from_diagonal(&Vector3::new(a, b, c));
    let m = r.matrix() * d * r.matrix().transpose();
    (m + m.transpose()) * 0.5
}

/// A random tree (or chain) on a random hub, with springs, dampers and gravity.
pub fn random_model(rng: &mut ChaCha8Rng, n: usize, chain: bool, damping: bool) -> Model {
    let hub = Hub {
        speed: rng.random_range(-3.0..3.0),
        azimuth0: rng.random_range(0.0..6.0),
        tilt: rng.random_range(-0.2..0.2),
        cone: rng.random_range(-0.2..0.2),
        pitch: rng.random_range(-1.0..1.0),
        yaw0: rng.random_range(0.0..6.0),
        yaw_rate: rng.random_range(-0.5..0.5),
    };
    let mut b = ModelBuilder::new(hub, Vector3::new(0.0, 0.0, -9.81));
    for i in 0..n {
        let parent = if i == 0 {
            None
        } else if chain {
            Some(format!("b{}", i - 1))
        } else {
            let p = rng.random_range(0..i + 1);
            if p == i { None } else { Some(format!("b{p}")) }
        };
        let joint = Joint::revolute(unit(rng), vec3(rng, 1.0))
            .with_spring(rng.random_range(0.0..50.0), rng.random_range(-0.3..0.3))
            .with_damper(if damping {
                rng.random_range(0.0..2.0)
            } else {
                0.0
            });
        b.body(BodySpec {
            name: format!("b{i}"),
            parent,
            mass: rng.random_range(0.5..2.0),
            com: vec3(rng, 0.7),
            inertia: inertia(rng),
            joint,
        });
        b.point(&format!("p{i}"), Some(&format!("b{i}")), vec3(rng, 1.0));
    }
    b.build().unwrap()
}

/// Planar chain of uniform rods (length `l` [m], mass `m` [kg]) hanging in
/// gravity, hinges about the hub y axis; the hub does not turn.
pub fn rod_chain(n: usize, l: f64, m: f64, g: f64) -> Model {
    let mut b = ModelBuilder::new(Hub::spinning(0.0), Vector3::new(0.0, 0.0, -g));
    for i in 0..n {
        let ir = m * l * l / 12.0;
        b.body(BodySpec {
            name: format!("rod{i}"),
            parent: if i == 0 {
                None
            } else {
                Some(format!("rod{}", i - 1))
            },
            mass: m,
            com: Vector3::new(0.0, 0.0, -0.5 * l),
            inertia: Matrix3::from_diagonal(&Vector3::new(ir, ir, 1e-6 * ir)),
            joint: Joint::revolute(
                Vector3::y(),
                if i == 0 {
                    Vector3::zeros()
                } else {
                    Vector3::new(0.0, 0.0, -l)
                },
            ),
        });
        b.point(
            &format!("end{i}"),
            Some(&format!("rod{i}")),
            Vector3::new(0.0, 0.0, -l),
        );
    }
    b.build().unwrap()
}

pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

use rotorsid_multibody::superelement::{
    BeamLayout, SuperelementParams, superelement_beam, uniform_reference_blade, uniform_stations,
};
use rotorsid_multibody::{LinearizeParams, StateForm, linearize, modes};

/// Section inertia per unit length of the "thin" test beams [kg m]: small
/// enough that rotary inertia changes the bending frequencies by ~1e-5
/// (Euler–Bernoulli neglects it), non-zero so the torsion hinges have inertia.
pub const THIN_J: f64 = 1e-6;

/// A uniform beam of unit length, mass per length, EI (flap and edge) and GJ,
/// clamped at the hub centre (zero hub radius) of a hub turning at `speed`.
pub fn unit_beam(n_el: usize, speed: f64) -> (Model, BeamLayout) {
    let st = uniform_stations(0.0, 1.0, 1.0, 1.0, 1.0, 1.0, THIN_J, THIN_J);
    let params = SuperelementParams {
        root_radius: 0.0,
        tip_radius: 1.0,
        boundaries: None,
        n_elements: n_el,
        dummy_mass_fraction: 1e-6,
    };
    superelement_beam(Hub::spinning(speed), Vector3::zeros(), &st, &params, &[]).unwrap()
}

/// Natural frequencies [rad/s] of the flap, lag and torsion modes of a beam
/// model linearized at q = 0 (an equilibrium of the straight beam), sorted.
pub fn beam_frequencies(model: &Model, layout: &BeamLayout) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = model.n_dof();
    let mut data = rotorsid_multibody::Data::new(model);
    let x = vec![0.0; 2 * n];
    let a = linearize(
        model,
        &mut data,
        0.0,
        &x,
        &LinearizeParams::second_order(1e-3),
        |_, _| {},
    );
    // Flap and lag decouple at the straight equilibrium of a beam without
    // offsets (their Coriolis coupling is ∝ the equilibrium flap angle): check
    // that block vanishes, then take the modes of each block (degenerate
    // flap/lag pairs would mix in a joint solve). Torsion couples to flap
    // and lag only gyroscopically (∝ Ω j_z, the section polar inertia), which
    // moves the bending frequencies by O(j_z/m) ~ 1e-6: ignored.
    let groups = [&layout.flap, &layout.lag, &layout.torsion];
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let idx =
        |g: &[usize]| -> Vec<usize> { g.iter().copied().chain(g.iter().map(|i| i + n)).collect() };
    for (gi, g) in groups.iter().enumerate() {
        for (hi, h) in groups.iter().enumerate() {
            if gi == hi || gi == 2 || hi == 2 {
                continue;
            }
            for &r in &idx(g) {
                for &c in &idx(h) {
                    assert!(
                        a[r * 2 * n + c].abs() < 1e-9 * scale,
                        "coupling {gi}-{hi}: {}",
                        a[r * 2 * n + c]
                    );
                }
            }
        }
    }
    let freqs = |g: &[usize]| -> Vec<f64> {
        let ix = idx(g);
        let k = ix.len();
        let sub: Vec<f64> = ix
            .iter()
            .flat_map(|&r| ix.iter().map(move |&c| (r, c)))
            .map(|(r, c)| a[r * 2 * n + c])
            .collect();
        modes(&sub, k, k / 2)
            .unwrap()
            .iter()
            .map(|m| 2.0 * std::f64::consts::PI * m.frequency_hz)
            .collect()
    };
    let (f, l, t) = (
        freqs(&layout.flap),
        freqs(&layout.lag),
        freqs(&layout.torsion),
    );
    (f, l, t)
}

/// A model plus its scratch as an `integrate::System` in either state form.
pub struct Sim<'a> {
    pub model: &'a Model,
    pub data: rotorsid_multibody::Data,
    pub form: StateForm,
}

impl<'a> Sim<'a> {
    pub fn new(model: &'a Model, form: StateForm) -> Self {
        Self {
            model,
            data: rotorsid_multibody::Data::new(model),
            form,
        }
    }
    /// The Jacobi integral at state `x` (in this form) [J].
    pub fn jacobi(&mut self, t: f64, x: &[f64]) -> f64 {
        match self.form {
            StateForm::Hamiltonian => {
                rotorsid_multibody::kinematics_hamiltonian(self.model, &mut self.data, t, x)
            }
            StateForm::SecondOrder => {
                rotorsid_multibody::kinematics_second_order(self.model, &mut self.data, t, x)
            }
        }
        rotorsid_multibody::jacobi_integral(self.model, &self.data)
    }
}

/// Fixed-step RK4 from `t = 0` over `n_steps` steps of `dt`, overwriting `x`
/// with the final state (no samples kept).
pub fn rk4_to_end<S: rotorsid_integrate::System>(
    sys: &mut S,
    x: &mut [f64],
    dt: f64,
    n_steps: usize,
) {
    let mut work = rotorsid_integrate::Rk4Work::new(x.len());
    let params = rotorsid_integrate::Rk4Params {
        dt,
        n_steps,
        observe_every: n_steps,
        bound: None,
    };
    rotorsid_integrate::rk4_integrate(sys, &mut work, &params, 0.0, x, |_, _, _, _| {}).unwrap();
}

impl rotorsid_integrate::System for Sim<'_> {
    fn dim(&self) -> usize {
        2 * self.model.n_dof()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        match self.form {
            StateForm::Hamiltonian => {
                rotorsid_multibody::hamiltonian_derivative(self.model, &mut self.data, t, x, dxdt)
            }
            StateForm::SecondOrder => {
                rotorsid_multibody::second_order_derivative(self.model, &mut self.data, t, x, dxdt)
            }
        }
    }
}

/// `[q, p]` from `[q, q̇]`.
pub fn to_hamiltonian(model: &Model, t: f64, x: &[f64]) -> Vec<f64> {
    let n = model.n_dof();
    let mut data = rotorsid_multibody::Data::new(model);
    let mut p = vec![0.0; n];
    rotorsid_multibody::momentum(model, &mut data, t, &x[..n], &x[n..], &mut p);
    let mut out = x[..n].to_vec();
    out.extend(p);
    out
}

/// A 15-DOF (3-element) uniform blade of NM80-like size and frequencies
/// (lowest flap ≈ 0.75 Hz, highest hinge mode ≈ 75 Hz) on a hub at 1.7 rad/s.
pub fn nm80_like_beam(n_el: usize) -> (Model, BeamLayout) {
    uniform_reference_blade(n_el).unwrap()
}
