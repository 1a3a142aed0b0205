//! Batch evaluation without code generation: states read from CSV one row at a time,
//! M, c, g and u written one row at a time (CSV or JSON lines), so that a million states
//! need one process and constant memory.
//!
//! Input: one state per line, the values `q1..qN, qd1..qdN` and optionally
//! `qdd1..qddN` (q̈ = 0 without them), comma separated; an optional first line naming
//! exactly those columns; blank lines and lines starting with `#` are skipped. Limits:
//! [`MAX_ROWS`] states, [`MAX_LINE`] bytes per line; every value a finite number.

use std::io::{BufRead, Write};

use nalgebra::DVector;

use crate::dynamics::{self, Data, NumericModel};

/// Largest number of states of one batch.
pub const MAX_ROWS: u64 = 100_000_000;
/// Largest length of one line, in bytes (a state of 7 joints with 3 × 7 values of 25
/// characters is under 600).
pub const MAX_LINE: usize = 64 * 1024;

/// Errors of a batch.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    #[error("{file}: line {line}: {rule}")]
    Line {
        file: String,
        line: u64,
        rule: String,
    },
    #[error("{file}: more than {limit} states (the limit of one batch); split the file")]
    TooManyRows { file: String, limit: u64 },
    #[error("{file}: cannot read: {source}")]
    Read {
        file: String,
        source: std::io::Error,
    },
    #[error("cannot write: {source}")]
    Write { source: std::io::Error },
}

/// One state read from the batch: its line number and values.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub line: u64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// The names of the input columns for `n` joints, with or without q̈.
pub fn column_names(n: usize, with_qdd: bool) -> Vec<String> {
    let mut v = Vec::with_capacity(3 * n);
    let prefixes: &[&str] = if with_qdd {
        &["q", "qd", "qdd"]
    } else {
        &["q", "qd"]
    };
    for p in prefixes {
        for i in 1..=n {
            v.push(format!("{p}{i}"));
        }
    }
    v
}

/// Reads states from CSV (see the module doc), one line at a time.
pub struct StateReader<R> {
    reader: R,
    file: String,
    n: usize,
    line: u64,
    rows: u64,
    /// 2N or 3N, fixed by the header or the first row.
    width: Option<usize>,
    buf: Vec<u8>,
    values: Vec<f64>,
}

impl<R: BufRead> StateReader<R> {
    /// A reader of states of a robot with `n` joints; `file` names the input in errors.
    pub fn new(reader: R, file: &str, n: usize) -> Self {
        StateReader {
            reader,
            file: file.to_owned(),
            n,
            line: 0,
            rows: 0,
            width: None,
            buf: Vec::new(),
            values: Vec::new(),
        }
    }

    fn err(&self, rule: String) -> BatchError {
        BatchError::Line {
            file: self.file.clone(),
            line: self.line,
            rule,
        }
    }

    /// Reads one line into `buf` (without its end), at most [`MAX_LINE`] bytes; false
    /// at the end of the input.
    fn read_line(&mut self) -> Result<bool, BatchError> {
        self.buf.clear();
        let mut limited = std::io::Read::take(self.reader.by_ref(), MAX_LINE as u64 + 1);
        let got = limited
            .read_until(b'\n', &mut self.buf)
            .map_err(|source| BatchError::Read {
                file: self.file.clone(),
                source,
            })?;
        if got == 0 {
            return Ok(false);
        }
        self.line += 1;
        if self.buf.last() == Some(&b'\n') {
            self.buf.pop();
        } else if self.buf.len() > MAX_LINE {
            return Err(self.err(format!("longer than {MAX_LINE} bytes")));
        }
        if self.buf.last() == Some(&b'\r') {
            self.buf.pop();
        }
        Ok(true)
    }

    /// The next state, `None` at the end of the input.
    pub fn next_state(&mut self) -> Result<Option<State>, BatchError> {
        loop {
            if !self.read_line()? {
                return Ok(None);
            }
            let buf = std::mem::take(&mut self.buf);
            let state = self.parse_line(&buf);
            self.buf = buf;
            match state? {
                Some(s) => return Ok(Some(s)),
                None => continue,
            }
        }
    }

    /// The state of one line of text, `None` for a blank, comment or header line.
    fn parse_line(&mut self, buf: &[u8]) -> Result<Option<State>, BatchError> {
        let text = std::str::from_utf8(buf)
            .map_err(|_| self.err("not UTF-8 text".to_owned()))?
            .trim();
        if text.is_empty() || text.starts_with('#') {
            return Ok(None);
        }
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        let (n2, n3) = (2 * self.n, 3 * self.n);
        if self.width.is_none()
            && self.rows == 0
            && fields
                .first()
                .is_some_and(|f| f.starts_with(|c: char| c.is_ascii_alphabetic()))
            && !fields[0].eq_ignore_ascii_case("nan")
            && !fields[0].eq_ignore_ascii_case("inf")
        {
            // A header: exactly the column names.
            for with_qdd in [false, true] {
                let names = column_names(self.n, with_qdd);
                if fields.len() == names.len() && fields.iter().zip(&names).all(|(a, b)| a == b) {
                    self.width = Some(names.len());
                }
            }
            if self.width.is_none() {
                return Err(self.err(format!(
                    "a header must name the columns {} (the last {} optional)",
                    column_names(self.n, true).join(","),
                    self.n
                )));
            }
            return Ok(None);
        }
        let width = match self.width {
            Some(w) => w,
            None if fields.len() == n2 || fields.len() == n3 => fields.len(),
            None => {
                return Err(self.err(format!(
                    "{} values, expected {n2} (q, qd) or {n3} (q, qd, qdd) for {} joints",
                    fields.len(),
                    self.n
                )));
            }
        };
        if fields.len() != width {
            return Err(self.err(format!(
                "{} values, expected {width} like the rows before ({})",
                fields.len(),
                column_names(self.n, width == n3).join(",")
            )));
        }
        self.width = Some(width);
        self.rows += 1;
        if self.rows > MAX_ROWS {
            return Err(BatchError::TooManyRows {
                file: self.file.clone(),
                limit: MAX_ROWS,
            });
        }
        self.values.clear();
        // The column names are only made for an error message.
        let name = |k: usize| column_names(self.n, width == n3)[k].clone();
        for (k, f) in fields.iter().enumerate() {
            match f.parse::<f64>() {
                Ok(x) if x.is_finite() => self.values.push(x),
                Ok(_) => {
                    return Err(self.err(format!(
                        "column {} ({}): `{f}` is not a finite number",
                        k + 1,
                        name(k)
                    )));
                }
                Err(_) => {
                    return Err(self.err(format!(
                        "column {} ({}): `{f}` is not a number",
                        k + 1,
                        name(k)
                    )));
                }
            }
        }
        let n = self.n;
        let v = &self.values;
        Ok(Some(State {
            line: self.line,
            q: v[..n].to_vec(),
            qd: v[n..2 * n].to_vec(),
            qdd: if width == n3 {
                v[2 * n..].to_vec()
            } else {
                vec![0.0; n]
            },
        }))
    }
}

/// `x` in decimal, in `buf`.
fn itoa(buf: &mut String, x: u64) -> &str {
    use std::fmt::Write as _;
    buf.clear();
    let _ = write!(buf, "{x}");
    buf
}

/// Output formats of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BatchFormat {
    /// A header `row,M11,..,MNN,c1..cN,g1..gN,u1..uN`, then one line per state.
    Csv,
    /// One JSON object `{"row","M","c","g","u"}` per line (M as rows).
    JsonLines,
}

/// The CSV header of the output for `n` joints.
pub fn output_header(n: usize) -> String {
    let mut h = vec!["row".to_owned()];
    for i in 1..=n {
        for j in 1..=n {
            h.push(format!("M{i}_{j}"));
        }
    }
    for p in ["c", "g", "u"] {
        for i in 1..=n {
            h.push(format!("{p}{i}"));
        }
    }
    h.join(",")
}

/// Evaluates every state of `reader` and writes M, c, g and u = M q̈ + c + g per state
/// to `out`, as it reads; returns the number of states. `row` in the output is the
/// state's line number in the input.
pub fn run<R: BufRead, W: Write>(
    model: &NumericModel,
    reader: &mut StateReader<R>,
    format: BatchFormat,
    out: &mut W,
) -> Result<u64, BatchError> {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut line = String::with_capacity(64 * (n * n + 3 * n));
    let werr = |source| BatchError::Write { source };
    if format == BatchFormat::Csv {
        writeln!(out, "{}", output_header(n)).map_err(werr)?;
    }
    let mut count = 0;
    // Numbers are written by Ryū (the shortest decimal that reads back to the same f64,
    // as `{:e}` but several times faster; finite values only, checked below).
    let mut num = ryu::Buffer::new();
    let mut row = String::new();
    let mut spans = vec![(0usize, 0usize); n * n];
    let mut num_m = ryu::Buffer::new();
    while let Some(s) = reader.next_state()? {
        let m = dynamics::crba(model, &mut data, &s.q).clone();
        let c = dynamics::coriolis_vector(model, &mut data, &s.q, &s.qd).clone();
        let g = dynamics::gravity(model, &mut data, &s.q).clone();
        let u: DVector<f64> = &m * DVector::from_column_slice(&s.qdd) + &c + &g;
        if !(m.iter().chain(c.iter()).chain(g.iter()).chain(u.iter())).all(|x| x.is_finite()) {
            return Err(BatchError::Line {
                file: reader.file.clone(),
                line: s.line,
                rule: "the model's values at this state overflow (are not finite numbers)"
                    .to_owned(),
            });
        }
        line.clear();
        let mut put = |line: &mut String, x: f64| line.push_str(num.format_finite(x));
        // M is symmetric (CRBA writes m_ij and m_ji from one value): the entries below
        // the diagonal are copies of the text written for those above it.
        let mut put_m = |line: &mut String, i: usize, j: usize| {
            if j < i {
                let (a, b) = spans[j * n + i];
                line.extend_from_within(a..b);
            } else {
                let a = line.len();
                line.push_str(num_m.format_finite(m[(i, j)]));
                spans[i * n + j] = (a, line.len());
            }
        };
        match format {
            BatchFormat::Csv => {
                line.push_str(itoa(&mut row, s.line));
                for i in 0..n {
                    for j in 0..n {
                        line.push(',');
                        put_m(&mut line, i, j);
                    }
                }
                for v in [&c, &g, &u] {
                    for x in v.iter() {
                        line.push(',');
                        put(&mut line, *x);
                    }
                }
            }
            BatchFormat::JsonLines => {
                line.push_str("{\"row\":");
                line.push_str(itoa(&mut row, s.line));
                line.push_str(",\"M\":[");
                for i in 0..n {
                    line.push_str(if i == 0 { "[" } else { ",[" });
                    for j in 0..n {
                        if j > 0 {
                            line.push(',');
                        }
                        put_m(&mut line, i, j);
                    }
                    line.push(']');
                }
                line.push(']');
                for (name, v) in [("c", &c), ("g", &g), ("u", &u)] {
                    line.push_str(",\"");
                    line.push_str(name);
                    line.push_str("\":[");
                    for (k, x) in v.iter().enumerate() {
                        if k > 0 {
                            line.push(',');
                        }
                        put(&mut line, *x);
                    }
                    line.push(']');
                }
                line.push('}');
            }
        }
        line.push('\n');
        out.write_all(line.as_bytes()).map_err(werr)?;
        count += 1;
    }
    out.flush().map_err(werr)?;
    Ok(count)
}
