//! The two forms of the equations against each other, forward against
//! inverse dynamics, and analytic derivatives against finite differences.

use nalgebra::Vector3;
use rand::Rng;
use rotorsid_multibody::*;

use crate::common::*;

/// Random states of random trees and chains on a yawing, tilted, coned,
/// pitched hub with gravity, springs, dampers and point loads: the
/// Hamiltonian `[q̇, ṗ]` equals the second-order `[q̇, q̈]` mapped through
/// `p = ∂T/∂q̇` (ṗ by the independent Newton–Euler route `d/dt (Sᵀ H)`).
/// Tolerance 1e-12 relative to the largest entry: both are exact recursive
/// algorithms, so only round-off (≈ n · 1e-16 · condition) separates them.
#[test]
fn hamiltonian_and_second_order_forms_agree_to_1e_12() {
    let mut rng = rng(1);
    let mut worst: f64 = 0.0;
    for trial in 0..60 {
        let n = 1 + trial % 12;
        let model = random_model(&mut rng, n, trial % 3 != 0, true);
        let mut data = Data::new(&model);
        let t = rng.random_range(0.0..10.0);
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let loads: Vec<(usize, Vector3<f64>, Vector3<f64>, LoadFrame)> = (0..n)
            .map(|k| {
                let frame = [LoadFrame::Inertial, LoadFrame::Hub, LoadFrame::Body][k % 3];
                (k, vec3(&mut rng, 5.0), vec3(&mut rng, 2.0), frame)
            })
            .collect();
        let torques: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let apply = |model: &Model, data: &mut Data| {
            for (k, f, m, frame) in &loads {
                add_point_load(model, data, *k, f, m, *frame);
            }
            data.generalized_force_mut().copy_from_slice(&torques);
        };

        // Second-order form.
        let mut x2 = q.clone();
        x2.extend_from_slice(&qd);
        let mut d2 = vec![0.0; 2 * n];
        kinematics_second_order(&model, &mut data, t, &x2);
        apply(&model, &mut data);
        second_order_rates(&model, &mut data, &mut d2);
        let p = data.p().to_vec();
        let mut pdot_ne = vec![0.0; n];
        momentum_rate(&model, &mut data, t, &q, &qd, &d2[n..], &mut pdot_ne);

        // Hamiltonian form at the mapped state.
        let mut xh = q.clone();
        xh.extend_from_slice(&p);
        let mut dh = vec![0.0; 2 * n];
        kinematics_hamiltonian(&model, &mut data, t, &xh);
        apply(&model, &mut data);
        hamiltonian_rates(&model, &mut data, &mut dh);

        let sv = max_abs(&qd);
        let sp = max_abs(&pdot_ne).max(max_abs(&dh[n..]));
        let e_v = max_diff(&dh[..n], &qd) / sv;
        let e_p = max_diff(&dh[n..], &pdot_ne) / sp;
        worst = worst.max(e_v).max(e_p);
        assert!(
            e_v < 1e-12 && e_p < 1e-12,
            "trial {trial} n={n}: q̇ rel {e_v:e}, ṗ rel {e_p:e}"
        );
    }
    eprintln!("hamiltonian vs second-order: worst relative difference {worst:e}");
}

/// The O(n) articulated-body forward dynamics of [`second_order_rates`]
/// against the mass-matrix route of [`second_order_rates_crba`] (RNEA bias,
/// CRBA mass matrix, Cholesky): random trees and chains on a yawing, tilted,
/// coned, pitched hub with gravity, springs, dampers, point loads and joint
/// torques, and the 15-DOF super-element blade (dummy bodies of mass
/// fraction 1e-6: the worst conditioning of the workspace). Tolerance 1e-12
/// relative to the largest q̈: two exact algorithms, round-off only. Also the
/// O(n) momenta of the second-order kinematics against `M q̇ + b`.
#[test]
fn articulated_body_and_mass_matrix_forward_dynamics_agree_to_1e_12() {
    let mut rng = rng(11);
    let mut worst: f64 = 0.0;
    let mut worst_p: f64 = 0.0;
    for trial in 0..80 {
        let n = 1 + trial % 15;
        let model = if trial == 79 {
            nm80_like_beam(3).0
        } else {
            random_model(&mut rng, n, trial % 3 != 0, true)
        };
        let n = model.n_dof();
        let mut data = Data::new(&model);
        let t = rng.random_range(0.0..10.0);
        let mut x: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        x.extend((0..n).map(|_| rng.random_range(-2.0..2.0)));
        let loads: Vec<(usize, Vector3<f64>, Vector3<f64>, LoadFrame)> = (0..model.points().len())
            .map(|k| {
                let frame = [LoadFrame::Inertial, LoadFrame::Hub, LoadFrame::Body][k % 3];
                (k, vec3(&mut rng, 5.0), vec3(&mut rng, 2.0), frame)
            })
            .collect();
        let torques: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let mut run = |crba: bool| {
            let mut d = vec![0.0; 2 * n];
            kinematics_second_order(&model, &mut data, t, &x);
            for (k, f, m, frame) in &loads {
                add_point_load(&model, &mut data, *k, f, m, *frame);
            }
            data.generalized_force_mut().copy_from_slice(&torques);
            if crba {
                second_order_rates_crba(&model, &mut data, &mut d);
            } else {
                second_order_rates(&model, &mut data, &mut d);
            }
            assert_eq!(data.mass_matrix_failure(), None);
            (d, data.p().to_vec())
        };
        let (d_aba, p) = run(false);
        let (d_crba, _) = run(true);
        assert_eq!(d_aba[..n], x[n..]);
        let e = max_diff(&d_aba[n..], &d_crba[n..]) / max_abs(&d_crba[n..]);
        worst = worst.max(e);
        assert!(e < 1e-12, "trial {trial} n={n}: q̈ rel {e:e}");
        // p = M q̇ + b from the mass matrix.
        update_mass_matrix(&model, &mut data);
        let (mm, b) = (data.mass_matrix(), data.hub_momentum());
        let p_mat: Vec<f64> = (0..n)
            .map(|i| b[i] + (0..n).map(|j| mm[i * n + j] * x[n + j]).sum::<f64>())
            .collect();
        let ep = max_diff(&p, &p_mat) / max_abs(&p_mat);
        worst_p = worst_p.max(ep);
        assert!(ep < 1e-12, "trial {trial} n={n}: p rel {ep:e}");
    }
    eprintln!("ABA vs CRBA: worst relative q̈ difference {worst:e}, p {worst_p:e}");
}

/// ∂T/∂q of the recursive formula `(V_λ × S)·H` against central differences
/// of the kinetic energy at fixed q̇ (springs, gravity, dampers and loads off,
/// so ṗ = ∂T/∂q). Step 1e-5 rad: truncation ~1e-10·T''' and round-off
/// ~1e-16·T/1e-5 ≈ 1e-11 relative; tolerance 1e-7 relative.
#[test]
fn dt_dq_matches_finite_differences_of_kinetic_energy() {
    let mut rng = rng(2);
    for trial in 0..20 {
        let n = 1 + trial % 8;
        let m0 = random_model(&mut rng, n, trial % 2 == 0, false);
        // strip springs and gravity
        let mut b = ModelBuilder::new(*m0.hub(), Vector3::zeros());
        for body in m0.bodies() {
            b.body(BodySpec {
                name: body.name.clone(),
                parent: body.parent.map(|p| m0.bodies()[p].name.clone()),
                mass: body.mass,
                com: body.com,
                inertia: body.inertia,
                joint: Joint::revolute(body.joint.axis, body.joint.position),
            });
        }
        let model = b.build().unwrap();
        let mut data = Data::new(&model);
        let t = rng.random_range(0.0..10.0);
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mut p = vec![0.0; n];
        momentum(&model, &mut data, t, &q, &qd, &mut p);
        let t0 = kinetic_energy(&data);
        let mut x = q.clone();
        x.extend_from_slice(&p);
        let mut dx = vec![0.0; 2 * n];
        hamiltonian_derivative(&model, &mut data, t, &x, &mut dx);
        let h = 1e-5;
        for k in 0..n {
            let mut qp = q.clone();
            qp[k] += h;
            kinematics(&model, &mut data, t, &qp, &qd);
            let tp = kinetic_energy(&data);
            qp[k] -= 2.0 * h;
            kinematics(&model, &mut data, t, &qp, &qd);
            let tm = kinetic_energy(&data);
            let fd = (tp - tm) / (2.0 * h);
            let err = (fd - dx[n + k]).abs() / t0.max(1.0);
            assert!(
                err < 1e-7,
                "trial {trial} dof {k}: fd {fd} vs {}",
                dx[n + k]
            );
        }
    }
}

/// Inverse dynamics returns the generalized force that forward dynamics was
/// given (round-off tolerance 1e-11 relative to the largest torque).
#[test]
fn forward_and_inverse_dynamics_are_inverse() {
    let mut rng = rng(3);
    for trial in 0..40 {
        let n = 1 + trial % 10;
        let model = random_model(&mut rng, n, trial % 2 == 0, true);
        let mut data = Data::new(&model);
        let t = rng.random_range(0.0..10.0);
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let tau: Vec<f64> = (0..n).map(|_| rng.random_range(-10.0..10.0)).collect();
        let mut x = q.clone();
        x.extend_from_slice(&qd);
        let mut dx = vec![0.0; 2 * n];
        kinematics_second_order(&model, &mut data, t, &x);
        data.generalized_force_mut().copy_from_slice(&tau);
        second_order_rates(&model, &mut data, &mut dx);
        let mut tau_back = vec![0.0; n];
        inverse_dynamics(&model, &mut data, t, &q, &qd, &dx[n..], &mut tau_back);
        let err = max_diff(&tau, &tau_back) / max_abs(&tau).max(max_abs(&dx[n..]));
        assert!(err < 1e-11, "trial {trial}: {err:e}");
    }
}

/// Point Jacobians against central differences of the point positions
/// (step 1e-6 rad, truncation ~1e-12 m, tolerance 1e-8 m), the point
/// velocity against `J q̇ + Ω × x`, and the generalized forces of point
/// loads against `Jᵀ F`.
#[test]
fn point_jacobians_match_finite_differences() {
    let mut rng = rng(4);
    for trial in 0..20 {
        let n = 1 + trial % 8;
        let model = random_model(&mut rng, n, trial % 2 == 1, false);
        let mut data = Data::new(&model);
        let t = rng.random_range(0.0..10.0);
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let mut jl = vec![0.0; 3 * n];
        let mut ja = vec![0.0; 3 * n];
        for k in 0..model.points().len() {
            kinematics(&model, &mut data, t, &q, &qd);
            point_jacobian(&model, &data, k, &mut jl, &mut ja);
            let x0 = *data.point_position(k);
            let v0 = *data.point_velocity(k);
            // velocity identity
            let mut v = data.hub_angular_velocity().cross(&x0);
            for j in 0..n {
                for r in 0..3 {
                    v[r] += jl[r * n + j] * qd[j];
                }
            }
            assert!((v - v0).norm() < 1e-12 * v0.norm().max(1.0));
            // generalized force of a load = Jᵀ F + Jωᵀ M
            let f = vec3(&mut rng, 3.0);
            let mo = vec3(&mut rng, 3.0);
            add_point_load(&model, &mut data, k, &f, &mo, LoadFrame::Inertial);
            let mut qf = vec![0.0; n];
            generalized_load_forces(&model, &mut data, &mut qf);
            for j in 0..n {
                let mut e = 0.0;
                for r in 0..3 {
                    e += jl[r * n + j] * f[r] + ja[r * n + j] * mo[r];
                }
                assert!((e - qf[j]).abs() < 1e-12 * (1.0 + e.abs()));
            }
            let h = 1e-6;
            for j in 0..n {
                let mut qp = q.clone();
                qp[j] += h;
                update_configuration(&model, &mut data, t, &qp);
                let xp = *data.point_position(k);
                qp[j] -= 2.0 * h;
                update_configuration(&model, &mut data, t, &qp);
                let xm = *data.point_position(k);
                let fd = (xp - xm) / (2.0 * h);
                for r in 0..3 {
                    assert!(
                        (fd[r] - jl[r * n + j]).abs() < 1e-8,
                        "trial {trial} point {k} dof {j}"
                    );
                }
            }
        }
    }
}
