//! How the robot page prints its values: in the page's [`Notation`], each distinct
//! value once (the page shows the same entries in M, Ṁ, S and the Euler–Lagrange
//! steps), a placeholder past [`MAX_PRINT`] bytes.

use std::cell::RefCell;

use nalgebra::{DMatrix, Vector3};

use crate::page::{Math, layout, tex};
use crate::symbolic::{Expr, ExprMap, Notation, Printed, Syntax};

/// Longest expression (in LaTeX bytes) printed in full; a longer one is replaced by its
/// term count (the JSON output always has everything).
pub(super) const MAX_PRINT: usize = 6000;

/// The printer of one page: its notation and the values printed so far (`None`: too
/// long for the page).
pub(super) struct Printer {
    pub(super) nt: Notation,
    memo: RefCell<ExprMap<Option<Printed>>>,
}

impl Printer {
    /// A printer in the notation `nt` (its budget set to [`MAX_PRINT`]) that starts
    /// from the values already printed in `memo`, in the same notation.
    pub(super) fn new(nt: Notation, memo: ExprMap<Option<Printed>>) -> Printer {
        Printer {
            nt: nt.within(MAX_PRINT),
            memo: RefCell::new(memo),
        }
    }

    /// The values printed, for a later page in the same notation.
    pub(super) fn into_memo(self) -> ExprMap<Option<Printed>> {
        self.memo.into_inner()
    }

    fn printed(&self, e: &Expr) -> Option<Printed> {
        let hash = ExprMap::<Option<Printed>>::hash_of(e);
        if let Some(p) = self.memo.borrow().get(hash, e) {
            return p.clone();
        }
        let p = e.print(Syntax::Latex, &self.nt);
        self.memo.borrow_mut().insert(hash, e.clone(), p.clone());
        p
    }

    /// A value as a part of display math, or the placeholder of a value too long to
    /// print.
    pub(super) fn value(&self, e: &Expr) -> Math {
        match self.printed(e) {
            Some(p) => p.into(),
            None => Math::tex(tex::too_long(e.n_terms())),
        }
    }

    /// The LaTeX of [`Printer::value`], for prose and for measuring.
    pub(super) fn tex(&self, e: &Expr) -> String {
        match self.printed(e) {
            Some(p) => p.text,
            None => tex::too_long(e.n_terms()),
        }
    }

    /// The length in bytes of [`Printer::tex`].
    pub(super) fn len(&self, e: &Expr) -> usize {
        match self.printed(e) {
            Some(p) => p.text.len(),
            None => tex::too_long(e.n_terms()).len(),
        }
    }

    /// A matrix of values as a `pmatrix`.
    pub(super) fn matrix(&self, m: &DMatrix<Expr>) -> Math {
        Math::matrix(m.nrows(), m.ncols(), |r, c| self.value(&m[(r, c)]))
    }

    /// A column of values.
    pub(super) fn column(&self, v: &[Expr]) -> Math {
        Math::matrix(v.len(), 1, |r, _| self.value(&v[r]))
    }

    /// A 3-vector of values as a column.
    pub(super) fn vec3(&self, v: &Vector3<Expr>) -> Math {
        Math::matrix(3, 1, |r, _| self.value(&v[r]))
    }

    /// A value as a factor of a product: in parentheses when it is a sum.
    pub(super) fn factor(&self, e: &Expr) -> Vec<Math> {
        if e.n_terms() > 1 {
            vec![Math::tex("\\left("), self.value(e), Math::tex("\\right)")]
        } else {
            vec![self.value(e)]
        }
    }

    /// Whether `Σ weight · (length of the LaTeX of every entry)` over `parts` is within
    /// `budget`: the layout's test for printing matrices whole. It stops at the entry
    /// that reaches the limit, so the matrices of a large robot that the page does not
    /// print (S, Ṁ, S_v, S′ of the PUMA) are not printed just to be measured.
    pub(super) fn shorter_than(
        &self,
        parts: &[(usize, &DMatrix<Expr>)],
        budget: layout::Budget,
    ) -> bool {
        let mut len = 0usize;
        for (weight, m) in parts {
            for e in m.iter() {
                len = len.saturating_add(weight.saturating_mul(self.len(e)));
                if !layout::short(budget, len) {
                    return false;
                }
            }
        }
        true
    }
}
