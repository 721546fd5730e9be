//! OMA preprocessing: detrending removes exact lines, decimation keeps tones
//! below the new Nyquist frequency within 1e-3 and suppresses tones above it
//! by at least 60 dB, glob selection picks the named channels.

use std::f64::consts::PI;

use rotorsid_capture::*;

/// Amplitude of the tone of frequency `f` [Hz] in samples `x` taken every
/// `dt` [s]: least-squares fit of `a cos + b sin` (exact for a pure tone).
fn tone_amplitude(x: &[f64], dt: f64, f: f64) -> f64 {
    let (mut scc, mut sss, mut scs, mut sxc, mut sxs) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        let (s, c) = (2.0 * PI * f * k as f64 * dt).sin_cos();
        scc += c * c;
        sss += s * s;
        scs += c * s;
        sxc += v * c;
        sxs += v * s;
    }
    let det = scc * sss - scs * scs;
    let a = (sxc * sss - sxs * scs) / det;
    let b = (sxs * scc - sxc * scs) / det;
    a.hypot(b)
}

#[test]
fn decimation_keeps_the_passband_and_suppresses_aliases_by_60_db() {
    let (fs, q) = (100.0, 5usize); // new Nyquist frequency 10 Hz
    let n = 4000;
    // Unit tones: 3, 6 and 8 Hz (passband, up to 0.8 of the new Nyquist),
    // 10.5, 12, 27 and 41 Hz (stopband: they would alias to 9.5, 8, 7, 1 Hz).
    let freqs = [3.0, 6.0, 8.0, 10.5, 12.0, 27.0, 41.0];
    let channels: Vec<Channel> = freqs
        .iter()
        .map(|f| Channel::unitless(format!("f{f}")))
        .collect();
    let mut v = Vec::with_capacity(n * freqs.len());
    for k in 0..n {
        let t = k as f64 / fs;
        v.extend(freqs.iter().map(|f| (2.0 * PI * f * t + 0.3).sin()));
    }
    let r = Record::from_sample_major(channels, 1.0 / fs, 0.0, v).unwrap();
    let params = DecimateParams::new(q);
    let d = r.decimate(&params).unwrap();
    assert_eq!(d.n_samples(), n / q);
    assert_eq!((d.t0(), d.dt()), (0.0, q as f64 / fs));
    // The interior, away from the padded ends (half the filter length).
    let m = params.taps().unwrap().len() / 2;
    let edge = m / q + 1;
    let fs2 = fs / q as f64;
    for (j, &f) in freqs.iter().enumerate() {
        let col: Vec<f64> = d.data().column(j).iter().copied().collect();
        let inner = &col[edge..col.len() - edge];
        let alias = (f - (f / fs2).round() * fs2).abs();
        let amp = tone_amplitude(inner, 1.0 / fs2, alias);
        if f <= 8.0 {
            assert!((amp - 1.0).abs() <= 1e-3, "{f} Hz: amplitude {amp}");
        } else {
            assert!(
                amp <= 1e-3,
                "{f} Hz (alias {alias} Hz): amplitude {amp} > -60 dB"
            );
        }
    }
    // Zero phase: the 3 Hz tone's kept samples are the original's.
    for k in edge..d.n_samples() - edge {
        let t = (k * q) as f64 / fs;
        let exact = (2.0 * PI * 3.0 * t + 0.3).sin();
        assert!((d.sample(k)[0] - exact).abs() <= 1e-3, "sample {k}");
    }
}

#[test]
fn decimation_passes_a_line_unchanged_to_the_ends_and_checks_its_input() {
    let n = 600;
    let v: Vec<f64> = (0..n).map(|k| 2.0 - 0.01 * k as f64).collect();
    let r = Record::from_sample_major(vec![Channel::new("x", "m")], 0.01, 1.0, v).unwrap();
    let d = r.decimate(&DecimateParams::new(4)).unwrap();
    for k in 0..d.n_samples() {
        // The taps sum to 1 and are symmetric, and the odd reflection
        // continues a line: every output is the line (to rounding).
        let exact = 2.0 - 0.01 * (4 * k) as f64;
        assert!((d.sample(k)[0] - exact).abs() <= 1e-12, "sample {k}");
    }
    assert_eq!(d.channels(), r.channels());
    for bad in [
        DecimateParams::new(1),
        DecimateParams {
            attenuation_db: 40.0,
            ..DecimateParams::new(2)
        },
        DecimateParams {
            passband: 1.0,
            ..DecimateParams::new(2)
        },
    ] {
        assert!(
            matches!(r.decimate(&bad), Err(Error::InvalidParams { .. })),
            "{bad:?}"
        );
    }
    let short = r.slice_samples(0, 50);
    let e = short.decimate(&DecimateParams::new(10)).unwrap_err();
    assert!(e.to_string().contains("needs more than"), "{e}");
}

#[test]
fn detrending_removes_exact_lines_and_means() {
    let (n, dt) = (257, 0.05);
    let mut v = Vec::new();
    for k in 0..n {
        let t = 2.0 + k as f64 * dt;
        v.extend_from_slice(&[3.0 + 0.5 * t, -1.0 + (2.0 * PI * 1.3 * t).sin()]);
    }
    let r = Record::from_sample_major(
        vec![Channel::new("line", "m"), Channel::new("wave", "m")],
        dt,
        2.0,
        v,
    )
    .unwrap();
    let mut lin = r.clone();
    let fit = lin.detrend(Detrend::Linear);
    // The line: offset at the mid time t̄ = 2 + 128·0.05 = 8.4 s, slope 0.5 m/s.
    assert!((fit[0].0 - (3.0 + 0.5 * 8.4)).abs() < 1e-12, "{:?}", fit[0]);
    assert!((fit[0].1 - 0.5).abs() < 1e-12, "{:?}", fit[0]);
    assert!(lin.data().column(0).iter().all(|x| x.abs() < 1e-12));
    // Mean removal agrees with `remove_mean`.
    let mut a = r.clone();
    let mut b = r.clone();
    let fit = a.detrend(Detrend::Mean);
    let means = b.remove_mean();
    for j in 0..2 {
        assert!((fit[j].0 - means[j]).abs() <= 1e-15 * means[j].abs().max(1.0));
        assert_eq!(fit[j].1, 0.0);
    }
    for (x, y) in a.as_slice().iter().zip(b.as_slice()) {
        assert!((x - y).abs() <= 1e-14);
    }
}

#[test]
fn channels_are_selected_by_glob_pattern() {
    let names = [
        "Time_x", "TipDxc1", "TipDxc2", "TipDyc1", "TipDxc3", "RootMyc1",
    ];
    let channels: Vec<Channel> = names.iter().map(|n| Channel::unitless(*n)).collect();
    let r =
        Record::from_sample_major(channels, 0.1, 0.0, (0..12).map(f64::from).collect()).unwrap();
    let s = r.select_matching(&["*TipDxc*"]).unwrap();
    assert_eq!(s.channel_names(), ["TipDxc1", "TipDxc2", "TipDxc3"]);
    assert_eq!(s.sample(1), [7.0, 8.0, 10.0]);
    let s = r
        .select_matching(&["Root*", "Tip?yc?", "TipDxc1", "*c1"])
        .unwrap();
    assert_eq!(
        s.channel_names(),
        ["RootMyc1", "TipDyc1", "TipDxc1"],
        "pattern order, each once"
    );
    let e = r.select_matching(&["*Blade*"]).unwrap_err();
    assert!(matches!(e, Error::UnknownChannel { .. }), "{e}");
    assert!(glob_match("a*b*c", "aXXbYc") && !glob_match("a*b*c", "aXXbY"));
    assert!(glob_match("*", "") && glob_match("?x", "yx") && !glob_match("?", ""));
}
