//! Airfoil polars: tables of cl, cd, cm against the angle of attack, their readers
//! (CSV `alpha_deg,cl,cd,cm` and OpenFAST AeroDyn v15), interpolation in α
//! (linear or monotone cubic), blending by thickness and the Viterna extension.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use crate::Error;

/// Interpolation of a polar in the angle of attack.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Piecewise linear (AeroDyn `InterpOrd = 1`).
    Linear,
    /// Monotone piecewise-cubic Hermite (Fritsch–Carlson, "PCHIP"): C¹, no
    /// overshoot between table points, so stall peaks are not exaggerated.
    Smooth,
}

/// Force and moment coefficients of an airfoil at one angle of attack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// Lift coefficient [-].
    pub cl: f64,
    /// Drag coefficient [-].
    pub cd: f64,
    /// Pitching-moment coefficient about the aerodynamic centre, positive nose up [-].
    pub cm: f64,
}

/// One airfoil table: cl, cd, cm against the angle of attack α.
///
/// Invariants (checked by [`Polar::new`]): at least two rows, α strictly
/// increasing, every value finite. Angles are stored in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    name: String,
    thickness: Option<f64>,
    alpha: Vec<f64>,
    cl: Vec<f64>,
    cd: Vec<f64>,
    cm: Vec<f64>,
    // Monotone-cubic slopes dy/dα of cl, cd, cm at the table points.
    dcl: Vec<f64>,
    dcd: Vec<f64>,
    dcm: Vec<f64>,
    // Per table row [α, cl, cd, cm, dcl, dcd, dcm]: what one interval's
    // interpolation reads, side by side (the same numbers as the columns).
    rows: Vec<[f64; 7]>,
}

impl Polar {
    /// A polar from columns; `alpha` in radians. `name` labels errors.
    pub fn new(
        name: &str,
        alpha: Vec<f64>,
        cl: Vec<f64>,
        cd: Vec<f64>,
        cm: Vec<f64>,
    ) -> Result<Self, Error> {
        let n = alpha.len();
        for (col, v) in [("cl", &cl), ("cd", &cd), ("cm", &cm)] {
            if v.len() != n {
                return Err(Error::MissingColumn {
                    source_name: name.to_string(),
                    line: v.len().min(n) + 1,
                    column: col.to_string(),
                });
            }
        }
        if n < 2 {
            return Err(Error::TooFewRows {
                source_name: name.to_string(),
                n_rows: n,
            });
        }
        for i in 0..n {
            for (col, v) in [
                ("alpha", alpha[i]),
                ("cl", cl[i]),
                ("cd", cd[i]),
                ("cm", cm[i]),
            ] {
                if !v.is_finite() {
                    return Err(Error::NonFinite {
                        source_name: name.to_string(),
                        line: i + 1,
                        column: col.to_string(),
                        value: v,
                    });
                }
            }
            if i > 0 && !(alpha[i] > alpha[i - 1]) {
                return Err(Error::NotIncreasing {
                    source_name: name.to_string(),
                    line: i + 1,
                    alpha_deg: alpha[i].to_degrees(),
                    previous_deg: alpha[i - 1].to_degrees(),
                });
            }
        }
        let dcl = pchip_slopes(&alpha, &cl);
        let dcd = pchip_slopes(&alpha, &cd);
        let dcm = pchip_slopes(&alpha, &cm);
        let rows = (0..n)
            .map(|i| [alpha[i], cl[i], cd[i], cm[i], dcl[i], dcd[i], dcm[i]])
            .collect();
        Ok(Self {
            name: name.to_string(),
            thickness: None,
            alpha,
            cl,
            cd,
            cm,
            dcl,
            dcd,
            dcm,
            rows,
        })
    }

    /// The same polar with a relative thickness t/c [-] (e.g. 0.211), used to
    /// interpolate between airfoils by thickness.
    pub fn with_thickness(mut self, thickness: f64) -> Self {
        self.thickness = Some(thickness);
        self
    }

    /// Name (file name or label).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Relative thickness t/c [-], if known.
    pub fn thickness(&self) -> Option<f64> {
        self.thickness
    }

    /// Angles of attack of the table [rad].
    pub fn alpha(&self) -> &[f64] {
        &self.alpha
    }

    /// Lift coefficients of the table [-].
    pub fn cl(&self) -> &[f64] {
        &self.cl
    }

    /// Drag coefficients of the table [-].
    pub fn cd(&self) -> &[f64] {
        &self.cd
    }

    /// Moment coefficients of the table [-].
    pub fn cm(&self) -> &[f64] {
        &self.cm
    }

    /// Whether the table covers [−π + tol, π − tol] [rad].
    pub fn covers_full_circle(&self, tol: f64) -> bool {
        self.alpha[0] <= -PI + tol && *self.alpha.last().unwrap() >= PI - tol
    }

    /// Coefficients at angle of attack `alpha` [rad] (any value: it is wrapped to
    /// [−π, π)). Beyond the table ends the gap across ±180° is bridged linearly
    /// (periodic closure); a table that stops short of ±180° should be extended
    /// first ([`viterna_extend`]; models check coverage when built).
    pub fn eval(&self, alpha: f64, interpolation: Interpolation) -> Coefficients {
        let x = wrap_angle(alpha);
        let n = self.alpha.len();
        let (x0, x1) = (self.alpha[0], self.alpha[n - 1]);
        if x < x0 || x > x1 {
            // periodic gap between the last row (at x1) and the first (at x0 + 2π)
            let (xa, xb) = (x1, x0 + 2.0 * PI);
            let xx = if x < x0 { x + 2.0 * PI } else { x };
            let t = if xb > xa { (xx - xa) / (xb - xa) } else { 0.0 };
            let lerp = |v: &[f64]| v[n - 1] + t * (v[0] - v[n - 1]);
            return Coefficients {
                cl: lerp(&self.cl),
                cd: lerp(&self.cd),
                cm: lerp(&self.cm),
            };
        }
        // interval k with alpha[k] <= x <= alpha[k+1]
        let k = (self.alpha.partition_point(|&a| a <= x).max(1) - 1).min(n - 2);
        self.eval_in(k, x, interpolation)
    }

    /// [`Polar::eval`] with a bracket hint: `hint` is the table interval of
    /// the previous call (any value is accepted) and is updated. The interval
    /// is taken from the hint when it brackets α, else from its neighbours,
    /// else by bisection, so the result is bit for bit that of `eval` (the
    /// same interval, the same arithmetic) at a fraction of the search cost
    /// when α moves little between calls (a time-stepping loop).
    pub fn eval_hinted(
        &self,
        alpha: f64,
        interpolation: Interpolation,
        hint: &mut usize,
    ) -> Coefficients {
        self.eval_hinted_wrapped(wrap_angle(alpha), interpolation, hint)
    }

    /// [`Polar::eval_hinted`] at an angle `x` already wrapped by
    /// [`wrap_angle`] (for a caller that needs the wrapped angle too).
    #[inline]
    pub(crate) fn eval_hinted_wrapped(
        &self,
        x: f64,
        interpolation: Interpolation,
        hint: &mut usize,
    ) -> Coefficients {
        let a = &self.alpha;
        let n = a.len();
        if !(x >= a[0] && x <= a[n - 1]) {
            return self.eval(x, interpolation);
        }
        // k brackets x exactly as in `eval`: a[k] <= x and (x < a[k+1] or k = n − 2).
        let fits = |k: usize| a[k] <= x && (x < a[k + 1] || k == n - 2);
        let k0 = (*hint).min(n - 2);
        let k = if fits(k0) {
            k0
        } else if k0 < n - 2 && fits(k0 + 1) {
            k0 + 1
        } else if k0 >= 1 && fits(k0 - 1) {
            k0 - 1
        } else {
            (a.partition_point(|&v| v <= x).max(1) - 1).min(n - 2)
        };
        *hint = k;
        self.eval_in(k, x, interpolation)
    }

    /// Interpolation in table interval `k` at the wrapped angle `x`.
    #[inline]
    fn eval_in(&self, k: usize, x: f64, interpolation: Interpolation) -> Coefficients {
        let pair = &self.rows[k..k + 2];
        let (r0, r1) = (&pair[0], &pair[1]);
        let h = r1[0] - r0[0];
        let t = (x - r0[0]) / h;
        match interpolation {
            Interpolation::Linear => {
                let lerp = |j: usize| r0[j] + t * (r1[j] - r0[j]);
                Coefficients {
                    cl: lerp(1),
                    cd: lerp(2),
                    cm: lerp(3),
                }
            }
            Interpolation::Smooth => {
                let t2 = t * t;
                let t3 = t2 * t;
                let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
                let h10 = t3 - 2.0 * t2 + t;
                let h01 = -2.0 * t3 + 3.0 * t2;
                let h11 = t3 - t2;
                let herm = |j: usize| {
                    h00 * r0[j] + h10 * h * r0[j + 3] + h01 * r1[j] + h11 * h * r1[j + 3]
                };
                Coefficients {
                    cl: herm(1),
                    cd: herm(2),
                    cm: herm(3),
                }
            }
        }
    }

    /// Read a polar file: `.dat` is read as AeroDyn v15, anything else as CSV.
    pub fn read_file(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|error| Error::Io {
            path: path.to_path_buf(),
            error,
        })?;
        let label = path.display().to_string();
        let is_dat = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("dat"));
        if is_dat {
            Self::from_aerodyn_str(&text, &label)
        } else {
            Self::from_csv_str(&text, &label)
        }
    }

    /// Parse the CSV format: a header line naming the columns `alpha_deg`, `cl`,
    /// `cd`, `cm` (any order, other columns ignored), then one row per angle,
    /// α in degrees. Blank lines and lines starting with `#` are skipped; `\r\n`
    /// line ends and quoted fields (`"cl"`) are accepted. `source_name` labels errors.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self, Error> {
        const COLUMNS: [&str; 4] = ["alpha_deg", "cl", "cd", "cm"];
        let (header_line, names, records) = csv_table(text, source_name, true)?;
        let mut idx = [0usize; 4];
        for (slot, col) in idx.iter_mut().zip(COLUMNS) {
            *slot = names
                .iter()
                .position(|n| n.eq_ignore_ascii_case(col))
                .ok_or_else(|| Error::MissingColumn {
                    source_name: source_name.to_string(),
                    line: header_line,
                    column: col.to_string(),
                })?;
        }
        let mut cols: [Vec<f64>; 4] = Default::default();
        let mut rows = Vec::with_capacity(records.len());
        for (line, fields) in &records {
            for (c, col) in COLUMNS.iter().enumerate() {
                cols[c].push(table_value(fields, idx[c], source_name, *line, col)?);
            }
            rows.push(*line);
        }
        from_degree_columns(source_name, cols, &rows)
    }

    /// Parse an OpenFAST AeroDyn v15 (AirfoilInfo v1.0x) airfoil file: the
    /// first table after the `NumAlf` key, columns α [deg], cl, cd, cm. Comment
    /// lines (`!`) inside the table are skipped; `\r\n` line ends are accepted.
    /// Only the first table of a multi-table file is read.
    pub fn from_aerodyn_str(text: &str, source_name: &str) -> Result<Self, Error> {
        let lines: Vec<(usize, &str)> = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .collect();
        let mut start = None;
        for (k, &(line, l)) in lines.iter().enumerate() {
            let mut tok = l.split_whitespace();
            let (Some(value), Some(key)) = (tok.next(), tok.next()) else {
                continue;
            };
            if key.eq_ignore_ascii_case("NumAlf") {
                let n: usize = value.parse().map_err(|_| Error::Parse {
                    source_name: source_name.to_string(),
                    line,
                    field: "NumAlf".into(),
                    text: value.to_string(),
                })?;
                start = Some((k + 1, n));
                break;
            }
        }
        let (first, n_rows) = start.ok_or_else(|| Error::MissingKey {
            source_name: source_name.to_string(),
            key: "NumAlf".into(),
        })?;
        let mut cols: [Vec<f64>; 4] = Default::default();
        let mut rows = Vec::with_capacity(n_rows);
        let mut k = first;
        while rows.len() < n_rows {
            let Some(&(line, l)) = lines.get(k) else {
                return Err(Error::Truncated {
                    source_name: source_name.to_string(),
                    line: lines.last().map_or(1, |x| x.0),
                    expected: n_rows,
                    found: rows.len(),
                });
            };
            k += 1;
            let t = l.trim();
            if t.is_empty() || t.starts_with('!') {
                continue;
            }
            let fields: Vec<&str> = t.split_whitespace().collect();
            for (c, col) in ["alpha_deg", "cl", "cd", "cm"].iter().enumerate() {
                cols[c].push(table_value(&fields, c, source_name, line, col)?);
            }
            rows.push(line);
        }
        from_degree_columns(source_name, cols, &rows)
    }
}

/// One row of a table: its 1-based line and trimmed fields.
pub(crate) type TableRow = (usize, Vec<String>);

/// A delimited (comma) table read with the `csv` crate: the header's 1-based
/// line and trimmed names, then each non-blank row's line and trimmed fields.
/// Quoted fields and `\r\n` line ends are accepted; lines starting with `#`
/// are skipped when `comments` is set. A text without a header is a missing
/// first column.
pub(crate) fn csv_table(
    text: &str,
    source_name: &str,
    comments: bool,
) -> Result<(usize, Vec<String>, Vec<TableRow>), Error> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .comment(comments.then_some(b'#'))
        .from_reader(text.as_bytes());
    let mut rows: Vec<TableRow> = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        let more = reader.read_record(&mut record).map_err(|e| Error::Parse {
            source_name: source_name.to_string(),
            line: e.position().map_or(0, |p| p.line() as usize),
            field: "record".into(),
            text: e.to_string(),
        })?;
        if !more {
            break;
        }
        let line = record.position().map_or(1, |p| p.line() as usize);
        let fields: Vec<String> = record.iter().map(|f| f.trim().to_string()).collect();
        let blank = fields.len() <= 1 && fields.iter().all(String::is_empty);
        let comment = comments && fields.first().is_some_and(|f| f.starts_with('#'));
        if !(blank || comment) {
            rows.push((line, fields));
        }
    }
    if rows.is_empty() {
        return Err(Error::MissingColumn {
            source_name: source_name.to_string(),
            line: 1,
            column: "alpha_deg".into(),
        });
    }
    let (header_line, names) = rows.remove(0);
    Ok((header_line, names, rows))
}

/// Field `index` of a table row as a finite number; `column` names it in errors.
pub(crate) fn table_value<S: AsRef<str>>(
    fields: &[S],
    index: usize,
    source_name: &str,
    line: usize,
    column: &str,
) -> Result<f64, Error> {
    let f = fields.get(index).ok_or_else(|| Error::MissingColumn {
        source_name: source_name.to_string(),
        line,
        column: column.to_string(),
    })?;
    parse_f64(f.as_ref(), source_name, line, column)
}

fn parse_f64(text: &str, source_name: &str, line: usize, field: &str) -> Result<f64, Error> {
    let v: f64 = text.parse().map_err(|_| Error::Parse {
        source_name: source_name.to_string(),
        line,
        field: field.to_string(),
        text: text.to_string(),
    })?;
    if !v.is_finite() {
        return Err(Error::NonFinite {
            source_name: source_name.to_string(),
            line,
            column: field.to_string(),
            value: v,
        });
    }
    Ok(v)
}

/// Build a polar from degree columns read from a file, reporting file lines.
fn from_degree_columns(
    source_name: &str,
    cols: [Vec<f64>; 4],
    rows: &[usize],
) -> Result<Polar, Error> {
    let [alpha_deg, cl, cd, cm] = cols;
    for i in 1..alpha_deg.len() {
        if !(alpha_deg[i] > alpha_deg[i - 1]) {
            return Err(Error::NotIncreasing {
                source_name: source_name.to_string(),
                line: rows[i],
                alpha_deg: alpha_deg[i],
                previous_deg: alpha_deg[i - 1],
            });
        }
    }
    let alpha = alpha_deg.iter().map(|a| a.to_radians()).collect();
    Polar::new(source_name, alpha, cl, cd, cm)
}

/// `atan2(y, x)` [rad] in [−π, π], within two ulp of `f64::atan2` (tested):
/// the quadrant from the signs, then `atan(|y/x|)` by fdlibm's reduction to
/// |t| < 7/16 around atan(1/2), atan(1), atan(3/2) and π/2 (tabulated in
/// high and low parts) and its 11-term odd polynomial. About a third of the
/// cost of the library call; the inflow angle φ of every section in every
/// derivative is one. Zeros, infinities and NaN go to `f64::atan2`.
#[inline]
pub fn fast_atan2(y: f64, x: f64) -> f64 {
    if !(x.is_finite() && y.is_finite()) || x == 0.0 || y == 0.0 {
        return y.atan2(x);
    }
    let z = atan_non_negative((y / x).abs());
    let z = if x > 0.0 { z } else { PI - z };
    if y < 0.0 { -z } else { z }
}

/// `atan(x)` for finite x ≥ 0 (fdlibm `s_atan.c`; its decimal constants,
/// which round to the tabulated doubles: hence the allowed lints).
#[inline]
#[allow(clippy::excessive_precision, clippy::approx_constant)]
fn atan_non_negative(x: f64) -> f64 {
    const ATAN_HI: [f64; 4] = [
        4.636_476_090_008_060_935_15e-1,
        7.853_981_633_974_482_789_99e-1,
        9.827_937_232_473_290_540_82e-1,
        1.570_796_326_794_896_558_00e0,
    ];
    const ATAN_LO: [f64; 4] = [
        2.269_877_745_296_168_709_24e-17,
        3.061_616_997_868_383_017_93e-17,
        1.390_331_103_123_099_845_16e-17,
        6.123_233_995_736_766_035_87e-17,
    ];
    const AT: [f64; 11] = [
        3.333_333_333_333_293_180_27e-1,
        -1.999_999_999_987_648_324_76e-1,
        1.428_571_427_250_346_637_11e-1,
        -1.111_111_040_546_235_578_80e-1,
        9.090_887_133_436_506_561_96e-2,
        -7.691_876_205_044_829_994_95e-2,
        6.661_073_137_387_531_206_69e-2,
        -5.833_570_133_790_573_486_45e-2,
        4.976_877_994_615_932_360_17e-2,
        -3.653_157_274_421_691_552_70e-2,
        1.628_582_011_536_578_236_23e-2,
    ];
    if x >= 7.378_697_629_483_820_6e19 {
        // 2^66: atan(x) = π/2 to double precision
        return ATAN_HI[3] + ATAN_LO[3];
    }
    let (id, t) = if x < 0.4375 {
        (None, x)
    } else if x < 0.6875 {
        (Some(0), (2.0 * x - 1.0) / (2.0 + x))
    } else if x < 1.1875 {
        (Some(1), (x - 1.0) / (x + 1.0))
    } else if x < 2.4375 {
        (Some(2), (x - 1.5) / (1.0 + 1.5 * x))
    } else {
        (Some(3), -1.0 / x)
    };
    let z = t * t;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    match id {
        None => t - t * (s1 + s2),
        Some(k) => ATAN_HI[k] - ((t * (s1 + s2) - ATAN_LO[k]) - t),
    }
}

/// Wrap an angle to [−π, π) [rad].
pub fn wrap_angle(x: f64) -> f64 {
    if (-PI..PI).contains(&x) {
        x
    } else {
        x - 2.0 * PI * ((x + PI) / (2.0 * PI)).floor()
    }
}

/// Fritsch–Carlson monotone slopes (as in PCHIP).
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = (0..n - 1).map(|k| x[k + 1] - x[k]).collect();
    let del: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    let mut d = vec![0.0; n];
    if n == 2 {
        d[0] = del[0];
        d[1] = del[0];
        return d;
    }
    for k in 1..n - 1 {
        if del[k - 1] * del[k] > 0.0 {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
        }
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if s * d0 <= 0.0 {
            0.0
        } else if d0 * d1 <= 0.0 && s.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            s
        }
    };
    d[0] = end(h[0], h[1], del[0], del[1]);
    d[n - 1] = end(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
    d
}

/// The table `(1 − w)·a + w·b` on the union of both α grids (each side
/// interpolated linearly), for a section between two airfoils of the family.
/// `w` in [0, 1]. The result carries the weighted thickness if both have one.
pub fn blend(a: &Polar, b: &Polar, w: f64) -> Polar {
    assert!((0.0..=1.0).contains(&w), "blend weight {w} not in [0, 1]");
    let mut grid: Vec<f64> = a.alpha.iter().chain(b.alpha.iter()).copied().collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|x, y| (*x - *y).abs() < 1e-12);
    let mut cl = Vec::with_capacity(grid.len());
    let mut cd = Vec::with_capacity(grid.len());
    let mut cm = Vec::with_capacity(grid.len());
    for &x in &grid {
        let ca = a.eval(x, Interpolation::Linear);
        let cb = b.eval(x, Interpolation::Linear);
        cl.push((1.0 - w) * ca.cl + w * cb.cl);
        cd.push((1.0 - w) * ca.cd + w * cb.cd);
        cm.push((1.0 - w) * ca.cm + w * cb.cm);
    }
    let name = format!("{}|{}@{w:.4}", a.name, b.name);
    let mut p = Polar::new(&name, grid, cl, cd, cm).expect("blend of valid polars is valid");
    if let (Some(ta), Some(tb)) = (a.thickness, b.thickness) {
        p.thickness = Some((1.0 - w) * ta + w * tb);
    }
    p
}

/// Knobs of the Viterna–Corrigan extension to ±180°.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViternaParams {
    /// Drag coefficient of the flat plate at 90° [-] (Viterna: 1.11 + 0.018·AR
    /// for aspect ratio AR ≤ 50; 2.01 for an infinite plate).
    pub cd_max: f64,
    /// Factor on cl for flow from the trailing edge, |α| > 90° (AirfoilPrep: 0.7).
    pub cl_reverse_factor: f64,
    /// Angle step of the generated rows [rad].
    pub step: f64,
    /// A side counts as covered when the table reaches within this of ±π [rad].
    pub coverage_tolerance: f64,
}

/// Extend a polar to ±180° by Viterna–Corrigan flat-plate theory from its table
/// ends (taken as the stall points), with the AirfoilPrep reflection beyond ±90°:
///
/// - α_s < α ≤ 90°: cl = (cd_max/2) sin 2α + A₂ cos²α / sin α,
///   cd = cd_max sin²α + B₂ cos α, with A₂ = (cl_s − cd_max sin α_s cos α_s) sin α_s / cos²α_s,
///   B₂ = (cd_s − cd_max sin²α_s)/cos α_s (continuous at the stall point);
/// - 90° < α ≤ 180° − α_s: cl = −k·cl_V(180° − α), cd = cd_V(180° − α);
/// - 180° − α_s < α ≤ 180°: cl linear to 0, cd linear to the table's least cd;
/// - the negative side mirrors this from the first row.
///
/// cm follows from the normal force with a centre of pressure moving linearly
/// from its value at the stall point to mid-chord at 90° and 3/4 chord at 180°:
/// cm = −cn (x_cp − 1/4). A side already covered is left as it is.
pub fn viterna_extend(polar: &Polar, params: &ViternaParams) -> Result<Polar, Error> {
    if !(params.cd_max > 0.0 && params.step > 0.0 && params.cl_reverse_factor.is_finite()) {
        return Err(Error::InvalidParams(format!(
            "Viterna: cd_max {} and step {} must be > 0",
            params.cd_max, params.step
        )));
    }
    let n = polar.alpha.len();
    let tol = params.coverage_tolerance;
    let cover_hi = polar.alpha[n - 1] >= PI - tol;
    let cover_lo = polar.alpha[0] <= -PI + tol;
    if cover_hi && cover_lo {
        return Ok(polar.clone());
    }
    let cd_floor = polar.cd.iter().copied().fold(f64::INFINITY, f64::min);
    let stall = |alpha_s: f64, cl_s: f64, cd_s: f64, cm_s: f64| -> Result<Side, Error> {
        if !(alpha_s > 0.0 && alpha_s < FRAC_PI_2 - 1e-6) {
            return Err(Error::CannotExtend {
                name: polar.name.clone(),
                alpha_deg: alpha_s.to_degrees(),
                reason: "the table end must lie strictly between 0 and 90 deg on its side".into(),
            });
        }
        let (s, c) = alpha_s.sin_cos();
        let cn_s = cl_s * c + cd_s * s;
        let x_s = if cn_s.abs() > 1e-3 {
            (0.25 - cm_s / cn_s).clamp(0.0, 1.0)
        } else {
            0.25
        };
        Ok(Side {
            alpha_s,
            cl_s,
            cd_s,
            x_s,
            a2: (cl_s - params.cd_max * s * c) * s / (c * c),
            b2: (cd_s - params.cd_max * s * s) / c,
            cd_max: params.cd_max,
            k: params.cl_reverse_factor,
            cd_180: cd_floor,
        })
    };
    let mut alpha = Vec::new();
    let mut cl = Vec::new();
    let mut cd = Vec::new();
    let mut cm = Vec::new();
    if !cover_lo {
        // mirror: cl(α) = −cl⁺(−α), cd(α) = cd⁺(−α), cm(α) = −cm⁺(−α)
        let side = stall(-polar.alpha[0], -polar.cl[0], polar.cd[0], -polar.cm[0])?;
        let m = ((PI - side.alpha_s) / params.step).ceil().max(1.0) as usize;
        for j in (1..=m).rev() {
            let x = side.alpha_s + (PI - side.alpha_s) * j as f64 / m as f64;
            let (l, d, mm) = side.eval(x);
            alpha.push(-x);
            cl.push(-l);
            cd.push(d);
            cm.push(-mm);
        }
    }
    alpha.extend_from_slice(&polar.alpha);
    cl.extend_from_slice(&polar.cl);
    cd.extend_from_slice(&polar.cd);
    cm.extend_from_slice(&polar.cm);
    if !cover_hi {
        let side = stall(
            polar.alpha[n - 1],
            polar.cl[n - 1],
            polar.cd[n - 1],
            polar.cm[n - 1],
        )?;
        let m = ((PI - side.alpha_s) / params.step).ceil().max(1.0) as usize;
        for j in 1..=m {
            let x = side.alpha_s + (PI - side.alpha_s) * j as f64 / m as f64;
            let (l, d, mm) = side.eval(x);
            alpha.push(x);
            cl.push(l);
            cd.push(d);
            cm.push(mm);
        }
    }
    let mut p = Polar::new(&polar.name, alpha, cl, cd, cm)?;
    p.thickness = polar.thickness;
    Ok(p)
}

struct Side {
    alpha_s: f64,
    cl_s: f64,
    cd_s: f64,
    x_s: f64,
    a2: f64,
    b2: f64,
    cd_max: f64,
    k: f64,
    cd_180: f64,
}

impl Side {
    /// Viterna branch valid for α_s ≤ α ≤ 90°.
    fn viterna(&self, x: f64) -> (f64, f64) {
        let (s, c) = x.sin_cos();
        let cl = 0.5 * self.cd_max * (2.0 * x).sin() + self.a2 * c * c / s;
        let cd = self.cd_max * s * s + self.b2 * c;
        (cl, cd)
    }

    /// (cl, cd, cm) for α in (α_s, π].
    fn eval(&self, x: f64) -> (f64, f64, f64) {
        let (l, d) = if x <= FRAC_PI_2 {
            self.viterna(x)
        } else if x <= PI - self.alpha_s {
            let (l, d) = self.viterna(PI - x);
            (-self.k * l, d)
        } else {
            let t = (PI - x) / self.alpha_s; // 1 at 180° − α_s, 0 at 180°
            (
                -self.k * self.cl_s * t,
                self.cd_180 + (self.cd_s - self.cd_180) * t,
            )
        };
        let x_cp = if x <= FRAC_PI_2 {
            self.x_s + (0.5 - self.x_s) * (x - self.alpha_s) / (FRAC_PI_2 - self.alpha_s)
        } else {
            0.5 + 0.25 * (x - FRAC_PI_2) / FRAC_PI_2
        };
        let cn = l * x.cos() + d * x.sin();
        (l, d, -cn * (x_cp - 0.25))
    }
}
