//! Structural damping of the blade: one ratio of critical on every mode of
//! the non-rotating structure, as ElastoDyn's per-mode `BldFlDmp`/`BldEdDmp`.
//!
//! With the mass matrix M of the hinge angles at the undeflected blade and
//! the hinge springs K = diag(kᵢ), the modes of the non-rotating blade solve
//! K φ = ω² M φ; with Φ normalised to Φᵀ M Φ = I the damping matrix
//!
//! C = M Φ diag(2 ζ ωᵢ) Φᵀ M
//!
//! makes every one of them a damped oscillator η̈ + 2ζωᵢ η̇ + ωᵢ² η = 0, i.e.
//! damping ratio exactly ζ (Rayleigh damping cannot give one ratio on every
//! mode; stiffness-proportional damping matched at the first flap mode would
//! give the 2nd flap ≈ 3× and the torsion modes ≈ 10× its ratio, which no
//! ElastoDyn user expects). Computed once per model by a Cholesky factor
//! M = L Lᵀ and the symmetric eigen-decomposition of L⁻¹ K L⁻ᵀ = V Λ Vᵀ:
//! C = L V diag(2ζ√λᵢ) Vᵀ Lᵀ. The coupled blade applies −C q̇ as a
//! generalized force on the elastic rates (relative to the rotating hub);
//! turning makes C a damping of the non-rotating modes, as in ElastoDyn.

use nalgebra::DMatrix;
use rotorsid_multibody::{Model, kinematics_second_order, update_mass_matrix};

use crate::Error;

/// The damping matrix C (n × n, row-major) [N m s/rad] of damping ratio
/// `ratio` (of critical, not %) on every mode of the non-rotating
/// structure `model` (its mass matrix at the undeflected blade, q = 0, and
/// its hinge springs). An empty vector for `ratio == 0` (no damping, and
/// no arithmetic on the rates at all).
pub fn structural_damping_matrix(model: &Model, ratio: f64) -> Result<Vec<f64>, Error> {
    if !(ratio.is_finite() && (0.0..1.0).contains(&ratio)) {
        return Err(Error::Operating(format!(
            "structural damping ratio {ratio}: must be finite, >= 0 and < 1"
        )));
    }
    if ratio == 0.0 {
        return Ok(Vec::new());
    }
    let n = model.n_dof();
    let mut data = rotorsid_multibody::Data::new(model);
    kinematics_second_order(model, &mut data, 0.0, &vec![0.0; 2 * n]);
    update_mass_matrix(model, &mut data);
    let m = DMatrix::from_row_slice(n, n, data.mass_matrix());
    let l = m
        .cholesky()
        .ok_or_else(|| {
            Error::Operating(
                "structural damping: the mass matrix of the blade is not positive definite".into(),
            )
        })?
        .unpack();
    let stiffness: Vec<f64> = model.bodies().iter().map(|b| b.joint.stiffness).collect();
    // A = L⁻¹ K L⁻ᵀ, symmetric: columns of L⁻¹ scaled by K, then L⁻¹ (·)ᵀ
    let l_inv = l
        .clone()
        .try_inverse()
        .expect("a Cholesky factor with a positive diagonal is invertible");
    let mut a = &l_inv
        * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(stiffness))
        * l_inv.transpose();
    a = 0.5 * (&a + a.transpose());
    let eig = a.symmetric_eigen();
    let rates: Vec<f64> = eig
        .eigenvalues
        .iter()
        .map(|&lambda| 2.0 * ratio * lambda.max(0.0).sqrt())
        .collect();
    let lv = &l * &eig.eigenvectors;
    let c = &lv * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(rates)) * lv.transpose();
    let mut out = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            // symmetric by construction; averaged so that it is so to the bit
            out[i * n + j] = 0.5 * (c[(i, j)] + c[(j, i)]);
        }
    }
    Ok(out)
}

/// Add the damping forces −C q̇ [N m] of `c` (n × n, row-major; empty: none)
/// at the hinge rates `qdot` [rad/s] to `force` (allocation-free: for the
/// per-evaluation derivative).
pub fn add_damping_forces(c: &[f64], qdot: &[f64], force: &mut [f64]) {
    let n = qdot.len();
    if c.is_empty() {
        return;
    }
    assert!(
        c.len() == n * n && force.len() == n,
        "damping forces: C must be n × n and the force n long (n = {n})"
    );
    for (row, f) in c.chunks_exact(n).zip(force.iter_mut()) {
        let mut s = 0.0;
        for (cij, v) in row.iter().zip(qdot) {
            s += cij * v;
        }
        *f -= s;
    }
}
