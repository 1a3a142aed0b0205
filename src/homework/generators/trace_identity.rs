//! Homework 2: ½ tr{S(ω) J_c Sᵀ(ω)} = ½ ωᵀ I_c ω, and the elements of I_c.

use nalgebra::Matrix3;
use serde::Deserialize;

use super::{Checked, QUAD_TOL, TubeInstance, checked, inertia_scale, tube_body, vector};
use crate::homework::{HomeworkError, Item, quadrature};
use crate::page::{Display, Page, tex};
use crate::rigid_body::{rotational_energy_trace, skew};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Instance {
    mass: f64,
    h: f64,
    a: f64,
    b: f64,
    omega: [f64; 3],
    /// A sample point at which Sᵀ(r)S(r) = rᵀr E − r rᵀ is shown.
    point: [f64; 3],
}

pub fn generate(item: &Item) -> Result<Page, HomeworkError> {
    let p: Instance = item.instance()?;
    let body = tube_body(
        item,
        TubeInstance {
            mass: p.mass,
            h: p.h,
            a: p.a,
            b: p.b,
        },
    )?;
    let omega = vector(item, "omega", p.omega)?;
    let point = vector(item, "point", p.point)?;
    let mut d = item.new_page();

    d.section("From the trace to the quadratic form", None);
    d.step(
        Display::tex("\\tfrac12 \\int_B r^T S^T(\\omega) S(\\omega)\\, r\\,dm = \\tfrac12 \\int_B \\mathrm{tr}\\{S(\\omega)\\, r\\, r^T S^T(\\omega)\\}\\,dm = \\tfrac12\\,\\mathrm{tr}\\{S(\\omega)\\, J_c\\, S^T(\\omega)\\}"),
        "The rotational part of the kinetic energy integrates $\\|S(\\omega) r\\|^2$. Writing the scalar $a^T a$ as $\\mathrm{tr}\\{a\\,a^T\\}$ with $a = S(\\omega) r$, and using that trace and integral are both linear while $S(\\omega)$ does not depend on the mass element, the integral moves onto $r\\,r^T$ and produces the Euler matrix.",
    );
    d.step(
        Display::tex("S(\\omega)\\, r = \\omega \\times r = -\\, r \\times \\omega = -S(r)\\,\\omega"),
        "To reach a quadratic form in $\\omega$, swap the roles of the two vectors with the antisymmetry of the cross product.",
    );
    d.step(
        Display::tex("r^T S^T(\\omega) S(\\omega)\\, r = \\omega^T S^T(r) S(r)\\, \\omega, \\qquad S^T(r) S(r) = r^T r\\,E - r\\,r^T"),
        "Both minus signs cancel in the squared norm. The product $S^T(r)S(r)$ is the identity proved in Homework 3: it has $y^2+z^2$, $x^2+z^2$, $x^2+y^2$ on the diagonal and $-xy$, $-xz$, $-yz$ off it.",
    );
    d.step(
        Display::tex("\\int_B S^T(r) S(r)\\,dm = \\mathrm{tr}(J_c)\\,E - J_c = I_c \\quad\\Longrightarrow\\quad \\tfrac12\\,\\mathrm{tr}\\{S(\\omega) J_c S^T(\\omega)\\} = \\tfrac12\\,\\omega^T I_c\\,\\omega"),
        "Integrating that matrix over the body gives exactly the body inertia matrix, and $\\omega$ comes out of the integral.",
    );
    d.step(
        Display::tex("I_c = \\begin{pmatrix} \\int (y^2+z^2)\\,dm & -\\int xy\\,dm & -\\int xz\\,dm \\\\ -\\int xy\\,dm & \\int (x^2+z^2)\\,dm & -\\int yz\\,dm \\\\ -\\int xz\\,dm & -\\int yz\\,dm & \\int (x^2+y^2)\\,dm \\end{pmatrix}"),
        "Reading the integral entry by entry gives the elements of $I_c$: moments of inertia on the diagonal, negated products of inertia elsewhere.",
    );

    d.section(
        "Numeric instance",
        Some(&format!(
            "A hollow cylinder (axis along $x$) of mass $m = {}$, length $h = {}$, outer radius $a = {}$ and inner radius $b = {}$, spinning with $\\omega = {}$.",
            tex::num(p.mass), tex::num(p.h), tex::num(p.a), tex::num(p.b), tex::vector3(&omega)
        )),
    );
    let s_r = skew(&point);
    let sts = s_r.transpose() * s_r;
    let direct = Matrix3::identity() * point.dot(&point) - point * point.transpose();
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "r = {}: \\quad S^T(r)S(r) = {} = r^T r\\,E - r\\,r^T",
                tex::vector3(&point),
                tex::matrix3(&sts)
            ),
            why: "The identity of the third step at a sample point.",
            what: "$S^T(r)S(r)$ against $r^Tr\\,E - r\\,r^T$",
            left: sts.as_slice(),
            right: direct.as_slice(),
            scale: point.dot(&point).max(f64::MIN_POSITIVE),
            tolerance: 1e-14,
        },
    )?;
    let j = body.euler_matrix();
    let i_c = body.inertia_matrix();
    let trace_form = rotational_energy_trace(&omega, &j);
    let quad_form = 0.5 * (omega.transpose() * i_c * omega)[(0, 0)];
    let energy_scale = 0.5 * inertia_scale(&body) * omega.norm_squared();
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "J_c = {}, \\qquad \\tfrac12\\,\\mathrm{{tr}}\\{{S(\\omega) J_c S^T(\\omega)\\}} = {}",
                tex::matrix3(&j),
                tex::num(trace_form)
            ),
            why: "The trace form of the energy evaluated with the tube's Euler matrix.",
            what: "the trace form against $\\frac12\\omega^T I_c \\omega$",
            left: &[trace_form],
            right: &[quad_form],
            scale: energy_scale.max(f64::MIN_POSITIVE),
            tolerance: 1e-13,
        },
    )?;
    let by_points: f64 = quadrature::integrate(&body, |r| 0.5 * omega.cross(r).norm_squared());
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I_c = {}, \\qquad \\tfrac12\\,\\omega^T I_c\\,\\omega = {}",
                tex::matrix3(&i_c),
                tex::num(quad_form)
            ),
            why: "The quadratic form with the body inertia matrix gives the same number, and so does the defining integral of the rotational energy.",
            what: "$\\frac12\\omega^T I_c\\omega$ against quadrature of $\\frac12\\int_B \\|\\omega\\times r\\|^2 dm$",
            left: &[quad_form],
            right: &[by_points],
            scale: energy_scale.max(f64::MIN_POSITIVE),
            tolerance: QUAD_TOL,
        },
    )?;
    Ok(d)
}
