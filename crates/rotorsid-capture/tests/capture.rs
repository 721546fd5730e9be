//! Records, operations, CSV/JSON round trips, every malformed-CSV error, and no panic on arbitrary bytes.

use std::path::Path;

use proptest::prelude::*;
use rotorsid_capture::*;

fn parse(text: &str) -> Result<Record, Error> {
    parse_csv(
        text.as_bytes(),
        Some(Path::new("run.csv")),
        &CsvParams::default(),
    )
}

/// The error's Display and its location (line, column).
fn err(text: &str) -> (Error, String, usize, usize) {
    let e = parse(text).unwrap_err();
    let (l, c) = e.location().map(|l| (l.line, l.column)).unwrap_or((0, 0));
    let s = e.to_string();
    (e, s, l, c)
}

#[test]
fn every_malformed_case_names_file_line_and_column() {
    // ragged row: fewer fields (column of the first missing field)
    let (e, s, l, c) = err("time,a,b\n0,1,2\n0.1,1\n");
    assert!(
        matches!(
            e,
            Error::Ragged {
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{s}"
    );
    assert_eq!((l, c), (3, 3));
    assert_eq!(s, "run.csv:3:3: expected 3 fields, found 2");
    // ragged row: more fields
    let (e, _, l, c) = err("time,a\n0,1\n0.1,1,5\n");
    assert!(matches!(e, Error::Ragged { found: 3, .. }));
    assert_eq!((l, c), (3, 3));
    // non-numeric
    let (e, s, l, c) = err("time,a,b\n0,1,2\n0.1,1,abc\n");
    assert!(matches!(e, Error::NotNumeric { .. }));
    assert_eq!((l, c), (3, 3));
    assert_eq!(s, "run.csv:3:3: not a number: `abc`");
    // empty field
    let (e, _, l, c) = err("time,a,b\n0,,2\n");
    assert!(matches!(e, Error::NotNumeric { .. }));
    assert_eq!((l, c), (2, 2));
    // non-finite
    for bad in ["NaN", "inf", "-inf", "1e999"] {
        let (e, _, l, c) = err(&format!("time,a\n0,1\n0.1,{bad}\n"));
        assert!(matches!(e, Error::NonFinite { .. }), "{bad}: {e}");
        assert_eq!((l, c), (3, 2));
    }
    // non-uniform time step beyond the tolerance (a missing sample)
    let (e, s, l, c) = err("time,a\n0,1\n0.1,1\n0.2,1\n0.4,1\n");
    assert!(matches!(e, Error::NonUniformTime { .. }), "{s}");
    assert_eq!((l, c), (5, 1));
    // non-increasing time
    let (e, _, l, c) = err("time,a\n0.1,1\n0.1,1\n");
    assert!(matches!(e, Error::NonIncreasingTime { .. }));
    assert_eq!((l, c), (3, 1));
    // missing time column
    let (e, _, l, c) = err("t,a\n0,1\n");
    assert!(matches!(e, Error::MissingTime { .. }));
    assert_eq!((l, c), (1, 1));
    let (e, _, _, _) = err("time [ms],a\n0,1\n1,1\n");
    assert!(matches!(e, Error::MissingTime { .. }));
    // missing channel names
    let (e, _, l, c) = err("time\n0\n");
    assert!(matches!(e, Error::NoChannels { .. }));
    assert_eq!((l, c), (1, 1));
    // empty channel name
    let (e, _, l, c) = err("time,a,,b\n0,1,2,3\n");
    assert!(matches!(e, Error::EmptyChannelName { .. }));
    assert_eq!((l, c), (1, 3));
    let (e, _, _, c) = err("time,a, [rad]\n0,1,2\n");
    assert!(matches!(e, Error::EmptyChannelName { .. }));
    assert_eq!(c, 3);
    // duplicated channel name (also with different units)
    let (e, s, l, c) = err("time,a [m],b,a [rad]\n0,1,2,3\n");
    assert!(
        matches!(
            e,
            Error::DuplicateChannel {
                first_column: 2,
                ..
            }
        ),
        "{s}"
    );
    assert_eq!((l, c), (1, 4));
    let (e, _, _, _) = err("time,time\n0,1\n");
    assert!(matches!(
        e,
        Error::DuplicateChannel {
            first_column: 1,
            ..
        }
    ));
    // malformed unit
    let (e, _, l, c) = err("time,a [m\n0,1\n");
    assert!(matches!(e, Error::BadUnit { .. }));
    assert_eq!((l, c), (1, 2));
    let (e, _, _, _) = err("time,a ]m[\n0,1\n");
    assert!(matches!(e, Error::BadUnit { .. }));
    // empty file, blank file, header only
    for text in ["", "\n\n", "\r\n"] {
        let (e, s, _, _) = err(text);
        assert!(matches!(e, Error::EmptyFile { .. }), "{text:?}");
        assert_eq!(
            s,
            "run.csv:1: empty file (expected a header `time,<name> [unit],...`)"
        );
    }
    let (e, _, _, _) = err("time,a\n");
    assert!(matches!(e, Error::NoSamples { .. }));
    // not UTF-8 (in the 2nd field of line 2)
    let e = parse_csv(b"time,a\n0,\xff\n", None, &CsvParams::default()).unwrap_err();
    assert_eq!(e.location().map(|l| (l.line, l.column)), Some((2, 2)));
    assert!(matches!(e, Error::NotUtf8 { .. }));
    // a requested channel that does not exist
    let r = parse("time,a,b\n0,1,2\n0.1,1,2\n").unwrap();
    let e = r.select(&["a", "zz"]).unwrap_err();
    assert!(matches!(e, Error::UnknownChannel { .. }));
    assert_eq!(e.to_string(), "run.csv:1: no channel `zz` (channels: a, b)");
}

#[test]
fn header_units_line_ends_and_whitespace() {
    let r = parse("\u{feff}time [s], q1 [rad] ,q2,  v [m/s]\r\n0, 1, 2, 3\r\n0.5,4,5,6\r\n\r\n")
        .unwrap();
    assert_eq!(r.channel_names(), ["q1", "q2", "v"]);
    assert_eq!(r.channels()[0].unit.as_deref(), Some("rad"));
    assert_eq!(r.channels()[1].unit, None);
    assert_eq!(r.channels()[2].unit.as_deref(), Some("m/s"));
    assert_eq!((r.n_samples(), r.dt(), r.t0()), (2, 0.5, 0.0));
    assert_eq!(r.sample(1), [4.0, 5.0, 6.0]);
    assert_eq!(r.source(), Some(Path::new("run.csv")));
}

#[test]
fn time_tolerance_is_relative_to_the_first_step() {
    // Times printed to 4 decimals of a 1/3 s step: within 1e-3 relative.
    let text = "time,a\n0,1\n0.3333,1\n0.6667,1\n1.0000,1\n";
    let r = parse(text).unwrap();
    assert!((r.dt() - 1.0 / 3.0).abs() < 1e-12);
    let strict = CsvParams {
        time_tolerance: 1e-6,
    };
    assert!(matches!(
        parse_csv(text.as_bytes(), None, &strict),
        Err(Error::NonUniformTime { .. })
    ));
}

fn sample_record() -> Record {
    let n = 50;
    let mut v = Vec::new();
    for k in 0..n {
        let t = k as f64 * 0.01;
        v.extend_from_slice(&[
            (3.0 * t).sin() + 2.0,
            1e-20 * k as f64,
            -1.5e12 + 0.1 * t,
            1.0 / 3.0,
        ]);
    }
    let mut r = Record::from_sample_major(
        vec![
            Channel::new("q1", "rad"),
            Channel::unitless("tiny"),
            Channel::new("big", "N"),
            Channel::unitless("third"),
        ],
        0.01,
        0.25,
        v,
    )
    .unwrap();
    r.metadata
        .insert("wind_speed_m_s".into(), serde_json::json!(7.0));
    // numbers whose shortest representation serde_json's default parser
    // reads back 1 ulp off (the workspace turns on `float_roundtrip`)
    r.metadata.insert(
        "seventeen_digits".into(),
        serde_json::json!([21.291890726713458, 47.961756426982596, 9.243132512813593]),
    );
    r
}

#[test]
fn csv_and_json_round_trip_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let r = sample_record();
    write_csv(&r, &path).unwrap();
    assert!(dir.path().join("run.json").is_file());
    let back = read_csv(&path, &CsvParams::default()).unwrap();
    assert_eq!(back.channels(), r.channels());
    assert_eq!(back.as_slice(), r.as_slice(), "samples differ");
    assert_eq!(back.t0(), r.t0());
    assert_eq!(back.dt().to_bits(), r.dt().to_bits());
    assert_eq!(back.metadata, r.metadata);
    // No temporary files left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn a_malformed_sidecar_is_reported_with_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    write_csv(&sample_record(), &path).unwrap();
    std::fs::write(dir.path().join("run.json"), "{\n  \"channels\": [,]\n}").unwrap();
    let e = read_csv(&path, &CsvParams::default()).unwrap_err();
    match e {
        Error::Metadata { line, column, .. } => assert_eq!((line, column), (2, 16)), // the `,` after `[`
        other => panic!("{other}"),
    }
}

#[test]
fn a_failed_write_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    // Target inside a missing directory: error, nothing created.
    let path = dir.path().join("missing").join("run.csv");
    assert!(matches!(
        write_csv(&sample_record(), &path),
        Err(Error::Io { .. })
    ));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // Overwriting replaces the old content completely.
    let path = dir.path().join("out.csv");
    write_atomic(&path, b"old content that is long\n").unwrap();
    write_atomic(&path, b"new\n").unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), b"new\n");
    // A directory in the way: the rename fails and the temporary file is removed.
    let blocker = dir.path().join("blocked.csv");
    std::fs::create_dir(&blocker).unwrap();
    std::fs::write(blocker.join("x"), b"x").unwrap();
    assert!(write_atomic(&blocker, b"data").is_err());
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn mean_removal_subtraction_trim_and_selection() {
    let r = sample_record();
    let mut m = r.clone();
    let means = m.remove_mean();
    for j in 0..4 {
        let col = m.data().column(j).to_vec();
        let mean: f64 = col.iter().sum::<f64>() / col.len() as f64;
        assert!(
            mean.abs() <= 1e-12 * means[j].abs().max(1.0),
            "channel {j}: mean {mean}"
        );
    }
    // steady-state subtraction (one-sample reference)
    let steady = Record::from_sample_major(
        r.channels().to_vec(),
        1.0,
        0.0,
        vec![2.0, 0.0, -1.5e12, 1.0 / 3.0],
    )
    .unwrap();
    let mut p = r.clone();
    p.subtract(&steady).unwrap();
    assert_eq!(p.sample(0)[3], 0.0);
    assert!((p.sample(10)[0] - (0.3f64).sin()).abs() < 1e-15);
    // aligned reference: a record minus itself is zero; a later window too
    let mut z = r.trim(0.35, 0.5).unwrap();
    assert_eq!(z.t0(), 0.35);
    assert_eq!(z.n_samples(), 16);
    z.subtract(&r).unwrap();
    assert!(z.as_slice().iter().all(|&v| v == 0.0));
    // out of range / off grid
    let mut late = r.clone();
    assert!(matches!(
        late.subtract(&r.trim(0.3, 0.4).unwrap()),
        Err(Error::Mismatch { .. })
    ));
    // periodic steady response: a 10-sample period tiled
    let period = r.slice_samples(0, 10);
    let mut q = r.clone();
    q.subtract_periodic(&period).unwrap();
    for k in 0..r.n_samples() {
        let want: Vec<f64> = r
            .sample(k)
            .iter()
            .zip(period.sample(k % 10))
            .map(|(a, b)| a - b)
            .collect();
        assert_eq!(q.sample(k), want.as_slice());
    }
    // selection in the requested order
    let s = r.select(&["third", "q1"]).unwrap();
    assert_eq!(s.channel_names(), ["third", "q1"]);
    assert_eq!(s.sample(3), [r.sample(3)[3], r.sample(3)[0]]);
    assert!(r.trim(10.0, 11.0).is_err());
}

#[test]
fn stacking_keeps_records_apart_and_checks_them() {
    let r = sample_record();
    let a = r.trim(0.25, 0.5).unwrap();
    let b = r.trim(0.5, 0.7).unwrap();
    let ex = Experiments::new(vec![a.clone(), b.clone()]).unwrap();
    assert_eq!(ex.pair_count(), (a.n_samples() - 1) + (b.n_samples() - 1));
    let other = r.select(&["q1"]).unwrap();
    assert!(matches!(
        Experiments::new(vec![a.clone(), other]),
        Err(Error::Mismatch { .. })
    ));
    let coarse =
        Record::from_sample_major(r.channels().to_vec(), 0.02, 0.0, r.as_slice()[..8].to_vec())
            .unwrap();
    assert!(matches!(
        Experiments::new(vec![a, coarse]),
        Err(Error::Mismatch { .. })
    ));
    assert!(Experiments::new(vec![]).is_err());
}

#[test]
fn recorder_reserves_once_and_checks_time() {
    let mut rec = Recorder::new(
        vec![Channel::unitless("x"), Channel::unitless("v")],
        0.5,
        1.0,
        4,
    )
    .unwrap();
    for k in 0..4 {
        rec.push_with(1.0 + 0.5 * k as f64, |row| {
            row[0] = k as f64;
            row[1] = -(k as f64);
        });
    }
    let r = rec.finish().unwrap();
    assert_eq!(r.sample(3), [3.0, -3.0]);
    assert_eq!(r.time(3), 2.5);
    assert!(
        Recorder::new(
            vec![Channel::unitless("x"), Channel::unitless("x")],
            0.5,
            0.0,
            1
        )
        .is_err()
    );
    let mut bad = Recorder::new(vec![Channel::unitless("x")], 0.5, 0.0, 1).unwrap();
    bad.push(0.0, &[f64::NAN]);
    assert!(bad.finish().is_err());
}

#[test]
#[should_panic(expected = "expected 0.5 s")]
fn recorder_rejects_a_skipped_sample() {
    let mut rec = Recorder::new(vec![Channel::unitless("x")], 0.5, 0.0, 4).unwrap();
    rec.push(0.0, &[1.0]);
    rec.push(1.0, &[1.0]);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, .. ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let _ = parse_csv(&bytes, None, &CsvParams::default());
        let _ = parse_delimited(&bytes, None, &CsvParams::default());
    }

    #[test]
    fn csv_like_text_never_panics(text in "[time,a-c0-9.eE+\\-\\[\\] \r\nNaif]{0,200}") {
        let _ = parse_csv(text.as_bytes(), None, &CsvParams::default());
        let _ = parse_delimited(text.as_bytes(), None, &CsvParams::default());
    }

    #[test]
    fn quoted_tab_text_never_panics(text in "[Time\"(),a-c0-9.eE+\\-\\[\\] \t\r\n;_sNaif]{0,200}") {
        let _ = parse_csv(text.as_bytes(), None, &CsvParams::default());
        let _ = parse_delimited(text.as_bytes(), None, &CsvParams::default());
    }

    #[test]
    fn valid_records_round_trip(values in proptest::collection::vec(-1e6f64..1e6, 4..60), dt in 1e-4f64..1.0, t0 in -10.0f64..10.0) {
        let n = values.len() / 2 * 2;
        let r = Record::from_sample_major(vec![Channel::unitless("a"), Channel::new("b", "m")], dt, t0, values[..n].to_vec()).unwrap();
        let back = parse_csv(to_csv_string(&r).as_bytes(), None, &CsvParams::default()).unwrap();
        prop_assert_eq!(back.as_slice(), r.as_slice());
        prop_assert!((back.dt() - dt).abs() <= 1e-9 * dt);
    }
}

#[test]
fn unusable_time_tolerance_and_missing_file_are_clear_errors() {
    for tol in [-1.0, f64::NAN, f64::INFINITY] {
        let e = parse_csv(
            b"time,a\n0,1\n0.1,2\n",
            None,
            &CsvParams {
                time_tolerance: tol,
            },
        )
        .unwrap_err();
        assert!(matches!(e, Error::InvalidParams { .. }), "{tol}: {e}");
    }
    let dir = tempfile::tempdir().unwrap();
    let e = read_csv(&dir.path().join("none.csv"), &CsvParams::default()).unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e}");
    assert!(e.to_string().contains("none.csv: "), "{e}");
    // The operating-system error is in the message and not chained again as
    // a source (an `anyhow` `{:#}` chain would print it twice).
    assert!(std::error::Error::source(&e).is_none());
}

#[test]
fn quoted_fields_and_crlf_read_like_plain_ones() {
    let plain = parse("time,a [m],b\n0,1,2\n0.5,3,4\n").unwrap();
    // Quoted header and data fields, a doubled quote inside a name, CRLF.
    let quoted = parse("\"time\",\"a [m]\",\"b\"\r\n\"0\",\"1\",2\r\n0.5,\"3\",\"4\"\r\n").unwrap();
    assert_eq!(quoted.channels(), plain.channels());
    assert_eq!(quoted.as_slice(), plain.as_slice());
    assert_eq!(quoted.dt(), plain.dt());
    let r = parse("time,\"x, y [m]\",\"say \"\"hi\"\"\"\n0,1,2\n1,3,4\n").unwrap();
    assert_eq!(r.channel_names(), ["x, y", "say \"hi\""]);
    assert_eq!(r.channels()[0].unit.as_deref(), Some("m"));
    // A comma inside quotes is not a delimiter: still 3 fields, and the
    // quoted number is not a number.
    let (e, _, l, c) = err("time,a,b\n0,\"1,5\",2\n");
    assert!(matches!(e, Error::NotNumeric { .. }), "{e}");
    assert_eq!((l, c), (2, 2));
    // Line numbers count the lines inside a quoted field.
    let (e, _, l, c) = err("time,\"a\nb\",c\n0,1,x\n");
    assert!(matches!(e, Error::NotNumeric { .. }), "{e}");
    assert_eq!((l, c), (3, 3));
}

#[test]
fn other_tools_tables_tab_whitespace_semicolon_and_units_rows() {
    let want = parse("time,a [m],b [rad]\n0,1,2\n0.5,3,4\n1,5,6\n").unwrap();
    let texts = [
        "Time\ta [m]\tb [rad]\n0\t1\t2\n0.5\t3\t4\n1\t5\t6\n",
        "  Time   a   b\n  (s)  (m)  (rad)\n 0  1  2\n  0.5 3   4\r\n1\t5 6\n",
        "time [s];a_[m];b (rad)\n0;1;2\n0.5;3;4\n1;5;6\n",
        "A title line\nanother, with a comma\nTime,a,b\ns,m,rad\n0,1,2\n0.5,3,4\n1,5,6\n",
        "Time_[s] a_[m] b_[rad]\n0.0000 1.000E+00 2\n0.5000 3 4\n1.0000 5 6\n",
        "Time [s]  a [m]  b (rad)\n0 1 2\n0.5 3 4\n1 5 6\n",
    ];
    for text in texts {
        let r = parse_delimited(text.as_bytes(), None, &CsvParams::default())
            .unwrap_or_else(|e| panic!("{text:?}: {e}"));
        assert_eq!(r.channels(), want.channels(), "{text:?}");
        assert_eq!(r.as_slice(), want.as_slice(), "{text:?}");
        assert_eq!((r.t0(), r.dt()), (want.t0(), want.dt()), "{text:?}");
    }
    // A semicolon table whose header has one channel name: given delimiter.
    let r = parse_delimited_with(
        b"time;a\n0;1,5\n1;2,5\n",
        None,
        &CsvParams::default(),
        Delimiter::Byte(b';'),
    );
    assert!(matches!(r, Err(Error::NotNumeric { .. })), "{r:?}");
    // rotorsid's own CSVs read the same through the generic reader.
    let r = sample_record();
    let text = to_csv_string(&r);
    let a = parse(&text).unwrap();
    let b = parse_delimited(text.as_bytes(), None, &CsvParams::default()).unwrap();
    assert_eq!(a.as_slice(), b.as_slice());
    assert_eq!((a.t0(), a.dt()), (b.t0(), b.dt()));
    assert_eq!(a.channels(), b.channels());
}

#[test]
fn other_tools_times_may_be_rounded_to_their_printed_digits_but_not_skip() {
    // A 1/160 s step printed with 4 decimals (OpenFAST's time format):
    // steps 0.0062 and 0.0063 alternate, each time within half a digit.
    let mut text = String::from("Time\tx\n(s)\t(m)\n");
    for k in 0..200 {
        text.push_str(&format!("{:.4}\t{}\n", k as f64 / 160.0, k));
    }
    let r = parse_delimited(text.as_bytes(), None, &CsvParams::default()).unwrap();
    assert!((r.dt() - 1.0 / 160.0).abs() < 1e-6, "{}", r.dt());
    // rotorsid's step rule would reject these times (a 1.6 % step change).
    assert!(matches!(
        parse_csv(
            text.replace('\t', ",")
                .replace("Time", "time")
                .replace("(s),(m)\n", "")
                .as_bytes(),
            None,
            &CsvParams::default()
        ),
        Err(Error::NonUniformTime { .. })
    ));
    // A missing sample is an error naming its line.
    let skipped = "Time x\n0.00 1\n0.10 2\n0.20 3\n0.40 4\n0.50 5\n";
    let e = parse_delimited(
        skipped.as_bytes(),
        Some(Path::new("a.out")),
        &CsvParams::default(),
    )
    .unwrap_err();
    assert!(matches!(e, Error::OffGridTime { .. }), "{e}");
    assert_eq!(e.location().map(|l| l.line), Some(5), "{e}");
    assert!(
        e.to_string().starts_with("a.out:5:1: time 0.4 s is off"),
        "{e}"
    );
    // A slow drift is caught too: step k is 0.1 + 0.004 k/39, each within
    // the 5 % step tolerance of the first, but the times bow away from the
    // straight line by about 0.004·40/8 = 0.02 s > 0.05·0.1 s.
    let drift: String = std::iter::once("Time x\n".to_string())
        .chain((0..40).map(|k| {
            let t = 0.1 * k as f64 + 0.004 * (k * (k + 1)) as f64 / 78.0;
            format!("{t:.6} 0\n")
        }))
        .collect();
    let e = parse_delimited(
        drift.as_bytes(),
        None,
        &CsvParams {
            time_tolerance: 0.05,
        },
    )
    .unwrap_err();
    assert!(matches!(e, Error::OffGridTime { .. }), "{e}");
    // No `Time` header at all.
    let e = parse_delimited(b"t x\n0 1\n", None, &CsvParams::default()).unwrap_err();
    assert!(matches!(e, Error::MissingTime { .. }), "{e}");
    let e = parse_delimited(b"Time [ms] x\n0 1\n1 1\n", None, &CsvParams::default()).unwrap_err();
    assert!(matches!(e, Error::MissingTime { .. }), "{e}");
}
