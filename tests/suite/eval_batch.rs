//! `dynbook eval --states`: batch evaluation from CSV, compared with the library at every
//! row and with the one-state `eval --json`; bad rows stop the batch with one line naming
//! the file and the line, and leave no output file.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::process::{Command, Output, Stdio};

use dynbook::dynamics::{self, Data};
use dynbook::robot::Model;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::cli_derive::robot;

fn dynbook(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(args)
        .output()
        .expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `rows` random states of `name` (with q̈ when `qdd`), as CSV lines.
fn states(name: &str, rows: usize, qdd: bool, seed: u64) -> (Vec<Vec<f64>>, String) {
    let n = Model::load(robot(name)).unwrap().dof();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let width = if qdd { 3 * n } else { 2 * n };
    let mut text = String::new();
    let mut out = Vec::new();
    for _ in 0..rows {
        let v: Vec<f64> = (0..width).map(|_| rng.random_range(-2.0..2.0)).collect();
        let cells: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
        out.push(v);
    }
    (out, text)
}

/// The library's M, c, g, u at one state, in the output's column order.
fn library_row(name: &str, v: &[f64]) -> Vec<f64> {
    let model = Model::load(robot(name)).unwrap();
    let num = model.numeric(&BTreeMap::new()).unwrap();
    let n = num.dof();
    let (q, qd) = (&v[..n], &v[n..2 * n]);
    let qdd: Vec<f64> = if v.len() == 3 * n {
        v[2 * n..].to_vec()
    } else {
        vec![0.0; n]
    };
    let mut data = Data::new(&num);
    let m = dynamics::crba(&num, &mut data, q).clone();
    let c: Vec<f64> = dynamics::coriolis_vector(&num, &mut data, q, qd)
        .iter()
        .copied()
        .collect();
    let g: Vec<f64> = dynamics::gravity(&num, &mut data, q)
        .iter()
        .copied()
        .collect();
    let u: Vec<f64> = dynamics::rnea(&num, &mut data, q, qd, &qdd)
        .iter()
        .copied()
        .collect();
    let mut row: Vec<f64> = (0..n * n).map(|k| m[(k / n, k % n)]).collect();
    row.extend(c);
    row.extend(g);
    row.extend(u);
    row
}

/// Entries agree to 1e-12 of the largest entry of the row: the batch computes u as
/// M q̈ + c + g, the library by RNEA, so they differ by rounding only (a few ulps of
/// the largest torque).
fn assert_close(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "{what}: column {k}: {a} against {b}"
        );
    }
}

#[test]
fn csv_batch_matches_the_library_at_every_row() {
    for (name, qdd) in [("rr_planar", true), ("puma560", false), ("panda", true)] {
        let dir = tempfile::tempdir().unwrap();
        let (rows, text) = states(name, 25, qdd, 7);
        let input = dir.path().join("states.csv");
        std::fs::write(&input, format!("# a comment\n\n{text}")).unwrap();
        let out = dir.path().join("out.csv");
        let o = dynbook(&[
            "eval",
            &robot(name),
            "--states",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let csv = std::fs::read_to_string(&out).unwrap();
        let mut lines = csv.lines();
        let header = lines.next().unwrap();
        assert!(header.starts_with("row,M1_1,"), "{header}");
        let body: Vec<&str> = lines.collect();
        assert_eq!(body.len(), rows.len());
        for (k, (line, v)) in body.iter().zip(&rows).enumerate() {
            let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
            // `row` is the line number of the state in the input (two lines skipped).
            assert_eq!(cells[0], (k + 3) as f64);
            assert_close(
                &cells[1..],
                &library_row(name, v),
                &format!("{name} row {k}"),
            );
        }
    }
}

#[test]
fn json_lines_from_standard_input_agree_with_one_state_eval() {
    let name = "rrr_planar";
    let (rows, text) = states(name, 5, true, 11);
    let header = "q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3\n";
    let mut child = Command::new(env!("CARGO_BIN_EXE_dynbook"))
        .args(["eval", &robot(name), "--states", "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(format!("{header}{text}").as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), rows.len());
    for (line, v) in lines.iter().zip(&rows) {
        let batch: serde_json::Value = serde_json::from_str(line).unwrap();
        let f = |x: &[f64]| {
            x.iter()
                .map(|y| format!("{y:?}"))
                .collect::<Vec<_>>()
                .join(",")
        };
        let one = dynbook(&[
            "eval",
            &robot(name),
            "--q",
            &f(&v[..3]),
            "--qd",
            &f(&v[3..6]),
            "--qdd",
            &f(&v[6..]),
            "--json",
        ]);
        assert!(one.status.success(), "{}", stderr(&one));
        let one: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
        let flat = |x: &serde_json::Value| -> Vec<f64> {
            match x {
                serde_json::Value::Array(a) => a.iter().flat_map(flat_one).collect(),
                _ => panic!("not an array"),
            }
        };
        for key in ["M", "c", "g", "u"] {
            assert_close(&flat(&batch[key]), &flat(&one[key]), key);
        }
    }
}

fn flat_one(x: &serde_json::Value) -> Vec<f64> {
    match x {
        serde_json::Value::Array(a) => a.iter().flat_map(flat_one).collect(),
        v => vec![v.as_f64().unwrap()],
    }
}

#[test]
fn bad_rows_stop_the_batch_with_one_line_naming_the_line_and_write_nothing() {
    let name = robot("rr_planar");
    let good = "0.1,0.2,0.3,0.4\n";
    let cases: &[(&str, &str)] = &[
        (
            "0.1,0.2,0.3\n",
            "line 2: 3 values, expected 4 like the rows before",
        ),
        (
            "0.1,nan,0.3,0.4\n",
            "line 2: column 2 (q2): `nan` is not a finite number",
        ),
        (
            "0.1,0.2,inf,0.4\n",
            "line 2: column 3 (qd1): `inf` is not a finite number",
        ),
        (
            "0.1,0.2,abc,0.4\n",
            "line 2: column 3 (qd1): `abc` is not a number",
        ),
        (
            "0.1,0.2,,0.4\n",
            "line 2: column 3 (qd1): `` is not a number",
        ),
        ("1,2,3,4,5,6,7\n", "line 2: 7 values, expected 4"),
    ];
    let dir = tempfile::tempdir().unwrap();
    for (bad, message) in cases {
        let input = dir.path().join("states.csv");
        std::fs::write(&input, format!("{good}{bad}{good}")).unwrap();
        let out = dir.path().join("out.csv");
        let o = dynbook(&[
            "eval",
            &name,
            "--states",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let e = stderr(&o);
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(e.contains("states.csv: "), "{e}");
        assert!(e.contains(message), "{bad}: {e}");
        assert!(!out.exists(), "{bad}: a partial output was written");
        // A tidy directory: no temporary file left behind.
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "{bad}");
    }
    // A first row of the wrong width, and a header that names other columns.
    for (text, message) in [
        (
            "1,2,3\n",
            "line 1: 3 values, expected 4 (q, qd) or 6 (q, qd, qdd) for 2 joints",
        ),
        (
            "q1,q2,qd2,qd1\n1,2,3,4\n",
            "line 1: a header must name the columns q1,q2,qd1,qd2",
        ),
    ] {
        let input = dir.path().join("states.csv");
        std::fs::write(&input, text).unwrap();
        let o = dynbook(&["eval", &name, "--states", input.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        let e = stderr(&o);
        assert!(e.contains(message), "{e}");
    }
    // A line longer than the limit.
    let input = dir.path().join("states.csv");
    std::fs::write(&input, format!("{good}{}\n", "1".repeat(70_000))).unwrap();
    let o = dynbook(&["eval", &name, "--states", input.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("line 2: longer than 65536 bytes"),
        "{}",
        stderr(&o)
    );
    // A missing file, and --states with --q.
    let o = dynbook(&["eval", &name, "--states", "/nonexistent/s.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/s.csv: cannot read"));
    let o = dynbook(&["eval", &name, "--states", "x.csv", "--q", "0,0"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_wrong_batch_evaluator_would_be_caught() {
    // The comparison used above rejects a row whose u misses one term of c.
    let (rows, _) = states("rr_planar", 1, true, 3);
    let want = library_row("rr_planar", &rows[0]);
    let mut wrong = want.clone();
    let n = 2;
    wrong[n * n + 3 * n - 1] -= want[n * n]; // u2 − c1
    let r = std::panic::catch_unwind(|| assert_close(&wrong, &want, "wrong"));
    assert!(r.is_err());
}
