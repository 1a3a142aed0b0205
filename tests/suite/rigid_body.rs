//! Rigid-body identities of the course notes ("Kinetic energy of a rigid body",
//! "Examples of body inertia matrices", Steiner and König theorems), each
//! checked against an independent second computation over random physically
//! valid inputs, and each with a deliberately wrong formula that the same
//! comparison must reject.

use crate::common::rigid_strategies;

use dynbook::rigid_body::{
    Axis, Body, InertiaError, Primitive, RigidBodyError, cuboid_inertia, euler_from_inertia,
    hollow_cylinder_inertia, inertia_from_euler, koenig_kinetic_energy, principal_moments,
    rod_inertia, rotate_inertia, rotational_energy_trace, skew, solid_cylinder_inertia,
    sphere_inertia, steiner, steiner_skew, validate_inertia,
};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rigid_strategies::*;

/// Relative rounding tolerance of a handful of f64 operations on quantities of
/// one scale (a few ulp ≈ 1e-15, with margin).
const EXACT_REL_TOL: f64 = 1e-12;

/// Mass times the square of the largest dimension: the scale of J_c and I_c.
fn m_l2(body: &Body) -> f64 {
    let l = body.shape.characteristic_length();
    body.mass * l * l
}

/// I_c of a body compared with the extrapolated quadrature of its definition.
/// Each diagonal entry I_kk = J_jj + J_ll inherits the relative error of the J
/// entries, so the tolerance is relative per entry; off-diagonal entries are 0
/// by symmetry up to rounding, bounded by the absolute floor.
fn inertia_vs_quadrature(candidate: &Matrix3<f64>, body: &Body) -> Result<(), String> {
    let numeric = cloud_inertia(&richardson_cloud(body, QUADRATURE_N));
    close(
        candidate,
        &numeric,
        QUADRATURE_REL_TOL,
        ROUNDING_REL_TOL * m_l2(body),
    )
}

/// The course notes' table, typed in from the slides (independent of the
/// Euler-matrix route of the library).
fn table_inertia(body: &Body) -> Matrix3<f64> {
    let m = body.mass;
    let d = match body.shape {
        Primitive::Parallelepiped { a, b, c } => Vector3::new(
            m * (b * b + c * c) / 12.0,
            m * (a * a + c * c) / 12.0,
            m * (a * a + b * b) / 12.0,
        ),
        Primitive::HollowCylinder { h, a, b } => {
            let side = m * (3.0 * (a * a + b * b) + h * h) / 12.0;
            Vector3::new(m * (a * a + b * b) / 2.0, side, side)
        }
        Primitive::SolidCylinder { h, r } => {
            let side = m * (3.0 * r * r + h * h) / 12.0;
            Vector3::new(m * r * r / 2.0, side, side)
        }
        Primitive::SolidSphere { r } => Vector3::repeat(0.4 * m * r * r),
        Primitive::ThinRod { l } => Vector3::new(0.0, m * l * l / 12.0, m * l * l / 12.0),
    };
    Matrix3::from_diagonal(&d)
}

/// Deliberately wrong closed forms, each a classic slip.
fn wrong_inertia(body: &Body) -> Matrix3<f64> {
    let m = body.mass;
    let d = match body.shape {
        // 1/6 instead of 1/12.
        Primitive::Parallelepiped { a, b, c } => Vector3::new(
            m * (b * b + c * c) / 6.0,
            m * (a * a + c * c) / 6.0,
            m * (a * a + b * b) / 6.0,
        ),
        // Missing factor 3 in front of (a² + b²).
        Primitive::HollowCylinder { h, a, b } => {
            let side = m * ((a * a + b * b) + h * h) / 12.0;
            Vector3::new(m * (a * a + b * b) / 2.0, side, side)
        }
        // Missing ½ on the axial moment.
        Primitive::SolidCylinder { h, r } => {
            let side = m * (3.0 * r * r + h * h) / 12.0;
            Vector3::new(m * r * r, side, side)
        }
        // The thin spherical shell's 2/3 instead of 2/5.
        Primitive::SolidSphere { r } => Vector3::repeat(2.0 / 3.0 * m * r * r),
        // The rod about its end, m l²/3, instead of about its CoM.
        Primitive::ThinRod { l } => Vector3::new(0.0, m * l * l / 3.0, m * l * l / 3.0),
    };
    Matrix3::from_diagonal(&d)
}

// ------------------------------------------------------------------ skew

proptest! {
    #![proptest_config(config(64))]

    /// S(v) w = v × w (nalgebra's cross product) and Sᵀ(v) = −S(v).
    #[test]
    fn skew_is_the_cross_product(v in vector(-2.0, 2.0), w in vector(-2.0, 2.0)) {
        // Products of two O(2) numbers: rounding ≤ a few ulp of |v||w|.
        let tol = EXACT_REL_TOL * (1.0 + v.norm() * w.norm());
        let cross = v.cross(&w);
        let check = |s: &Matrix3<f64>| -> Result<(), String> {
            (0..3).try_for_each(|k| close_scalar((s * w)[k], cross[k], tol))
        };
        prop_assert!(check(&skew(&v)).is_ok(), "{:?}", check(&skew(&v)));
        prop_assert_eq!(skew(&v).transpose(), -skew(&v));
        // Wrong: the transpose computes w × v = −v × w.
        prop_assume!(cross.norm() > 1e-3);
        prop_assert!(check(&skew(&v).transpose()).is_err());
    }
}

// ------------------------------------------------------ body primitives

proptest! {
    #![proptest_config(config(24))]

    /// I_c and J_c of every primitive equal the numerical integration of their
    /// definitions, ∫(rᵀr E − r rᵀ) dm and ∫ r rᵀ dm, over the body; the
    /// quadrature mass equals m (checks `volume`); and the closed form matches
    /// the course notes' table.
    #[test]
    fn primitive_inertia_matches_integration(body in body()) {
        let cloud = richardson_cloud(&body, QUADRATURE_N);
        // The mass integrand (1, ρ, ρ²) has no n⁻⁴ midpoint term, so the
        // extrapolated mass is exact up to rounding.
        let r = close_scalar(cloud_mass(&cloud), body.mass, ROUNDING_REL_TOL * body.mass);
        prop_assert!(r.is_ok(), "mass/volume of {}: {:?}", body.describe(), r);

        let r = inertia_vs_quadrature(&body.inertia_matrix(), &body);
        prop_assert!(r.is_ok(), "I_c of {}: {:?}", body.describe(), r);

        let r = close(
            &body.euler_matrix(),
            &cloud_euler(&cloud),
            QUADRATURE_REL_TOL,
            ROUNDING_REL_TOL * m_l2(&body),
        );
        prop_assert!(r.is_ok(), "J_c of {}: {:?}", body.describe(), r);

        let r = close(&body.inertia_matrix(), &table_inertia(&body), EXACT_REL_TOL, 0.0);
        prop_assert!(r.is_ok(), "table of {}: {:?}", body.describe(), r);
    }

    /// The same comparison rejects each deliberately wrong closed form.
    #[test]
    fn wrong_primitive_formula_is_caught(body in body()) {
        prop_assert!(inertia_vs_quadrature(&wrong_inertia(&body), &body).is_err());
    }

    /// I_c of a body with volume is symmetric, positive definite and satisfies
    /// the triangle inequalities; the thin rod is positive semi-definite with a
    /// zero axial moment, and the triangle inequality holds with equality.
    #[test]
    fn primitive_inertia_is_physical(body in body()) {
        let i = body.inertia_matrix();
        prop_assert_eq!(i, i.transpose());
        let [small, middle, large] = principal_moments(&i);
        // Eigenvalues of a diagonal matrix: exact up to rounding of tr I.
        let tol = EXACT_REL_TOL * i.trace();
        prop_assert!(large <= small + middle + tol);
        match body.shape {
            Primitive::ThinRod { .. } => {
                prop_assert!(small.abs() <= tol);
                let rejected = matches!(
                    validate_inertia(&i),
                    Err(InertiaError::NotPositiveDefinite { .. })
                );
                prop_assert!(rejected);
            }
            _ => {
                prop_assert!(small > 0.0);
                prop_assert_eq!(validate_inertia(&i), Ok(()));
            }
        }
    }

    /// `sample_point` maps the unit cube onto the body preserving mass: every
    /// image is inside the body, and an equal-weight midpoint grid in u
    /// reproduces J_c. In u the integrands are quadratic (x from u₀), linear
    /// (ρ² of cylinders), trigonometric (φ, exact) or, for the sphere,
    /// u^(2/3) and 4u(1−u), with midpoint errors 1/n², 0, 0, 0.26/n² and
    /// 0.5/n² relative (computed): tolerance 3/n².
    #[test]
    fn sample_point_is_mass_preserving(body in body()) {
        const N: usize = 24;
        let tol = 3.0 / (N * N) as f64;
        let slack = 1e-12 * body.shape.characteristic_length();
        let mid = |i: usize| (i as f64 + 0.5) / N as f64;
        let mut cloud = Cloud::new();
        for i in 0..N {
            for j in 0..N {
                for k in 0..N {
                    let p = body.sample_point([mid(i), mid(j), mid(k)]);
                    prop_assert!(inside(&body.shape, &p, slack), "{p} outside {}", body.describe());
                    cloud.push((body.mass / (N * N * N) as f64, p));
                }
            }
        }
        let r = close(&cloud_euler(&cloud), &body.euler_matrix(), tol, ROUNDING_REL_TOL * m_l2(&body));
        prop_assert!(r.is_ok(), "{}: {:?}", body.describe(), r);
    }
}

/// Whether `p` lies in the shape (with `slack` for rounding), from the
/// shape's defining inequalities.
fn inside(shape: &Primitive, p: &Vector3<f64>, slack: f64) -> bool {
    let radial = (p.y * p.y + p.z * p.z).sqrt();
    match *shape {
        Primitive::Parallelepiped { a, b, c } => {
            p.x.abs() <= a / 2.0 + slack
                && p.y.abs() <= b / 2.0 + slack
                && p.z.abs() <= c / 2.0 + slack
        }
        Primitive::HollowCylinder { h, a, b } => {
            p.x.abs() <= h / 2.0 + slack && radial <= a + slack && radial >= b - slack
        }
        Primitive::SolidCylinder { h, r } => p.x.abs() <= h / 2.0 + slack && radial <= r + slack,
        Primitive::SolidSphere { r } => p.norm() <= r + slack,
        Primitive::ThinRod { l } => p.x.abs() <= l / 2.0 + slack && radial <= slack,
    }
}

/// The homework's axis translation of the cylinder, I'_zz = I_zz + m(h/2)²:
/// Steiner with r = (h/2, 0, 0) from the centre of an end face to the CoM.
#[test]
fn cylinder_axis_translation() {
    let body = Body::new(
        3.0,
        Primitive::HollowCylinder {
            h: 0.8,
            a: 0.2,
            b: 0.1,
        },
    )
    .unwrap();
    let i_c = body.inertia_matrix();
    let moved = steiner(&i_c, body.mass, &Vector3::new(0.4, 0.0, 0.0));
    let expected = i_c[(2, 2)] + body.mass * 0.4 * 0.4;
    assert!(close_scalar(moved[(2, 2)], expected, EXACT_REL_TOL * expected).is_ok());
    // And against integrating the cylinder shifted so its end face is at the origin.
    let cloud = shifted(
        &richardson_cloud(&body, QUADRATURE_N),
        &Vector3::new(0.4, 0.0, 0.0),
    );
    let numeric = cloud_inertia(&cloud)[(2, 2)];
    assert!(close_scalar(numeric, expected, QUADRATURE_REL_TOL * expected).is_ok());
}

// ------------------------------------------------------------ J_c <-> I_c

/// J_c recovered from I_c compared with the true J_c; absolute tolerance
/// EXACT_REL_TOL × tr J (a few operations on entries of that size).
fn euler_close(candidate: &Matrix3<f64>, j: &Matrix3<f64>) -> Result<(), String> {
    close(candidate, j, 0.0, EXACT_REL_TOL * j.trace())
}

proptest! {
    #![proptest_config(config(64))]

    /// I_c = tr(J_c)E − J_c and J_c = ½tr(I_c)E − I_c on random rotated Euler
    /// matrices (the inertia built independently from the principal moments)
    /// and on every primitive.
    #[test]
    fn euler_and_inertia_are_inverse((j, i) in euler_and_inertia(), body in body()) {
        let tol = EXACT_REL_TOL * j.trace();
        prop_assert!(close(&inertia_from_euler(&j), &i, 0.0, tol).is_ok());
        prop_assert!(euler_close(&euler_from_inertia(&i), &j).is_ok());
        prop_assert!(euler_close(&euler_from_inertia(&inertia_from_euler(&j)), &j).is_ok());
        let jb = body.euler_matrix();
        prop_assert!(euler_close(&euler_from_inertia(&body.inertia_matrix()), &jb).is_ok());
        // Wrong inverse: tr(I_c)E − I_c (forgetting that tr I_c = 2 tr J_c).
        let wrong = Matrix3::identity() * i.trace() - i;
        prop_assert!(euler_close(&wrong, &j).is_err());
    }
}

// -------------------------------------------------------- trace identity

proptest! {
    #![proptest_config(config(64))]

    /// ½ tr{S(ω) J_c Sᵀ(ω)} = ½ ωᵀ I_c ω, for random bodies and random rotated
    /// general Euler matrices; the wrong ½ tr{S(ω) I_c Sᵀ(ω)} differs by
    /// ωᵀ J_c ω > 0 and is rejected.
    #[test]
    fn trace_identity(
        body in solid_body(),
        (j, i) in euler_and_inertia(),
        omega in nonzero_vector(3.0, 0.1),
    ) {
        for (j, i) in [(body.euler_matrix(), body.inertia_matrix()), (j, i)] {
            let quadratic = 0.5 * omega.dot(&(i * omega));
            // A sum of a few dozen products of size |ω|² tr J.
            let tol = EXACT_REL_TOL * omega.norm_squared() * j.trace();
            let r = close_scalar(rotational_energy_trace(&omega, &j), quadratic, tol);
            prop_assert!(r.is_ok(), "{:?}", r);
            prop_assert!(close_scalar(rotational_energy_trace(&omega, &i), quadratic, tol).is_err());
        }
    }
}

// ---------------------------------------------------------------- Steiner

proptest! {
    #![proptest_config(config(64))]

    /// The two forms I_c + m(rᵀr E − r rᵀ) and I_c + m Sᵀ(r)S(r) agree; a sign
    /// flip of the shift term is rejected by the same comparison.
    #[test]
    fn steiner_forms_agree(i_c in physical_inertia(), m in mass(), r in nonzero_vector(2.0, 0.1)) {
        let tol = EXACT_REL_TOL * (scale(&i_c) + m * r.norm_squared());
        let second = steiner_skew(&i_c, m, &r);
        prop_assert!(close(&steiner(&i_c, m, &r), &second, 0.0, tol).is_ok());
        let flipped = i_c - (Matrix3::identity() * r.dot(&r) - r * r.transpose()) * m;
        prop_assert!(close(&flipped, &second, 0.0, tol).is_err());
    }

    /// Steiner equals the inertia of the point cloud shifted by r, exactly (up
    /// to rounding of sums of m|r|²-sized terms).
    #[test]
    fn steiner_matches_shifted_point_cloud(cloud in point_cloud(), d in nonzero_vector(2.0, 0.1)) {
        let m = cloud_mass(&cloud);
        let i_c = cloud_inertia(&cloud);
        let numeric = cloud_inertia(&shifted(&cloud, &d));
        let tol = EXACT_REL_TOL * m * (3.0 + d.norm()).powi(2);
        prop_assert!(close(&steiner(&i_c, m, &d), &numeric, 0.0, tol).is_ok());
        prop_assert!(close(&steiner_skew(&i_c, m, &d), &numeric, 0.0, tol).is_ok());
    }
}

proptest! {
    #![proptest_config(config(24))]

    /// Steiner applied to a primitive's closed-form I_c equals integrating the
    /// body shifted by r. The diagonal shift m(|r|² − r_k²) ≥ 0 is integrated
    /// exactly (mass integrand), so the per-entry quadrature tolerance of I_c
    /// still applies; the off-diagonal −m r_i r_j are exact up to rounding.
    #[test]
    fn steiner_matches_shifted_body(body in body(), d in nonzero_vector(2.0, 0.1)) {
        let numeric = cloud_inertia(&shifted(&richardson_cloud(&body, QUADRATURE_N), &d));
        let l = body.shape.characteristic_length();
        let abs = ROUNDING_REL_TOL * body.mass * (l * l + d.norm_squared());
        let check = |candidate: &Matrix3<f64>| close(candidate, &numeric, QUADRATURE_REL_TOL, abs);
        let i_c = body.inertia_matrix();
        let r = check(&steiner(&i_c, body.mass, &d));
        prop_assert!(r.is_ok(), "{}: {:?}", body.describe(), r);
        let r = check(&steiner_skew(&i_c, body.mass, &d));
        prop_assert!(r.is_ok(), "{}: {:?}", body.describe(), r);
        // Wrong: r rᵀ − rᵀr E (sign flip of the shift).
        let flipped = i_c + (d * d.transpose() - Matrix3::identity() * d.dot(&d)) * body.mass;
        prop_assert!(check(&flipped).is_err());
    }
}

// ------------------------------------------------------------------ König

proptest! {
    #![proptest_config(config(64))]

    /// König's ½ m v_cᵀv_c + ½ ωᵀI_cω equals ½ Σ vᵀv Δm over a random point
    /// cloud centred at its CoM, with v = v_c + ω × r. Tolerance: rounding of
    /// a sum of terms of size m(|v_c| + |ω| R)², R ≤ 2√3 the cloud radius.
    /// Wrong: forgetting the ½ on the rotational term.
    #[test]
    fn koenig_matches_point_cloud(
        cloud in point_cloud(),
        v_c in vector(-3.0, 3.0),
        omega in nonzero_vector(3.0, 0.1),
    ) {
        let m = cloud_mass(&cloud);
        let i_c = cloud_inertia(&cloud);
        let numeric = cloud_kinetic_energy(&cloud, &v_c, &omega);
        let tol = EXACT_REL_TOL * m * (v_c.norm() + 3.5 * omega.norm()).powi(2);
        let r = close_scalar(koenig_kinetic_energy(m, &v_c, &omega, &i_c), numeric, tol);
        prop_assert!(r.is_ok(), "{:?}", r);
        let wrong = 0.5 * m * v_c.norm_squared() + omega.dot(&(i_c * omega));
        prop_assert!(close_scalar(wrong, numeric, tol).is_err());
    }
}

proptest! {
    #![proptest_config(config(24))]

    /// König with a primitive's closed-form I_c equals ½∫vᵀv dm integrated over
    /// the body. The translational part and the vanishing cross term are exact
    /// (mass integrand, symmetry); the rotational part ½ Σ ω_k² I_kk carries the
    /// per-entry quadrature tolerance.
    #[test]
    fn koenig_matches_body_integration(
        body in body(),
        v_c in vector(-3.0, 3.0),
        omega in nonzero_vector(3.0, 0.1),
    ) {
        let cloud = richardson_cloud(&body, QUADRATURE_N);
        let numeric = cloud_kinetic_energy(&cloud, &v_c, &omega);
        let i_c = body.inertia_matrix();
        let rot_diag: f64 = (0..3).map(|k| 0.5 * omega[k] * omega[k] * i_c[(k, k)]).sum();
        let tol = QUADRATURE_REL_TOL * rot_diag
            + ROUNDING_REL_TOL * (body.mass * v_c.norm_squared() + omega.norm_squared() * m_l2(&body));
        let r = close_scalar(koenig_kinetic_energy(body.mass, &v_c, &omega, &i_c), numeric, tol);
        prop_assert!(r.is_ok(), "{}: {:?}", body.describe(), r);
    }
}

// ------------------------------------------------------- change of frame

proptest! {
    #![proptest_config(config(64))]

    /// ωᵀIω = (Rω)ᵀ(R I Rᵀ)(Rω), and R I Rᵀ equals the inertia of the rotated
    /// point cloud {R r}; the wrong Rᵀ I R is rejected by the cloud comparison.
    #[test]
    fn energy_is_frame_invariant(
        cloud in point_cloud(),
        i in physical_inertia(),
        rot in rotation(),
        omega in nonzero_vector(3.0, 0.1),
    ) {
        let tol = EXACT_REL_TOL * omega.norm_squared() * i.trace();
        let w2 = rot * omega;
        let r = close_scalar(w2.dot(&(rotate_inertia(&rot, &i) * w2)), omega.dot(&(i * omega)), tol);
        prop_assert!(r.is_ok(), "{:?}", r);

        let i_c = cloud_inertia(&cloud);
        let numeric = cloud_inertia(&rotated(&cloud, &rot));
        let tol = EXACT_REL_TOL * i_c.trace();
        prop_assert!(close(&rotate_inertia(&rot, &i_c), &numeric, 0.0, tol).is_ok());
        let wrong = rot.transpose() * i_c * rot;
        prop_assert!(close(&wrong, &numeric, 0.0, tol).is_err());
    }
}

// ------------------------------------------------------------- validation

/// R diag(moments) Rᵀ.
fn with_moments(moments: [f64; 3], rot: &Matrix3<f64>) -> Matrix3<f64> {
    rot * Matrix3::from_diagonal(&Vector3::from(moments)) * rot.transpose()
}

proptest! {
    #![proptest_config(config(64))]

    /// Inertias of random point clouds (4 to 11 masses, not collinear almost
    /// surely) and rotated inertias of solid primitives are accepted.
    #[test]
    fn validate_accepts_physical_inertia(cloud in point_cloud(), body in solid_body(), rot in rotation()) {
        prop_assert_eq!(validate_inertia(&cloud_inertia(&cloud)), Ok(()));
        prop_assert_eq!(validate_inertia(&rotate_inertia(&rot, &body.inertia_matrix())), Ok(()));
    }

    /// Perturbing one off-diagonal entry by 0.1% to 100% of the matrix scale
    /// (far above SYMMETRY_REL_TOL = 1e-9) gives NotSymmetric at that pair.
    #[test]
    fn validate_rejects_asymmetric(
        i in physical_inertia(),
        (row, col) in prop_oneof![Just((0usize, 1usize)), Just((0, 2)), Just((1, 2))],
        lower in any::<bool>(),
        delta in 1e-3f64..1.0,
    ) {
        let mut bad = i;
        let (r, c) = if lower { (col, row) } else { (row, col) };
        bad[(r, c)] += delta * scale(&i);
        let err = validate_inertia(&bad).unwrap_err();
        prop_assert!(
            matches!(err, InertiaError::NotSymmetric { row: er, col: ec, .. } if er == row && ec == col),
            "{err:?}"
        );
    }

    /// A negative principal moment gives NotPositiveDefinite reporting it
    /// (eigenvalues exact up to rounding of the matrix scale).
    #[test]
    fn validate_rejects_indefinite(
        neg in -2.0f64..-0.01,
        a in 0.1f64..2.0,
        b in 0.1f64..2.0,
        rot in rotation(),
    ) {
        let err = validate_inertia(&with_moments([a, neg, b], &rot)).unwrap_err();
        match err {
            InertiaError::NotPositiveDefinite { min_eigenvalue } => {
                prop_assert!(close_scalar(min_eigenvalue, neg, EXACT_REL_TOL * 4.0).is_ok());
            }
            other => prop_assert!(false, "{other:?}"),
        }
    }

    /// Principal moments with I_3 = (I_1 + I_2)(1 + δ), δ ≥ 1% (far above
    /// TRIANGLE_REL_TOL = 1e-6 of the trace), in a random frame, give
    /// TriangleInequality with the sorted moments.
    #[test]
    fn validate_rejects_triangle_violation(
        a in 0.1f64..2.0,
        b in 0.1f64..2.0,
        delta in 0.01f64..1.0,
        rot in rotation(),
    ) {
        let c = (a + b) * (1.0 + delta);
        let err = validate_inertia(&with_moments([c, a, b], &rot)).unwrap_err();
        let mut expected = [a, b, c];
        expected.sort_by(f64::total_cmp);
        match err {
            InertiaError::TriangleInequality { moments } => {
                for k in 0..3 {
                    prop_assert!(close_scalar(moments[k], expected[k], EXACT_REL_TOL * 2.0 * c).is_ok());
                }
            }
            other => prop_assert!(false, "{other:?}"),
        }
    }

    /// A NaN or infinite entry gives NotFinite at that entry.
    #[test]
    fn validate_rejects_non_finite(
        i in physical_inertia(),
        row in 0usize..3,
        col in 0usize..3,
        value in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
    ) {
        let mut bad = i;
        bad[(row, col)] = value;
        let err = validate_inertia(&bad).unwrap_err();
        prop_assert!(
            matches!(err, InertiaError::NotFinite { row: r, col: c, .. } if r == row && c == col),
            "{err:?}"
        );
    }
}

/// The triangle inequality is a property of the principal moments, not of the
/// diagonal: E + 2nnᵀ with n = (1,1,1)/√3 has diagonal (5/3, 5/3, 5/3), which
/// passes a (wrong) diagonal check, but principal moments (1, 1, 3).
#[test]
fn triangle_check_uses_principal_moments() {
    let i = Matrix3::identity() + Matrix3::repeat(2.0 / 3.0);
    let d = i.diagonal();
    assert!(d[0] <= d[1] + d[2], "the wrong diagonal check accepts it");
    assert!(matches!(
        validate_inertia(&i),
        Err(InertiaError::TriangleInequality { .. })
    ));
}

/// Positive definiteness is relative to the largest moment, so the verdict does not
/// depend on the units: diag(λ, L, L) is refused when λ ≤ 1e-12 L and accepted above,
/// for a heavy body (L = 1e4) as for a small one (L = 1e-4).
#[test]
fn positive_definiteness_is_relative_to_the_largest_moment() {
    for large in [1e4, 1.0, 1e-4] {
        let with_smallest =
            |ratio: f64| Matrix3::from_diagonal(&Vector3::new(ratio * large, large, large));
        assert!(
            matches!(
                validate_inertia(&with_smallest(1e-13)),
                Err(InertiaError::NotPositiveDefinite { .. })
            ),
            "L = {large}"
        );
        assert_eq!(
            validate_inertia(&with_smallest(1e-11)),
            Ok(()),
            "L = {large}"
        );
    }
}

/// Every validation message is one line and names the broken rule.
#[test]
fn validation_messages_are_one_line_and_teach() {
    let cases = [
        (
            InertiaError::NotFinite {
                row: 0,
                col: 1,
                value: f64::NAN,
            },
            "finite",
        ),
        (
            InertiaError::NotSymmetric {
                row: 0,
                col: 2,
                upper: 1.0,
                lower: 2.0,
            },
            "symmetric",
        ),
        (
            InertiaError::NotPositiveDefinite {
                min_eigenvalue: -1.0,
            },
            "positive definite",
        ),
        (
            InertiaError::TriangleInequality {
                moments: [1.0, 1.0, 3.0],
            },
            "triangle inequality",
        ),
    ];
    for (err, rule) in cases {
        let msg = err.to_string();
        assert!(!msg.contains('\n') && msg.contains(rule), "{msg}");
    }
    let msg = InertiaError::NotSymmetric {
        row: 0,
        col: 2,
        upper: 1.0,
        lower: 2.0,
    }
    .to_string();
    assert!(
        msg.contains("I_xz = 1") && msg.contains("I_zx = 2"),
        "{msg}"
    );
}

// ------------------------------------------------------------- bad bodies

proptest! {
    #![proptest_config(config(64))]

    /// Body::new rejects a non-positive or non-finite mass, a non-positive or
    /// non-finite dimension and an inner radius not below the outer one, each
    /// with its error variant and a one-line message.
    #[test]
    fn body_new_rejects_bad_input(
        body in body(),
        bad in prop_oneof![Just(0.0), -10.0f64..-1e-9, Just(f64::NAN), Just(f64::INFINITY)],
        which in 0usize..3,
        t in 1.0f64..3.0,
    ) {
        prop_assert_eq!(Body::new(body.mass, body.shape), Ok(body));
        let err = Body::new(bad, body.shape).unwrap_err();
        prop_assert!(matches!(err, RigidBodyError::InvalidMass { .. }), "{err:?}");
        prop_assert!(!err.to_string().contains('\n'));

        let dims = body.shape.dimensions();
        let k = which % dims.len();
        let mut v: Vec<f64> = dims.iter().map(|d| d.1).collect();
        v[k] = bad;
        let shape = match body.shape {
            Primitive::Parallelepiped { .. } => Primitive::Parallelepiped { a: v[0], b: v[1], c: v[2] },
            Primitive::HollowCylinder { .. } => Primitive::HollowCylinder { h: v[0], a: v[1], b: v[2] },
            Primitive::SolidCylinder { .. } => Primitive::SolidCylinder { h: v[0], r: v[1] },
            Primitive::SolidSphere { .. } => Primitive::SolidSphere { r: v[0] },
            Primitive::ThinRod { .. } => Primitive::ThinRod { l: v[0] },
        };
        let err = Body::new(body.mass, shape).unwrap_err();
        prop_assert!(
            matches!(err, RigidBodyError::InvalidDimension { dimension, .. } if dimension == dims[k].0),
            "{err:?}"
        );
        prop_assert!(err.to_string().contains(dims[k].0));

        if let Primitive::HollowCylinder { h, a, .. } = body.shape {
            let err = Body::new(body.mass, Primitive::HollowCylinder { h, a, b: a * t }).unwrap_err();
            prop_assert!(matches!(err, RigidBodyError::InnerRadiusNotSmaller { .. }), "{err:?}");
        }
    }
}

// ------------------------------------------------------- exact arithmetic

/// A test-only exact scalar (arbitrary-precision rationals) implementing
/// `dynbook::scalar::Scalar`, so the generic identities are checked as exact
/// equalities (`==`), and the f64 results agree with them at the same points.
mod exact {
    use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

    use num_bigint::BigInt;
    use num_rational::BigRational;
    use num_traits::{One, ToPrimitive, Zero};

    #[derive(Clone, Debug, PartialEq)]
    pub struct Q(pub BigRational);

    impl Q {
        pub fn int(p: i64) -> Q {
            Q(BigRational::from_integer(BigInt::from(p)))
        }
        /// ½ x.
        pub fn half(x: Q) -> Q {
            Q(x.0 / BigInt::from(2))
        }
        pub fn to_f64(&self) -> f64 {
            self.0.to_f64().expect("finite")
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $tra:ident, $fa:ident) => {
            impl $tr for Q {
                type Output = Q;
                fn $f(self, o: Q) -> Q {
                    Q(self.0.$f(o.0))
                }
            }
            impl $tra for Q {
                fn $fa(&mut self, o: Q) {
                    self.0.$fa(o.0)
                }
            }
        };
    }
    binop!(Add, add, AddAssign, add_assign);
    binop!(Sub, sub, SubAssign, sub_assign);
    binop!(Mul, mul, MulAssign, mul_assign);

    impl Neg for Q {
        type Output = Q;
        fn neg(self) -> Q {
            Q(-self.0)
        }
    }
    impl Zero for Q {
        fn zero() -> Q {
            Q(BigRational::zero())
        }
        fn is_zero(&self) -> bool {
            self.0.is_zero()
        }
    }
    impl One for Q {
        fn one() -> Q {
            Q(BigRational::one())
        }
    }
    impl dynbook::scalar::Scalar for Q {
        fn from_ratio(p: i64, q: i64) -> Q {
            Q(BigRational::new(BigInt::from(p), BigInt::from(q)))
        }
    }
}

use exact::Q;

/// A small-integer 3-vector, as f64 and as exact rationals.
fn int_vector() -> impl Strategy<Value = (Vector3<f64>, Vector3<Q>)> {
    [-9i64..10, -9i64..10, -9i64..10].prop_map(|v| {
        (
            Vector3::from(v.map(|x| x as f64)),
            Vector3::from(v.map(Q::int)),
        )
    })
}

/// A small-integer symmetric 3×3 matrix, as f64 and as exact rationals.
fn int_symmetric() -> impl Strategy<Value = (Matrix3<f64>, Matrix3<Q>)> {
    [
        -9i64..10,
        -9i64..10,
        -9i64..10,
        -9i64..10,
        -9i64..10,
        -9i64..10,
    ]
    .prop_map(|e| {
        let m = [[e[0], e[1], e[2]], [e[1], e[3], e[4]], [e[2], e[4], e[5]]];
        (
            Matrix3::from_fn(|i, j| m[i][j] as f64),
            Matrix3::from_fn(|i, j| Q::int(m[i][j])),
        )
    })
}

/// f64 result against the exact one: integer inputs ≤ 9, so every
/// intermediate is an integer or half-integer below 2⁵³ and f64 is exact too.
fn agrees(x: &Matrix3<f64>, q: &Matrix3<Q>) -> bool {
    (0..9).all(|k| x[k] == q[k].to_f64())
}

proptest! {
    #![proptest_config(config(64))]

    /// Over exact rationals: Sᵀ(r)S(r) = rᵀr E − r rᵀ (both Steiner forms),
    /// J ↔ I inverse maps and ½tr{S(ω)JSᵀ(ω)} = ½ωᵀ(tr(J)E − J)ω hold with
    /// `==`, and the f64 instantiation agrees exactly on integer inputs.
    #[test]
    fn generic_identities_are_exact(
        (jf, jq) in int_symmetric(),
        (rf, rq) in int_vector(),
        (wf, wq) in int_vector(),
        m in 1i64..10,
    ) {
        let iq = inertia_from_euler(&jq);
        prop_assert_eq!(steiner(&iq, Q::int(m), &rq), steiner_skew(&iq, Q::int(m), &rq));
        prop_assert!(agrees(&steiner(&inertia_from_euler(&jf), m as f64, &rf), &steiner(&iq, Q::int(m), &rq)));
        prop_assert_eq!(euler_from_inertia(&iq), jq.clone());
        prop_assert!(agrees(&inertia_from_euler(&jf), &iq));
        let quadratic = Q::half(wq.dot(&(&iq * &wq)));
        prop_assert_eq!(rotational_energy_trace(&wq, &jq), quadratic.clone());
        prop_assert_eq!(rotational_energy_trace(&wf, &jf), quadratic.to_f64());
        // König is then exact too: ½ m v_cᵀv_c + ½ ωᵀIω with v_c = r.
        let t = koenig_kinetic_energy(Q::int(m), &rq, &wq, &iq);
        prop_assert_eq!(t.clone(), Q::half(Q::int(m) * rq.dot(&rq)) + quadratic);
        prop_assert_eq!(koenig_kinetic_energy(m as f64, &rf, &wf, &inertia_from_euler(&jf)), t.to_f64());
        // Wrong (sign flip) is caught by the same exact comparison.
        let flipped = &iq - (Matrix3::identity() * rq.dot(&rq) - &rq * rq.transpose()) * Q::int(m);
        prop_assume!(rq != Vector3::zeros());
        prop_assert_ne!(flipped, steiner_skew(&iq, Q::int(m), &rq));
    }
}

// ------------------------------------------- closed-form table (generic, with axis)

/// The generic closed-form inertia of `body`'s shape with its symmetry axis along
/// `axis` (the table robots and exercises use).
fn table_about(body: &Body, axis: Axis) -> Matrix3<f64> {
    let m = body.mass;
    match body.shape {
        Primitive::Parallelepiped { a, b, c } => cuboid_inertia(m, [a, b, c]),
        Primitive::HollowCylinder { h, a, b } => hollow_cylinder_inertia(m, a, b, h, axis),
        Primitive::SolidCylinder { h, r } => solid_cylinder_inertia(m, r, h, axis),
        Primitive::SolidSphere { r } => sphere_inertia(m, r),
        Primitive::ThinRod { l } => rod_inertia(m, l, axis),
    }
}

/// The permutation taking the x axis onto `axis` (a cyclic shift of the axes).
fn axis_permutation(axis: Axis) -> Matrix3<f64> {
    let k = axis.index();
    Matrix3::from_fn(|r, c| if r == (c + k) % 3 { 1.0 } else { 0.0 })
}

proptest! {
    #![proptest_config(config(64))]

    /// [`Body`] reads the generic table (axis x) bit for bit, so robots, exercises and
    /// bodies share one source; the table itself is checked independently against
    /// the slides' values (`table_inertia` above) and quadrature. Moving the symmetry
    /// axis from x to y or z permutes the matrix, I_axis = P I_x Pᵀ (P a cyclic
    /// permutation; equal up to the order of the trace sum, EXACT_REL_TOL).
    #[test]
    fn closed_form_table_matches_body(body in body()) {
        let table = table_about(&body, Axis::X);
        prop_assert_eq!(table, body.inertia_matrix());
        let r = close(&table, &table_inertia(&body), EXACT_REL_TOL, 0.0);
        prop_assert!(r.is_ok(), "{}: {:?}", body.describe(), r);
        if !matches!(body.shape, Primitive::Parallelepiped { .. }) {
            for axis in [Axis::Y, Axis::Z] {
                let p = axis_permutation(axis);
                let r = close(&table_about(&body, axis), &(p * table * p.transpose()), EXACT_REL_TOL, 0.0);
                prop_assert!(r.is_ok(), "{}: {:?}", body.describe(), r);
            }
        }
    }

    /// A table that swaps the axial and transverse moments of the cylinder is caught
    /// by the same comparison.
    #[test]
    fn wrong_table_is_caught(body in solid_body()) {
        if let Primitive::SolidCylinder { h, r } = body.shape {
            let right = solid_cylinder_inertia(body.mass, r, h, Axis::X);
            let wrong = solid_cylinder_inertia(body.mass, r, h, Axis::Y);
            // Equal only when 3r² + h² = 6r², i.e. h = √3 r.
            prop_assume!((h - 3f64.sqrt() * r).abs() > 1e-3 * h);
            prop_assert!(close(&right, &body.inertia_matrix(), EXACT_REL_TOL, 0.0).is_ok());
            prop_assert!(close(&wrong, &body.inertia_matrix(), EXACT_REL_TOL, 0.0).is_err());
        }
    }
}

/// The generic table in exact arithmetic: a 1 kg box with sides 1, 2, 3 has
/// I = diag(13, 10, 5)/12 exactly, and a rod of length 2 about z has diag(1, 1, 0)/3.
#[test]
fn closed_form_table_is_exact_symbolically() {
    use dynbook::symbolic::Expr;
    let i = cuboid_inertia(Expr::int(1), [Expr::int(1), Expr::int(2), Expr::int(3)]);
    assert_eq!(i[(0, 0)], Expr::ratio(13, 12));
    assert_eq!(i[(1, 1)], Expr::ratio(10, 12));
    assert_eq!(i[(2, 2)], Expr::ratio(5, 12));
    assert_eq!(i[(0, 1)], Expr::int(0));
    let rod = rod_inertia(Expr::int(1), Expr::int(2), Axis::Z);
    assert_eq!(rod[(0, 0)], Expr::ratio(1, 3));
    assert_eq!(rod[(1, 1)], Expr::ratio(1, 3));
    assert_eq!(rod[(2, 2)], Expr::int(0));
}

/// What a shape is called and how it is described in a statement, and its length
/// scale (the largest side, length or diameter), for each kind of shape.
#[test]
fn shapes_are_named_described_and_sized() {
    let cases = [
        (
            Primitive::Parallelepiped {
                a: 0.2,
                b: 0.5,
                c: 0.3,
            },
            "solid parallelepiped with a = 0.2 m, b = 0.5 m, c = 0.3 m",
            0.5,
        ),
        (
            Primitive::HollowCylinder {
                h: 0.1,
                a: 0.4,
                b: 0.3,
            },
            "hollow cylinder with h = 0.1 m, a = 0.4 m, b = 0.3 m",
            0.8,
        ),
        (
            Primitive::SolidCylinder { h: 0.9, r: 0.2 },
            "solid cylinder with h = 0.9 m, r = 0.2 m",
            0.9,
        ),
        (
            Primitive::SolidSphere { r: 0.25 },
            "solid sphere with r = 0.25 m",
            0.5,
        ),
        (
            Primitive::ThinRod { l: 1.5 },
            "thin rod with l = 1.5 m",
            1.5,
        ),
    ];
    for (shape, text, length) in cases {
        assert_eq!(shape.to_string(), text);
        assert!(text.starts_with(shape.name()), "{text}");
        assert_eq!(shape.characteristic_length(), length, "{text}");
    }
    assert_eq!(
        ["x", "y", "z", "w", "X", ""].map(Axis::parse),
        [
            Some(Axis::X),
            Some(Axis::Y),
            Some(Axis::Z),
            None,
            None,
            None
        ]
    );
}

/// Volumes and densities of the primitives by the school formulas: a 1 × 2 × 3 box has
/// V = 6, a hollow cylinder of length 2 and radii 2 and 1 has V = π(4 − 1)·2 = 6π, a
/// solid cylinder of length 2 and radius 1 has V = 2π, a sphere of radius 3 has
/// V = 36π, and the thin rod has no volume (its density is per metre).
#[test]
fn body_volumes_and_densities_follow_the_school_formulas() {
    use std::f64::consts::PI;
    let cases = [
        (
            Primitive::Parallelepiped {
                a: 1.0,
                b: 2.0,
                c: 3.0,
            },
            6.0,
        ),
        (
            Primitive::HollowCylinder {
                h: 2.0,
                a: 2.0,
                b: 1.0,
            },
            6.0 * PI,
        ),
        (Primitive::SolidCylinder { h: 2.0, r: 1.0 }, 2.0 * PI),
        (Primitive::SolidSphere { r: 3.0 }, 36.0 * PI),
    ];
    for (shape, volume) in cases {
        let body = Body::new(3.0, shape).unwrap();
        // Closed forms of a few operations: rounding only, 1e-14 of the value.
        assert!(
            (body.volume() - volume).abs() <= 1e-14 * volume,
            "{shape:?}"
        );
        assert!((body.density() - 3.0 / volume).abs() <= 1e-14 * (3.0 / volume));
    }
    let rod = Body::new(3.0, Primitive::ThinRod { l: 2.0 }).unwrap();
    assert_eq!(rod.volume(), 0.0);
    assert_eq!(rod.density(), 1.5);
}
