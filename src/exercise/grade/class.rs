//! Grading a whole class: one report per student, the grade table and the summary.

use std::collections::BTreeMap;

use super::{Report, Verdict, grade, read_answers};
use crate::exercise::Key;

/// Largest number of answer files graded in one class run.
pub const MAX_CLASS_FILES: usize = 10_000;
/// Largest answer file of a class run (bytes); a bigger one is reported as malformed.
pub const MAX_ANSWER_BYTES: u64 = 1 << 20;

/// One student's answer file in a class run.
#[derive(Debug, Clone, PartialEq)]
pub struct Submission {
    /// The student: the file name without its extension (the whole file name when two
    /// files share a stem).
    pub student: String,
    /// The file name.
    pub file: String,
    /// The report, or the one-line reason the file could not be graded.
    pub outcome: Result<Report, String>,
}

/// The result of grading a whole class against one key ([`grade_class`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ClassReport {
    pub seed: u64,
    /// Slot ids with the exercise each belongs to (`e3` for `e3-M`), in key order.
    pub slots: Vec<(String, String)>,
    pub submissions: Vec<Submission>,
    /// Files of the folder that are not answer files (neither `.toml` nor `.json`).
    pub skipped: Vec<String>,
}

/// The exercise of a slot id: the part before the first `-` (`e3-M` → `e3`).
pub fn exercise_of(slot_id: &str) -> &str {
    slot_id.split('-').next().unwrap_or(slot_id)
}

/// Grades every answer file of a class: `files` are `(file name, contents)` (contents
/// `Err` when the file could not be read), graded in the order given. A malformed file
/// is recorded with its reason, never fatal.
pub fn grade_class(
    key: &Key,
    files: &[(String, Result<String, String>)],
    skipped: Vec<String>,
) -> ClassReport {
    let stem = |f: &str| -> String {
        match f.rsplit_once('.') {
            Some((s, _)) if !s.is_empty() => s.to_owned(),
            _ => f.to_owned(),
        }
    };
    let names: Vec<String> = files.iter().map(|(f, _)| f.clone()).collect();
    let students = student_names(&names, stem);
    let submissions = files
        .iter()
        .zip(students)
        .map(|((file, text), student)| Submission {
            student,
            file: file.clone(),
            outcome: grade_text(key, file, text.clone()),
        })
        .collect();
    class_report(key, submissions, skipped)
}

/// [`grade_class`] reading each file only when it is graded (`read` gives its contents
/// or the one-line reason it could not be read): one answer file is in memory at a
/// time, so a class of 3 000 files of 1 MB needs a few MB, not 3 GB.
pub fn grade_class_with(
    key: &Key,
    names: &[String],
    mut read: impl FnMut(&str) -> Result<String, String>,
    skipped: Vec<String>,
) -> ClassReport {
    let stem = |f: &str| -> String {
        match f.rsplit_once('.') {
            Some((s, _)) if !s.is_empty() => s.to_owned(),
            _ => f.to_owned(),
        }
    };
    let students = student_names(names, stem);
    let submissions = names
        .iter()
        .zip(students)
        .map(|(file, student)| {
            let outcome = grade_text(key, file, read(file));
            Submission {
                student,
                file: file.clone(),
                outcome,
            }
        })
        .collect();
    class_report(key, submissions, skipped)
}

/// Longest answer kept, in characters, for the class statistics (the most common wrong
/// answers): a longer one is cut (with `…`), so a class of huge answers stays small.
const MAX_KEPT_ANSWER: usize = 200;

fn grade_text(key: &Key, file: &str, text: Result<String, String>) -> Result<Report, String> {
    let mut report = text.and_then(|text| {
        read_answers(file, &text)
            .and_then(|a| grade(key, &a, file))
            .map_err(|e| e.to_string())
    })?;
    for slot in &mut report.slots {
        for e in &mut slot.entries {
            if let Some(g) = &mut e.given
                && g.chars().count() > MAX_KEPT_ANSWER
            {
                *g = g.chars().take(MAX_KEPT_ANSWER).collect::<String>() + "…";
            }
        }
    }
    Ok(report)
}

/// The student of each file: its stem (`alice` for `alice.toml`), or its whole name
/// when another file has the same stem, or when that name is some other file's student
/// (`a.json` next to `a.toml` and `a.json.toml`): names are unique, so no feedback
/// file is written twice.
fn student_names(files: &[String], stem: impl Fn(&str) -> String) -> Vec<String> {
    let mut names: Vec<String> = files.iter().map(|f| stem(f)).collect();
    loop {
        let mut count: BTreeMap<String, usize> = BTreeMap::new();
        for n in &names {
            *count.entry(feedback_file(n)).or_default() += 1;
        }
        let mut changed = false;
        for (n, f) in names.iter_mut().zip(files) {
            if count[&feedback_file(n)] > 1 && n != f {
                *n = f.clone();
                changed = true;
            }
        }
        if !changed {
            return names;
        }
    }
}

/// The feedback file of a student, `feedback-<student>.txt`, with the name cut to 120
/// bytes and a hash of the whole name appended when longer (a file name has at most
/// 255 bytes; a 250-character answer file must not fail the whole class).
pub fn feedback_file(student: &str) -> String {
    const KEEP: usize = 120;
    if student.len() <= KEEP {
        return format!("feedback-{student}.txt");
    }
    let mut cut = KEEP;
    while !student.is_char_boundary(cut) {
        cut -= 1;
    }
    // FNV-1a, 64 bits: deterministic across runs and platforms.
    let hash = student.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    format!("feedback-{}-{hash:016x}.txt", &student[..cut])
}

fn class_report(key: &Key, submissions: Vec<Submission>, skipped: Vec<String>) -> ClassReport {
    ClassReport {
        seed: key.seed,
        slots: key
            .slots
            .iter()
            .map(|s| (s.id.clone(), exercise_of(&s.id).to_owned()))
            .collect(),
        submissions,
        skipped,
    }
}

/// A CSV field: quoted when it holds a comma, a semicolon or a tab (the separators of
/// other spreadsheet locales: `x;=1+1;` read with `;` would start a formula), a quote
/// or a line break; a leading `=`, `+`, `-`, `@` (a spreadsheet formula) is prefixed
/// with `'`.
pub fn csv_field(s: &str) -> String {
    let s = if s.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{s}")
    } else {
        s.to_owned()
    };
    if s.contains([',', ';', '\t', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

/// Text for a Markdown table cell: Markdown-escaped, `|`, `*`, `_`, `[`, `]`, `` ` ``
/// and `#` backslash-escaped, line breaks as spaces.
fn md_cell(s: &str) -> String {
    let mut out = String::new();
    for c in crate::page::prose::escape_markdown(s).chars() {
        match c {
            '|' | '*' | '_' | '[' | ']' | '`' | '#' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// An answer as a Markdown code span inside a table cell (at most 40 characters).
fn md_code(s: &str) -> String {
    let mut t: String = s
        .chars()
        .map(|c| match c {
            '`' => '\'',
            c if c.is_control() => ' ',
            c => c,
        })
        .take(40)
        .collect();
    if s.chars().count() > 40 {
        t.push('…');
    }
    format!("`{}`", t.replace('|', "\\|"))
}

fn score_text(x: f64) -> String {
    format!("{x:.2}")
}

impl ClassReport {
    /// The exercises, in key order, each once.
    pub fn exercises(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for (_, e) in &self.slots {
            if !out.contains(&e.as_str()) {
                out.push(e);
            }
        }
        out
    }

    /// Score of one exercise in a report (sum of its slots' credit).
    fn exercise_score(&self, report: &Report, exercise: &str) -> f64 {
        report
            .slots
            .iter()
            .filter(|s| exercise_of(&s.id) == exercise)
            .map(|s| s.score)
            .sum()
    }

    /// `grades.csv`: `student,file,status,<exercise>...,total,max`, one row per file;
    /// a malformed file has status `malformed` and empty scores.
    pub fn csv(&self) -> String {
        let ex = self.exercises();
        let mut out = String::from("student,file,status");
        for e in &ex {
            out.push(',');
            out.push_str(&csv_field(e));
        }
        out.push_str(",total,max\n");
        for s in &self.submissions {
            out.push_str(&csv_field(&s.student));
            out.push(',');
            out.push_str(&csv_field(&s.file));
            match &s.outcome {
                Ok(r) => {
                    out.push_str(",graded");
                    for e in &ex {
                        out.push(',');
                        out.push_str(&score_text(self.exercise_score(r, e)));
                    }
                    out.push_str(&format!(
                        ",{},{}\n",
                        score_text(r.score),
                        score_text(r.max_score)
                    ));
                }
                Err(_) => {
                    out.push_str(",malformed");
                    out.push_str(&",".repeat(ex.len() + 2));
                    out.push('\n');
                }
            }
        }
        out
    }

    /// `summary.md`: the scores table, per-slot statistics (right / wrong / did not
    /// parse / missing, the three most common wrong answers in normal form), the
    /// malformed and the skipped files.
    pub fn summary_md(&self) -> String {
        let ex = self.exercises();
        let graded: Vec<(&Submission, &Report)> = self
            .submissions
            .iter()
            .filter_map(|s| s.outcome.as_ref().ok().map(|r| (s, r)))
            .collect();
        let malformed: Vec<(&Submission, &String)> = self
            .submissions
            .iter()
            .filter_map(|s| s.outcome.as_ref().err().map(|e| (s, e)))
            .collect();
        let max = self.slots.len() as f64;
        let mut out = format!("# Class results (key seed {})\n\n", self.seed);
        out.push_str(&format!(
            "{} answer files: {} graded, {} malformed.",
            self.submissions.len(),
            graded.len(),
            malformed.len()
        ));
        if !graded.is_empty() {
            let mean = graded.iter().map(|(_, r)| r.score).sum::<f64>() / graded.len() as f64;
            out.push_str(&format!(
                " Mean total {} / {}.",
                score_text(mean),
                score_text(max)
            ));
        }
        out.push_str("\n\n## Scores\n\n| student |");
        for e in &ex {
            out.push_str(&format!(" {} |", md_cell(e)));
        }
        out.push_str(" total |\n|---|");
        out.push_str(&"---:|".repeat(ex.len() + 1));
        out.push('\n');
        for (s, r) in &graded {
            out.push_str(&format!("| {} |", md_cell(&s.student)));
            for e in &ex {
                out.push_str(&format!(" {} |", score_text(self.exercise_score(r, e))));
            }
            out.push_str(&format!(" {} |\n", score_text(r.score)));
        }
        out.push_str("\n## Per slot\n\n");
        out.push_str("| slot | correct | wrong | did not parse | missing | most common wrong answers |\n|---|---:|---:|---:|---:|---|\n");
        for (k, (id, _)) in self.slots.iter().enumerate() {
            let mut counts = [0usize; 4];
            let mut wrong: BTreeMap<(String, String), usize> = BTreeMap::new();
            for (_, r) in &graded {
                let Some(slot) = r.slots.get(k) else { continue };
                let i = match slot.verdict {
                    Verdict::Correct | Verdict::CorrectNumeric => 0,
                    Verdict::Wrong => 1,
                    Verdict::DidNotParse => 2,
                    Verdict::Missing => 3,
                };
                counts[i] += 1;
                for e in &slot.entries {
                    if let (Verdict::Wrong | Verdict::DidNotParse, Some(g)) = (&e.verdict, &e.given)
                    {
                        let at = e
                            .entry
                            .map(|(r, c)| format!("({r},{c}) "))
                            .unwrap_or_default();
                        *wrong.entry((at, g.clone())).or_default() += 1;
                    }
                }
            }
            let mut common: Vec<((String, String), usize)> = wrong.into_iter().collect();
            common.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
            let common: Vec<String> = common
                .iter()
                .take(3)
                .map(|((at, g), n)| format!("{at}{} ×{n}", md_code(g)))
                .collect();
            out.push_str(&format!(
                "| {} | {} / {} | {} | {} | {} | {} |\n",
                md_code(id),
                counts[0],
                graded.len(),
                counts[1],
                counts[2],
                counts[3],
                common.join("; ")
            ));
        }
        if !malformed.is_empty() {
            out.push_str("\n## Malformed files (not graded)\n\n");
            for (s, e) in &malformed {
                out.push_str(&format!("- {}: {}\n", md_code(&s.file), md_cell(e)));
            }
        }
        if !self.skipped.is_empty() {
            out.push_str("\n## Skipped files (neither .toml nor .json)\n\n");
            for f in &self.skipped {
                out.push_str(&format!("- {}\n", md_code(f)));
            }
        }
        out
    }

    /// The feedback of one student, plain text: the graded table, or why the file could
    /// not be graded.
    pub fn feedback(&self, s: &Submission) -> String {
        let head = format!(
            "Feedback for {} ({}), exercise sheet {}\n\n",
            s.student, s.file, self.seed
        );
        match &s.outcome {
            Ok(r) => head + &r.table(),
            Err(e) => format!(
                "{head}Your answer file could not be graded: {e}\nFix it and hand it in again.\n"
            ),
        }
    }

    /// The files of the report folder: `grades.csv`, `summary.md` and
    /// `feedback-<student>.txt` per student.
    pub fn files(&self) -> Vec<(String, String)> {
        let mut out = vec![
            ("grades.csv".to_owned(), self.csv()),
            ("summary.md".to_owned(), self.summary_md()),
        ];
        for s in &self.submissions {
            out.push((feedback_file(&s.student), self.feedback(s)));
        }
        out
    }
}
