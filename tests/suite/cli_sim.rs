//! Command-line behaviour of `dynbook simulate`, `inverse` and `learn`: outputs, exit
//! codes, one-line errors and no partial files.

use std::process::{Command, Output};

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("dynbook runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 2, one line on stderr containing every fragment, and no output file.
fn assert_bad(args: &[&str], fragments: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let mut all: Vec<&str> = args.to_vec();
    let out_s = out.to_str().unwrap().to_owned();
    all.extend(["--out", &out_s]);
    let o = dynbook(&all);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    for f in fragments {
        assert!(err.contains(f), "{args:?}: '{f}' missing in {err}");
    }
    assert!(!out.exists(), "{args:?}: partial output written");
}

#[test]
fn simulate_writes_the_trajectory_csv_and_the_energy_plot() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("traj.csv"), dir.path().join("energy.svg"));
    let args = [
        "simulate",
        "builtin:rr-planar",
        "--q0",
        "0.3,1",
        "--t",
        "0.5",
        "--dt",
        "0.01",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ];
    let o = dynbook(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,q1,q2,qd1,qd2,u1,u2,T,U,E"));
    assert_eq!(lines.count(), 51);
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(
        plot.starts_with("<svg") && plot.contains("time t [s]") && plot.contains("total E = T + U")
    );
    // Deterministic bytes.
    let first = (text, plot);
    assert!(dynbook(&args).status.success());
    assert_eq!(
        first,
        (
            std::fs::read_to_string(&csv).unwrap(),
            std::fs::read_to_string(&svg).unwrap()
        )
    );
}

#[test]
fn inverse_torques_replayed_by_simulate_reproduce_the_motion() {
    let dir = tempfile::tempdir().unwrap();
    let u = dir.path().join("u.csv");
    let o = dynbook(&[
        "inverse",
        "builtin:pendulum",
        "--trajectory",
        "quintic",
        "--q1",
        "2",
        "--t",
        "1",
        "--dt",
        "0.002",
        "--out",
        u.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = String::from_utf8_lossy(&o.stdout).into_owned();
    let err: f64 = summary
        .split("max |q_d - q| = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // O(h² ü_d) torque interpolation error: ≈ 2e-5 rad for this 2 rad move in 1 s at h = 2 ms.
    assert!(err < 1e-4, "{summary}");
    let traj = dir.path().join("traj.csv");
    let o = dynbook(&[
        "simulate",
        "builtin:pendulum",
        "--torque",
        u.to_str().unwrap(),
        "--dt",
        "0.002",
        "--out",
        traj.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The last row's q1 is the goal 2 rad (to the reported accuracy).
    let text = std::fs::read_to_string(&traj).unwrap();
    let q1: f64 = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((q1 - 2.0).abs() < 1e-4, "{q1}");
}

#[test]
fn learn_prints_a_decreasing_error_per_trial() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, svg) = (dir.path().join("l.csv"), dir.path().join("l.svg"));
    let o = dynbook(&[
        "learn",
        "builtin:pendulum",
        "--trajectory",
        "quintic",
        "--q1",
        "2",
        "--trials",
        "5",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let e: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(e.len(), 5);
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("trial k"));
}

#[test]
fn bad_inputs_give_one_line_errors_and_exit_2() {
    let p = "builtin:pendulum";
    assert_bad(&["simulate", p, "--dt", "0"], &["--dt", "> 0"]);
    assert_bad(&["simulate", p, "--dt", "-1e-3"], &["--dt", "> 0"]);
    assert_bad(&["simulate", p, "--dt", "NaN"], &["--dt", "finite"]);
    assert_bad(&["simulate", p, "--t", "0"], &["--t", "> 0"]);
    assert_bad(&["simulate", p, "--t", "-2"], &["--t", "> 0"]);
    assert_bad(&["simulate", p, "--q0", "1,2"], &["--q0", "expected 1"]);
    assert_bad(
        &["simulate", "builtin:rr-planar", "--qd0", "1"],
        &["--qd0", "expected 2"],
    );
    assert_bad(
        &["simulate", p, "--q0", "abc"],
        &["--q0", "`abc` is not a number"],
    );
    assert_bad(&["simulate", p, "--q0", "nan"], &["--q0", "finite"]);
    assert_bad(
        &["simulate", p, "--integrator", "euler"],
        &["--integrator", "rk4 or semi-implicit-euler"],
    );
    assert_bad(
        &["simulate", "builtin:scara"],
        &["builtin:scara", "unknown built-in model"],
    );
    assert_bad(
        &["inverse", p, "--trajectory", "cubic"],
        &["--trajectory", "quintic or sine"],
    );
    assert_bad(
        &["inverse", p, "--trajectory", "sine", "--frequency", "0"],
        &["--frequency", "> 0"],
    );
    assert_bad(
        &["inverse", p, "--trajectory", "quintic", "--q1", "1,2"],
        &["--q1", "expected 1"],
    );
    assert_bad(
        &["inverse", p, "--trajectory", "quintic", "--dt", "0"],
        &["--dt", "> 0"],
    );
    assert_bad(
        &["learn", p, "--trajectory", "quintic", "--trials", "0"],
        &["--trials"],
    );
    assert_bad(
        &["learn", p, "--trajectory", "quintic", "--gains", "1"],
        &["--gains", "KP,KD"],
    );
    assert_bad(
        &["learn", p, "--trajectory", "quintic", "--gains", "-1,2"],
        &["--gains", "≥ 0"],
    );
    assert_bad(
        &[
            "learn",
            p,
            "--trajectory",
            "quintic",
            "--tc",
            "0.001",
            "--dt",
            "0.01",
        ],
        &["--dt", "sampling time"],
    );
}

#[test]
fn bad_torque_files_name_the_file_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_owned()
    };
    let cases = [
        (
            write("cols.csv", "t,u1\n0,1\n1,2,3\n"),
            "line 3: 3 columns, but the header has 2",
        ),
        (
            write("nan.csv", "t,u1\n0,1\n1,x\n"),
            "line 3: column 'u1': 'x' is not a number",
        ),
        (write("missing.csv", "t,u2\n0,1\n"), "missing column 'u1'"),
        (write("order.csv", "t,u1\n0,1\n0,2\n"), "strictly increase"),
        (
            write("short.csv", "t,u1\n0,1\n1,1\n"),
            "ends at t = 1 s, before --t 2 s",
        ),
    ];
    for (path, rule) in &cases {
        let mut args = vec!["simulate", "builtin:pendulum", "--torque", path.as_str()];
        if path.ends_with("short.csv") {
            args.extend(["--t", "2"]);
        }
        assert_bad(&args, &[path.as_str(), rule]);
    }
    assert_bad(
        &[
            "simulate",
            "builtin:pendulum",
            "--torque",
            "/nonexistent/u.csv",
        ],
        &["/nonexistent/u.csv", "cannot read"],
    );
}

#[test]
fn robot_files_simulate_like_the_closed_form_models() {
    // Two independent computations of the same pendulum: the TOML file through
    // dynbook::dynamics and the closed form; the CSVs agree to rounding (1e-9 relative).
    let root = env!("CARGO_MANIFEST_DIR");
    let file = format!("{root}/robots/pendulum.toml");
    let a = dynbook(&[
        "simulate", &file, "--q0", "1.5", "--t", "1", "--dt", "0.01", "--format", "csv",
    ]);
    let b = dynbook(&[
        "simulate",
        "builtin:pendulum",
        "--q0",
        "1.5",
        "--t",
        "1",
        "--dt",
        "0.01",
        "--format",
        "csv",
    ]);
    assert!(a.status.success() && b.status.success(), "{}", stderr(&a));
    let parse = |o: &Output| -> Vec<Vec<f64>> {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let (ra, rb) = (parse(&a), parse(&b));
    assert_eq!(ra.len(), 101);
    for (x, y) in ra.iter().flatten().zip(rb.iter().flatten()) {
        assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()), "{x} vs {y}");
    }
    // Overrides reach the model: a heavier link changes the energy.
    let c = dynbook(&[
        "simulate", &file, "--q0", "1.5", "--t", "0.1", "--dt", "0.01", "--set", "m=3", "--format",
        "csv",
    ]);
    assert!(c.status.success(), "{}", stderr(&c));
    assert_ne!(
        String::from_utf8_lossy(&c.stdout).lines().nth(1),
        String::from_utf8_lossy(&a.stdout).lines().nth(1)
    );
    assert_bad(
        &["simulate", "/nonexistent/robot.toml"],
        &["/nonexistent/robot.toml"],
    );
    assert_bad(
        &["learn", &file, "--trajectory", "quintic", "--q0", "1,2"],
        &["--q0", "expected 1"],
    );
}

/// Without --out, `simulate` prints a summary, not the series: a few lines whose final
/// state and energies are those of the last row of the CSV that `--format csv` prints.
#[test]
fn simulate_prints_a_summary_unless_the_series_is_asked_for() {
    let args = [
        "simulate",
        "builtin:rr-planar",
        "--q0",
        "0.3,1",
        "--t",
        "0.5",
    ];
    let table = dynbook(&args);
    assert!(table.status.success(), "{}", stderr(&table));
    let text = String::from_utf8_lossy(&table.stdout).into_owned();
    assert!(text.lines().count() < 20, "{text}");
    let mut with_csv = args.to_vec();
    with_csv.extend(["--format", "csv"]);
    let csv = dynbook(&with_csv);
    assert!(csv.status.success(), "{}", stderr(&csv));
    let csv = String::from_utf8_lossy(&csv.stdout).into_owned();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(csv.lines().count(), 502, "t = 0 and 500 steps");
    let col = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];
    // The table's numbers have six significant digits: within 1e-5 relative of the CSV's.
    let close = |shown: &str, x: f64| {
        let v: f64 = shown.trim_end_matches(',').parse().unwrap();
        (v - x).abs() <= 1e-5 * x.abs().max(1e-12)
    };
    for j in 1..=2 {
        let row = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(&j.to_string()))
            .unwrap_or_else(|| panic!("no row for joint {j}: {text}"));
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert!(close(cells[1], col(&format!("q{j}"))), "{row} vs {last:?}");
        assert!(close(cells[2], col(&format!("qd{j}"))), "{row} vs {last:?}");
    }
    let energies = text.lines().find(|l| l.starts_with("energy (J)")).unwrap();
    let e_t = energies
        .split("E(T) = ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap();
    assert!(close(e_t, col("E")), "{energies} vs {}", col("E"));
    assert!(text.contains("energy drift"), "{text}");
    // The comparison tells states apart: the initial q1 would not pass as the final one.
    assert!(!close("0.3", col("q1")), "the arm moved");
}
