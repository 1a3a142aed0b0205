//! Where output goes (issue 13): a symbolic link is written through, a FIFO is
//! streamed to, a directory is an error, `-` is standard output; multi-file outputs
//! are all or nothing; and every command writes standard output through one writer
//! (a closed pipe ends quietly with exit 0, a full disk is exit 2 with one line).
//!
//! Special files are only ever created in temporary folders (never /dev/stdout).

use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::common::workbook;

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dynbook"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn dynbook(args: &[&str]) -> Output {
    bin().args(args).output().expect("run dynbook")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const INVERSE: [&str; 8] = [
    "inverse",
    "robots/pendulum.toml",
    "--trajectory",
    "sine",
    "--t",
    "0.02",
    "--dt",
    "0.01",
];

fn inverse_to(out: &str) -> Output {
    let mut args = INVERSE.to_vec();
    args.extend(["--out", out]);
    dynbook(&args)
}

fn no_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!n.contains(".tmp") && !n.contains(".old-"), "stray {n}");
    }
}

#[cfg(unix)]
#[test]
fn out_through_a_symlink_keeps_the_link() {
    let d = tempfile::tempdir().unwrap();
    let real = d.path().join("real.csv");
    std::fs::write(&real, "old").unwrap();
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let o = inverse_to(link.to_str().unwrap());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let csv = std::fs::read_to_string(&real).unwrap();
    assert!(csv.starts_with("t,"), "{csv}");
    no_temporaries(d.path());
}

#[cfg(unix)]
#[test]
fn out_to_a_fifo_streams_and_keeps_the_fifo() {
    use std::os::unix::fs::FileTypeExt;
    let d = tempfile::tempdir().unwrap();
    let fifo = d.path().join("pipe");
    if !Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        eprintln!("mkfifo unavailable; skipping");
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let o = inverse_to(fifo.to_str().unwrap());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(reader.join().unwrap().starts_with("t,"));
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    no_temporaries(d.path());
}

#[test]
fn out_to_a_directory_is_an_error_and_dash_is_stdout() {
    let d = tempfile::tempdir().unwrap();
    let o = inverse_to(d.path().to_str().unwrap());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    assert!(d.path().is_dir());
    let o = inverse_to("-");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("t,"));
    assert!(!Path::new(env!("CARGO_MANIFEST_DIR")).join("-").exists());
}

#[test]
fn exercise_folder_is_all_or_nothing() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("ex");
    let run = |seed: &str| dynbook(&["exercise", "--seed", seed, "--out", out.to_str().unwrap()]);
    assert!(run("1").status.success());
    let key1 = std::fs::read(out.join("key.json")).unwrap();
    assert!(run("2").status.success());
    let key2 = std::fs::read(out.join("key.json")).unwrap();
    assert_ne!(key1, key2);
    no_temporaries(d.path());
    // A folder holding someone else's file is never replaced.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run("3");
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("key.json")).unwrap(), key2);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    no_temporaries(d.path());
}

/// One invocation of every command that writes to standard output. `grade` needs
/// files, made in `dir`.
fn stdout_commands(dir: &Path) -> Vec<Vec<String>> {
    let ex = dir.join("ex");
    let o = dynbook(&[
        "exercise",
        "--seed",
        "3",
        "--kinds",
        "structure",
        "--out",
        ex.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let answers = dir.join("answers.toml");
    std::fs::write(&answers, "").unwrap();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    vec![
        s(&["expr", "(q1 + m2)^3"]),
        s(&["homework", "--list"]),
        s(&["homework", "steiner"]),
        s(&[
            "eval",
            "robots/pr.toml",
            "--q",
            "0.1,0.2",
            "--qd",
            "0.3,0.4",
        ]),
        s(&["check", "robots/pendulum.toml", "--samples", "2"]),
        s(&["exercise", "--list-kinds"]),
        s(&[
            "grade",
            "--key",
            ex.join("key.json").to_str().unwrap(),
            "--answers",
            answers.to_str().unwrap(),
        ]),
        s(&["derive", "robots/pendulum.toml"]),
        s(&[
            "learn",
            "builtin:pendulum",
            "--trajectory",
            "quintic",
            "--q1",
            "1",
            "--trials",
            "2",
        ]),
        s(&["simulate", "robots/pendulum.toml", "--t", "0.05"]),
        s(&[
            "simulate",
            "robots/pendulum.toml",
            "--t",
            "0.05",
            "--format",
            "csv",
        ]),
        s(&INVERSE),
    ]
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_exit_2_with_one_line() {
    let d = tempfile::tempdir().unwrap();
    for args in stdout_commands(d.path()) {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin().args(&args).stdout(full).output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        let last = err.lines().last().unwrap_or_default();
        assert!(last.contains("standard output"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let d = tempfile::tempdir().unwrap();
    for args in stdout_commands(d.path()) {
        let mut child = bin()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = stderr(&o);
        assert!(o.status.success(), "{args:?}: {err}");
        assert!(
            !err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

/// A failed book build leaves the previous build untouched and no temporary folder.
#[test]
fn book_build_is_all_or_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let book = workbook::copy_workbook(tmp.path());
    let build = |b: &Path| dynbook(&["book", "--book-dir", b.to_str().unwrap()]);
    let o = build(&book);
    assert!(o.status.success(), "{}", stderr(&o));
    let index = book.join("build/index.html");
    let before = std::fs::read(&index).unwrap();
    std::fs::write(
        book.join("src/introduction.md"),
        "# Bad\n\n{{#dynbook homework nope}}\n",
    )
    .unwrap();
    let o = build(&book);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(&index).unwrap(), before);
    no_temporaries(&book);
}

/// `--plot` and `--out` are written together: when one of the two cannot be written,
/// neither file appears (and no temporary file is left).
#[test]
fn plot_and_out_are_all_or_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("u.csv");
    let svg = tmp.path().join("u.svg");
    let missing = tmp.path().join("no-such-folder");
    let base = INVERSE;
    for (out, plot) in [
        (csv.clone(), missing.join("u.svg")),
        (missing.join("u.csv"), svg.clone()),
    ] {
        let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
        args.extend([
            "--out".into(),
            out.display().to_string(),
            "--plot".into(),
            plot.display().to_string(),
        ]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = dynbook(&args);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
        assert!(
            !csv.exists() && !svg.exists(),
            "a partial output was written"
        );
        no_temporaries(tmp.path());
    }
    // Both writable: both written.
    let o = dynbook(&[
        base[0],
        base[1],
        base[2],
        base[3],
        base[4],
        base[5],
        base[6],
        base[7],
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(csv.exists() && svg.exists());
}
