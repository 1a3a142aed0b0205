//! The König theorem, from T = ½∫vᵀv dm with v = v_c + S(ω) r.

use serde::Deserialize;

use super::{BoxInstance, Checked, QUAD_TOL, box_body, checked, inertia_scale, vector};
use crate::homework::{HomeworkError, Item, quadrature};
use crate::page::{Display, Page, tex};
use crate::rigid_body::{koenig_kinetic_energy, rotational_energy_trace};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Instance {
    mass: f64,
    a: f64,
    b: f64,
    c: f64,
    v_c: [f64; 3],
    omega: [f64; 3],
}

pub fn generate(item: &Item) -> Result<Page, HomeworkError> {
    let p: Instance = item.instance()?;
    let body = box_body(
        item,
        BoxInstance {
            mass: p.mass,
            a: p.a,
            b: p.b,
            c: p.c,
        },
    )?;
    let v_c = vector(item, "v_c", p.v_c)?;
    let omega = vector(item, "omega", p.omega)?;
    let m = p.mass;
    let mut d = item.new_page();

    d.section("Splitting the kinetic energy", Some(
        "Every point of a rigid body moves with the velocity of the centre of mass plus the rotation about it; $r$ is the position of the mass element relative to the centre of mass.",
    ));
    d.step(
        Display::tex("T = \\tfrac12 \\int_B v^T v\\,dm, \\qquad v = v_c + \\omega \\times r = v_c + S(\\omega)\\,r"),
        "The kinetic energy sums $\\frac12 v^Tv$ over all mass elements; the velocity field of a rigid body is the fundamental kinematic relation.",
    );
    d.step(
        Display::tex("T = \\tfrac12 \\int_B v_c^T v_c\\,dm + \\int_B v_c^T S(\\omega)\\,r\\,dm + \\tfrac12 \\int_B r^T S^T(\\omega) S(\\omega)\\,r\\,dm"),
        "Expand the product of the two sums; the two mixed terms are equal scalars and combine into one.",
    );
    d.step(
        Display::tex("\\int_B v_c^T S(\\omega)\\,r\\,dm = v_c^T S(\\omega) \\int_B r\\,dm = 0"),
        "$v_c$ and $\\omega$ are the same for every mass element, so they leave the integral, and the first moment about the centre of mass vanishes.",
    );
    d.step(
        Display::tex("T = \\tfrac12\\, m\\, v_c^T v_c + \\tfrac12\\,\\mathrm{tr}\\{S(\\omega)\\,J_c\\,S^T(\\omega)\\} = \\tfrac12\\, m\\, v_c^T v_c + \\tfrac12\\,\\omega^T I_c\\,\\omega"),
        "The first term is the energy of a point mass $m$ moving with the centre of mass; the last is the rotational energy, rewritten with the trace identity of Homework 2. This is the König theorem.",
    );

    d.section(
        "Numeric instance",
        Some(&format!(
            "A parallelepiped of mass $m = {}$ and sides $a = {}$, $b = {}$, $c = {}$ moving with $v_c = {}$ and $\\omega = {}$.",
            tex::num(m), tex::num(p.a), tex::num(p.b), tex::num(p.c), tex::vector3(&v_c), tex::vector3(&omega)
        )),
    );
    let first_moment = quadrature::integrate(&body, |r| *r);
    let length_scale = inertia_scale(&body).sqrt() * m.sqrt();
    checked(
        item,
        &mut d,
        Checked {
            equation: "\\int_B r\\,dm = 0".to_owned(),
            why: "The mixed term vanishes for this body: its first moment about the centre of mass is zero.",
            what: "quadrature of $\\int_B r\\,dm$ against zero",
            left: first_moment.as_slice(),
            right: &[0.0; 3],
            scale: length_scale.max(f64::MIN_POSITIVE),
            tolerance: QUAD_TOL,
        },
    )?;
    let i_c = body.inertia_matrix();
    let t_koenig = koenig_kinetic_energy(m, &v_c, &omega, &i_c);
    let t_trace =
        0.5 * m * v_c.norm_squared() + rotational_energy_trace(&omega, &body.euler_matrix());
    let t_points: f64 =
        quadrature::integrate(&body, |r| 0.5 * (v_c + omega.cross(r)).norm_squared());
    let e_scale = 0.5 * m * v_c.norm_squared() + 0.5 * inertia_scale(&body) * omega.norm_squared();
    checked(
        item,
        &mut d,
        Checked {
            equation: format!(
                "T = \\tfrac12 \\cdot {} \\cdot {} + \\tfrac12\\,\\omega^T {} \\,\\omega = {}",
                tex::num(m),
                tex::num(v_c.norm_squared()),
                tex::matrix3(&i_c),
                tex::num(t_koenig)
            ),
            why: "König's formula with the body inertia matrix, against the trace form and against the defining integral of the kinetic energy over the body.",
            what: "$\\frac12 m v_c^Tv_c + \\frac12\\omega^TI_c\\omega$ against the trace form and quadrature of $\\frac12\\int_B v^Tv\\,dm$",
            left: &[t_koenig, t_koenig],
            right: &[t_trace, t_points],
            scale: e_scale.max(f64::MIN_POSITIVE),
            tolerance: QUAD_TOL,
        },
    )?;
    Ok(d)
}
