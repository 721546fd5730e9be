//! The `analyze` summary document: per operating point and mode the exact and
//! identified frequency and damping with the quality verdict
//! (`summary.json`), the Campbell table (`campbell.csv`) and the printed table.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::Result;
use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_aeroelastic::study::{OperatingPointResult, Study, StudyOptions};
use rotorsid_capture::write_atomic_with;
use serde::{Deserialize, Serialize};

/// Frequency and damping of one mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FreqDamp {
    /// Undamped natural frequency [Hz].
    pub frequency_hz: f64,
    /// Damping ratio (a fraction; negative: unstable).
    pub damping_ratio: f64,
}

/// One tracked mode at one operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeSummary {
    /// Track number (the same physical mode at every wind speed).
    pub track: usize,
    /// Label ("1st flap", ...).
    pub label: String,
    /// Identified mode (None: no identified partner).
    pub identified: Option<FreqDamp>,
    /// Exact linearization.
    pub exact: FreqDamp,
    /// MAC of identified and exact shapes over the hinge angles.
    pub mac: Option<f64>,
    /// The verdict on the identified mode with the numbers behind it (None:
    /// no identified partner, which is poor).
    pub quality: Option<rotorsid_ident::ModeQuality>,
}

impl ModeSummary {
    /// `good`, `uncertain` or `poor` (no identified partner: `poor`).
    pub fn verdict(&self) -> rotorsid_ident::Verdict {
        self.quality
            .as_ref()
            .map_or(rotorsid_ident::Verdict::Poor, |q| q.verdict)
    }
}

/// One operating point of a summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointSummary {
    /// Wind speed [m/s].
    pub wind_speed_m_s: f64,
    /// Rotor speed [rpm].
    pub rotor_speed_rpm: f64,
    /// Pitch [deg].
    pub pitch_deg: f64,
    /// Condition number of the data matrix.
    pub condition_number: f64,
    /// Singular values of the data matrix, largest first.
    pub singular_values: Vec<f64>,
    /// Tracked modes, by track.
    pub modes: Vec<ModeSummary>,
    /// VAF of each identified state's free response [%].
    pub vaf_percent: BTreeMap<String, f64>,
    /// Simulated length of each decay record, in the excitation's order [s].
    #[serde(default)]
    pub record_durations_s: Vec<f64>,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Blade name.
    pub blade: String,
    /// `frozen` or `dynamic`.
    pub wake: String,
    /// `uniform` or `annular`.
    pub induction: String,
    /// Amplitude scale of the perturbation.
    pub amplitude_scale: f64,
    /// The decay parameters' duration [s]: the reference record's length,
    /// the longest record of the modes excitation (each point's
    /// `record_durations_s` says what was simulated).
    pub duration_s: f64,
    /// Excitation design (`modes`, `reference`).
    #[serde(default)]
    pub excitation: String,
    /// One entry per wind speed, in the order given.
    pub operating_points: Vec<PointSummary>,
}

/// The summary of one operating point, modes in track order (`tracks`:
/// per track, its exact-mode index here and its number and label).
pub fn point_summary(p: &OperatingPointResult, tracks: &[(usize, String, usize)]) -> PointSummary {
    let modes = tracks
        .iter()
        .map(|(number, label, e)| {
            let ex = &p.exact_modes[*e];
            let id = p.identified_for_exact(*e);
            ModeSummary {
                track: *number,
                label: label.clone(),
                identified: id.map(|(m, _)| FreqDamp {
                    frequency_hz: m.frequency_hz,
                    damping_ratio: m.damping_ratio,
                }),
                exact: FreqDamp {
                    frequency_hz: ex.frequency_hz,
                    damping_ratio: ex.damping_ratio,
                },
                mac: id.map(|(_, mac)| mac),
                quality: p.quality_for_exact(*e).cloned(),
            }
        })
        .collect();
    PointSummary {
        wind_speed_m_s: p.wind_speed,
        rotor_speed_rpm: p.rotor_speed * 30.0 / std::f64::consts::PI,
        pitch_deg: p.pitch.to_degrees(),
        condition_number: p.condition_number,
        singular_values: p.singular_values.clone(),
        modes,
        vaf_percent: p.vaf_percent.iter().cloned().collect(),
        record_durations_s: p
            .records
            .iter()
            .map(|r| r.n_samples() as f64 * r.dt())
            .collect(),
    }
}

/// The summary of a study.
pub fn summarize(
    study: &Study,
    blade: &str,
    wake: Wake,
    induction: InductionLayout,
    options: &StudyOptions,
) -> Summary {
    let operating_points = study
        .points
        .iter()
        .enumerate()
        .map(|(s, p)| {
            let tracks: Vec<(usize, String, usize)> = study
                .tracks
                .iter()
                .filter_map(|t| t.exact[s].map(|e| (t.number, t.label.clone(), e)))
                .collect();
            point_summary(p, &tracks)
        })
        .collect();
    Summary {
        blade: blade.into(),
        wake: wake.name().into(),
        induction: induction.name().into(),
        amplitude_scale: options.decay.amplitude_scale,
        duration_s: options.decay.duration,
        excitation: options.excitation.name().into(),
        operating_points,
    }
}

/// Write `campbell.csv` (one row per wind speed and mode): the operating
/// point (wind speed [m/s], rotor speed [rpm], pitch [deg], as in
/// summary.json) and the modes, frequencies [Hz] and damping ratios in
/// percent as in the table; each unit in its column name.
pub fn write_campbell(path: &Path, summaries: &[&Summary]) -> Result<()> {
    let percent = |z: f64| (100.0 * z).to_string();
    write_atomic_with(path, |w| {
        writeln!(
            w,
            "blade,wake,induction,amplitude_scale,wind_speed_m_s,rotor_speed_rpm,pitch_deg,mode,\
             label,f_identified_hz,zeta_identified_percent,f_exact_hz,zeta_exact_percent,mac,\
             verdict"
        )?;
        for s in summaries {
            for p in &s.operating_points {
                for m in &p.modes {
                    let (fi, zi) = m.identified.map_or((String::new(), String::new()), |i| {
                        (i.frequency_hz.to_string(), percent(i.damping_ratio))
                    });
                    writeln!(
                        w,
                        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                        s.blade,
                        s.wake,
                        s.induction,
                        s.amplitude_scale,
                        p.wind_speed_m_s,
                        p.rotor_speed_rpm,
                        p.pitch_deg,
                        m.track,
                        m.label,
                        fi,
                        zi,
                        m.exact.frequency_hz,
                        percent(m.exact.damping_ratio),
                        m.mac.map_or(String::new(), |v| v.to_string()),
                        m.verdict().name()
                    )?;
                }
            }
        }
        Ok(())
    })?;
    Ok(())
}

/// Print the table: per mode and wind speed, f and ζ identified and exact,
/// the MAC; then per wind speed the VAF range and condition number.
pub fn print_table(summary: &Summary, n_modes: usize) {
    let lengths = summary
        .operating_points
        .iter()
        .flat_map(|p| p.record_durations_s.iter().copied());
    let (lo, hi) = lengths.fold((f64::INFINITY, 0.0f64), |(a, b), t| (a.min(t), b.max(t)));
    let n_records = summary
        .operating_points
        .first()
        .map_or(0, |p| p.record_durations_s.len());
    let records = if lo > hi {
        format!("{} s records", summary.duration_s)
    } else if hi - lo < 0.05 {
        format!("{n_records} record(s) of {hi:.1} s per wind speed")
    } else {
        format!("{n_records} records of {lo:.1}–{hi:.1} s per wind speed")
    };
    outln!(
        "blade {}, {} wake, {} induction, amplitude scale {}, {} excitation, {records}",
        summary.blade,
        summary.wake,
        summary.induction,
        summary.amplitude_scale,
        summary.excitation
    );
    outln!(
        "{:>4}  {:<12} {:>6}  {:>9} {:>9}  {:>8} {:>8}  {:>6}  {:<9} {}",
        "mode",
        "label",
        "U[m/s]",
        "f_id[Hz]",
        "f_ex[Hz]",
        "ζ_id[%]",
        "ζ_ex[%]",
        "MAC",
        "verdict",
        "reasons"
    );
    let n_tracks = summary
        .operating_points
        .iter()
        .flat_map(|p| p.modes.iter().map(|m| m.track))
        .max()
        .unwrap_or(0);
    for t in 1..=n_tracks.min(n_modes) {
        for p in &summary.operating_points {
            if let Some(m) = p.modes.iter().find(|m| m.track == t) {
                let (fi, zi) = m.identified.map_or(("-".into(), "-".into()), |i| {
                    (
                        format!("{:.4}", i.frequency_hz),
                        format!("{:.3}", 100.0 * i.damping_ratio),
                    )
                });
                let reasons = m.quality.as_ref().map_or_else(
                    || "no identified partner".to_string(),
                    |q| q.reasons.join("; "),
                );
                outln!(
                    "{:>4}  {:<12} {:>6.1}  {:>9} {:>9.4}  {:>8} {:>8.3}  {:>6}  {:<9} {}",
                    t,
                    m.label,
                    p.wind_speed_m_s,
                    fi,
                    m.exact.frequency_hz,
                    zi,
                    100.0 * m.exact.damping_ratio,
                    m.mac.map_or("-".into(), |v| format!("{v:.4}")),
                    m.verdict().name(),
                    reasons
                );
            }
        }
    }
    outln!(
        "{:>6}  {:>22}  {:>10}",
        "U[m/s]",
        "VAF range q, q̇ [%]",
        "cond(X)"
    );
    for p in &summary.operating_points {
        let (lo, hi) = p
            .vaf_percent
            .values()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        outln!(
            "{:>6.1}  {:>10.3} – {:<9.3}  {:>10.3e}",
            p.wind_speed_m_s,
            lo,
            hi,
            p.condition_number
        );
    }
}
