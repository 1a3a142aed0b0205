//! Sampled signals: a time column and named value columns, with linear interpolation and
//! a deterministic CSV form.

use std::fmt::Write as _;

use super::SimError;

/// Most columns of a CSV read by [`TimeSeries::from_csv`]: a robot of
/// [`crate::robot::MAX_DOF`] joints writes 4 per joint (q, q̇, q̈, u) and a few more.
pub const MAX_CSV_COLUMNS: usize = 1000;

/// A sampled signal `t ↦ (x_1, ..., x_W)`: strictly increasing finite times and finite
/// values, stored row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// Column names (without the leading `t`).
    pub names: Vec<String>,
    /// Sample times (s), strictly increasing.
    pub t: Vec<f64>,
    /// Row-major values, `t.len() × names.len()`.
    pub values: Vec<f64>,
}

/// Formats a number for CSV output: the shortest decimal that reads back to the same
/// `f64`, in plain notation for `1e-4 ≤ |x| < 1e15` and in exponent notation otherwise;
/// `-0` is written `0`. The same input gives the same bytes on every platform.
pub fn format_number(x: f64) -> String {
    crate::number::format(x, crate::number::Style::RoundTrip)
}

impl TimeSeries {
    /// An empty series with the given column names.
    pub fn new(names: Vec<String>) -> TimeSeries {
        TimeSeries {
            names,
            t: Vec::new(),
            values: Vec::new(),
        }
    }

    /// Number of value columns W.
    pub fn width(&self) -> usize {
        self.names.len()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Appends a sample; `row` has `width()` entries and `t` exceeds the last time.
    pub fn push(&mut self, t: f64, row: &[f64]) {
        debug_assert_eq!(row.len(), self.width());
        debug_assert!(self.t.last().is_none_or(|&last| t > last));
        self.t.push(t);
        self.values.extend_from_slice(row);
    }

    /// Sample `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.width();
        &self.values[i * w..(i + 1) * w]
    }

    /// Column `j` as a vector.
    pub fn column(&self, j: usize) -> Vec<f64> {
        (0..self.len()).map(|i| self.row(i)[j]).collect()
    }

    /// Last sample time (0 when empty).
    pub fn end(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// Linear interpolation at time `t`, written into `out` (`width()` entries); held
    /// constant before the first and after the last sample.
    pub fn sample(&self, t: f64, out: &mut [f64]) {
        let n = self.len();
        if n == 0 {
            out.fill(0.0);
            return;
        }
        if n == 1 || t <= self.t[0] {
            out.copy_from_slice(self.row(0));
            return;
        }
        if t >= self.t[n - 1] {
            out.copy_from_slice(self.row(n - 1));
            return;
        }
        // First index with t_i > t; 1 ≤ hi ≤ n − 1.
        let hi = self.t.partition_point(|&ti| ti <= t);
        let (t0, t1) = (self.t[hi - 1], self.t[hi]);
        let s = (t - t0) / (t1 - t0);
        let (a, b) = (self.row(hi - 1), self.row(hi));
        for ((o, x0), x1) in out.iter_mut().zip(a).zip(b) {
            *o = x0 + s * (x1 - x0);
        }
    }

    /// The CSV text: header `t,NAME1,...` and one line per sample, numbers by
    /// [`format_number`].
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.len() * (self.width() + 1) * 12);
        s.push('t');
        for name in &self.names {
            s.push(',');
            s.push_str(name);
        }
        s.push('\n');
        for i in 0..self.len() {
            s.push_str(&format_number(self.t[i]));
            for &x in self.row(i) {
                s.push(',');
                let _ = write!(s, "{}", format_number(x));
            }
            s.push('\n');
        }
        s
    }

    /// Reads CSV text with a header whose first column is `t`; `file` names the source in
    /// errors. Rules: every line has as many fields as the header, every field is a finite
    /// number, times strictly increase, at least one sample.
    pub fn from_csv(text: &str, file: &str) -> Result<TimeSeries, SimError> {
        let err = |line: usize, rule: String| SimError::Csv {
            file: file.to_owned(),
            line,
            rule,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| {
            err(
                1,
                "empty file (expected a header starting with 't')".to_owned(),
            )
        })?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_owned()).collect();
        if names[0] != "t" {
            return Err(err(
                1,
                format!(
                    "the first column must be 't' (time in s), found '{}'",
                    names[0]
                ),
            ));
        }
        if names.len() > MAX_CSV_COLUMNS {
            return Err(err(
                1,
                format!(
                    "{} columns, more than the {MAX_CSV_COLUMNS} accepted",
                    names.len()
                ),
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for (j, name) in names.iter().enumerate() {
            if name.is_empty() || !seen.insert(name.as_str()) {
                return Err(err(
                    1,
                    format!("column {} has an empty or repeated name '{name}'", j + 1),
                ));
            }
        }
        let mut series = TimeSeries::new(names[1..].to_vec());
        let mut row = vec![0.0; series.width()];
        for (index, line) in lines {
            let number = index + 1;
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(err(
                    number,
                    format!(
                        "{} columns, but the header has {}",
                        fields.len(),
                        names.len()
                    ),
                ));
            }
            let mut t = 0.0;
            for (j, field) in fields.iter().enumerate() {
                let x: f64 = field.trim().parse().map_err(|_| {
                    err(
                        number,
                        format!("column '{}': '{}' is not a number", names[j], field.trim()),
                    )
                })?;
                if !x.is_finite() {
                    return Err(err(
                        number,
                        format!("column '{}': {} is not finite", names[j], field.trim()),
                    ));
                }
                if j == 0 {
                    t = x;
                } else {
                    row[j - 1] = x;
                }
            }
            if let Some(&last) = series.t.last()
                && t <= last
            {
                return Err(err(
                    number,
                    format!("times must strictly increase ({t} after {last})"),
                ));
            }
            series.push(t, &row);
        }
        if series.is_empty() {
            return Err(err(1, "no data line after the header".to_owned()));
        }
        Ok(series)
    }

    /// The sub-series of the named columns, in the given order; `file` names the source in
    /// errors.
    pub fn select(&self, names: &[String], file: &str) -> Result<TimeSeries, SimError> {
        let mut index = Vec::with_capacity(names.len());
        for name in names {
            let j = self
                .names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| SimError::Csv {
                    file: file.to_owned(),
                    line: 1,
                    rule: format!("missing column '{name}' (expected t,{})", names.join(",")),
                })?;
            index.push(j);
        }
        let mut out = TimeSeries::new(names.to_vec());
        let mut row = vec![0.0; names.len()];
        for i in 0..self.len() {
            let src = self.row(i);
            for (r, &j) in row.iter_mut().zip(&index) {
                *r = src[j];
            }
            out.push(self.t[i], &row);
        }
        Ok(out)
    }
}

/// Joint-indexed column names: `prefix1, ..., prefixN`.
pub(crate) fn joint_names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}
