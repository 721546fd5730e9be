//! The recursive algorithms: kinematics, composite-rigid-body mass matrix,
//! Hamilton's canonical equations, forward and inverse dynamics, loads,
//! point Jacobians and energies.

use nalgebra::{Matrix3, Vector3};

use crate::data::{Data, LoadFrame, Stage};
use crate::model::Model;
use crate::spatial::{ArticulatedInertia, Force, Inertia, Motion};

fn assert_len(what: &str, got: usize, want: usize) {
    assert_eq!(
        got, want,
        "multibody: {what} has length {got}, expected {want}"
    );
}

/// Stage 1a: position-level kinematics at `(t, q)`.
///
/// Fills body and point positions and orientations, joint axes, world-frame
/// inertias, composite inertias, the mass matrix `M(q)` (composite-rigid-body
/// algorithm) and its Cholesky factor, and the hub-induced momentum `b(q, t)`.
/// Clears the external loads and extra generalized forces.
pub fn update_configuration(model: &Model, data: &mut Data, t: f64, q: &[f64]) {
    configuration_without_factor(model, data, t, q, true);
    data.chol_ok = cholesky(&data.mass, &mut data.chol, model.n_dof());
    data.chol_valid = true;
}

/// [`update_configuration`] without the Cholesky factor and, unless
/// `with_mass`, without the mass matrix (the Hamiltonian path solves for q̇
/// by the articulated-body recursion instead).
fn configuration_without_factor(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    with_mass: bool,
) {
    let n = model.n_dof();
    assert_len("q", q.len(), n);
    assert_len("Data (made for another model)", data.n, n);
    let hub = &model.hub;
    data.t = t;
    // The yaw–tilt rotation and the root frame in the hub are constant
    // without yaw rate: computed once per hub.
    let (yt, root_in_hub) = match &data.hub_cache {
        Some((h, yt, rh)) if h == hub && hub.yaw_rate == 0.0 => (*yt, *rh),
        _ => {
            let c = (hub.yaw_tilt(t), hub.root_in_hub());
            data.hub_cache = Some((*hub, c.0, c.1));
            c
        }
    };
    data.hub_rot = hub.hub_rotation_from(&yt, t);
    data.root_rot = data.hub_rot * root_in_hub;
    let (w, wdot) = hub.rates_from(&yt);
    data.hub_twist = Motion {
        w,
        v: Vector3::zeros(),
    };
    data.hub_acc = Motion {
        w: wdot,
        v: Vector3::zeros(),
    };
    data.q.copy_from_slice(q);
    if data.ext_loaded {
        data.ext.iter_mut().for_each(|w| *w = Force::zero());
        data.ext_loaded = false;
    }
    // Every per-body slice re-sliced to n: the loop runs unchecked.
    let bodies = &model.bodies[..n];
    let axis_kind = &model.axis_kind[..n];
    let zero_position = &model.zero_position[..n];
    let zero_com = &model.zero_com[..n];
    let diagonal_inertia = &model.diagonal_inertia[..n];
    let rot = &mut data.rot[..n];
    let pos = &mut data.pos[..n];
    let axis = &mut data.axis[..n];
    let com = &mut data.com[..n];
    let inertia = &mut data.inertia[..n];
    let gen_force = &mut data.gen_force[..n];
    for (i, body) in bodies.iter().enumerate() {
        // the parent's frame by reference (parents precede their children)
        let (rot_done, rot_rest) = rot.split_at_mut(i);
        let (r_par, p_par) = match body.parent {
            Some(j) => (&rot_done[j], pos[j]),
            None => (&data.root_rot, Vector3::zeros()),
        };
        let j = &body.joint;
        let kind = axis_kind[i];
        let a_w = if kind < 3 {
            r_par.column(kind as usize).into_owned()
        } else {
            r_par * j.axis
        };
        // Constant zero offsets (coincident hinges, point-mass dummies) skip
        // their products: the same values.
        let p = if zero_position[i] {
            p_par
        } else {
            p_par + r_par * j.position
        };
        let r = rotate_about(r_par, kind, &j.axis, q[i]);
        let c = if zero_com[i] { p } else { p + r * body.com };
        let ic = if diagonal_inertia[i] {
            // Σ_k I_kk r_k r_kᵀ over the columns r_k of R (symmetric: 6 entries)
            let d = &body.inertia;
            let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
            let (d0, d1, d2) = (c0 * d[(0, 0)], c1 * d[(1, 1)], c2 * d[(2, 2)]);
            let e = |a: usize, b: usize| d0[a] * c0[b] + d1[a] * c1[b] + d2[a] * c2[b];
            let (xx, xy, xz, yy, yz, zz) = (e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2));
            Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
        } else {
            r * body.inertia * r.transpose()
        };
        rot_rest[0] = r;
        pos[i] = p;
        axis[i] = Motion {
            w: a_w,
            v: p.cross(&a_w),
        };
        com[i] = c;
        inertia[i] = Inertia::from_body(body.mass, &c, &ic);
        gen_force[i] = 0.0;
    }
    let np = model.points.len();
    for (x, pt) in data.point_pos[..np].iter_mut().zip(&model.points) {
        *x = match pt.body {
            Some(i) => pos[i] + rot[i] * pt.position,
            None => data.root_rot * pt.position,
        };
    }
    data.mass_valid = false;
    if with_mass {
        mass_matrix_crba(model, data);
    }
    data.chol_ok = None;
    data.chol_valid = false;
    data.stage = Stage::Configuration;
}

/// `r_par · Rot(axis, angle)`, with a short path for the coordinate axes
/// (`kind` 0, 1, 2: only two columns of `r_par` mix).
#[inline]
fn rotate_about(r_par: &Matrix3<f64>, kind: u8, axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = hinge_sin_cos(angle);
    let (a, b) = match kind {
        0 => (1, 2),
        1 => (2, 0),
        2 => (0, 1),
        _ => return r_par * axis_rotation(axis, angle),
    };
    // Rot about e_k maps e_a -> c e_a + s e_b, e_b -> −s e_a + c e_b (k, a, b cyclic).
    let ca = r_par.column(a).into_owned();
    let cb = r_par.column(b).into_owned();
    let (na, nb) = (ca * c + cb * s, cb * c - ca * s);
    let ck = r_par.column(3 - a - b).into_owned();
    match kind {
        0 => Matrix3::from_columns(&[ck, na, nb]),
        1 => Matrix3::from_columns(&[nb, ck, na]),
        _ => Matrix3::from_columns(&[na, nb, ck]),
    }
}

/// `(sin x, cos x)`: for the small hinge angles |x| ≤ 1/2 by their Taylor
/// series (to x¹³ and x¹⁴: truncation below 5e-17, so within an ulp or two of
/// `f64::sin_cos`, tested; a third of its cost), else by `f64::sin_cos`.
#[inline]
fn hinge_sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() <= 0.5) {
        return x.sin_cos();
    }
    let x2 = x * x;
    let s = x + x
        * x2
        * (-1.0 / 6.0
            + x2 * (1.0 / 120.0
                + x2 * (-1.0 / 5040.0
                    + x2 * (1.0 / 362_880.0
                        + x2 * (-1.0 / 39_916_800.0 + x2 * (1.0 / 6_227_020_800.0))))));
    let c = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0
                + x2 * (-1.0 / 720.0
                    + x2 * (1.0 / 40_320.0
                        + x2 * (-1.0 / 3_628_800.0
                            + x2 * (1.0 / 479_001_600.0 + x2 * (-1.0 / 87_178_291_200.0)))))));
    (s, c)
}

/// Rotation by `angle` about the unit `axis` (Rodrigues).
#[inline]
fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = hinge_sin_cos(angle);
    let (x, y, z) = (axis.x, axis.y, axis.z);
    let t = 1.0 - c;
    Matrix3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// Cholesky `M = L Lᵀ` into the lower triangle of `l` (row-major); the
/// diagonal of `l` holds `1/L_ii` (the solves multiply instead of divide).
fn cholesky(m: &[f64], l: &mut [f64], n: usize) -> Option<(usize, f64)> {
    for i in 0..n {
        let (done, rest) = l.split_at_mut(i * n);
        let row_i = &mut rest[..n];
        for j in 0..i {
            let row_j = &done[j * n..j * n + j];
            let dot: f64 = row_i[..j].iter().zip(row_j).map(|(a, b)| a * b).sum();
            row_i[j] = (m[i * n + j] - dot) * done[j * n + j];
        }
        let dot: f64 = row_i[..i].iter().map(|a| a * a).sum();
        let d = m[i * n + i] - dot;
        if !(d > 0.0) {
            return Some((i, d));
        }
        row_i[i] = 1.0 / d.sqrt();
    }
    None
}

/// Solve `L Lᵀ x = b` in place (factor from [`cholesky`]).
fn cholesky_solve(l: &[f64], x: &mut [f64], n: usize) {
    for i in 0..n {
        let row = &l[i * n..i * n + i];
        let dot: f64 = row.iter().zip(&x[..i]).map(|(a, b)| a * b).sum();
        x[i] = (x[i] - dot) * l[i * n + i];
    }
    for i in (0..n).rev() {
        let xi = x[i] * l[i * n + i];
        x[i] = xi;
        for k in 0..i {
            x[k] -= l[i * n + k] * xi;
        }
    }
}

/// Solve `M x = rhs` with the factor of the last configuration (formed
/// here if the configuration stage skipped it); NaN if it failed.
fn solve_mass(model: &Model, data: &mut Data, x: &mut [f64]) {
    if !data.mass_valid {
        mass_matrix_crba(model, data);
    }
    if !data.chol_valid {
        data.chol_ok = cholesky(&data.mass, &mut data.chol, data.n);
        data.chol_valid = true;
    }
    if data.chol_ok.is_some() {
        x.iter_mut().for_each(|v| *v = f64::NAN);
        return;
    }
    cholesky_solve(&data.chol, x, data.n);
}

/// Composite inertias `I^c_k`, the mass matrix `M_jk = S_j · I^c_k S_k`
/// (j an ancestor of k or k itself; composite-rigid-body algorithm) and the
/// hub momentum `b_k = S_k · (I^c_k V_0)`.
fn mass_matrix_crba(model: &Model, data: &mut Data) {
    let n = model.n_dof();
    // Composite inertias (children have larger indices than parents).
    data.composite.copy_from_slice(&data.inertia);
    for i in (0..n).rev() {
        if let Some(p) = model.bodies[i].parent {
            let ci = data.composite[i];
            data.composite[p] += ci;
        }
    }
    for k in 0..n {
        // I^c V_0 with V_0 = [ω_0; 0]: [io ω_0; −mc × ω_0]
        let ck = &data.composite[k];
        let w0 = &data.hub_twist.w;
        let s = &data.axis[k];
        data.b[k] = s.w.dot(&(ck.io * w0)) - s.v.dot(&ck.mc.cross(w0));
    }
    // Entries of bodies on different branches of a tree stay zero (never written).
    for k in 0..n {
        let f = data.composite[k].mul_motion(&data.axis[k]);
        data.mass[k * n + k] = data.axis[k].dot(&f);
        let mut j = model.bodies[k].parent;
        while let Some(jj) = j {
            let v = data.axis[jj].dot(&f);
            data.mass[jj * n + k] = v;
            data.mass[k * n + jj] = v;
            j = model.bodies[jj].parent;
        }
    }
    data.mass_valid = true;
}

/// Stage 1b: velocity-level kinematics from generalized velocities `qdot` [rad/s].
pub fn update_velocities(model: &Model, data: &mut Data, qdot: &[f64]) {
    let n = model.n_dof();
    assert_len("qdot", qdot.len(), n);
    data.assert_stage(Stage::Configuration);
    data.qdot.copy_from_slice(qdot);
    velocities_from_qdot(model, data);
    // p = M q̇ + b = ∂T/∂q̇: p_k = S_k · Σ_subtree(k) I_i V_i, in O(n).
    let bodies = &model.bodies[..n];
    let axis = &data.axis[..n];
    let sum = &mut data.sum_a[..n];
    let p = &mut data.p[..n];
    sum.copy_from_slice(&data.mom[..n]);
    for i in (0..n).rev() {
        if let Some(par) = bodies[i].parent {
            let h = sum[i];
            sum[par] += h;
        }
        p[i] = axis[i].dot(&sum[i]);
    }
}

/// Form the mass matrix `M(q)` and the hub momentum `b(q, t)` of the current
/// configuration if the kinematics skipped them ([`kinematics_second_order`]
/// and [`kinematics_hamiltonian`] do not need them), so that
/// [`Data::mass_matrix`] and [`Data::hub_momentum`] can be read.
pub fn update_mass_matrix(model: &Model, data: &mut Data) {
    data.assert_stage(Stage::Configuration);
    if !data.mass_valid {
        mass_matrix_crba(model, data);
    }
}

/// Stage 1b (Hamiltonian): velocities from generalized momenta `p`
/// [kg m²/s]: `q̇ = M⁻¹ (p − b)`, solved in O(n) by the articulated-body
/// recursion (no mass-matrix factor): with twists `V_i = V_λ(i) + S_i q̇_i`
/// from the hub twist `V_0`, `p_k = S_k · Σ_subtree(k) I_i V_i`.
pub fn update_velocities_from_momenta(model: &Model, data: &mut Data, p: &[f64]) {
    let n = model.n_dof();
    assert_len("p", p.len(), n);
    data.assert_stage(Stage::Configuration);
    data.p.copy_from_slice(p);
    articulated_velocities(model, data);
    momenta_and_point_velocities(model, data);
}

/// `q̇` from `p` by the articulated-body recursion (Featherstone's ABA with
/// the momenta in place of the joint forces and the hub twist in place of the
/// base acceleration; cf. Naudet, Lefeber et al. 2003). Backward sweep:
/// `U_i = I^A_i S_i`, `D_i = S_i·U_i`, `r_i = p_i − S_i·p^A_i`,
/// `I^A_λ += I^A_i − U_i U_iᵀ/D_i`, `p^A_λ += p^A_i + U_i r_i/D_i`; forward:
/// `q̇_i = (r_i − U_i·V_λ(i))/D_i`. A pivot `D_i ≤ 0` gives NaN and is reported
/// by [`Data::mass_matrix_failure`].
fn articulated_velocities(model: &Model, data: &mut Data) {
    let n = model.n_dof();
    for i in 0..n {
        data.art[i] = ArticulatedInertia::from_rigid(&data.inertia[i]);
        data.art_bias[i] = Force::zero();
    }
    let mut fail = None;
    for i in (0..n).rev() {
        let s = data.axis[i];
        let (art_lo, art_hi) = data.art.split_at_mut(i);
        let ia = &art_hi[0];
        let u = ia.mul_motion(&s);
        let d = s.dot(&u);
        if !(d > 0.0) && fail.is_none() {
            fail = Some((i, d));
        }
        let inv_d = 1.0 / d;
        let pa = data.art_bias[i];
        let r = data.p[i] - s.dot(&pa);
        data.aba_u[i] = u;
        data.aba_inv_d[i] = inv_d;
        data.aba_r[i] = r;
        if let Some(par) = model.bodies[i].parent {
            art_lo[par].add_minus_rank1(ia, &u, inv_d);
            let k = r * inv_d;
            data.art_bias[par] += Force {
                n: pa.n + u.n * k,
                f: pa.f + u.f * k,
            };
        }
    }
    data.chol_ok = fail;
    if fail.is_some() {
        data.qdot.iter_mut().for_each(|v| *v = f64::NAN);
        for i in 0..n {
            let vp = match model.bodies[i].parent {
                Some(j) => data.vel[j],
                None => data.hub_twist,
            };
            data.vel[i] = vp.add_scaled(&data.axis[i], f64::NAN);
        }
        return;
    }
    for i in 0..n {
        let vp = match model.bodies[i].parent {
            Some(j) => data.vel[j],
            None => data.hub_twist,
        };
        let qd = (data.aba_r[i] - vp.dot(&data.aba_u[i])) * data.aba_inv_d[i];
        data.qdot[i] = qd;
        data.vel[i] = vp.add_scaled(&data.axis[i], qd);
    }
}

fn velocities_from_qdot(model: &Model, data: &mut Data) {
    let n = model.n_dof();
    let axis = &data.axis[..n];
    let qdot = &data.qdot[..n];
    let vel = &mut data.vel[..n];
    for (i, body) in model.bodies[..n].iter().enumerate() {
        // the parent's twist by reference (parents precede their children)
        let (vel_done, vel_rest) = vel.split_at_mut(i);
        let vp = match body.parent {
            Some(j) => &vel_done[j],
            None => &data.hub_twist,
        };
        vel_rest[0] = vp.add_scaled(&axis[i], qdot[i]);
    }
    momenta_and_point_velocities(model, data);
}

/// Body momenta `I_i V_i` and point velocities from the twists.
fn momenta_and_point_velocities(model: &Model, data: &mut Data) {
    let n = model.n_dof();
    let vel = &data.vel[..n];
    for ((h, inn), v) in data.mom[..n].iter_mut().zip(&data.inertia[..n]).zip(vel) {
        *h = inn.mul_motion(v);
    }
    let np = model.points.len();
    let point_pos = &data.point_pos[..np];
    for ((pv, pt), x) in data.point_vel[..np]
        .iter_mut()
        .zip(&model.points)
        .zip(point_pos)
    {
        let v = match pt.body {
            Some(i) => &vel[i],
            None => &data.hub_twist,
        };
        *pv = v.point_velocity(x);
    }
    data.stage = Stage::Velocity;
}

/// Stage 1 of the Hamiltonian form: all kinematics at `(t, x)`, `x = [q, p]`
/// (q̇ by the O(n) articulated-body solve; the mass matrix, its factor and
/// the hub momentum are not formed: [`update_configuration`] does).
pub fn kinematics_hamiltonian(model: &Model, data: &mut Data, t: f64, x: &[f64]) {
    let n = model.n_dof();
    assert_len("x = [q, p]", x.len(), 2 * n);
    configuration_without_factor(model, data, t, &x[..n], false);
    update_velocities_from_momenta(model, data, &x[n..]);
}

/// Stage 1 of the second-order form: all kinematics at `(t, x)`, `x = [q, q̇]`,
/// and the momenta `p` (O(n)). The mass matrix, its factor and the hub
/// momentum are not formed ([`second_order_rates`] solves for q̈ by the
/// O(n) articulated-body algorithm): [`update_mass_matrix`] forms them.
pub fn kinematics_second_order(model: &Model, data: &mut Data, t: f64, x: &[f64]) {
    let n = model.n_dof();
    assert_len("x = [q, q̇]", x.len(), 2 * n);
    configuration_without_factor(model, data, t, &x[..n], false);
    update_velocities(model, data, &x[n..]);
}

/// Stage 1 for a configuration and velocity given separately.
pub fn kinematics(model: &Model, data: &mut Data, t: f64, q: &[f64], qdot: &[f64]) {
    update_configuration(model, data, t, q);
    update_velocities(model, data, qdot);
}

/// Stage 2: add a force [N] and a moment [N m] acting at point `point`,
/// with components in `frame`. Accumulated as a wrench on the carrying
/// body; mapped to generalized forces `Q = Jᵀ F` in stage 3. Loads on points
/// of the hub's root frame do no work on the chain and are ignored.
pub fn add_point_load(
    model: &Model,
    data: &mut Data,
    point: usize,
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
    frame: LoadFrame,
) {
    data.assert_stage(Stage::Configuration);
    let Some(i) = model.points[point].body else {
        return;
    };
    let r = match frame {
        LoadFrame::Inertial => Matrix3::identity(),
        LoadFrame::Hub => data.hub_rot,
        LoadFrame::Body => data.rot[i],
    };
    let f = r * force;
    let m = r * moment;
    data.ext[i] += Force::at_point(&data.point_pos[point], &f, &m);
    data.ext_loaded = true;
}

/// Stage 2: add a wrench to body `i` (force [N] at the inertial point `x` [m],
/// plus a moment [N m], inertial components).
pub fn add_body_load(
    data: &mut Data,
    i: usize,
    x: &Vector3<f64>,
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
) {
    data.assert_stage(Stage::Configuration);
    data.ext[i] += Force::at_point(x, force, moment);
    data.ext_loaded = true;
}

/// Generalized forces `Q = Σ Jᵀ F` [N m] of the loads accumulated so far
/// (stage 2), written into `out` (the extra generalized forces are not included).
pub fn generalized_load_forces(model: &Model, data: &mut Data, out: &mut [f64]) {
    let n = model.n_dof();
    assert_len("out", out.len(), n);
    data.sum_b.copy_from_slice(&data.ext);
    for i in (0..n).rev() {
        if let Some(p) = model.bodies[i].parent {
            let w = data.sum_b[i];
            data.sum_b[p] += w;
        }
        out[i] = data.axis[i].dot(&data.sum_b[i]);
    }
}

/// Stage 3 of the Hamiltonian form: `dxdt = [q̇, ṗ]` from the kinematics of
/// stage 1 and the loads of stage 2,
/// `ṗ_k = (V_λ(k) × S_k)·H_k + S_k·W_k − c_k (q_k − q0_k) − d_k q̇_k + Q_k`,
/// where `H_k` is the momentum and `W_k` the gravity plus external wrench of the
/// subtree of body k, `V_λ(k)` the twist of its parent.
pub fn hamiltonian_rates(model: &Model, data: &mut Data, dxdt: &mut [f64]) {
    let n = model.n_dof();
    assert_len("dxdt", dxdt.len(), 2 * n);
    data.assert_stage(Stage::Velocity);
    let g = model.gravity;
    let has_gravity = g != Vector3::zeros();
    // Without gravity and external loads the wrench terms vanish identically.
    let with_wrench = has_gravity || data.ext_loaded;
    for i in 0..n {
        data.sum_a[i] = data.mom[i];
        if with_wrench {
            let inn = &data.inertia[i];
            data.sum_b[i] = if has_gravity {
                Force {
                    n: inn.mc.cross(&g),
                    f: g * inn.m,
                } + data.ext[i]
            } else {
                data.ext[i]
            };
        }
    }
    let (qd, pd) = dxdt.split_at_mut(n);
    for i in (0..n).rev() {
        let body = &model.bodies[i];
        let vp = match body.parent {
            Some(p) => {
                let a = data.sum_a[i];
                data.sum_a[p] += a;
                if with_wrench {
                    let b = data.sum_b[i];
                    data.sum_b[p] += b;
                }
                data.vel[p]
            }
            None => data.hub_twist,
        };
        let s = &data.axis[i];
        let j = &body.joint;
        let mut rate = vp.cross_motion(s).dot(&data.sum_a[i]);
        if with_wrench {
            rate += s.dot(&data.sum_b[i]);
        }
        pd[i] = rate - j.stiffness * (data.q[i] - j.neutral) - j.damping * data.qdot[i]
            + data.gen_force[i];
        qd[i] = data.qdot[i];
    }
}

/// Bias of the recursive Newton–Euler algorithm at the current kinematics
/// with generalized accelerations `qddot` (zero if `None`): fills
/// `data.rhs[k] = S_k · Σ_subtree (I A + V ×* I V − W_gravity − W_ext)`.
fn rnea(model: &Model, data: &mut Data, qddot: Option<&[f64]>) {
    let n = model.n_dof();
    let g = model.gravity;
    for (i, body) in model.bodies.iter().enumerate() {
        let ap = match body.parent {
            Some(j) => data.acc[j],
            None => data.hub_acc,
        };
        let s = &data.axis[i];
        let sdot = data.vel[i].cross_motion(s);
        let mut a = ap.add_scaled(&sdot, data.qdot[i]);
        if let Some(qdd) = qddot {
            a = a.add_scaled(s, qdd[i]);
        }
        data.acc[i] = a;
        let inn = &data.inertia[i];
        let f = inn.mul_motion(&a) + data.vel[i].cross_force(&data.mom[i]);
        let w = Force {
            n: inn.mc.cross(&g),
            f: g * inn.m,
        } + data.ext[i];
        data.sum_a[i] = f - w;
    }
    for i in (0..n).rev() {
        if let Some(p) = model.bodies[i].parent {
            let f = data.sum_a[i];
            data.sum_a[p] += f;
        }
        data.rhs[i] = data.axis[i].dot(&data.sum_a[i]);
    }
}

/// Stage 3 of the second-order form: `dxdt = [q̇, q̈]` by forward dynamics,
/// `M q̈ = τ − c(q, q̇, t)` with `τ = −K (q − q0) − D q̇ + Q` and the bias `c`
/// (hub motion, velocity products, gravity, external loads), solved in O(n)
/// by Featherstone's articulated-body algorithm (no mass matrix). A pivot
/// `S_i · I^A_i S_i ≤ 0` gives NaN and is reported by
/// [`Data::mass_matrix_failure`]. [`second_order_rates_crba`] solves the same
/// equation through the mass matrix (the cross-check).
pub fn second_order_rates(model: &Model, data: &mut Data, dxdt: &mut [f64]) {
    let n = model.n_dof();
    assert_len("dxdt", dxdt.len(), 2 * n);
    data.assert_stage(Stage::Velocity);
    let (qd, qdd) = dxdt.split_at_mut(n);
    for (i, body) in model.bodies.iter().enumerate() {
        let j = &body.joint;
        qdd[i] =
            -j.stiffness * (data.q[i] - j.neutral) - j.damping * data.qdot[i] + data.gen_force[i];
        qd[i] = data.qdot[i];
    }
    articulated_accelerations(model, data, qdd);
}

/// Forward dynamics by the articulated-body algorithm (Featherstone 2008,
/// ch. 7, in inertial-frame spatial vectors about the origin): `qdd` holds
/// the joint forces `τ` on entry and `q̈` on return.
///
/// With the velocity-product accelerations `c_i = (V_i ×ₘ S_i) q̇_i` and the
/// bias wrenches `p_i = V_i ×* I_i V_i − W_i` (gravity and external loads
/// `W_i`), the backward sweep forms `U_i = I^A_i S_i`, `D_i = S_i·U_i`,
/// `u_i = τ_i − S_i·p^A_i` and passes to the parent
/// `I^A_λ += I^A_i − U_i U_iᵀ/D_i`,
/// `p^A_λ += p^A_i + I^A_i c_i + U_i (u_i − U_i·c_i)/D_i`; the forward sweep
/// from the hub acceleration gives `q̈_i = (u_i − U_i·(A_λ + c_i))/D_i`,
/// `A_i = A_λ + c_i + S_i q̈_i`.
fn articulated_accelerations(model: &Model, data: &mut Data, qdd: &mut [f64]) {
    let n = model.n_dof();
    let g = model.gravity;
    let has_gravity = g != Vector3::zeros();
    let ext_loaded = data.ext_loaded;
    // Every per-body slice re-sliced to n: the loops below run unchecked.
    let bodies = &model.bodies[..n];
    let inertia = &data.inertia[..n];
    let vel = &data.vel[..n];
    let mom = &data.mom[..n];
    let ext = &data.ext[..n];
    let axis = &data.axis[..n];
    let qdot = &data.qdot[..n];
    let art = &mut data.art[..n];
    let art_bias = &mut data.art_bias[..n];
    let acc = &mut data.acc[..n];
    let aba_u = &mut data.aba_u[..n];
    let aba_inv_d = &mut data.aba_inv_d[..n];
    let aba_r = &mut data.aba_r[..n];
    let qdd = &mut qdd[..n];
    for i in 0..n {
        let inn = &inertia[i];
        art[i] = ArticulatedInertia::from_rigid(inn);
        let mut pb = vel[i].cross_force(&mom[i]);
        if has_gravity {
            pb = pb
                - Force {
                    n: inn.mc.cross(&g),
                    f: g * inn.m,
                };
        }
        if ext_loaded {
            pb = pb - ext[i];
        }
        art_bias[i] = pb;
    }
    let mut fail = None;
    for i in (0..n).rev() {
        let s = &axis[i];
        // c_i (kept in acc for the forward sweep)
        let sdot = vel[i].cross_motion(s);
        acc[i] = Motion {
            w: sdot.w * qdot[i],
            v: sdot.v * qdot[i],
        };
        // the parent (index < i) is written, body i only read
        let (art_lo, art_hi) = art.split_at_mut(i);
        let ia = &art_hi[0];
        let u = ia.mul_motion(s);
        let d = s.dot(&u);
        if !(d > 0.0) && fail.is_none() {
            fail = Some((i, d));
        }
        let inv_d = 1.0 / d;
        let (bias_lo, bias_hi) = art_bias.split_at_mut(i);
        let pa = &bias_hi[0];
        let r = qdd[i] - s.dot(pa);
        aba_u[i] = u;
        aba_inv_d[i] = inv_d;
        aba_r[i] = r;
        if let Some(par) = bodies[i].parent {
            let c = &acc[i];
            let ic = ia.mul_motion(c);
            let k = (r - c.dot(&u)) * inv_d;
            art_lo[par].add_minus_rank1(ia, &u, inv_d);
            bias_lo[par] += Force {
                n: pa.n + ic.n + u.n * k,
                f: pa.f + ic.f + u.f * k,
            };
        }
    }
    data.chol_ok = fail;
    if fail.is_some() {
        qdd.iter_mut().for_each(|v| *v = f64::NAN);
        return;
    }
    for i in 0..n {
        // the parent's acceleration by reference (parents precede their children)
        let (acc_done, acc_rest) = acc.split_at_mut(i);
        let ap = match bodies[i].parent {
            Some(j) => &acc_done[j],
            None => &data.hub_acc,
        };
        let c = acc_rest[0];
        let a1 = Motion {
            w: ap.w + c.w,
            v: ap.v + c.v,
        };
        let qddi = (aba_r[i] - a1.dot(&aba_u[i])) * aba_inv_d[i];
        qdd[i] = qddi;
        acc_rest[0] = a1.add_scaled(&axis[i], qddi);
    }
}

/// [`second_order_rates`] through the mass matrix: the bias by the recursive
/// Newton–Euler algorithm, `M` by the composite-rigid-body algorithm (formed
/// here if the kinematics skipped it) and its Cholesky factor, O(n³). The
/// independent cross-check of the articulated-body solve.
pub fn second_order_rates_crba(model: &Model, data: &mut Data, dxdt: &mut [f64]) {
    let n = model.n_dof();
    assert_len("dxdt", dxdt.len(), 2 * n);
    data.assert_stage(Stage::Velocity);
    rnea(model, data, None);
    let (qd, qdd) = dxdt.split_at_mut(n);
    for (i, body) in model.bodies.iter().enumerate() {
        let j = &body.joint;
        qdd[i] = -j.stiffness * (data.q[i] - j.neutral) - j.damping * data.qdot[i]
            + data.gen_force[i]
            - data.rhs[i];
        qd[i] = data.qdot[i];
    }
    solve_mass(model, data, qdd);
}

/// The Hamiltonian state derivative at `(t, x = [q, p])` without external loads.
pub fn hamiltonian_derivative(model: &Model, data: &mut Data, t: f64, x: &[f64], dxdt: &mut [f64]) {
    kinematics_hamiltonian(model, data, t, x);
    hamiltonian_rates(model, data, dxdt);
}

/// The second-order state derivative at `(t, x = [q, q̇])` without external loads.
pub fn second_order_derivative(
    model: &Model,
    data: &mut Data,
    t: f64,
    x: &[f64],
    dxdt: &mut [f64],
) {
    kinematics_second_order(model, data, t, x);
    second_order_rates(model, data, dxdt);
}

/// Inverse dynamics: the extra generalized forces `tau` [N m] that, added
/// through [`Data::generalized_force_mut`], make the second-order form produce
/// `qddot` at `(t, q, qdot)`:
/// `τ = M q̈ + c(q, q̇, t) + K (q − q0) + D q̇` (recursive Newton–Euler).
/// External loads are not included (the call recomputes the kinematics).
pub fn inverse_dynamics(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    qdot: &[f64],
    qddot: &[f64],
    tau: &mut [f64],
) {
    let n = model.n_dof();
    assert_len("qddot", qddot.len(), n);
    assert_len("tau", tau.len(), n);
    kinematics(model, data, t, q, qdot);
    rnea(model, data, Some(qddot));
    for (i, body) in model.bodies.iter().enumerate() {
        let j = &body.joint;
        tau[i] = data.rhs[i] + j.stiffness * (q[i] - j.neutral) + j.damping * qdot[i];
    }
}

/// Generalized momenta `p = ∂T/∂q̇ = M q̇ + b` [kg m²/s] at `(t, q, q̇)`.
pub fn momentum(model: &Model, data: &mut Data, t: f64, q: &[f64], qdot: &[f64], p: &mut [f64]) {
    kinematics(model, data, t, q, qdot);
    p.copy_from_slice(&data.p);
}

/// Rate of the generalized momenta along a motion `(q, q̇, q̈)` by the
/// Newton–Euler route `ṗ_k = d/dt (S_k · H_k) = (V_k × S_k)·H_k + S_k·Σ ḣ_i`,
/// `ḣ_i = I_i A_i + V_i ×* I_i V_i`: an independent check of the Hamiltonian
/// `ṗ` (tests) and the map of second-order states to `[q, p]` rates.
pub fn momentum_rate(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64],
    qdot: &[f64],
    qddot: &[f64],
    pdot: &mut [f64],
) {
    let n = model.n_dof();
    assert_len("qddot", qddot.len(), n);
    assert_len("pdot", pdot.len(), n);
    kinematics(model, data, t, q, qdot);
    for (i, body) in model.bodies.iter().enumerate() {
        let ap = match body.parent {
            Some(j) => data.acc[j],
            None => data.hub_acc,
        };
        let s = &data.axis[i];
        let sdot = data.vel[i].cross_motion(s);
        let a = ap.add_scaled(&sdot, qdot[i]).add_scaled(s, qddot[i]);
        data.acc[i] = a;
        data.sum_a[i] = data.inertia[i].mul_motion(&a) + data.vel[i].cross_force(&data.mom[i]);
        data.sum_b[i] = data.mom[i];
    }
    for i in (0..n).rev() {
        if let Some(p) = model.bodies[i].parent {
            let (a, b) = (data.sum_a[i], data.sum_b[i]);
            data.sum_a[p] += a;
            data.sum_b[p] += b;
        }
        let s = &data.axis[i];
        pdot[i] = data.vel[i].cross_motion(s).dot(&data.sum_b[i]) + s.dot(&data.sum_a[i]);
    }
}

/// Linear velocity Jacobian `∂v_point/∂q̇` (3×n row-major, inertial
/// components [m/rad]) and angular velocity Jacobian (3×n [-]) of point
/// `point` at the current configuration.
pub fn point_jacobian(
    model: &Model,
    data: &Data,
    point: usize,
    linear: &mut [f64],
    angular: &mut [f64],
) {
    let n = model.n_dof();
    assert_len("linear", linear.len(), 3 * n);
    assert_len("angular", angular.len(), 3 * n);
    data.assert_stage(Stage::Configuration);
    linear.iter_mut().for_each(|v| *v = 0.0);
    angular.iter_mut().for_each(|v| *v = 0.0);
    let x = data.point_pos[point];
    let mut cur = model.points[point].body;
    while let Some(k) = cur {
        let s = &data.axis[k];
        let dv = s.point_velocity(&x);
        for r in 0..3 {
            linear[r * n + k] = dv[r];
            angular[r * n + k] = s.w[r];
        }
        cur = model.bodies[k].parent;
    }
}

/// Kinetic energy `T = ½ Σ Vᵢ · Iᵢ Vᵢ` in the inertial frame [J] (after velocity kinematics).
pub fn kinetic_energy(data: &Data) -> f64 {
    data.assert_stage(Stage::Velocity);
    0.5 * data
        .vel
        .iter()
        .zip(&data.mom)
        .map(|(v, h)| v.dot(h))
        .sum::<f64>()
}

/// Potential energy of the springs, `½ Σ c (q − q0)²` [J].
pub fn spring_energy(model: &Model, data: &Data) -> f64 {
    model
        .bodies
        .iter()
        .zip(&data.q)
        .map(|(b, q)| 0.5 * b.joint.stiffness * (q - b.joint.neutral).powi(2))
        .sum()
}

/// Gravitational potential energy `−Σ m g · c` [J] (zero at the hub centre).
pub fn gravity_energy(model: &Model, data: &Data) -> f64 {
    data.assert_stage(Stage::Configuration);
    -data
        .inertia
        .iter()
        .map(|i| i.mc.dot(&model.gravity))
        .sum::<f64>()
}

/// Potential energy (springs + gravity) [J].
pub fn potential_energy(model: &Model, data: &Data) -> f64 {
    spring_energy(model, data) + gravity_energy(model, data)
}

/// The Jacobi integral (the Hamiltonian `pᵀ q̇ − T + V`) [J], conserved for a
/// constant-speed hub without yaw rate, dampers, external loads and with
/// gravity zero or along the shaft.
pub fn jacobi_integral(model: &Model, data: &Data) -> f64 {
    let pq: f64 = data.p.iter().zip(data.qdot()).map(|(p, v)| p * v).sum();
    pq - kinetic_energy(data) + potential_energy(model, data)
}

#[cfg(test)]
mod tests {
    use super::hinge_sin_cos;

    /// The series agree with the library `sin_cos` to 2.3e-16 absolute
    /// (|sin|, |cos| ≤ 1 there: about one ulp of each, round-off of the
    /// Horner sums; truncation < 5e-17) over the whole series range, and
    /// the library is used outside it.
    #[test]
    fn hinge_sin_cos_matches_the_library() {
        let mut worst: f64 = 0.0;
        for k in 0..=200_000 {
            let x = -0.5 + k as f64 * 5e-6;
            let (s, c) = hinge_sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst <= 2.3e-16, "worst {worst:e}");
        for x in [0.500_000_1, -0.7, 3.0, 1e3] {
            assert_eq!(hinge_sin_cos(x), x.sin_cos());
        }
        assert!(hinge_sin_cos(f64::NAN).0.is_nan());
        assert_eq!(hinge_sin_cos(0.0), (0.0, 1.0));
        eprintln!("hinge_sin_cos vs sin_cos: worst {worst:e}");
    }
}
