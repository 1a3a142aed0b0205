//! Homework 1: the elements of the Euler matrix J_c and how they give I_c.

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::Deserialize;

use super::{
    BoxInstance, Checked, QUAD_TOL, box_body, checked, euler_by_quadrature, inertia_scale,
};
use crate::homework::{HomeworkError, Item, quadrature};
use crate::page::{Display, Page, tex};
use crate::rigid_body::{euler_from_inertia, inertia_from_euler};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Instance {
    mass: f64,
    a: f64,
    b: f64,
    c: f64,
    /// A rotation of the body about z, in degrees, to show products of inertia.
    turn_deg: f64,
}

pub fn generate(item: &Item) -> Result<Page, HomeworkError> {
    let p: Instance = item.instance()?;
    if !p.turn_deg.is_finite() {
        return Err(item.instance_error("turn_deg: must be a finite number of degrees"));
    }
    let body = box_body(
        item,
        BoxInstance {
            mass: p.mass,
            a: p.a,
            b: p.b,
            c: p.c,
        },
    )?;
    let mut d = item.new_page();

    d.section("The Euler matrix", Some(
        "All vectors are expressed in a body frame $RF_c$ with its origin at the centre of mass, so that $\\int_B r\\,dm = 0$.",
    ));
    d.step(
        Display::tex("J_c = \\int_B r\\,r^T\\,dm, \\qquad r = \\begin{pmatrix} x \\\\ y \\\\ z \\end{pmatrix}"),
        "The Euler matrix collects the second moments of the mass distribution: it integrates the dyad $r\\,r^T$ of each mass element.",
    );
    d.step(
        Display::tex("J_c = \\begin{pmatrix} \\int x^2\\,dm & \\int xy\\,dm & \\int xz\\,dm \\\\ \\int xy\\,dm & \\int y^2\\,dm & \\int yz\\,dm \\\\ \\int xz\\,dm & \\int yz\\,dm & \\int z^2\\,dm \\end{pmatrix}"),
        "Entry $(i,j)$ of $r\\,r^T$ is $r_i r_j$, and integration acts entry by entry. Since $r_i r_j = r_j r_i$, the matrix is symmetric.",
    );
    d.step(
        Display::tex("\\mathrm{tr}\\,J_c = \\int_B (x^2 + y^2 + z^2)\\,dm = \\int_B r^T r\\,dm"),
        "The trace adds the three diagonal moments, that is the integral of the squared distance from the centre of mass.",
    );
    d.step(
        Display::tex("I_c = \\mathrm{tr}(J_c)\\,E - J_c = \\begin{pmatrix} \\int (y^2+z^2)\\,dm & -\\int xy\\,dm & -\\int xz\\,dm \\\\ -\\int xy\\,dm & \\int (x^2+z^2)\\,dm & -\\int yz\\,dm \\\\ -\\int xz\\,dm & -\\int yz\\,dm & \\int (x^2+y^2)\\,dm \\end{pmatrix}"),
        "Subtracting $J_c$ from its trace times the identity $E$ leaves, on the diagonal, the moments of inertia about the axes (the squared distance from each axis), and off the diagonal the products of inertia with a minus sign.",
    );
    d.step(
        Display::tex("\\mathrm{tr}\\,I_c = 3\\,\\mathrm{tr}\\,J_c - \\mathrm{tr}\\,J_c = 2\\,\\mathrm{tr}\\,J_c \\quad\\Longrightarrow\\quad J_c = \\tfrac{1}{2}\\,\\mathrm{tr}(I_c)\\,E - I_c"),
        "The map can be inverted: taking the trace of the previous line gives $\\mathrm{tr}\\,J_c$ from $I_c$, so either matrix determines the other.",
    );

    let (m, a, b, c) = (p.mass, p.a, p.b, p.c);
    d.section(
        "Numeric instance",
        Some(&format!(
            "A homogeneous parallelepiped of mass $m = {}$ with sides $a = {}$ (along $x$), $b = {}$ (along $y$) and $c = {}$ (along $z$).",
            tex::num(m), tex::num(a), tex::num(b), tex::num(c)
        )),
    );
    let j = body.euler_matrix();
    let j_quad = euler_by_quadrature(&body);
    let scale = inertia_scale(&body);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "J_c = \\frac{{m}}{{12}}\\begin{{pmatrix}} a^2 & 0 & 0 \\\\ 0 & b^2 & 0 \\\\ 0 & 0 & c^2 \\end{{pmatrix}} = {}",
                tex::matrix3(&j)
            ),
            why: "For the centred box, $\\int x^2\\,dm = \\frac{m}{a}\\int_{-a/2}^{a/2} x^2\\,dx = \\frac{m a^2}{12}$, and the mixed moments vanish because their integrands are odd in at least one coordinate.",
            what: "the closed form of $J_c$ against Gauss quadrature of $\\int_B r\\,r^T\\,dm$",
            left: j.as_slice(),
            right: j_quad.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    let i_c = inertia_from_euler(&j);
    let table = Matrix3::from_diagonal(&Vector3::new(
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
    ));
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I_c = \\mathrm{{tr}}(J_c)\\,E - J_c = {}",
                tex::matrix3(&i_c)
            ),
            why: "Applying the map of the previous section gives the inertia matrix of the course notes' table, $I_{xx} = \\frac{1}{12}m(b^2+c^2)$ and its two companions.",
            what: "$\\mathrm{tr}(J_c)E - J_c$ against the table of body inertia matrices",
            left: i_c.as_slice(),
            right: table.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;

    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), p.turn_deg.to_radians());
    let r = rot.matrix();
    let j_turned = r * j * r.transpose();
    let j_turned_quad: Matrix3<f64> = quadrature::integrate(&body, |q| {
        let t = r * q;
        t * t.transpose()
    });
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "J_c' = R_z\\,J_c\\,R_z^T = {}, \\qquad \\int x'y'\\,dm = {}",
                tex::matrix3(&j_turned),
                tex::num(j_turned[(0, 1)])
            ),
            why: &format!(
                "Turning the body by ${}^\\circ$ about $z$ moves every point to $r' = R_z r$, so $J_c' = \\int r' r'^T dm = R_z J_c R_z^T$: the product $\\int x'y'\\,dm$ no longer vanishes once the frame is not aligned with the axes of symmetry.",
                tex::num(p.turn_deg)
            ),
            what: "$R_z J_c R_z^T$ against quadrature of $\\int r' r'^T dm$ over the turned body",
            left: j_turned.as_slice(),
            right: j_turned_quad.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    let i_turned = inertia_from_euler(&j_turned);
    let back = euler_from_inertia(&i_turned);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I_c' = {}, \\qquad \\tfrac12\\mathrm{{tr}}(I_c')\\,E - I_c' = J_c'",
                tex::matrix3(&i_turned)
            ),
            why: "The turned inertia matrix carries the products of inertia with a minus sign, and the inverse map recovers $J_c'$ from it.",
            what: "$J_c'$ recovered from $I_c'$ against $J_c'$",
            left: back.as_slice(),
            right: j_turned.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    Ok(d)
}
