//! Running the command on a terminal: `script` (util-linux, in every Debian and Ubuntu
//! base system) gives it a pseudo-terminal, and [`screen`] replays what it wrote the way
//! a terminal shows it, so a test can tell what a user is left looking at.
#![allow(dead_code)]

use std::process::{Command, Stdio};

/// Runs `dynbook ARGS` with stderr (and stdin) on a pseudo-terminal and stdout to
/// `/dev/null`, with the environment variables `env`: the exit code and the raw bytes
/// written to the terminal.
pub fn run_on_terminal(args: &[&str], env: &[(&str, &str)]) -> (Option<i32>, String) {
    let quote = |s: &str| format!("'{}'", s.replace('\'', r"'\''"));
    let mut line = quote(env!("CARGO_BIN_EXE_dynbook"));
    for a in args {
        line.push(' ');
        line.push_str(&quote(a));
    }
    line.push_str(" >/dev/null");
    let mut cmd = Command::new("script");
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["-q", "-e", "-c", &line, "/dev/null"])
        .stdin(Stdio::null());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let o = cmd
        .output()
        .expect("the `script` command (util-linux) runs the command on a pseudo-terminal");
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
    )
}

/// The lines a terminal shows after receiving `raw`: a carriage return moves to the
/// start of the line, `ESC [ K` erases to its end, other text overwrites; empty lines are
/// dropped.
pub fn screen(raw: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line: Vec<char> = Vec::new();
    let mut col = 0;
    let mut chars = raw.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\r' => col = 0,
            '\n' => {
                lines.push(line.iter().collect::<String>());
                line.clear();
                col = 0;
            }
            '\u{1b}' if chars.peek() == Some(&'[') => {
                chars.next();
                let mut code = String::new();
                for d in chars.by_ref() {
                    if d.is_ascii_alphabetic() {
                        code.push(d);
                        break;
                    }
                }
                if code == "K" {
                    line.truncate(col);
                }
            }
            c => {
                if col < line.len() {
                    line[col] = c;
                } else {
                    line.push(c);
                }
                col += 1;
            }
        }
    }
    lines.push(line.iter().collect());
    lines.into_iter().filter(|l| !l.is_empty()).collect()
}
