//! Validation of user-given inertia matrices.

use nalgebra::Matrix3;
use thiserror::Error;

/// Relative tolerance of the symmetry check: |I_ij − I_ji| must not exceed
/// `SYMMETRY_REL_TOL` times the largest |entry|. Computing R I Rᵀ or a sum of
/// point-mass terms in f64 leaves an asymmetry of a few units in the last
/// place (~1e-16 relative); 1e-9 accepts any such rounding and rejects every
/// real typo.
pub const SYMMETRY_REL_TOL: f64 = 1e-9;

/// Relative tolerance of the positive-definiteness check: the smallest
/// principal moment must exceed `PD_REL_TOL` times the largest. The symmetric
/// eigen-solver is backward stable (eigenvalue error ~1e-16 ‖I‖), so the zero
/// moment of a semi-definite matrix (a thin rod, a point mass) computes to
/// ≲ 1e-15 ‖I‖ and is rejected, while a real body passes unless its aspect
/// ratio exceeds ~10⁶.
pub const PD_REL_TOL: f64 = 1e-12;

/// Relative tolerance of the triangle inequality: the largest principal moment
/// may exceed the sum of the other two by at most `TRIANGLE_REL_TOL` times the
/// trace. A flat body lies exactly on the boundary (I_3 = I_1 + I_2), and data
/// rounded to 6 significant digits can cross it by ~1e-6 of the trace.
pub const TRIANGLE_REL_TOL: f64 = 1e-6;

/// Why a matrix is not the inertia matrix of a physical body.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InertiaError {
    /// An entry is NaN or infinite.
    #[error(
        "inertia matrix entry I_{} is {value}: every entry must be a finite number",
        axes(*row, *col)
    )]
    NotFinite {
        /// Row index (0 = x).
        row: usize,
        /// Column index (0 = x).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// I ≠ Iᵀ beyond [`SYMMETRY_REL_TOL`].
    #[error(
        "inertia matrix is not symmetric: I_{} = {upper} but I_{} = {lower} \
         (an inertia matrix must equal its transpose)",
        axes(*row, *col),
        axes(*col, *row)
    )]
    NotSymmetric {
        /// Row of the upper-triangle entry (row < col).
        row: usize,
        /// Column of the upper-triangle entry.
        col: usize,
        /// The entry `I[row][col]`.
        upper: f64,
        /// The entry `I[col][row]`.
        lower: f64,
    },
    /// A principal moment is zero or negative (see [`PD_REL_TOL`]).
    #[error(
        "inertia matrix is not positive definite: its smallest principal moment is \
         {min_eigenvalue} (a body with volume has ωᵀIω > 0 for every ω ≠ 0)"
    )]
    NotPositiveDefinite {
        /// The smallest eigenvalue of the (symmetric part of the) matrix.
        min_eigenvalue: f64,
    },
    /// The largest principal moment exceeds the sum of the other two (see
    /// [`TRIANGLE_REL_TOL`]).
    #[error(
        "principal moments {moments:?} break the triangle inequality: the largest, {}, \
         exceeds the sum of the other two, {} (for any body I_xx = ∫(y²+z²)dm \
         ≤ ∫(2x²+y²+z²)dm = I_yy + I_zz)",
        moments[2],
        moments[0] + moments[1]
    )]
    TriangleInequality {
        /// The principal moments, sorted ascending.
        moments: [f64; 3],
    },
}

/// Axis-pair label of an entry, e.g. (0, 1) → "xy".
fn axes(row: usize, col: usize) -> String {
    const AXIS: [char; 3] = ['x', 'y', 'z'];
    format!("{}{}", AXIS[row], AXIS[col])
}

/// Principal moments of inertia: the eigenvalues of the symmetric part
/// ½(I + Iᵀ) of the 3×3 matrix `i`, sorted ascending.
///
/// Reference: Siciliano et al., §7.2.1 (principal axes of inertia).
pub fn principal_moments(i: &Matrix3<f64>) -> [f64; 3] {
    let sym = (i + i.transpose()) * 0.5;
    let ev = sym.symmetric_eigenvalues();
    let mut moments = [ev[0], ev[1], ev[2]];
    moments.sort_by(f64::total_cmp);
    moments
}

/// Checks that the 3×3 matrix `i` can be the inertia matrix of a physical body,
/// in this order: every entry finite; symmetric within [`SYMMETRY_REL_TOL`];
/// positive definite within [`PD_REL_TOL`]; principal moments I_1 ≤ I_2 ≤ I_3
/// satisfying the triangle inequality I_3 ≤ I_1 + I_2 within
/// [`TRIANGLE_REL_TOL`] (the other two inequalities follow from positivity).
///
/// The triangle inequality holds for every mass distribution because, in
/// principal axes, I_1 = J_2 + J_3 with J_k = ∫ r_k² dm ≥ 0 the diagonal of the
/// Euler matrix, so I_2 + I_3 − I_1 = 2 J_1 ≥ 0. Reference: course notes,
/// "Kinetic energy of a rigid body"; Siciliano et al., §7.2.1.
pub fn validate_inertia(i: &Matrix3<f64>) -> Result<(), InertiaError> {
    for row in 0..3 {
        for col in 0..3 {
            let value = i[(row, col)];
            if !value.is_finite() {
                return Err(InertiaError::NotFinite { row, col, value });
            }
        }
    }
    let scale = i.amax();
    for row in 0..3 {
        for col in row + 1..3 {
            let (upper, lower) = (i[(row, col)], i[(col, row)]);
            if (upper - lower).abs() > SYMMETRY_REL_TOL * scale {
                return Err(InertiaError::NotSymmetric {
                    row,
                    col,
                    upper,
                    lower,
                });
            }
        }
    }
    let moments = principal_moments(i);
    let [smallest, middle, largest] = moments;
    if smallest <= PD_REL_TOL * largest.abs() {
        return Err(InertiaError::NotPositiveDefinite {
            min_eigenvalue: smallest,
        });
    }
    let trace = smallest + middle + largest;
    if largest - (smallest + middle) > TRIANGLE_REL_TOL * trace {
        return Err(InertiaError::TriangleInequality { moments });
    }
    Ok(())
}
