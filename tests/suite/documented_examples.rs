//! Every example of every `--help` and of the README runs as written.
//!
//! The examples of a help text are the lines starting with `dynbook ` in its
//! `Example:`/`Examples:` blocks (indented lines after the heading, up to a blank or an
//! unindented line); a block headed by a file name (`alice.toml:`) is a file the examples
//! read, written before they run. The README's examples are the `dynbook ` lines of its
//! `sh` blocks and the `$ dynbook ` lines of its `console` blocks, whose other lines are
//! the expected output. Each help text (and the README) runs its examples in order, in a
//! fresh folder holding copies of the project's `robots/`, `homework/` and
//! `tests/fixtures/*.urdf`, through `sh` with the built binary first on the PATH; each
//! must exit 0 with nothing that looks like an error on standard error.

use std::path::Path;
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_dynbook")
}

/// The subcommands listed by `dynbook --help`.
fn subcommands() -> Vec<String> {
    let o = Command::new(bin()).arg("--help").output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let mut out = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if line.trim() == "Commands:" {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with("  ") {
                break;
            }
            if line.starts_with("   ") {
                continue; // a wrapped description
            }
            let name = line.split_whitespace().next().unwrap();
            if name != "help" {
                out.push(name.to_owned());
            }
        }
    }
    out
}

fn help(sub: Option<&str>) -> String {
    let mut c = Command::new(bin());
    if let Some(s) = sub {
        c.arg(s);
    }
    let o = c.arg("--help").output().unwrap();
    assert!(o.status.success(), "{sub:?} --help");
    String::from_utf8(o.stdout).unwrap()
}

/// The examples of a help text: the commands to run, the other lines of the example
/// blocks (shown but not run), and the files the blocks name.
#[derive(Debug, Default)]
struct Examples {
    commands: Vec<String>,
    not_run: Vec<String>,
    files: Vec<(String, String)>,
}

fn indent(line: &str) -> usize {
    line.len() - line.trim_start().len()
}

/// `alice.toml:` names a file block; `Examples:` an example block.
fn file_heading(line: &str) -> Option<&str> {
    let name = line.trim().strip_suffix(':')?;
    (name.contains('.') && !name.contains(char::is_whitespace)).then_some(name)
}

fn help_examples(text: &str) -> Examples {
    let lines: Vec<&str> = text.lines().collect();
    let mut ex = Examples::default();
    let mut i = 0;
    while i < lines.len() {
        let head = lines[i];
        let is_examples = matches!(head.trim(), "Example:" | "Examples:");
        let file = file_heading(head);
        if !is_examples && file.is_none() {
            i += 1;
            continue;
        }
        let base = indent(head);
        let mut body = Vec::new();
        i += 1;
        while i < lines.len() && !lines[i].trim().is_empty() && indent(lines[i]) > base {
            body.push(lines[i]);
            i += 1;
        }
        assert!(!body.is_empty(), "empty block after {head:?}");
        if let Some(name) = file {
            let cut = indent(body[0]);
            let content: String = body
                .iter()
                .map(|l| format!("{}\n", l.get(cut..).unwrap_or(l.trim_start())))
                .collect();
            ex.files.push((name.to_owned(), content));
        } else {
            for l in body {
                let l = l.trim();
                if l.starts_with("dynbook ") {
                    ex.commands.push(l.to_owned());
                } else {
                    ex.not_run.push(l.to_owned());
                }
            }
        }
    }
    ex
}

/// A README example: a command (and, from a `console` block, its expected output), or
/// a file that later commands read (a block whose info string names it: ```` ```toml
/// alice.toml ````).
#[derive(Debug, PartialEq)]
enum Step {
    Run {
        command: String,
        output: Option<String>,
    },
    File {
        name: String,
        content: String,
    },
}

fn readme_examples(text: &str) -> Vec<Step> {
    let mut out: Vec<Step> = Vec::new();
    let mut block: Option<&str> = None;
    // Whether the lines of a console block are the output of the last example.
    let mut appending = false;
    for line in text.lines() {
        if let Some(info) = line.strip_prefix("```") {
            appending = false;
            block = match block {
                None => {
                    let mut words = info.split_whitespace();
                    let (lang, file) = (words.next().unwrap_or(""), words.next());
                    if let Some(name) = file {
                        out.push(Step::File {
                            name: name.to_owned(),
                            content: String::new(),
                        });
                        Some("file")
                    } else {
                        Some(lang)
                    }
                }
                Some(_) => None,
            };
            continue;
        }
        match (block, out.last_mut()) {
            (Some("sh"), _) if line.starts_with("dynbook ") => out.push(Step::Run {
                command: line.to_owned(),
                output: None,
            }),
            (Some("file"), Some(Step::File { content, .. })) => {
                content.push_str(line);
                content.push('\n');
            }
            (Some("console"), last) => {
                if let Some(cmd) = line.strip_prefix("$ ") {
                    appending = cmd.starts_with("dynbook ");
                    if appending {
                        out.push(Step::Run {
                            command: cmd.to_owned(),
                            output: Some(String::new()),
                        });
                    }
                } else if appending
                    && let Some(Step::Run {
                        output: Some(o), ..
                    }) = last
                {
                    o.push_str(line);
                    o.push('\n');
                }
            }
            _ => {}
        }
    }
    out
}

/// Copies `from/*.ext` (files only) into `to`.
fn copy_files(from: &Path, to: &Path, ext: &str) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let p = entry.unwrap().path();
        if p.is_file() && p.extension().is_some_and(|e| e == ext) {
            std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
        }
    }
}

/// A fresh folder laid out like the project for the examples.
fn workspace() -> tempfile::TempDir {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = tempfile::tempdir().unwrap();
    copy_files(&root.join("robots"), &tmp.path().join("robots"), "toml");
    copy_files(&root.join("homework"), &tmp.path().join("homework"), "toml");
    copy_files(
        &root.join("tests/fixtures"),
        &tmp.path().join("tests/fixtures"),
        "urdf",
    );
    tmp
}

/// Runs `command` through `sh` in `dir` with the built binary first on the PATH and
/// returns its standard output; fails when it exits non-zero or reports an error.
fn run(dir: &Path, command: &str, origin: &str) -> String {
    let bin_dir = Path::new(bin()).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let o = Command::new("sh")
        .arg("-c")
        .arg(command)
        .current_dir(dir)
        .env("PATH", path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "{origin}: `{command}` exited with {:?}: {stderr}",
        o.status.code()
    );
    assert!(
        !stderr.contains("error") && !stderr.contains("warning"),
        "{origin}: `{command}` reported: {stderr}"
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Lines a help may show in an example block without running them: other programs
/// reading what the examples wrote.
const OTHER_TOOLS: &[&str] = &["pdflatex ", "gcc "];

#[test]
fn every_help_example_runs_as_written() {
    let mut origins = vec![None];
    origins.extend(subcommands().into_iter().map(Some));
    assert!(origins.len() > 10, "{origins:?}");
    let mut ran = 0;
    let mut without = Vec::new();
    for sub in origins {
        let name = sub.clone().unwrap_or_else(|| "dynbook".to_owned());
        let ex = help_examples(&help(sub.as_deref()));
        if ex.commands.is_empty() {
            without.push(name.clone());
            continue;
        }
        for line in &ex.not_run {
            assert!(
                OTHER_TOOLS.iter().any(|t| line.starts_with(t)),
                "{name} --help: example line `{line}` neither starts with `dynbook ` nor \
                 names another tool"
            );
        }
        let dir = workspace();
        for (file, content) in &ex.files {
            let p = dir.path().join(file);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, content).unwrap();
        }
        for cmd in &ex.commands {
            run(dir.path(), cmd, &format!("{name} --help"));
            ran += 1;
        }
    }
    // Only the protocol command, which reads JSON from mdBook, has no example.
    assert_eq!(
        without,
        ["mdbook-preprocessor"],
        "commands without examples"
    );
    eprintln!("{ran} help examples ran");
    assert!(ran >= 40, "only {ran} help examples");
}

#[test]
fn every_readme_example_runs_as_written() {
    let text = include_str!("../../README.md");
    let steps = readme_examples(text);
    let dir = workspace();
    let mut ran = 0;
    for step in &steps {
        match step {
            Step::File { name, content } => std::fs::write(dir.path().join(name), content).unwrap(),
            Step::Run { command, output } => {
                let out = run(dir.path(), command, "README");
                if let Some(expected) = output {
                    // Line by line, without trailing blanks (which a README does not keep).
                    let lines = |t: &str| -> Vec<String> {
                        t.trim_end()
                            .lines()
                            .map(|l| l.trim_end().to_owned())
                            .collect()
                    };
                    assert_eq!(
                        lines(&out),
                        lines(expected),
                        "README: the output of `{command}`"
                    );
                }
                ran += 1;
            }
        }
    }
    eprintln!("{ran} README examples ran");
    assert!(ran >= 8, "{steps:?}");
}

/// The extraction itself: a block ends at a blank line, file blocks are dedented, and a
/// line that is no command is kept apart (so a broken example cannot hide as prose).
#[test]
fn the_extractors_find_commands_files_and_outputs() {
    let help = "About.\n\nExamples:\n  dynbook a --x 1\n  pdflatex a.tex\n\nnot.an.example\n\
                \nfile.toml:\n  k = 1\n    deeper = 2\n\nExample:\n  dynbook b\nafter\n";
    let ex = help_examples(help);
    assert_eq!(ex.commands, ["dynbook a --x 1", "dynbook b"]);
    assert_eq!(ex.not_run, ["pdflatex a.tex"]);
    assert_eq!(
        ex.files,
        [("file.toml".to_owned(), "k = 1\n  deeper = 2\n".to_owned())]
    );
    let readme = "```sh\ncargo test\ndynbook x\n```\n\n```console\n$ dynbook y\n1\n2\n$ ls\nx\n\
                  ```\ndynbook not-in-a-block\n```toml a.toml\nk = 1\n```\n";
    let r = readme_examples(readme);
    let run = |c: &str, o: Option<&str>| Step::Run {
        command: c.to_owned(),
        output: o.map(str::to_owned),
    };
    assert_eq!(
        r,
        [
            run("dynbook x", None),
            run("dynbook y", Some("1\n2\n")),
            Step::File {
                name: "a.toml".to_owned(),
                content: "k = 1\n".to_owned()
            }
        ]
    );
}
