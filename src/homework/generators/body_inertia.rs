//! The parallelepiped and hollow-cylinder inertia matrices from their integrals.

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use super::{
    BoxInstance, Checked, QUAD_TOL, TubeInstance, box_body, checked, inertia_by_quadrature,
    inertia_scale, tube_body,
};
use crate::homework::{HomeworkError, Item};
use crate::page::{Display, Page, tex};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Instance {
    parallelepiped: BoxInstance,
    cylinder: TubeInstance,
}

pub fn generate(item: &Item) -> Result<Page, HomeworkError> {
    let p: Instance = item.instance()?;
    let cuboid = box_body(item, p.parallelepiped)?;
    let tube = tube_body(item, p.cylinder)?;
    let mut d = item.new_page();

    d.section("Parallelepiped", Some(
        "A homogeneous box of mass $m$ with side $a$ along $x$, $b$ along $y$, $c$ along $z$, centred at its centre of mass; its density is $\\rho = m/(abc)$.",
    ));
    d.step(
        Display::tex("\\int_B x^2\\,dm = \\rho\\, b\\, c \\int_{-a/2}^{a/2} x^2\\,dx = \\rho\\, b\\, c\\, \\frac{a^3}{12} = \\frac{m\\,a^2}{12}"),
        "Integrate over $y$ and $z$ first, which gives the cross-section $bc$; the remaining one-dimensional integral is elementary. By the same steps $\\int y^2 dm = m b^2/12$ and $\\int z^2 dm = m c^2/12$.",
    );
    d.step(
        Display::tex("\\int_B xy\\,dm = \\rho\\, c \\int_{-a/2}^{a/2} x\\,dx \\int_{-b/2}^{b/2} y\\,dy = 0"),
        "Each product of inertia contains a factor integrated over an interval symmetric about zero with an odd integrand, so all of them vanish: the frame axes are axes of symmetry.",
    );
    let (m, a, b, c) = (
        p.parallelepiped.mass,
        p.parallelepiped.a,
        p.parallelepiped.b,
        p.parallelepiped.c,
    );
    let table = Matrix3::from_diagonal(&Vector3::new(
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
    ));
    let quad = inertia_by_quadrature(&cuboid, &Vector3::zeros());
    let scale = inertia_scale(&cuboid);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I_c = \\begin{{pmatrix}} \\frac{{1}}{{12}} m(b^2+c^2) & 0 & 0 \\\\ 0 & \\frac{{1}}{{12}} m(a^2+c^2) & 0 \\\\ 0 & 0 & \\frac{{1}}{{12}} m(a^2+b^2) \\end{{pmatrix}} \\overset{{m={},\\,a={},\\,b={},\\,c={}}}{{=}} {}",
                tex::num(m),
                tex::num(a),
                tex::num(b),
                tex::num(c),
                tex::matrix3(&table)
            ),
            why: "Each moment of inertia is the integral of the squared distance from its axis, e.g. $I_{xx} = \\int (y^2+z^2)\\,dm$.",
            what: "the closed form against quadrature of $\\int_B (r^Tr E - r r^T)\\,dm$",
            left: table.as_slice(),
            right: quad.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    let lib = cuboid.inertia_matrix();
    checked(
        item,
        &mut d,
        Checked {
            equation: "I_c = \\mathrm{tr}(J_c)\\,E - J_c".to_owned(),
            why: "The rigid-body library computes the same matrix from the Euler matrix.",
            what: "the library's $I_c$ against the closed form",
            left: lib.as_slice(),
            right: table.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;

    d.section("Hollow cylinder", Some(
        "A homogeneous tube of mass $m$, length $h$ along its axis $x$, outer radius $a$ and inner radius $b$. Use cylindrical coordinates $y = s\\cos\\varphi$, $z = s\\sin\\varphi$, with $b \\le s \\le a$; the volume element is $s\\,ds\\,d\\varphi\\,dx$ and the density $\\rho = m / (\\pi (a^2 - b^2) h)$.",
    ));
    d.step(
        Display::tex("I_{xx} = \\int_B (y^2+z^2)\\,dm = \\rho\\, h\\, 2\\pi \\int_b^a s^3\\,ds = \\rho\\,h\\,2\\pi\\,\\frac{a^4 - b^4}{4} = \\frac12\\, m\\,(a^2 + b^2)"),
        "The squared distance from the axis is $s^2$; factor $a^4 - b^4 = (a^2-b^2)(a^2+b^2)$ and substitute the density.",
    );
    d.step(
        Display::tex("\\int_B x^2\\,dm = \\frac{m\\,h^2}{12}, \\qquad \\int_B y^2\\,dm = \\rho\\,h \\int_b^a s^3\\,ds \\int_0^{2\\pi} \\cos^2\\varphi\\,d\\varphi = \\frac14\\, m\\,(a^2+b^2)"),
        "Along the axis the tube behaves like a rod; around it, $\\cos^2\\varphi$ averages to one half, so $\\int y^2 dm$ is half of $I_{xx}$, and by symmetry $\\int z^2 dm$ is the same.",
    );
    let (m, h, a, b) = (p.cylinder.mass, p.cylinder.h, p.cylinder.a, p.cylinder.b);
    let ixx = 0.5 * m * (a * a + b * b);
    let iyy = m * (3.0 * (a * a + b * b) + h * h) / 12.0;
    let table = Matrix3::from_diagonal(&Vector3::new(ixx, iyy, iyy));
    let quad = inertia_by_quadrature(&tube, &Vector3::zeros());
    let scale = inertia_scale(&tube);
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "I_c = \\begin{{pmatrix}} \\frac12 m(a^2+b^2) & 0 & 0 \\\\ 0 & \\frac{{1}}{{12}} m\\left(3(a^2+b^2)+h^2\\right) & 0 \\\\ 0 & 0 & I_{{zz}} \\end{{pmatrix}}, \\quad I_{{zz}} = I_{{yy}} \\overset{{m={},\\,h={},\\,a={},\\,b={}}}{{=}} {}",
                tex::num(m),
                tex::num(h),
                tex::num(a),
                tex::num(b),
                tex::matrix3(&table)
            ),
            why: "Then $I_{yy} = \\int (x^2 + z^2)\\,dm = \\frac{m h^2}{12} + \\frac{m(a^2+b^2)}{4}$; the products of inertia vanish by the symmetry of the tube.",
            what: "the closed form against quadrature of $\\int_B (r^Tr E - r r^T)\\,dm$",
            left: table.as_slice(),
            right: quad.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    let lib = tube.inertia_matrix();
    checked(
        item,
        &mut d,
        Checked {
            equation: "I_c = \\mathrm{tr}(J_c)\\,E - J_c".to_owned(),
            why: "The rigid-body library agrees.",
            what: "the library's $I_c$ against the closed form",
            left: lib.as_slice(),
            right: table.as_slice(),
            scale,
            tolerance: QUAD_TOL,
        },
    )?;
    Ok(d)
}
