//! `rotorsid simulate`: integrate a multibody model file with RK4 (the
//! Hamiltonian form) and write q, q̇ and named points as a capture CSV.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use rotorsid_integrate::{Rk4Params, Rk4Work, System, rk4_integrate};
use rotorsid_multibody::{Data, Model, hamiltonian_derivative, kinematics_hamiltonian, momentum};

/// Arguments of `rotorsid simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The model file (TOML, format in rotorsid-multibody's `file` docs).
    #[arg(long, required_unless_present = "blade", conflicts_with = "blade")]
    pub model: Option<PathBuf>,
    /// The aero-elastic blade instead of a model file (module cmd_blade).
    #[command(flatten)]
    pub blade: crate::cmd_blade::BladeSimArgs,
    /// Simulated time [s].
    #[arg(long, default_value_t = 40.0)]
    pub duration: f64,
    /// RK4 step [s].
    #[arg(long, default_value_t = 0.0005)]
    pub dt: f64,
    /// Output sample rate [Hz]; 1/(dt · rate) must be a whole number of steps.
    #[arg(long, default_value_t = 2000.0)]
    pub sample_rate: f64,
    /// Output record: CSV, or Parquet (with a JSON sidecar) when the name
    /// ends in `.parquet`.
    #[arg(long)]
    pub out: PathBuf,
    /// Initial hinge angles [rad], overriding the file's `initial_deg`:
    /// `q1=0.01,e1_flap1=0.02` (1-based DOF index or body name).
    #[arg(long)]
    pub initial: Option<String>,
    /// Named points whose hub-frame positions are written (comma-separated; `all` for every point).
    #[arg(long)]
    pub points: Option<String>,
}

/// The model and its scratch as an RK4 system in the Hamiltonian form `[q, p]`.
pub struct HamiltonianSystem<'a> {
    /// The model.
    pub model: &'a Model,
    /// Its scratch.
    pub data: Data,
}

impl System for HamiltonianSystem<'_> {
    fn dim(&self) -> usize {
        2 * self.model.n_dof()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        hamiltonian_derivative(self.model, &mut self.data, t, x, dxdt);
    }
}

/// Apply `--initial` assignments to `q`.
pub fn parse_initial(model: &Model, spec: &str, q: &mut [f64]) -> Result<()> {
    // the name each DOF was set by, to refuse a DOF named twice
    let mut set_by: Vec<Option<String>> = vec![None; model.n_dof()];
    for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (key, value) = item
            .split_once('=')
            .with_context(|| format!("--initial: `{item}` is not NAME=VALUE"))?;
        let value: f64 = value
            .trim()
            .parse()
            .with_context(|| format!("--initial: `{value}` is not a number"))?;
        let key = key.trim();
        if key.is_empty() {
            bail!("--initial: `{item}`: the body or DOF name before `=` is empty");
        }
        let idx = if let Some(i) = model.body_index(key) {
            i
        } else if let Some(k) = key.strip_prefix('q').and_then(|s| s.parse::<usize>().ok()) {
            if k == 0 || k > model.n_dof() {
                bail!("--initial: `{key}`: the model has q1..q{}", model.n_dof());
            }
            k - 1
        } else {
            bail!("--initial: no body or DOF called `{key}`");
        };
        if !value.is_finite() {
            bail!(
                "--initial: `{key}` = {} is not finite",
                crate::args::number(value)
            );
        }
        if let Some(first) = &set_by[idx] {
            bail!(
                "--initial: `{key}` and `{first}` both set q{} (a DOF named twice)",
                idx + 1
            );
        }
        set_by[idx] = Some(key.to_string());
        q[idx] = value;
    }
    Ok(())
}

/// Run `rotorsid simulate`.
pub fn run(args: SimulateArgs) -> Result<()> {
    crate::args::refuse_output_that_is_an_input(
        "--out",
        &args.out,
        crate::args::model_and_blade_inputs(
            args.model.as_deref(),
            args.blade.common.blade.as_deref(),
        ),
    )?;
    if args.blade.common.blade.is_some() {
        return crate::cmd_blade::simulate(
            &args.blade,
            args.duration,
            args.dt,
            args.sample_rate,
            &args.out,
        );
    }
    let model_path = args
        .model
        .clone()
        .context("--model or --blade is required")?;
    let file = rotorsid_multibody::read_model_file(&model_path)?;
    let model = &file.model;
    let n = model.n_dof();
    if !(args.dt > 0.0 && args.dt.is_finite()) {
        bail!("--dt {} must be > 0", crate::args::number(args.dt));
    }
    if !(args.duration > 0.0 && args.duration.is_finite()) {
        bail!(
            "--duration {} must be > 0",
            crate::args::number(args.duration)
        );
    }
    if !(args.sample_rate > 0.0 && args.sample_rate.is_finite()) {
        bail!(
            "--sample-rate {} must be > 0",
            crate::args::number(args.sample_rate)
        );
    }
    let every_f = 1.0 / (args.dt * args.sample_rate);
    let every = every_f.round() as usize;
    if every == 0 || (every_f - every as f64).abs() > 1e-9 * every_f {
        bail!(
            "--sample-rate {} Hz is not a whole fraction of 1/dt = {} Hz",
            crate::args::number(args.sample_rate),
            crate::args::number(1.0 / args.dt)
        );
    }
    let n_steps = crate::args::whole_steps(args.duration, args.dt)?;
    let mut q0 = file.initial_q.clone();
    if let Some(spec) = &args.initial {
        parse_initial(model, spec, &mut q0)?;
    }
    let points: Vec<usize> = match args.points.as_deref() {
        None => Vec::new(),
        Some("all") => (0..model.points().len()).collect(),
        Some(list) => list
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|name| {
                model
                    .point_index(name)
                    .with_context(|| format!("--points: no point called `{name}`"))
            })
            .collect::<Result<_>>()?,
    };
    let mut data = Data::new(model);
    let mut p0 = vec![0.0; n];
    momentum(model, &mut data, 0.0, &q0, &vec![0.0; n], &mut p0);
    let mut x: Vec<f64> = q0.iter().copied().chain(p0).collect();

    // Channels: time, q, q̇, point positions in the hub frame.
    let mut header = vec!["time [s]".to_string()];
    for b in model.bodies() {
        header.push(format!("{} [rad]", b.name));
    }
    for b in model.bodies() {
        header.push(format!("{}_dot [rad/s]", b.name));
    }
    for &k in &points {
        let name = &model.points()[k].name;
        for axis in ["x", "y", "z"] {
            header.push(format!("{name}_{axis}_hub [m]"));
        }
    }
    let n_samples = n_steps / every + 1;
    let width = header.len();
    crate::args::check_record_memory("--duration, --sample-rate", n_samples as f64, width)?;
    let mut rows = vec![0.0; n_samples * width];
    let mut sys = HamiltonianSystem { model, data };
    let mut out_data = Data::new(model);
    let mut work = Rk4Work::new(2 * n);
    let params = Rk4Params {
        dt: args.dt,
        n_steps,
        observe_every: every,
        bound: Some(1e12),
    };
    rk4_integrate(&mut sys, &mut work, &params, 0.0, &mut x, |_, k, t, x| {
        kinematics_hamiltonian(model, &mut out_data, t, x);
        let row = &mut rows[k * width..(k + 1) * width];
        row[0] = t;
        row[1..=n].copy_from_slice(&x[..n]);
        row[n + 1..=2 * n].copy_from_slice(out_data.qdot());
        for (j, &pk) in points.iter().enumerate() {
            let r = out_data.point_position_hub(pk);
            row[2 * n + 1 + 3 * j..2 * n + 4 + 3 * j].copy_from_slice(r.as_slice());
        }
    })
    .with_context(|| format!("simulating {}", model_path.display()))?;
    if rotorsid_capture::is_parquet_path(&args.out) {
        // the same channels as a record: Parquet with its JSON sidecar
        let channels = header[1..]
            .iter()
            .map(|h| {
                let (name, unit) = h.split_once(" [").unwrap_or((h, "]"));
                rotorsid_capture::Channel::new(name, unit.trim_end_matches(']'))
            })
            .collect();
        let values = rows.chunks(width).flat_map(|r| &r[1..]).copied().collect();
        let dt = args.dt * every as f64;
        let record = rotorsid_capture::Record::from_sample_major(channels, dt, 0.0, values)?;
        rotorsid_capture::write_parquet(&record, &args.out)?;
    } else {
        rotorsid_capture::write_atomic_with(&args.out, |w| {
            writeln!(w, "{}", header.join(","))?;
            for row in rows.chunks(width) {
                let line: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
                writeln!(w, "{}", line.join(","))?;
            }
            Ok(())
        })?;
    }
    eprintln!(
        "simulated {} s of {} ({n} DOF) in {n_steps} steps; wrote {n_samples} samples to {}",
        args.duration,
        model_path.display(),
        args.out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const PENDULUM: &str = r#"gravity = [0.0, 0.0, -9.81]
[hub]
speed_rpm = 0.0
[[body]]
name = "bob"
mass = 1.0
com = [0.0, 0.0, -1.0]
inertia = [1e-4, 1e-4, 1e-6]
axis = [0.0, 1.0, 0.0]
position = [0.0, 0.0, 0.0]
stiffness = 0.0
initial_deg = 10.0
[[body.point]]
name = "tip"
position = [0.0, 0.0, -1.0]
"#;

    /// 1 s of the pendulum from q1 = 0.2 rad at 100 Hz, its tip recorded, into `out`.
    fn run_pendulum(model: &std::path::Path, out: &std::path::Path) {
        run(SimulateArgs {
            model: Some(model.to_path_buf()),
            blade: crate::cmd_blade::BladeSimArgs::none(),
            duration: 1.0,
            dt: 1e-3,
            sample_rate: 100.0,
            out: out.to_path_buf(),
            initial: Some("q1=0.2".into()),
            points: Some("tip".into()),
        })
        .unwrap();
    }

    /// `--out x.parquet` writes the same channels and the same bits as
    /// the CSV, both read back by capture's one reader.
    #[test]
    fn simulate_writes_parquet_by_extension_with_the_csv_values() {
        let dir = tempfile::tempdir().unwrap();
        let model = dir.path().join("p.toml");
        std::fs::write(&model, PENDULUM).unwrap();
        let sim = |out: &std::path::Path| {
            run_pendulum(&model, out);
            rotorsid_capture::read_record(out).unwrap()
        };
        let csv = sim(&dir.path().join("run.csv"));
        let pq = sim(&dir.path().join("run.parquet"));
        assert!(dir.path().join("run.json").is_file());
        assert_eq!(pq.channels(), csv.channels());
        assert_eq!(pq.n_samples(), 101);
        assert!((pq.dt() - 0.01).abs() < 1e-15, "{}", pq.dt());
        let bits = |r: &rotorsid_capture::Record| -> Vec<u64> {
            r.as_slice().iter().map(|v| v.to_bits()).collect()
        };
        assert_eq!(bits(&pq), bits(&csv));
    }

    #[test]
    fn simulate_writes_capture_csv_and_linearize_writes_modes() {
        let dir = tempfile::tempdir().unwrap();
        let model = dir.path().join("p.toml");
        std::fs::write(&model, PENDULUM).unwrap();
        let out = dir.path().join("run.csv");
        run_pendulum(&model, &out);
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "time [s],bob [rad],bob_dot [rad/s],tip_x_hub [m],tip_y_hub [m],tip_z_hub [m]"
        );
        let first: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(first[..3], [0.0, 0.2, 0.0]);
        assert_eq!(text.lines().count(), 102);
        let json = dir.path().join("modes.json");
        crate::cmd_linearize::run(crate::cmd_linearize::LinearizeArgs {
            model: Some(model),
            rotor: None,
            mbc: false,
            mbc_azimuths: 1,
            blade: crate::cmd_blade::BladeLinArgs::none(),
            json: Some(json.clone()),
            time: 0.0,
            tolerance: 1e-10,
        })
        .unwrap();
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
        let f = v["modes"][0]["frequency_hz"].as_f64().unwrap();
        // point-mass pendulum of 1 m with I_c = 1e-4: ω² = g / (1 + 1e-4)
        let exact = (9.81_f64 / (1.0 + 1e-4)).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((f - exact).abs() < 1e-7 * exact, "{f} vs {exact}");
    }

    #[test]
    fn bad_arguments_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let model = dir.path().join("p.toml");
        std::fs::write(&model, PENDULUM).unwrap();
        let args = |rate: f64, init: &str| SimulateArgs {
            model: Some(model.clone()),
            blade: crate::cmd_blade::BladeSimArgs::none(),
            duration: 1.0,
            dt: 1e-3,
            sample_rate: rate,
            out: dir.path().join("x.csv"),
            initial: Some(init.into()),
            points: None,
        };
        assert!(run(args(300.0, "q1=0.1")).is_err());
        assert!(run(args(100.0, "q2=0.1")).is_err());
        assert!(run(args(100.0, "nobody=0.1")).is_err());
        assert!(run(args(100.0, "q1")).is_err());
        let e = run(args(100.0, "q1=0.1, =0.2")).unwrap_err().to_string();
        assert!(
            e.contains("`=0.2`: the body or DOF name before `=` is empty"),
            "{e}"
        );
    }
}
