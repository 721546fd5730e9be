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
            .with_damper(if damping { rng.random_range(0.0..2.0) } else { 0.0 });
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
            parent: if i == 0 { None } else { Some(format!("rod{}", i - 1)) },
            mass: m,
            com: Vector3::new(0.0, 0.0, -0.5 * l),
            inertia: Matrix3::from_diagonal(&Vector3::new(ir, ir, 1e-6 * ir)),
            joint: Joint::revolute(
                Vector3::y(),
                if i == 0 { Vector3::zeros() } else { Vector3::new(0.0, 0.0, -l) },
            ),
        });
        b.point(&format!("end{i}"), Some(&format!("rod{i}")), Vector3::new(0.0, 0.0, -l));
    }
    b.build().unwrap()
}

pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}
