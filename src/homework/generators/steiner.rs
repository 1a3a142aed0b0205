//! Homework 3: I_c + m(rᵀr E − r rᵀ) = I_c + m Sᵀ(r) S(r), and the axis translation
//! I'_zz = I_zz + m(h/2)² of the cylinder.

use nalgebra::Vector3;
use serde::Deserialize;

use super::{
    ALGEBRA_TOL, Checked, QUAD_TOL, TubeInstance, checked, inertia_by_quadrature, inertia_scale,
    tube_body, vector,
};
use crate::homework::{HomeworkError, Item};
use crate::page::{Display, Page, tex};
use crate::rigid_body::{steiner, steiner_skew};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Instance {
    mass: f64,
    h: f64,
    a: f64,
    b: f64,
    /// Position of the centre of mass in the new frame.
    shift: [f64; 3],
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
    let shift = vector(item, "shift", p.shift)?;
    let m = p.mass;
    let mut d = item.new_page();

    d.section("The skew-symmetric form", None);
    d.step(
        Display::tex("S(r) = \\begin{pmatrix} 0 & -z & y \\\\ z & 0 & -x \\\\ -y & x & 0 \\end{pmatrix}, \\qquad S(r)\\,v = r \\times v"),
        "Write the cross-product matrix of $r = (x, y, z)^T$.",
    );
    d.step(
        Display::tex("S^T(r)\\,S(r) = \\begin{pmatrix} 0 & z & -y \\\\ -z & 0 & x \\\\ y & -x & 0 \\end{pmatrix} \\begin{pmatrix} 0 & -z & y \\\\ z & 0 & -x \\\\ -y & x & 0 \\end{pmatrix} = \\begin{pmatrix} y^2+z^2 & -xy & -xz \\\\ -xy & x^2+z^2 & -yz \\\\ -xz & -yz & x^2+y^2 \\end{pmatrix}"),
        "Multiply row by column: each diagonal entry collects the squares of the two other coordinates, each off-diagonal entry a single product with a minus sign.",
    );
    d.step(
        Display::tex("S^T(r)\\,S(r) = (x^2+y^2+z^2)\\,E - \\begin{pmatrix} x^2 & xy & xz \\\\ xy & y^2 & yz \\\\ xz & yz & z^2 \\end{pmatrix} = r^T r\\,E - r\\,r^T"),
        "Adding and subtracting $x^2$, $y^2$, $z^2$ on the diagonal separates a multiple of the identity from the dyad $r\\,r^T$, which proves the equality of the two forms.",
    );

    d.section("The parallel-axis theorem", Some(
        "Let the centre of mass sit at $r$ in a new frame with the same orientation, and let $p$ be the position of a mass element relative to the centre of mass, so its position in the new frame is $r + p$ and $\\int_B p\\,dm = 0$.",
    ));
    d.step(
        Display::tex("J = \\int_B (r + p)(r + p)^T dm = m\\,r\\,r^T + r \\left(\\int_B p\\,dm\\right)^T + \\left(\\int_B p\\,dm\\right) r^T + J_c = J_c + m\\,r\\,r^T"),
        "The Euler matrix about the new origin splits into four terms; the two mixed ones vanish because the first moment about the centre of mass is zero.",
    );
    d.step(
        Display::tex("I = \\mathrm{tr}(J)\\,E - J = I_c + m\\,(r^T r\\,E - r\\,r^T) = I_c + m\\,S^T(r)\\,S(r)"),
        "Apply $I = \\mathrm{tr}(J)E - J$ on both sides, with $\\mathrm{tr}(r\\,r^T) = r^T r$, then use the identity of the first section.",
    );
    d.step(
        Display::tex("r = \\begin{pmatrix} h/2 \\\\ 0 \\\\ 0 \\end{pmatrix}: \\qquad I'_{xx} = I_{xx}, \\qquad I'_{yy} = I_{yy} + m\\left(\\frac{h}{2}\\right)^2, \\qquad I'_{zz} = I_{zz} + m\\left(\\frac{h}{2}\\right)^2"),
        "For a cylinder with its axis along $x$, moving the frame to the centre of one end face shifts by half the length along the axis: the moment about the axis itself does not change, while the two transverse ones grow by $m(h/2)^2$.",
    );

    d.section(
        "Numeric instance",
        Some(&format!(
            "A hollow cylinder (axis along $x$) of mass $m = {}$, length $h = {}$, radii $a = {}$ and $b = {}$, with its centre of mass at $r = {}$ in the new frame.",
            tex::num(m), tex::num(p.h), tex::num(p.a), tex::num(p.b), tex::vector3(&shift)
        )),
    );
    let i_c = body.inertia_matrix();
    let scale = inertia_scale(&body) + m * shift.norm_squared();
    let first = steiner(&i_c, m, &shift);
    let second = steiner_skew(&i_c, m, &shift);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I_c = {}, \\qquad I_c + m(r^Tr\\,E - r\\,r^T) = {}",
                tex::matrix3(&i_c),
                tex::matrix3(&first)
            ),
            why: "Both forms of the theorem give the same matrix.",
            what: "$I_c + m(r^Tr E - r r^T)$ against $I_c + m S^T(r)S(r)$",
            left: first.as_slice(),
            right: second.as_slice(),
            scale,
            tolerance: ALGEBRA_TOL,
        },
    )?;
    let quad = inertia_by_quadrature(&body, &shift);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I = \\int_B \\left((r+p)^T(r+p)\\,E - (r+p)(r+p)^T\\right)\\,dm = {}",
                tex::matrix3(&quad)
            ),
            why: "Integrating the definition of the inertia matrix directly over the displaced body confirms the theorem.",
            what: "the Steiner formula against quadrature over the shifted body",
            left: first.as_slice(),
            right: quad.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    let end = Vector3::new(p.h / 2.0, 0.0, 0.0);
    let at_end = steiner(&i_c, m, &end);
    let by_formula = i_c[(2, 2)] + m * (p.h / 2.0).powi(2);
    let end_quad = inertia_by_quadrature(&body, &end);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I'_{{zz}} = I_{{zz}} + m\\left(\\frac{{h}}{{2}}\\right)^2 = {} + {} \\cdot {}^2 = {}",
                tex::num(i_c[(2, 2)]),
                tex::num(m),
                tex::num(p.h / 2.0),
                tex::num(by_formula)
            ),
            why: "The axis translation to the centre of an end face, against the full Steiner matrix and against direct integration.",
            what: "$I_{zz} + m(h/2)^2$ against the Steiner matrix and quadrature about the end face",
            left: &[by_formula, by_formula],
            right: &[at_end[(2, 2)], end_quad[(2, 2)]],
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    Ok(d)
}
