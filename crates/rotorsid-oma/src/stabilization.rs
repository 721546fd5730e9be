//! The stabilization diagram over model orders, the hard criteria (damping range, MPC, MPD) and the automatic clustering of poles into physical modes.
//!
//! At each order `n` the realization gives poles; a pole is compared with
//! the best-matching pole of the previous order (smallest
//! `|Δf|/f + (1 − MAC)`) and is *stable in frequency* when
//! `|Δf|/f ≤ frequency_tolerance`, *in damping* when
//! `|Δζ| ≤ damping_tolerance·|ζ|`, *in shape* when `MAC ≥ min_mac`.
//! Hard criteria reject poles that cannot be structural modes whatever the
//! order: damping outside `damping_range`, modal phase collinearity
//! `MPC < min_mpc` or mean phase deviation `MPD > max_mpd_deg` (Pappa et al.
//! 1993; Reynders 2012). The poles that are stable in all three and pass the
//! hard criteria are clustered by single linkage on the distance
//! `d = |f_a − f_b| / max(f_a, f_b) + (1 − MAC_ab)` cut at
//! `distance_cutoff` (Magalhães, Cunha & Caetano 2009); a cluster spanning at
//! least `min_fraction` of the orders is a physical mode.

use rotorsid_ident::{C64, ModalParams, mac};
use serde::Serialize;

use crate::{Error, Realization};

/// How a pole compares with the previous order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    /// No pole of the previous order within the frequency tolerance (or the
    /// lowest order).
    New,
    /// Stable in frequency only.
    Frequency,
    /// Stable in frequency and damping.
    FrequencyDamping,
    /// Stable in frequency and shape (MAC).
    FrequencyShape,
    /// Stable in frequency, damping and shape.
    Stable,
}

/// One pole of the diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pole {
    /// Model order of the realization it comes from.
    pub order: usize,
    /// Natural frequency `|λ|/2π` [Hz].
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ/|λ|` (fraction).
    pub damping_ratio: f64,
    /// Continuous eigenvalue `[Re λ, Im λ]` [1/s].
    pub eigenvalue: [f64; 2],
    /// Mode shape over the channels, largest entry 1 (not serialized).
    #[serde(skip)]
    pub shape: Vec<C64>,
    /// Modal phase collinearity ∈ [0, 1] (1: a real, normal mode).
    pub mpc: f64,
    /// Mean phase deviation from the best straight line [deg] (0: real).
    pub mpd_deg: f64,
    /// Comparison with the previous order.
    pub stability: Stability,
    /// Passes the hard criteria (damping range, MPC, MPD).
    pub physical: bool,
    /// The physical mode (cluster) it was assigned to.
    pub cluster: Option<usize>,
}

/// Knobs of the stabilization diagram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StabilizationParams {
    /// Lowest order (even, ≥ 2).
    pub min_order: usize,
    /// Highest order (capped at the numerical rank of the Hankel matrix).
    pub max_order: usize,
    /// Order step (2: one conjugate pair per step).
    pub order_step: usize,
    /// Largest relative frequency change between orders for stability.
    pub frequency_tolerance: f64,
    /// Largest relative damping change `|Δζ|/|ζ|` between orders.
    pub damping_tolerance: f64,
    /// Smallest MAC with the previous order's pole.
    pub min_mac: f64,
    /// Accepted damping ratios `(lowest, highest)`, e.g. `(0, 0.6)`.
    pub damping_range: (f64, f64),
    /// Smallest accepted MPC.
    pub min_mpc: f64,
    /// Largest accepted MPD [deg].
    pub max_mpd_deg: f64,
    /// Poles with `|arg μ| ≥ π (1 − margin)` are dropped (at Nyquist).
    pub nyquist_margin: f64,
}

impl StabilizationParams {
    /// Orders 2, 4, … `max_order`; stable within 1 % in f, 5 % in ζ, MAC ≥
    /// 0.98 (the usual values, e.g. Peeters & De Roeck 2001); damping in
    /// (0, 0.6] (a blade's first flap mode can be 40–50 % damped
    /// aerodynamically); MPC ≥ 0.5, MPD ≤ 45°; Nyquist margin 0.02.
    pub fn standard(max_order: usize) -> Self {
        StabilizationParams {
            min_order: 2,
            max_order,
            order_step: 2,
            frequency_tolerance: 0.01,
            damping_tolerance: 0.05,
            min_mac: 0.98,
            damping_range: (0.0, 0.6),
            min_mpc: 0.5,
            max_mpd_deg: 45.0,
            nyquist_margin: 0.02,
        }
    }

    pub(crate) fn check(&self) -> Result<(), Error> {
        if self.min_order == 0 || self.order_step == 0 || self.max_order < self.min_order {
            return Err(Error::Invalid(format!(
                "orders {}..={} step {}: need 1 ≤ min ≤ max and a step ≥ 1",
                self.min_order, self.max_order, self.order_step
            )));
        }
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        if !(self.frequency_tolerance > 0.0)
            || !(self.damping_tolerance > 0.0)
            || !unit(self.min_mac)
            || !unit(self.min_mpc)
            || !(self.max_mpd_deg >= 0.0)
            || !(self.damping_range.0 < self.damping_range.1)
            || !(0.0..0.5).contains(&self.nyquist_margin)
        {
            return Err(Error::Invalid(format!(
                "stabilization criteria out of range: {self:?}"
            )));
        }
        Ok(())
    }
}

/// Knobs of the automatic clustering.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClusterParams {
    /// Single-linkage cut of `|Δf|/f + (1 − MAC)`, e.g. 0.02.
    pub distance_cutoff: f64,
    /// A cluster is a physical mode when its poles come from at least this
    /// fraction of the diagram's orders (and from at least 3 orders).
    pub min_fraction: f64,
}

impl ClusterParams {
    /// Cut 0.02 (Magalhães et al. 2009), at least 30 % of the orders.
    pub fn standard() -> Self {
        ClusterParams {
            distance_cutoff: 0.02,
            min_fraction: 0.3,
        }
    }
}

/// A physical mode found by clustering: the poles of one mode over the orders.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cluster {
    /// Indices into [`StabilizationDiagram::poles`], one per order (the
    /// pole nearest the medoid when an order has several).
    pub poles: Vec<usize>,
    /// The medoid (least total distance to the others): the representative.
    pub representative: usize,
    /// Mean natural frequency over the poles [Hz].
    pub mean_frequency_hz: f64,
    /// Sample standard deviation of the frequency over the orders [Hz].
    pub spread_frequency_hz: f64,
    /// Mean damping ratio over the poles.
    pub mean_damping_ratio: f64,
    /// Sample standard deviation of the damping ratio over the orders.
    pub spread_damping_ratio: f64,
    /// Fraction of the diagram's orders in which the mode appears.
    pub order_fraction: f64,
}

/// The diagram as data: every pole of every order, with its flags.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StabilizationDiagram {
    /// The orders computed.
    pub orders: Vec<usize>,
    /// Every oscillatory pole, by order then frequency.
    pub poles: Vec<Pole>,
    /// The physical modes found by clustering, by frequency.
    pub clusters: Vec<Cluster>,
    /// The criteria used.
    pub params: StabilizationParams,
    /// The clustering knobs used.
    pub cluster_params: ClusterParams,
}

/// Modal phase collinearity of a complex shape (Pappa, Elliott & Schenk
/// 1993): `((λ₁ − λ₂)/(λ₁ + λ₂))²` with `λ₁ ≥ λ₂` the eigenvalues of the
/// 2×2 scatter matrix of `(Re φ, Im φ)`. 1 for a real (normal) mode, 0 for a
/// circular one; independent of the complex scaling of φ.
pub fn mpc(shape: &[C64]) -> f64 {
    let (sxx, syy, sxy) = scatter(shape);
    let tr = sxx + syy;
    if !(tr > 0.0) {
        return 0.0;
    }
    let disc = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    (2.0 * disc / tr).powi(2)
}

fn scatter(shape: &[C64]) -> (f64, f64, f64) {
    shape.iter().fold((0.0, 0.0, 0.0), |(a, b, c), v| {
        (a + v.re * v.re, b + v.im * v.im, c + v.re * v.im)
    })
}

/// Mean phase deviation [deg] of a complex shape from its best straight
/// line through the origin (the major axis of the scatter matrix), weighted
/// by `|φ_i|` (Reynders, Houbrechts & De Roeck 2012). 0 for a real mode.
pub fn mpd_deg(shape: &[C64]) -> f64 {
    let (sxx, syy, sxy) = scatter(shape);
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let pi = std::f64::consts::PI;
    let (mut num, mut den) = (0.0, 0.0);
    for v in shape {
        let r = v.norm();
        if r == 0.0 {
            continue;
        }
        let d = (v.im.atan2(v.re) - theta).rem_euclid(pi);
        num += r * d.min(pi - d);
        den += r;
    }
    if den > 0.0 {
        (num / den).to_degrees()
    } else {
        0.0
    }
}

fn distance(a: &Pole, b: &Pole) -> f64 {
    (a.frequency_hz - b.frequency_hz).abs() / a.frequency_hz.max(b.frequency_hz)
        + (1.0 - mac(&a.shape, &b.shape))
}

/// The diagram of `realization` over the orders of `params` (capped at the
/// realization's largest order), with the poles clustered.
pub fn stabilization_diagram(
    realization: &Realization,
    channels: &[String],
    params: &StabilizationParams,
    cluster_params: &ClusterParams,
) -> Result<StabilizationDiagram, Error> {
    params.check()?;
    if !(cluster_params.distance_cutoff > 0.0)
        || !(0.0..=1.0).contains(&cluster_params.min_fraction)
    {
        return Err(Error::Invalid(format!(
            "clustering knobs out of range: {cluster_params:?}"
        )));
    }
    let top = params.max_order.min(realization.max_order);
    if top < params.min_order {
        return Err(Error::RankTooLow {
            rank: realization.max_order,
            order: params.min_order,
            ratio: crate::realization::RANK_RATIO,
        });
    }
    let orders: Vec<usize> = (params.min_order..=top)
        .step_by(params.order_step)
        .collect();
    let modal = ModalParams::named(channels.to_vec());
    let mut poles: Vec<Pole> = Vec::new();
    let mut previous: std::ops::Range<usize> = 0..0;
    for &order in &orders {
        let analysis = realization.modes(order, &modal, params.nyquist_margin)?;
        let start = poles.len();
        for m in analysis.modes {
            let mut pole = Pole {
                order,
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                eigenvalue: [m.eigenvalue.re, m.eigenvalue.im],
                mpc: mpc(&m.shape),
                mpd_deg: mpd_deg(&m.shape),
                shape: m.shape,
                stability: Stability::New,
                physical: false,
                cluster: None,
            };
            pole.physical = pole.damping_ratio > params.damping_range.0
                && pole.damping_ratio <= params.damping_range.1
                && pole.mpc >= params.min_mpc
                && pole.mpd_deg <= params.max_mpd_deg;
            let best = poles[previous.clone()]
                .iter()
                .map(|q| (distance(&pole, q), q))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((_, q)) = best {
                let f = (pole.frequency_hz - q.frequency_hz).abs() / q.frequency_hz
                    <= params.frequency_tolerance;
                let d = (pole.damping_ratio - q.damping_ratio).abs()
                    <= params.damping_tolerance * q.damping_ratio.abs();
                let v = mac(&pole.shape, &q.shape) >= params.min_mac;
                pole.stability = match (f, d, v) {
                    (false, _, _) => Stability::New,
                    (true, true, true) => Stability::Stable,
                    (true, true, false) => Stability::FrequencyDamping,
                    (true, false, true) => Stability::FrequencyShape,
                    (true, false, false) => Stability::Frequency,
                };
            }
            poles.push(pole);
        }
        previous = start..poles.len();
    }
    let clusters = cluster(&mut poles, orders.len(), cluster_params);
    Ok(StabilizationDiagram {
        orders,
        poles,
        clusters,
        params: *params,
        cluster_params: *cluster_params,
    })
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Mean and sample standard deviation (0 for one value).
pub(crate) fn mean_std(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count() as f64;
    let mean = v.clone().sum::<f64>() / n;
    let var = if n > 1.0 {
        v.map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

/// Single-linkage clustering of the stable physical poles (deterministic:
/// edges in order of distance, then of index).
fn cluster(poles: &mut [Pole], n_orders: usize, params: &ClusterParams) -> Vec<Cluster> {
    let candidates: Vec<usize> = (0..poles.len())
        .filter(|&i| poles[i].physical && poles[i].stability == Stability::Stable)
        .collect();
    let mut parent: Vec<usize> = (0..candidates.len()).collect();
    let mut edges = Vec::new();
    for a in 0..candidates.len() {
        for b in a + 1..candidates.len() {
            let d = distance(&poles[candidates[a]], &poles[candidates[b]]);
            if d <= params.distance_cutoff {
                edges.push((d, a, b));
            }
        }
    }
    edges.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    for &(_, a, b) in &edges {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut root_group: Vec<Option<usize>> = vec![None; candidates.len()];
    for a in 0..candidates.len() {
        let r = find(&mut parent, a);
        let g = *root_group[r].get_or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(candidates[a]);
    }
    let needed = ((params.min_fraction * n_orders as f64).ceil() as usize).max(3);
    let mut clusters: Vec<Cluster> = Vec::new();
    for members in groups {
        let medoid = *members
            .iter()
            .min_by(|&&a, &&b| {
                let da: f64 = members
                    .iter()
                    .map(|&c| distance(&poles[a], &poles[c]))
                    .sum();
                let db: f64 = members
                    .iter()
                    .map(|&c| distance(&poles[b], &poles[c]))
                    .sum();
                da.total_cmp(&db).then(a.cmp(&b))
            })
            .expect("a group has members");
        // One pole per order: the nearest to the medoid.
        let mut chosen: Vec<usize> = Vec::new();
        for &i in &members {
            match chosen
                .iter_mut()
                .find(|c| poles[**c].order == poles[i].order)
            {
                Some(c) => {
                    if distance(&poles[i], &poles[medoid]) < distance(&poles[*c], &poles[medoid]) {
                        *c = i;
                    }
                }
                None => chosen.push(i),
            }
        }
        if chosen.len() < needed {
            continue;
        }
        chosen.sort_unstable();
        let (mean_f, spread_f) = mean_std(chosen.iter().map(|&i| poles[i].frequency_hz));
        let (mean_z, spread_z) = mean_std(chosen.iter().map(|&i| poles[i].damping_ratio));
        clusters.push(Cluster {
            order_fraction: chosen.len() as f64 / n_orders as f64,
            poles: chosen,
            representative: medoid,
            mean_frequency_hz: mean_f,
            spread_frequency_hz: spread_f,
            mean_damping_ratio: mean_z,
            spread_damping_ratio: spread_z,
        });
    }
    clusters.sort_by(|a, b| a.mean_frequency_hz.total_cmp(&b.mean_frequency_hz));
    for (k, c) in clusters.iter().enumerate() {
        for &i in &c.poles {
            poles[i].cluster = Some(k);
        }
    }
    clusters
}
