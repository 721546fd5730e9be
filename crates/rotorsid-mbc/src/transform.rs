//! The Coleman / MBC3 transformation: blade partitions, `T(ψ)`, its derivatives and inverse, and `A_NR = T⁻¹ (A T − Ṫ)`.
//!
//! Blade `b = 0..B` (blade `b + 1` in OpenFAST's numbering) sits at azimuth
//! `ψ_b = ψ + 2π b / B`. A blade DOF `j` seen on all blades, `q_{b,j}`, is
//! written in multi-blade coordinates `z_{m,j}` (slot `m = 0..B`):
//!
//! ```text
//! q_b = z_0 + Σ_{n=1}^{⌊(B−1)/2⌋} (z_{cn} cos nψ_b + z_{sn} sin nψ_b) [+ z_d (−1)^b for even B]
//! z_0 = (1/B) Σ_b q_b,  z_{cn} = (2/B) Σ_b q_b cos nψ_b,  z_{sn} = (2/B) Σ_b q_b sin nψ_b,  z_d = (1/B) Σ_b (−1)^b q_b
//! ```
//!
//! The slot `m` of a DOF takes the place of blade `m`'s entry in the vector
//! (OpenFAST's convention: the triplet `(blade 1, 2, 3)` becomes
//! `(collective, cosine, sine)` at the same indices); fixed-frame entries are
//! unchanged. Per DOF this is `q = C(ψ) z` with the `B × B` matrix
//! `C_{bm} = c_m(ψ_b)`, `C⁻¹ = D` analytically.

use faer::{Mat, MatRef};

use crate::Error;

/// The kind of one multi-blade coordinate (its slot in a blade-DOF group).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Harmonic {
    /// Collective `z_0 = (1/B) Σ_b q_b`.
    Collective,
    /// Cosine of harmonic `n ≥ 1`: `z_cn = (2/B) Σ_b q_b cos nψ_b`.
    Cos(usize),
    /// Sine of harmonic `n ≥ 1`: `z_sn = (2/B) Σ_b q_b sin nψ_b`.
    Sin(usize),
    /// Differential (even `B` only): `z_d = (1/B) Σ_b (−1)^b q_b`.
    Differential,
}

impl Harmonic {
    /// The coordinate in slot `slot` of a rotor with `n_blades` blades:
    /// 0 collective, then cos 1, sin 1, cos 2, sin 2, ..., and for even `B`
    /// the differential last.
    pub fn of_slot(slot: usize, n_blades: usize) -> Harmonic {
        assert!(slot < n_blades, "slot {slot} of {n_blades} blades");
        if slot == 0 {
            Harmonic::Collective
        } else if n_blades.is_multiple_of(2) && slot == n_blades - 1 {
            Harmonic::Differential
        } else if slot % 2 == 1 {
            Harmonic::Cos(slot.div_ceil(2))
        } else {
            Harmonic::Sin(slot / 2)
        }
    }

    /// Channel-name suffix: `coll`, `cos`, `sin`, `cos2`, `sin2`, ..., `diff`.
    pub fn suffix(self) -> String {
        match self {
            Harmonic::Collective => "coll".into(),
            Harmonic::Cos(1) => "cos".into(),
            Harmonic::Sin(1) => "sin".into(),
            Harmonic::Cos(n) => format!("cos{n}"),
            Harmonic::Sin(n) => format!("sin{n}"),
            Harmonic::Differential => "diff".into(),
        }
    }

    /// `c_m(ψ_b)` and its first and second derivatives in `ψ` for blade `b`.
    fn basis(self, psi_b: f64, b: usize) -> [f64; 3] {
        match self {
            Harmonic::Collective => [1.0, 0.0, 0.0],
            Harmonic::Differential => [alternating(b), 0.0, 0.0],
            Harmonic::Cos(n) => {
                let k = n as f64;
                let (s, c) = (k * psi_b).sin_cos();
                [c, -k * s, -k * k * c]
            }
            Harmonic::Sin(n) => {
                let k = n as f64;
                let (s, c) = (k * psi_b).sin_cos();
                [s, k * c, -k * k * s]
            }
        }
    }

    /// The weight of blade `b` in the inverse: `z_m = Σ_b d_m(ψ_b) q_b`.
    fn inverse_weight(self, psi_b: f64, b: usize, n_blades: usize) -> f64 {
        let inv_b = 1.0 / n_blades as f64;
        match self {
            Harmonic::Collective => inv_b,
            Harmonic::Differential => inv_b * alternating(b),
            Harmonic::Cos(n) => 2.0 * inv_b * (n as f64 * psi_b).cos(),
            Harmonic::Sin(n) => 2.0 * inv_b * (n as f64 * psi_b).sin(),
        }
    }
}

/// `(−1)^b`.
fn alternating(b: usize) -> f64 {
    if b.is_multiple_of(2) { 1.0 } else { -1.0 }
}

/// Which entries of a coordinate vector (displacements, first-order states,
/// inputs or outputs) belong to the blades: every blade has the same DOF
/// layout, DOF `j` of blade `b` at index `blade_dofs[b][j]`; every other
/// index is a fixed-frame (non-rotating) entry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BladePartition {
    n: usize,
    n_blades: usize,
    n_dofs: usize,
    /// `groups[j * B + b]`: index of DOF `j` of blade `b`.
    groups: Vec<usize>,
    fixed: Vec<usize>,
}

impl BladePartition {
    /// A partition of a vector of length `n`; `blade_dofs[b]` lists blade
    /// `b`'s indices in DOF order (the same count for every blade).
    ///
    /// Errors: fewer than 3 blades ([`Error::TooFewBlades`]), a blade list of
    /// another length ([`Error::BladeDofCount`]), an index `≥ n`
    /// ([`Error::IndexOutOfRange`]) or named twice ([`Error::RepeatedIndex`]).
    pub fn new(n: usize, blade_dofs: &[Vec<usize>]) -> Result<Self, Error> {
        let n_blades = blade_dofs.len();
        if n_blades < 3 {
            return Err(Error::TooFewBlades { n_blades });
        }
        let n_dofs = blade_dofs[0].len();
        let mut seen = vec![false; n];
        for (b, dofs) in blade_dofs.iter().enumerate() {
            if dofs.len() != n_dofs {
                return Err(Error::BladeDofCount {
                    blade: b,
                    expected: n_dofs,
                    found: dofs.len(),
                });
            }
            for &i in dofs {
                if i >= n {
                    return Err(Error::IndexOutOfRange {
                        blade: b,
                        index: i,
                        len: n,
                    });
                }
                if seen[i] {
                    return Err(Error::RepeatedIndex { index: i });
                }
                seen[i] = true;
            }
        }
        let mut groups = vec![0; n_dofs * n_blades];
        for (b, dofs) in blade_dofs.iter().enumerate() {
            for (j, &i) in dofs.iter().enumerate() {
                groups[j * n_blades + b] = i;
            }
        }
        let fixed = (0..n).filter(|&i| !seen[i]).collect();
        Ok(BladePartition {
            n,
            n_blades,
            n_dofs,
            groups,
            fixed,
        })
    }

    /// The blade-major layout `[fixed (n_fixed), blade 0 (n_dofs), blade 1, ...]`.
    pub fn blade_major(n_fixed: usize, n_blades: usize, n_dofs: usize) -> Result<Self, Error> {
        let lists: Vec<Vec<usize>> = (0..n_blades)
            .map(|b| (0..n_dofs).map(|j| n_fixed + b * n_dofs + j).collect())
            .collect();
        if n_blades < 3 {
            return Err(Error::TooFewBlades { n_blades });
        }
        Self::new(n_fixed + n_blades * n_dofs, &lists)
    }

    /// Length of the vector.
    pub fn len(&self) -> usize {
        self.n
    }

    /// `true` for a vector of length 0.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of blades `B`.
    pub fn n_blades(&self) -> usize {
        self.n_blades
    }

    /// DOFs per blade.
    pub fn n_blade_dofs(&self) -> usize {
        self.n_dofs
    }

    /// Index of DOF `dof` of blade `blade` (and of multi-blade slot `blade`
    /// of that DOF after the transform).
    pub fn index(&self, blade: usize, dof: usize) -> usize {
        self.groups[dof * self.n_blades + blade]
    }

    /// The fixed-frame indices, increasing.
    pub fn fixed(&self) -> &[usize] {
        &self.fixed
    }

    fn group(&self, j: usize) -> &[usize] {
        &self.groups[j * self.n_blades..(j + 1) * self.n_blades]
    }
}

/// The state layout `x = [q, q̇, w]` of a linearization: `n_q` displacements
/// `q` (second-order origin, their rates `q̇` next) and `n_w` first-order
/// states `w` (inflow, ...), each partitioned into fixed and blade entries.
/// `n = 2 n_q + n_w`. Both partitions have the same `B`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateLayout {
    q: BladePartition,
    w: BladePartition,
}

impl StateLayout {
    /// The layout `[q, q̇, w]`; `w` may be empty (`BladePartition::blade_major(0, B, 0)`).
    ///
    /// Errors: [`Error::BladeCountMismatch`] when `q` and `w` differ in `B`.
    pub fn new(q: BladePartition, w: BladePartition) -> Result<Self, Error> {
        if q.n_blades != w.n_blades {
            return Err(Error::BladeCountMismatch {
                expected: q.n_blades,
                found: w.n_blades,
            });
        }
        Ok(StateLayout { q, w })
    }

    /// Number of states `2 n_q + n_w`.
    pub fn n_states(&self) -> usize {
        2 * self.q.n + self.w.n
    }

    /// Number of blades `B`.
    pub fn n_blades(&self) -> usize {
        self.q.n_blades
    }

    /// The displacement partition.
    pub fn q(&self) -> &BladePartition {
        &self.q
    }

    /// The first-order-state partition.
    pub fn w(&self) -> &BladePartition {
        &self.w
    }
}

/// Rotor azimuth and its rates at one linearization point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorMotion {
    /// Azimuth `ψ` of blade 1 (`b = 0`) [rad].
    pub azimuth: f64,
    /// Rotor speed `Ω = ψ̇` [rad/s].
    pub speed: f64,
    /// Rotor acceleration `Ω̇` [rad/s²] (0 at constant speed).
    pub acceleration: f64,
}

impl RotorMotion {
    /// Constant speed `Ω` [rad/s] at azimuth `ψ` [rad].
    pub fn steady(azimuth: f64, speed: f64) -> Self {
        RotorMotion {
            azimuth,
            speed,
            acceleration: 0.0,
        }
    }
}

/// The `B × B` matrices at one azimuth: `C` (`(b, m)`, row-major
/// `[b * B + m]`), `dC/dψ`, `d²C/dψ²`, `D = C⁻¹` (`(m, b)`), `E = D (dC/dψ) D`.
#[derive(Debug, Clone)]
pub(crate) struct Coefficients {
    pub(crate) n_blades: usize,
    pub(crate) c: Vec<f64>,
    pub(crate) c1: Vec<f64>,
    pub(crate) c2: Vec<f64>,
    pub(crate) d: Vec<f64>,
    pub(crate) k: Vec<f64>,
    pub(crate) e: Vec<f64>,
}

impl Coefficients {
    pub(crate) fn new(n_blades: usize) -> Self {
        let z = vec![0.0; n_blades * n_blades];
        Coefficients {
            n_blades,
            c: z.clone(),
            c1: z.clone(),
            c2: z.clone(),
            d: z.clone(),
            k: z.clone(),
            e: z,
        }
    }

    /// Fill for azimuth `ψ` of blade 0 (no allocation).
    pub(crate) fn set(&mut self, azimuth: f64) {
        let nb = self.n_blades;
        for b in 0..nb {
            let psi_b = azimuth + std::f64::consts::TAU * b as f64 / nb as f64;
            for m in 0..nb {
                let h = Harmonic::of_slot(m, nb);
                let [v, d1, d2] = h.basis(psi_b, b);
                self.c[b * nb + m] = v;
                self.c1[b * nb + m] = d1;
                self.c2[b * nb + m] = d2;
                self.d[m * nb + b] = h.inverse_weight(psi_b, b, nb);
            }
        }
        // K = D C1 (m, slot), then E = K D (m, b).
        for m in 0..nb {
            for slot in 0..nb {
                self.k[m * nb + slot] = (0..nb)
                    .map(|p| self.d[m * nb + p] * self.c1[p * nb + slot])
                    .sum();
            }
        }
        for m in 0..nb {
            for b in 0..nb {
                self.e[m * nb + b] = (0..nb)
                    .map(|slot| self.k[m * nb + slot] * self.d[slot * nb + b])
                    .sum();
            }
        }
    }
}

/// `dst[:, dst_off + ·] += alpha · src[:, src_off + ·] · T1` for a blade
/// partition, `T1 = C` on the blade groups (coefficients `coef[(b, m)]`) and
/// `fixed_weight · I` on the fixed entries. Column-major, `ld` rows.
#[allow(clippy::too_many_arguments)]
fn right_apply(
    src: &[f64],
    src_off: usize,
    dst: &mut [f64],
    dst_off: usize,
    ld: usize,
    part: &BladePartition,
    coef: &[f64],
    fixed_weight: f64,
    alpha: f64,
) {
    let nb = part.n_blades;
    let mut axpy = |to: usize, from: usize, w: f64| {
        let s = &src[from * ld..(from + 1) * ld];
        let d = &mut dst[to * ld..(to + 1) * ld];
        for (d, s) in d.iter_mut().zip(s) {
            *d += w * s;
        }
    };
    if fixed_weight != 0.0 {
        for &i in &part.fixed {
            axpy(dst_off + i, src_off + i, alpha * fixed_weight);
        }
    }
    for j in 0..part.n_dofs {
        let g = part.group(j);
        for m in 0..nb {
            for b in 0..nb {
                let w = alpha * coef[b * nb + m];
                if w != 0.0 {
                    axpy(dst_off + g[m], src_off + g[b], w);
                }
            }
        }
    }
}

/// `dst[dst_off + ·, :] += alpha · L · src[src_off + ·, :]` with `L = coef`
/// (`(m, b)`) on the blade groups and `fixed_weight · I` on the fixed
/// entries; `ncols` columns, column-major with `ld_src` / `ld_dst` rows.
#[allow(clippy::too_many_arguments)]
fn left_apply(
    src: &[f64],
    ld_src: usize,
    src_off: usize,
    dst: &mut [f64],
    ld_dst: usize,
    dst_off: usize,
    ncols: usize,
    part: &BladePartition,
    coef: &[f64],
    fixed_weight: f64,
    alpha: f64,
) {
    let nb = part.n_blades;
    for k in 0..ncols {
        let s = &src[k * ld_src..(k + 1) * ld_src];
        let d = &mut dst[k * ld_dst..(k + 1) * ld_dst];
        if fixed_weight != 0.0 {
            for &i in &part.fixed {
                d[dst_off + i] += alpha * fixed_weight * s[src_off + i];
            }
        }
        for j in 0..part.n_dofs {
            let g = part.group(j);
            for m in 0..nb {
                let mut acc = 0.0;
                for b in 0..nb {
                    acc += coef[m * nb + b] * s[src_off + g[b]];
                }
                d[dst_off + g[m]] += alpha * acc;
            }
        }
    }
}

/// `dst[(row_off + g[b], col_off + g[m])] += alpha · coef[(b, m)]` (and
/// `alpha · fixed_weight` on the fixed diagonal): adds a `T1`-shaped block.
fn add_block(
    dst: &mut [f64],
    ld: usize,
    row_off: usize,
    col_off: usize,
    part: &BladePartition,
    coef: &[f64],
    fixed_weight: f64,
    alpha: f64,
) {
    let nb = part.n_blades;
    if fixed_weight != 0.0 {
        for &i in &part.fixed {
            dst[(row_off + i) + (col_off + i) * ld] += alpha * fixed_weight;
        }
    }
    for j in 0..part.n_dofs {
        let g = part.group(j);
        for b in 0..nb {
            for m in 0..nb {
                dst[(row_off + g[b]) + (col_off + g[m]) * ld] += alpha * coef[b * nb + m];
            }
        }
    }
}

/// `dst = src · T` for the state transform (`src`: `ld × n`, column-major).
fn right_state(
    layout: &StateLayout,
    k: &Coefficients,
    speed: f64,
    src: &[f64],
    dst: &mut [f64],
    ld: usize,
) {
    let (nq, v0, w0) = (layout.q.n, layout.q.n, 2 * layout.q.n);
    dst.iter_mut().for_each(|v| *v = 0.0);
    right_apply(src, 0, dst, 0, ld, &layout.q, &k.c, 1.0, 1.0);
    if nq > 0 {
        right_apply(src, v0, dst, 0, ld, &layout.q, &k.c1, 0.0, speed);
        right_apply(src, v0, dst, v0, ld, &layout.q, &k.c, 1.0, 1.0);
    }
    right_apply(src, w0, dst, w0, ld, &layout.w, &k.c, 1.0, 1.0);
}

/// `dst = T⁻¹ · src` for the state transform (`src`: `n × ncols`).
fn left_state(
    layout: &StateLayout,
    k: &Coefficients,
    speed: f64,
    src: &[f64],
    dst: &mut [f64],
    ncols: usize,
) {
    let n = layout.n_states();
    let (nq, v0, w0) = (layout.q.n, layout.q.n, 2 * layout.q.n);
    dst.iter_mut().for_each(|v| *v = 0.0);
    let q = &layout.q;
    left_apply(src, n, 0, dst, n, 0, ncols, q, &k.d, 1.0, 1.0);
    if nq > 0 {
        left_apply(src, n, v0, dst, n, v0, ncols, q, &k.d, 1.0, 1.0);
        left_apply(src, n, 0, dst, n, v0, ncols, q, &k.e, 0.0, -speed);
    }
    left_apply(src, n, w0, dst, n, w0, ncols, &layout.w, &k.d, 1.0, 1.0);
}

/// Add `sign · Ṫ` (`n × n`, column-major) to `m`.
fn add_t_dot(
    layout: &StateLayout,
    k: &Coefficients,
    motion: &RotorMotion,
    m: &mut [f64],
    sign: f64,
) {
    let n = layout.n_states();
    let (v0, w0) = (layout.q.n, 2 * layout.q.n);
    let (om, om_dot) = (motion.speed, motion.acceleration);
    let q = &layout.q;
    add_block(m, n, 0, 0, q, &k.c1, 0.0, sign * om);
    add_block(m, n, v0, 0, q, &k.c2, 0.0, sign * om * om);
    add_block(m, n, v0, 0, q, &k.c1, 0.0, sign * om_dot);
    add_block(m, n, v0, v0, q, &k.c1, 0.0, sign * om);
    add_block(m, n, w0, w0, &layout.w, &k.c1, 0.0, sign * om);
}

/// Copy any faer view into a contiguous column-major buffer (slice copies
/// for column- and row-major views, element access otherwise).
pub(crate) fn copy_col_major(src: MatRef<'_, f64>, dst: &mut [f64]) {
    let (r, c) = (src.nrows(), src.ncols());
    if let Some(cm) = src.try_as_col_major() {
        for j in 0..c {
            dst[j * r..(j + 1) * r].copy_from_slice(cm.col(j).as_slice());
        }
    } else if let Some(rm) = src.transpose().try_as_col_major() {
        for i in 0..r {
            for (j, &v) in rm.col(i).as_slice().iter().enumerate() {
                dst[j * r + i] = v;
            }
        }
    } else {
        for j in 0..c {
            for i in 0..r {
                dst[j * r + i] = src[(i, j)];
            }
        }
    }
}

/// Caller-owned scratch of [`mbc_state_matrix`]: allocate once per layout.
#[derive(Debug, Clone)]
pub struct MbcWork {
    n: usize,
    pub(crate) coef: Coefficients,
    a: Vec<f64>,
    m: Vec<f64>,
    pub(crate) out: Vec<f64>,
}

impl MbcWork {
    /// Scratch for `layout`'s `n × n` state matrices.
    pub fn new(layout: &StateLayout) -> Self {
        let n = layout.n_states();
        MbcWork {
            n,
            coef: Coefficients::new(layout.n_blades()),
            a: vec![0.0; n * n],
            m: vec![0.0; n * n],
            out: vec![0.0; n * n],
        }
    }

    /// The last result of [`mbc_state_matrix`] (column-major `n × n`).
    pub fn result(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.out, self.n, self.n)
    }
}

/// The fixed-frame state matrix `A_NR = T⁻¹ (A T − Ṫ)` of a rotating-frame
/// `A` (`n × n`, state `[q, q̇, w]` of `layout`) at `motion`, written to
/// `work` (read it with [`MbcWork::result`]). Does not allocate.
///
/// Panics (programmer error) when `a` is not `n × n` or `work` was made for
/// another layout.
pub fn mbc_state_matrix(
    layout: &StateLayout,
    work: &mut MbcWork,
    motion: &RotorMotion,
    a: MatRef<'_, f64>,
) {
    let n = layout.n_states();
    assert!(
        a.nrows() == n && a.ncols() == n && work.n == n,
        "mbc_state_matrix: A is {}x{}, layout has {n} states, work {}",
        a.nrows(),
        a.ncols(),
        work.n
    );
    work.coef.set(motion.azimuth);
    copy_col_major(a, &mut work.a);
    right_state(layout, &work.coef, motion.speed, &work.a, &mut work.m, n);
    add_t_dot(layout, &work.coef, motion, &mut work.m, -1.0);
    left_state(layout, &work.coef, motion.speed, &work.m, &mut work.out, n);
}

/// A linear state-space model `ẋ = A x + B u`, `y = C x + D u`; `B`, `C`,
/// `D` optional (OpenFAST's linearization files may omit them).
#[derive(Debug, Clone)]
pub struct LinearSystem {
    /// State matrix `A` (`n × n`) [1/s].
    pub a: Mat<f64>,
    /// Input matrix `B` (`n × n_u`).
    pub b: Option<Mat<f64>>,
    /// Output matrix `C` (`n_y × n`).
    pub c: Option<Mat<f64>>,
    /// Feed-through `D` (`n_y × n_u`).
    pub d: Option<Mat<f64>>,
}

/// The layout of a whole state-space model: states, and the blade entries
/// of the inputs `u` and outputs `y` (e.g. blade pitch inputs, blade root
/// moment outputs; `u = T_u u_NR`, `y_NR = T_y⁻¹ y`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SystemLayout {
    /// The state layout `[q, q̇, w]`.
    pub states: StateLayout,
    /// The input partition (needed when `B` or `D` is given).
    pub inputs: Option<BladePartition>,
    /// The output partition (needed when `C` or `D` is given).
    pub outputs: Option<BladePartition>,
}

fn check_shape(what: &'static str, m: &Mat<f64>, rows: usize, cols: usize) -> Result<(), Error> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(Error::Shape {
            what,
            expected: (rows, cols),
            found: (m.nrows(), m.ncols()),
        });
    }
    if let Some((i, j)) = (0..cols)
        .flat_map(|j| (0..rows).map(move |i| (i, j)))
        .find(|&(i, j)| !m[(i, j)].is_finite())
    {
        return Err(Error::NonFinite {
            what,
            row: i,
            col: j,
        });
    }
    Ok(())
}

fn partition_for<'a>(
    p: &'a Option<BladePartition>,
    what: &'static str,
    len: usize,
    n_blades: usize,
) -> Result<&'a BladePartition, Error> {
    let p = p.as_ref().ok_or(Error::MissingPartition { what })?;
    if p.n != len {
        return Err(Error::Shape {
            what,
            expected: (len, 1),
            found: (p.n, 1),
        });
    }
    if p.n_blades != n_blades {
        return Err(Error::BladeCountMismatch {
            expected: n_blades,
            found: p.n_blades,
        });
    }
    Ok(p)
}

/// `L(M R)` of a matrix `M` with the column operator `right` (`dst = src · R`)
/// and the row operator `left` (`dst = L · src`), both on column-major
/// buffers of `M`'s shape.
fn sandwich(
    m: &Mat<f64>,
    right: impl FnOnce(&[f64], &mut [f64]),
    left: impl FnOnce(&[f64], &mut [f64]),
) -> Mat<f64> {
    let (r, c) = (m.nrows(), m.ncols());
    let mut src = vec![0.0; r * c];
    copy_col_major(m.as_ref(), &mut src);
    let mut mid = vec![0.0; r * c];
    right(&src, &mut mid);
    let mut out = vec![0.0; r * c];
    left(&mid, &mut out);
    MatRef::from_column_major_slice(&out, r, c).to_owned()
}

/// The fixed-frame model of one rotating-frame linearization (OpenFAST
/// `fx_mbc3` per azimuth): `A_NR = T⁻¹ (A T − Ṫ)`, `B_NR = T⁻¹ B T_u`,
/// `C_NR = T_y⁻¹ C T`, `D_NR = T_y⁻¹ D T_u`.
///
/// Errors: a matrix of the wrong shape or with a non-finite entry, a missing
/// input/output partition for a given `B`, `C` or `D`.
pub fn mbc_system(
    layout: &SystemLayout,
    motion: &RotorMotion,
    sys: &LinearSystem,
) -> Result<LinearSystem, Error> {
    let st = &layout.states;
    let n = st.n_states();
    check_shape("A", &sys.a, n, n)?;
    let mut work = MbcWork::new(st);
    mbc_state_matrix(st, &mut work, motion, sys.a.as_ref());
    let a = work.result().to_owned();
    let k = &work.coef;
    let n_u = sys
        .b
        .as_ref()
        .map(|b| b.ncols())
        .or(sys.d.as_ref().map(|d| d.ncols()));
    let n_y = sys
        .c
        .as_ref()
        .map(|c| c.nrows())
        .or(sys.d.as_ref().map(|d| d.nrows()));
    let nb = st.n_blades();
    let b = match &sys.b {
        None => None,
        Some(bm) => {
            let nu = bm.ncols();
            check_shape("B", bm, n, nu)?;
            let pu = partition_for(&layout.inputs, "inputs", nu, nb)?;
            Some(sandwich(
                bm,
                |src, dst| right_apply(src, 0, dst, 0, n, pu, &k.c, 1.0, 1.0),
                |src, dst| left_state(st, k, motion.speed, src, dst, nu),
            ))
        }
    };
    let c = match &sys.c {
        None => None,
        Some(cm) => {
            let ny = cm.nrows();
            check_shape("C", cm, ny, n)?;
            let py = partition_for(&layout.outputs, "outputs", ny, nb)?;
            Some(sandwich(
                cm,
                |src, dst| right_state(st, k, motion.speed, src, dst, ny),
                |src, dst| left_apply(src, ny, 0, dst, ny, 0, n, py, &k.d, 1.0, 1.0),
            ))
        }
    };
    let d = match &sys.d {
        None => None,
        Some(dm) => {
            let (ny, nu) = (n_y.unwrap_or(dm.nrows()), n_u.unwrap_or(dm.ncols()));
            check_shape("D", dm, ny, nu)?;
            let pu = partition_for(&layout.inputs, "inputs", nu, nb)?;
            let py = partition_for(&layout.outputs, "outputs", ny, nb)?;
            Some(sandwich(
                dm,
                |src, dst| right_apply(src, 0, dst, 0, ny, pu, &k.c, 1.0, 1.0),
                |src, dst| left_apply(src, ny, 0, dst, ny, 0, nu, py, &k.d, 1.0, 1.0),
            ))
        }
    };
    Ok(LinearSystem { a, b, c, d })
}

/// The dense transformation of the state `x = T z` at one azimuth, with `Ṫ`
/// and `T⁻¹` (for inspection and cross-checks; [`mbc_state_matrix`] never
/// forms them).
#[derive(Debug, Clone)]
pub struct Transformation {
    /// `T(ψ)` (`n × n`): `x = T z`.
    pub t: Mat<f64>,
    /// `Ṫ = dT/dt` [1/s].
    pub t_dot: Mat<f64>,
    /// `T⁻¹` (analytic).
    pub t_inv: Mat<f64>,
}

/// `T = [[T1_q, 0, 0], [Ω T1_q′, T1_q, 0], [0, 0, T1_w]]` (`′ = d/dψ`),
/// `Ṫ = [[Ω T1_q′, 0, 0], [Ω² T1_q″ + Ω̇ T1_q′, Ω T1_q′, 0], [0, 0, Ω T1_w′]]`,
/// and `T⁻¹ = [[T1_q⁻¹, 0, 0], [−Ω T1_q⁻¹ T1_q′ T1_q⁻¹, T1_q⁻¹, 0], [0, 0, T1_w⁻¹]]`.
pub fn transformation(layout: &StateLayout, motion: &RotorMotion) -> Transformation {
    let n = layout.n_states();
    let mut k = Coefficients::new(layout.n_blades());
    k.set(motion.azimuth);
    let om = motion.speed;
    let (v0, w0) = (layout.q.n, 2 * layout.q.n);
    let (q, w) = (&layout.q, &layout.w);
    let mut t = vec![0.0; n * n];
    add_block(&mut t, n, 0, 0, q, &k.c, 1.0, 1.0);
    add_block(&mut t, n, v0, 0, q, &k.c1, 0.0, om);
    add_block(&mut t, n, v0, v0, q, &k.c, 1.0, 1.0);
    add_block(&mut t, n, w0, w0, w, &k.c, 1.0, 1.0);
    let mut t_dot = vec![0.0; n * n];
    add_t_dot(layout, &k, motion, &mut t_dot, 1.0);
    // T⁻¹ blocks (m, b) at (g[m], g[b]): `add_block` with the (m, b)-ordered D and E.
    let mut t_inv = vec![0.0; n * n];
    add_block(&mut t_inv, n, 0, 0, q, &k.d, 1.0, 1.0);
    add_block(&mut t_inv, n, v0, 0, q, &k.e, 0.0, -om);
    add_block(&mut t_inv, n, v0, v0, q, &k.d, 1.0, 1.0);
    add_block(&mut t_inv, n, w0, w0, w, &k.d, 1.0, 1.0);
    let to_mat = |v: &[f64]| MatRef::from_column_major_slice(v, n, n).to_owned();
    Transformation {
        t: to_mat(&t),
        t_dot: to_mat(&t_dot),
        t_inv: to_mat(&t_inv),
    }
}

/// Write the fixed-frame result of `work` row-major into `a` (`n × n`).
pub(crate) fn result_row_major(work: &MbcWork, a: &mut [f64]) {
    let n = work.n;
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = work.out[j * n + i];
        }
    }
}
