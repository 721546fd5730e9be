//! `campbell.csv`: the tracked modes of `analyze` and `merge`, one row per
//! operating point and mode.

use std::path::Path;

use anyhow::Result;
use rotorsid_capture::write_atomic_with;

use crate::cmd_analyze::Summary;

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
