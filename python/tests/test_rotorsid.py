"""rotorsid for Python against the rotorsid CLI: the same inputs give the
same JSON documents, number for number (dict equality compares every float
exactly); bad input raises ValueError / OSError with the CLI's message;
records come back as numpy arrays without copies."""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import rotorsid

ROOT = Path(__file__).resolve().parents[2]
DECAY = ROOT / "examples" / "decay.csv"


def _cli_binary() -> Path:
    """The `rotorsid` binary: $ROTORSID_BIN, or built with cargo (a no-op
    after `cargo test --workspace`, which builds it)."""
    given = os.environ.get("ROTORSID_BIN")
    if given:
        return Path(given)
    subprocess.run(
        ["cargo", "build", "--quiet", "-p", "rotorsid-cli", "--bin", "rotorsid"],
        cwd=ROOT,
        check=True,
    )
    return ROOT / "target" / "debug" / "rotorsid"


@pytest.fixture(scope="session")
def cli():
    binary = _cli_binary()

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(binary), *args], cwd=ROOT, capture_output=True, text=True
        )

    return run


def cli_json(cli, tmp_path, *args: str) -> dict:
    out = tmp_path / "cli.json"
    r = cli(*args, "--json", str(out))
    assert r.returncode == 0, r.stderr
    return json.loads(out.read_text())


def cli_error(cli, *args: str) -> str:
    r = cli(*args)
    assert r.returncode == 1, (r.returncode, r.stdout)
    line = r.stderr.strip()
    assert line.startswith("error: "), line
    return line[len("error: ") :]


def decay_columns() -> dict:
    """examples/decay.csv parsed in Python (float() is correctly rounded, as
    the CLI's parser): channel name (unit stripped) -> numpy array."""
    with open(DECAY, newline="") as f:
        rows = list(csv.reader(f))
    names = [h.split(" [")[0] for h in rows[0]]
    values = np.array([[float(v) for v in row] for row in rows[1:]])
    return {name: values[:, j].copy() for j, name in enumerate(names)}


def test_identify_numpy_columns_equal_the_cli_json(cli, tmp_path):
    expected = cli_json(cli, tmp_path, "identify", str(DECAY))
    got = rotorsid.identify(decay_columns())
    assert got == expected
    assert got["kind"] == "time-invariant" and len(got["modes"]) == 3


def test_identify_with_dt_and_no_time_column_equals_the_cli_json(cli, tmp_path):
    cols = decay_columns()
    t = cols.pop("time")
    dt = (t[-1] - t[0]) / (len(t) - 1)  # the CLI's step: (t_last - t_0) / (n - 1)
    expected = cli_json(cli, tmp_path, "identify", str(DECAY), "--states", "q1,q2,q3,q1dot,q2dot,q3dot")
    assert rotorsid.identify(cols, dt=dt, states=["q1", "q2", "q3", "q1dot", "q2dot", "q3dot"]) == expected


def test_identified_modes_match_the_exact_modes_of_the_record(cli, tmp_path):
    # decay.json holds the exact modes of the linear system that made the
    # record, which carries 0.1 % noise: frequencies to 1e-3 relative,
    # damping ratios to 1e-3 absolute (as the CLI's own test of this record)
    rec = rotorsid.read_record(DECAY)
    exact = sorted((m["frequency_hz"], m["damping_ratio"]) for m in rec["metadata"]["exact_modes"])
    got = sorted((m["frequency_hz"], m["damping_ratio"]) for m in rotorsid.identify(rec)["modes"])
    assert len(got) == len(exact) == 3
    for (f, z), (fe, ze) in zip(got, exact):
        assert abs(f - fe) < 1e-3 * fe and abs(z - ze) < 1e-3, (f, fe, z, ze)


def test_identify_era_and_several_records_equal_the_cli_json(cli, tmp_path):
    expected = cli_json(
        cli, tmp_path, "identify", str(DECAY), str(DECAY), "--method", "era",
        "--channels", "q1,q2,q3", "--bootstrap", "20",
    )
    rec = rotorsid.read_record(DECAY)
    got = rotorsid.identify([rec, rec], method="era", channels=["q1", "q2", "q3"], bootstrap=20)
    assert got == expected


def test_linearize_nrel5mw_equals_the_cli_json(cli, tmp_path):
    expected = cli_json(
        cli, tmp_path, "linearize", "--blade", "nrel5mw", "--wind", "8",
        "--rotor-speed", "9", "--pitch", "0",
    )
    got = rotorsid.linearize(blade="nrel5mw", wind=8.0, rotor_speed=9.0, pitch=0.0)
    assert got == expected
    assert got["kind"] == "exact-linearization" and got["rotor_speed_rpm"] == pytest.approx(9.0, rel=1e-15)


def test_bem_equals_the_cli_json(cli, tmp_path):
    expected = cli_json(
        cli, tmp_path, "bem", "--blade", "nrel5mw", "--wind", "8", "--rpm", "9.156", "--pitch", "0",
    )
    assert rotorsid.bem("nrel5mw", wind=8.0, rpm=9.156, pitch=0.0) == expected


def test_bad_input_raises_value_error_with_the_cli_message(cli):
    message = cli_error(cli, "linearize", "--blade", "nrel5mw", "--wind=-1")
    with pytest.raises(ValueError) as e:
        rotorsid.linearize(blade="nrel5mw", wind=-1.0)
    assert str(e.value) == message
    message = cli_error(cli, "identify", str(DECAY), "--groups", "lag=q1", "--groups", "lag=q2")
    with pytest.raises(ValueError) as e:
        rotorsid.identify(rotorsid.read_record(DECAY), groups=["lag=q1", "lag=q2"])
    assert str(e.value) == message and "given twice" in message
    message = cli_error(cli, "bem", "--blade", "nrel5mw", "--wind", "8", "--rpm", "-9", "--pitch", "0")
    with pytest.raises(ValueError) as e:
        rotorsid.bem("nrel5mw", wind=8.0, rpm=-9.0, pitch=0.0)
    assert str(e.value) == message and message.startswith("--rpm -9:")


@pytest.mark.parametrize(
    "data, dt, needle",
    [
        ({"q1": np.ones(10)}, -0.1, "dt = -0.1"),
        ({"q1": np.ones(10)}, None, "dt [s] is required"),
        ({"q1": np.ones(10), "q2": np.ones(9)}, 0.1, "`q2` has 9 samples"),
        ({"q1": np.array([0.0, np.nan, 1.0])}, 0.1, "non-finite value NaN at sample 1"),
        ({"q1": np.ones((3, 2))}, 0.1, "1-D array"),
        ({"time": np.array([0.0, 0.1, 0.25, 0.3]), "q1": np.ones(4)}, None, "off the uniform grid"),
        ("a string", 0.1, "a record must be"),
    ],
)
def test_bad_records_raise_value_error(data, dt, needle):
    with pytest.raises(ValueError) as e:
        rotorsid.identify(data, dt=dt)
    assert needle in str(e.value)


def test_unknown_option_raises_value_error():
    with pytest.raises(ValueError, match="rotorsid bem: .*--no-such-flag"):
        rotorsid._rotorsid.bem_json(["--blade=nrel5mw", "--wind=8", "--rpm=9", "--pitch=0", "--no-such-flag"])
    with pytest.raises(TypeError):
        rotorsid.linearize(blade="nrel5mw", wind=object())


def test_missing_file_raises_os_error(tmp_path):
    with pytest.raises(OSError, match="no-such.csv"):
        rotorsid.read_record(tmp_path / "no-such.csv")


def test_read_record_columns_are_views_of_one_array_read_by_rust():
    rec = rotorsid.read_record(DECAY)
    cols = decay_columns()
    samples = rec["samples"]
    assert samples.dtype == np.float64 and samples.shape == (2001, 6)
    assert rec["channels"] == ["q1", "q2", "q3", "q1dot", "q2dot", "q3dot"]
    assert rec["units"] == ["rad"] * 3 + ["rad/s"] * 3
    assert rec["dt"] == (cols["time"][-1] - cols["time"][0]) / 2000 and rec["t0"] == 0.0
    for name in rec["channels"]:
        column = rec["data"][name]
        assert np.array_equal(column, cols[name])  # the same bits as Python's parse
        assert np.shares_memory(column, samples)  # a view, not a copy
    # the array holds the buffer Rust filled: numpy did not allocate it
    assert not samples.flags.owndata and samples.base is not None


def test_dataframe_input_equals_dict_input():
    pd = pytest.importorskip("pandas")
    cols = decay_columns()
    assert rotorsid.identify(pd.DataFrame(cols)) == rotorsid.identify(cols)
    # a record as a DataFrame indexed by time, its columns the record's own
    rec = rotorsid.read_record(DECAY)
    df = rotorsid.to_dataframe(rec)
    assert df.index.name == "time" and list(df.columns) == rec["channels"]
    assert rotorsid.identify(df.reset_index()) == rotorsid.identify(rec)


def test_floquet_flaplag_equals_the_cli_json(cli, tmp_path):
    expected = cli_json(cli, tmp_path, "floquet", "--case", "flaplag", "--param", "gamma=6", "--revolutions", "2")
    got = rotorsid.floquet(case="flaplag", param={"gamma": 6.0}, revolutions=2)
    assert got == expected


def test_simulate_record_equals_the_cli_csv_and_sidecar(cli, tmp_path):
    out = tmp_path / "decay.csv"
    r = cli(
        "simulate", "--blade", "nm80", "--wind", "10", "--duration", "1", "--sample-rate", "200",
        "--out", str(out),
    )
    assert r.returncode == 0, r.stderr
    from_cli = rotorsid.read_record(out)
    got = rotorsid.simulate("nm80", wind=10.0, duration=1.0, sample_rate=200.0)
    assert got["channels"] == from_cli["channels"] and got["dt"] == from_cli["dt"]
    # the CSV holds shortest round-trip decimals: reading it back gives the same bits
    assert np.array_equal(got["samples"], from_cli["samples"])
    # the metadata as the CLI wrote it in the sidecar (read by Python's exact
    # float parser: serde_json's default parser may be 1 ulp off)
    sidecar = json.loads(out.with_suffix(".json").read_text())
    assert got["metadata"] == sidecar["metadata"]
    assert not got["samples"].flags.owndata  # numpy holds the Rust buffer


def test_analyze_summary_equals_the_cli_summary_json_for_any_thread_count(cli, tmp_path):
    out = tmp_path / "results"
    r = cli(
        "analyze", "--winds", "8,12", "--duration", "2", "--wake", "frozen", "--no-records",
        "--no-plots", "--quiet", "--out", str(out), "--threads", "2",
    )
    assert r.returncode == 0, r.stderr
    expected = json.loads((out / "summary.json").read_text())
    got = rotorsid.analyze(winds=[8.0, 12.0], duration=2.0, wake="frozen", threads=1)
    assert got == expected
    with pytest.raises(ValueError, match="--out would write a file"):
        rotorsid.analyze(winds=[8.0], duration=2.0, out=str(tmp_path / "x"))
