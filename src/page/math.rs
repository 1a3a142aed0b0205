//! Display math as typed parts: dynbook's own LaTeX, printed values, relations and
//! matrices. A value keeps the fact that it was rounded, so the relation before it is
//! written `≈` when the display is laid out, never by rewriting printed text.

use serde::Serialize;

use crate::symbolic::Printed;

/// A relation between the parts of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Rel {
    /// `=`, written `≈` when a value it relates is rounded (see [`Display::latex_rows`]).
    Eq,
    /// `≈`, whatever the values.
    Approx,
}

/// A part of a row of display math.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Math {
    /// LaTeX written by dynbook's own code (names, operators, structure).
    Tex { tex: String },
    /// A printed value, and whether one of its coefficients is rounded.
    Value { tex: String, rounded: bool },
    /// A relation, with spaces around it; `aligned` puts the alignment point `&`
    /// before it (`x &= y`).
    Rel { rel: Rel, aligned: bool },
    /// A `pmatrix` of entries, row by row.
    Matrix {
        ncols: usize,
        entries: Vec<Vec<Math>>,
    },
}

impl Math {
    /// dynbook's own LaTeX.
    pub fn tex(s: impl Into<String>) -> Math {
        Math::Tex { tex: s.into() }
    }

    /// `=`.
    pub fn eq() -> Math {
        Math::Rel {
            rel: Rel::Eq,
            aligned: false,
        }
    }

    /// `&=`, the alignment point of an aligned block.
    pub fn aligned_eq() -> Math {
        Math::Rel {
            rel: Rel::Eq,
            aligned: true,
        }
    }

    /// A `pmatrix` with `nrows × ncols` entries given by `entry(row, col)`.
    pub fn matrix(nrows: usize, ncols: usize, entry: impl Fn(usize, usize) -> Math) -> Math {
        Math::Matrix {
            ncols,
            entries: (0..nrows * ncols)
                .map(|k| vec![entry(k / ncols.max(1), k % ncols.max(1))])
                .collect(),
        }
    }

    /// Whether a rounded value is part of this one.
    pub fn rounded(&self) -> bool {
        match self {
            Math::Value { rounded, .. } => *rounded,
            Math::Matrix { entries, .. } => entries.iter().flatten().any(Math::rounded),
            Math::Tex { .. } | Math::Rel { .. } => false,
        }
    }

    /// The LaTeX of the part, every relation written as given.
    pub fn latex(&self) -> String {
        let mut out = String::new();
        self.write(&mut out, false);
        out
    }

    /// The length in bytes of [`Math::latex`], which the layout measures.
    pub fn latex_len(&self) -> usize {
        self.latex().len()
    }

    /// The LaTeX of the part; `approx` writes an `=` relation as `≈`.
    fn write(&self, out: &mut String, approx: bool) {
        match self {
            Math::Tex { tex } | Math::Value { tex, .. } => out.push_str(tex),
            Math::Rel { rel, aligned } => {
                let r = match (rel, approx) {
                    (Rel::Eq, false) => "=",
                    (Rel::Eq, true) | (Rel::Approx, _) => "\\approx",
                };
                out.push_str(if *aligned { " &" } else { " " });
                out.push_str(r);
                out.push(' ');
            }
            Math::Matrix { ncols, entries } => {
                let ncols = (*ncols).max(1);
                out.push_str("\\begin{pmatrix} ");
                for (k, e) in entries.iter().enumerate() {
                    if k > 0 {
                        out.push_str(if k % ncols == 0 { " \\\\ " } else { " & " });
                    }
                    for part in e {
                        part.write(out, false);
                    }
                }
                out.push_str(" \\end{pmatrix}");
            }
        }
    }
}

impl From<Printed> for Math {
    fn from(p: Printed) -> Math {
        Math::Value {
            tex: p.text,
            rounded: p.rounded,
        }
    }
}

/// One row of display math: an equation, or (in an aligned block) a part of one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row(pub Vec<Math>);

impl Row {
    /// A row of dynbook's own LaTeX.
    pub fn tex(s: impl Into<String>) -> Row {
        Row(vec![Math::tex(s)])
    }

    /// `lhs = rhs…`.
    pub fn equation(lhs: impl Into<String>, rhs: impl IntoIterator<Item = Math>) -> Row {
        let mut parts = vec![Math::tex(lhs), Math::eq()];
        parts.extend(rhs);
        Row(parts)
    }

    /// Whether a rounded value is part of the row.
    pub fn rounded(&self) -> bool {
        self.0.iter().any(Math::rounded)
    }

    /// The LaTeX of the row, every relation written as given.
    pub fn latex(&self) -> String {
        let mut out = String::new();
        for part in &self.0 {
            part.write(&mut out, false);
        }
        out
    }

    /// The length in bytes of [`Row::latex`].
    pub fn latex_len(&self) -> usize {
        self.latex().len()
    }
}

/// Display math: one or more rows. A single row is one equation; several rows are laid
/// out as an aligned block (rows may hold `&` alignment points), so long formulas can
/// break across lines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Display {
    pub rows: Vec<Row>,
    /// Laid out as an aligned block (always true for more than one row).
    pub aligned: bool,
}

impl Display {
    /// One row on one line.
    pub fn line(row: Row) -> Self {
        Display {
            rows: vec![row],
            aligned: false,
        }
    }

    /// One line of dynbook's own LaTeX.
    pub fn tex(latex: impl Into<String>) -> Self {
        Display::line(Row::tex(latex))
    }

    /// Rows laid out as an aligned block (even a single one).
    pub fn aligned(rows: Vec<Row>) -> Self {
        Display {
            rows,
            aligned: true,
        }
    }

    /// Rows of dynbook's own LaTeX as an aligned block.
    pub fn tex_rows(rows: Vec<String>) -> Self {
        Display::aligned(rows.into_iter().map(Row::tex).collect())
    }

    /// `lhs = rhs…` on one line.
    pub fn equation(lhs: impl Into<String>, rhs: impl IntoIterator<Item = Math>) -> Self {
        Display::line(Row::equation(lhs, rhs))
    }

    /// Whether a rounded value is part of the display.
    pub fn rounded(&self) -> bool {
        self.rows.iter().any(Row::rounded)
    }

    /// The LaTeX of each row, before the layout breaks it. An `=` is written `≈` when
    /// it relates a rounded value: the relation of a value is the nearest one before it
    /// in its row, or the first after it when the row has none before it (`… = u`), or
    /// for a row without a relation (a continuation) the last one of the rows above.
    pub fn latex_rows(&self) -> Vec<String> {
        // The relation each rounded value belongs to, as (row, part).
        let mut approx: Vec<(usize, usize)> = Vec::new();
        let mut last_rel: Option<(usize, usize)> = None;
        for (r, row) in self.rows.iter().enumerate() {
            let rels: Vec<usize> = (0..row.0.len())
                .filter(|&k| matches!(row.0[k], Math::Rel { .. }))
                .collect();
            for (k, part) in row.0.iter().enumerate() {
                if !part.rounded() {
                    continue;
                }
                let before = rels.iter().rev().find(|&&p| p < k);
                let after = rels.iter().find(|&&p| p > k);
                match before.or(after) {
                    Some(&p) => approx.push((r, p)),
                    None => approx.extend(last_rel),
                }
            }
            if let Some(&p) = rels.last() {
                last_rel = Some((r, p));
            }
        }
        self.rows
            .iter()
            .enumerate()
            .map(|(r, row)| {
                let mut out = String::new();
                for (k, part) in row.0.iter().enumerate() {
                    part.write(&mut out, approx.contains(&(r, k)));
                }
                out
            })
            .collect()
    }
}
