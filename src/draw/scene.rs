//! From geometry to a scene: the projection (the arm's plane, or an axonometric view),
//! the shapes in screen pixels with their depth (painter's order), and the labels placed
//! so that no two overlap.

use nalgebra::Vector3;

use super::geometry::{Geometry, extent};
use super::label::Label;
use crate::robot::JointKind;

/// A point on the page, pixels, y down.
pub type P2 = (f64, f64);

/// Font size of labels, px.
pub const FONT_PX: f64 = 14.0;
/// The drawing (without labels) fits in this box, px: readable at the book's column
/// (750 px) and, at 0.75 bp/px, within the PDF's 16 cm column.
const TARGET_W: f64 = 380.0;
const TARGET_H: f64 = 300.0;
const MARGIN: f64 = 6.0;

pub const LINK: &str = "#2b2b2b";
pub const X_COLOR: &str = "#b3261e";
pub const Z_COLOR: &str = "#1f4fbf";
pub const Q_COLOR: &str = "#1a7f37";
pub const DIM: &str = "#555555";

/// How model points map to the page: `screen = (ox + s p·e1, oy − s p·e2)`, depth `p·view`.
#[derive(Debug, Clone, PartialEq)]
pub struct Projection {
    pub e1: Vector3<f64>,
    pub e2: Vector3<f64>,
    /// Towards the viewer.
    pub view: Vector3<f64>,
    pub scale: f64,
    pub ox: f64,
    pub oy: f64,
    /// The arm lies in the page's plane.
    pub planar: bool,
}

impl Projection {
    pub fn screen(&self, p: &Vector3<f64>) -> P2 {
        (
            self.ox + self.scale * p.dot(&self.e1),
            self.oy - self.scale * p.dot(&self.e2),
        )
    }
    pub fn depth(&self, p: &Vector3<f64>) -> f64 {
        p.dot(&self.view)
    }
    /// The page direction (unnormalized, px per metre) of a model direction.
    fn dir(&self, v: &Vector3<f64>) -> P2 {
        (self.scale * v.dot(&self.e1), -self.scale * v.dot(&self.e2))
    }
}

/// One drawn shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Line {
        a: P2,
        b: P2,
        width: f64,
        color: &'static str,
        dash: bool,
    },
    /// A polyline, or a polygon when `fill` is given.
    Path {
        points: Vec<P2>,
        width: f64,
        color: &'static str,
        fill: Option<&'static str>,
        dash: bool,
    },
    Circle {
        c: P2,
        r: f64,
        fill: &'static str,
        stroke: &'static str,
        width: f64,
    },
    Text {
        /// Top-left corner and size of the label's box, px.
        bbox: (f64, f64, f64, f64),
        label: Label,
        color: &'static str,
    },
}

/// A shape with its place in the drawing order and, for the points the geometry test
/// reads back, an id and the model point it draws (the first point of the shape).
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    pub layer: u8,
    pub depth: f64,
    pub shape: Shape,
    pub id: Option<String>,
    pub model: Option<Vector3<f64>>,
    pub class: &'static str,
}

/// A figure ready to be written.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub title: String,
    pub width: f64,
    pub height: f64,
    pub projection: Projection,
    /// In drawing order.
    pub items: Vec<Item>,
    pub q: Vec<f64>,
}

fn add(a: P2, b: P2) -> P2 {
    (a.0 + b.0, a.1 + b.1)
}
fn sub(a: P2, b: P2) -> P2 {
    (a.0 - b.0, a.1 - b.1)
}
fn mul(a: P2, k: f64) -> P2 {
    (a.0 * k, a.1 * k)
}
fn norm(a: P2) -> f64 {
    (a.0 * a.0 + a.1 * a.1).sqrt()
}
fn unit(a: P2) -> P2 {
    let n = norm(a);
    if n > 1e-12 {
        mul(a, 1.0 / n)
    } else {
        (1.0, 0.0)
    }
}
fn perp(a: P2) -> P2 {
    (-a.1, a.0)
}

/// Chooses the projection: the arm's plane when every revolute axis is along one
/// normal n, every prismatic axis ⟂ n and every point on one plane ⟂ n; otherwise an
/// axonometric view about the world's up (−g, or z), from 60° beside the arm's
/// horizontal direction and 25° above.
pub fn projection(g: &Geometry) -> Projection {
    let pts = points(g);
    let ext = extent(&pts);
    let up = if g.gravity.norm() > 1e-12 {
        -g.gravity.normalize()
    } else {
        Vector3::z()
    };
    let normal = g
        .joints
        .iter()
        .find(|j| j.kind == JointKind::Revolute)
        .map(|j| j.axis.normalize());
    let planar = normal.filter(|n| {
        let tol = 1e-9;
        g.joints.iter().all(|j| match j.kind {
            JointKind::Revolute => j.axis.cross(n).norm() < tol,
            JointKind::Prismatic => j.axis.dot(n).abs() < tol,
        }) && pts
            .iter()
            .all(|p| (p - pts[0]).dot(n).abs() < tol * (1.0 + ext))
    });
    if let Some(n) = planar {
        // Up on the page: the world's up if it lies in the plane, else the world axis
        // most perpendicular to n (z, then y, then x).
        let e2 = if up.cross(&n).norm() > 1.0 - 1e-9 {
            up
        } else {
            let candidates = [Vector3::z(), Vector3::y(), Vector3::x()];
            let best = candidates
                .iter()
                .copied()
                .fold(None::<Vector3<f64>>, |acc, c| match acc {
                    Some(a) if a.dot(&n).abs() <= c.dot(&n).abs() + 1e-12 => Some(a),
                    _ => Some(c),
                })
                .expect("three candidates");
            (best - n * best.dot(&n)).normalize()
        };
        let e1 = e2.cross(&n);
        return Projection {
            e1,
            e2,
            view: n,
            scale: 1.0,
            ox: 0.0,
            oy: 0.0,
            planar: true,
        };
    }
    let (u1, u2) = {
        let a = if up.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u1 = (a - up * a.dot(&up)).normalize();
        (u1, up.cross(&u1))
    };
    // The camera looks at the arm from 60° beside its horizontal direction (the base to
    // the mean of the drawn points), so the arm is never seen edge-on; elevation 25°.
    let mean = pts
        .iter()
        .fold(Vector3::zeros(), |acc, p| acc + (p - pts[0]))
        / pts.len() as f64;
    let arm = mean - up * mean.dot(&up);
    let arm_az = if arm.norm() > 1e-6 * ext {
        arm.dot(&u2).atan2(arm.dot(&u1))
    } else {
        0.0
    };
    let (az, el) = (arm_az - 60f64.to_radians(), 25f64.to_radians());
    let view = (u1 * az.cos() + u2 * az.sin()) * el.cos() + up * el.sin();
    let e1 = up.cross(&view).normalize();
    let e2 = view.cross(&e1);
    Projection {
        e1,
        e2,
        view,
        scale: 1.0,
        ox: 0.0,
        oy: 0.0,
        planar: false,
    }
}

/// Every point the figure draws (for the scale).
fn points(g: &Geometry) -> Vec<Vector3<f64>> {
    let mut p: Vec<Vector3<f64>> = g.frames.iter().map(|f| f.origin).collect();
    p.extend(g.joints.iter().map(|j| j.centre));
    p.extend(g.joints.iter().map(|j| j.rail_start));
    p.extend(g.coms.iter().map(|c| c.position));
    p.extend(g.links.iter().flatten().copied());
    p
}

struct Builder {
    items: Vec<Item>,
    /// Boxes labels must not cover (joint circles, CoM dots, axis markers).
    obstacles: Vec<(f64, f64, f64, f64)>,
    /// Segments labels should avoid.
    segments: Vec<(P2, P2)>,
    labels: Vec<(f64, f64, f64, f64)>,
}

impl Builder {
    fn push(&mut self, layer: u8, depth: f64, shape: Shape, class: &'static str) {
        if let Shape::Line { a, b, .. } = &shape {
            self.segments.push((*a, *b));
        }
        if let Shape::Path { points, .. } = &shape {
            for w in points.windows(2) {
                self.segments.push((w[0], w[1]));
            }
        }
        self.items.push(Item {
            layer,
            depth,
            shape,
            id: None,
            model: None,
            class,
        });
    }

    fn push_point(
        &mut self,
        layer: u8,
        depth: f64,
        shape: Shape,
        class: &'static str,
        id: String,
        model: Vector3<f64>,
    ) {
        self.push(layer, depth, shape, class);
        let last = self.items.last_mut().expect("just pushed");
        last.id = Some(id);
        last.model = Some(model);
    }

    fn line(&mut self, layer: u8, depth: f64, a: P2, b: P2, width: f64, color: &'static str) {
        let shape = Shape::Line {
            a,
            b,
            width,
            color,
            dash: false,
        };
        self.push(layer, depth, shape, "line");
    }

    fn arrow(&mut self, layer: u8, a: P2, b: P2, color: &'static str, class: &'static str) {
        let u = unit(sub(b, a));
        let w = perp(u);
        let base = sub(b, mul(u, 8.0));
        self.push(
            layer,
            0.0,
            Shape::Line {
                a,
                b: base,
                width: 1.6,
                color,
                dash: false,
            },
            class,
        );
        self.push(
            layer,
            0.0,
            Shape::Path {
                points: vec![b, add(base, mul(w, 3.5)), sub(base, mul(w, 3.5))],
                width: 0.8,
                color,
                fill: Some(color),
                dash: false,
            },
            class,
        );
    }

    /// A dimension line `a`–`b` offset by `offset` px to its left, with end ticks.
    fn dimension(&mut self, a: P2, b: P2, offset: f64, color: &'static str) -> (P2, P2) {
        let u = unit(sub(b, a));
        let w = perp(u);
        let (a2, b2) = (add(a, mul(w, offset)), add(b, mul(w, offset)));
        self.push(
            3,
            0.0,
            Shape::Line {
                a: a2,
                b: b2,
                width: 1.0,
                color,
                dash: false,
            },
            "dimension",
        );
        for p in [a2, b2] {
            self.push(
                3,
                0.0,
                Shape::Line {
                    a: add(p, mul(w, 4.0)),
                    b: sub(p, mul(w, 4.0)),
                    width: 1.0,
                    color,
                    dash: false,
                },
                "dimension",
            );
        }
        (mul(add(a2, b2), 0.5), mul(w, offset.signum()))
    }
}

struct PendingLabel {
    id: String,
    label: Label,
    anchor: P2,
    toward: P2,
    color: &'static str,
}

fn overlaps(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64), pad: f64) -> bool {
    a.0 < b.0 + b.2 + pad && b.0 < a.0 + a.2 + pad && a.1 < b.1 + b.3 + pad && b.1 < a.1 + a.3 + pad
}

/// Whether the segment `p`–`q` meets the box.
fn crosses(b: (f64, f64, f64, f64), p: P2, q: P2) -> bool {
    // Clip the segment against the box (Liang–Barsky).
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let d = sub(q, p);
    for (pk, qk) in [
        (-d.0, p.0 - b.0),
        (d.0, b.0 + b.2 - p.0),
        (-d.1, p.1 - b.1),
        (d.1, b.1 + b.3 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return false;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Builds the scene of a geometry.
pub fn scene(g: &Geometry) -> Scene {
    let mut proj = projection(g);
    let pts = points(g);
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (-f64::INFINITY, -f64::INFINITY),
    );
    for p in &pts {
        let s = proj.screen(p);
        lo = (lo.0.min(s.0), lo.1.min(s.1));
        hi = (hi.0.max(s.0), hi.1.max(s.1));
    }
    let ext = extent(&pts);
    let (w, h) = ((hi.0 - lo.0).max(0.25 * ext), (hi.1 - lo.1).max(0.25 * ext));
    proj.scale = (TARGET_W / w).min(TARGET_H / h);
    let s = proj.scale;
    let mut b = Builder {
        items: Vec::new(),
        obstacles: Vec::new(),
        segments: Vec::new(),
        labels: Vec::new(),
    };
    let mut pending: Vec<PendingLabel> = Vec::new();
    let sc = |p: &Vector3<f64>| proj.screen(p);
    let dp = |p: &Vector3<f64>| proj.depth(p);

    // Ground: a hatched line under the base, with a pedestal up to the first joint.
    let base = sc(&g.frames[0].origin);
    let gy = base.1 + 16.0;
    b.line(0, 0.0, (base.0 - 30.0, gy), (base.0 + 30.0, gy), 2.0, LINK);
    for k in 0..7 {
        let x = base.0 - 27.0 + 9.0 * k as f64;
        b.line(0, 0.0, (x, gy), (x - 7.0, gy + 7.0), 1.0, LINK);
    }
    b.line(0, 0.0, base, (base.0 - 9.0, gy), 1.6, LINK);
    b.line(0, 0.0, base, (base.0 + 9.0, gy), 1.6, LINK);
    b.obstacles.push((base.0 - 31.0, gy - 1.0, 62.0, 9.0));

    // Links: thick segments, a white halo in the axonometric view so nearer links hide
    // farther ones.
    for (i, link) in g.links.iter().enumerate() {
        for w in link.windows(2) {
            let (a, c) = (sc(&w[0]), sc(&w[1]));
            if norm(sub(c, a)) < 0.5 {
                continue;
            }
            let depth = dp(&((w[0] + w[1]) * 0.5));
            if !proj.planar {
                b.push(
                    1,
                    depth - 1e-9,
                    Shape::Line {
                        a,
                        b: c,
                        width: 11.0,
                        color: "#ffffff",
                        dash: false,
                    },
                    "halo",
                );
            }
            let width = if i == 0 { 4.0 } else { 6.0 };
            b.line(1, depth, a, c, width, LINK);
        }
    }

    // Joints.
    for j in &g.joints {
        let c = sc(&j.centre);
        let depth = dp(&j.centre) + 1e-6;
        let id = format!("joint-{}", j.index);
        match j.kind {
            JointKind::Revolute if proj.planar => {
                b.push_point(
                    1,
                    depth,
                    Shape::Circle {
                        c,
                        r: 7.0,
                        fill: "#ffffff",
                        stroke: LINK,
                        width: 2.0,
                    },
                    "joint",
                    id,
                    j.centre,
                );
                b.obstacles.push((c.0 - 7.0, c.1 - 7.0, 14.0, 14.0));
            }
            JointKind::Revolute => {
                // A cylinder along the axis: the hull of its two end circles.
                let (rho, half) = (7.0 / s, 9.0 / s);
                let a = j.axis.normalize();
                let u = if a.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                };
                let u = (u - a * u.dot(&a)).normalize();
                let v = a.cross(&u);
                let cap = |sign: f64| -> Vec<P2> {
                    (0..24)
                        .map(|k| {
                            let t = k as f64 / 24.0 * std::f64::consts::TAU;
                            sc(&(j.centre + a * (sign * half) + (u * t.cos() + v * t.sin()) * rho))
                        })
                        .collect()
                };
                let (c1, c2) = (cap(1.0), cap(-1.0));
                let mut all = c1.clone();
                all.extend(c2.iter().copied());
                let hull = convex_hull(&all);
                b.push(
                    1,
                    depth,
                    Shape::Path {
                        points: hull,
                        width: 1.5,
                        color: LINK,
                        fill: Some("#d9d9d9"),
                        dash: false,
                    },
                    "joint",
                );
                let near = if a.dot(&proj.view) >= 0.0 { c1 } else { c2 };
                let mut near = near;
                near.push(near[0]);
                b.push(
                    1,
                    depth,
                    Shape::Path {
                        points: near,
                        width: 1.2,
                        color: LINK,
                        fill: Some("#f2f2f2"),
                        dash: false,
                    },
                    "joint",
                );
                b.push_point(
                    1,
                    depth,
                    Shape::Circle {
                        c,
                        r: 2.0,
                        fill: LINK,
                        stroke: LINK,
                        width: 0.5,
                    },
                    "joint",
                    id,
                    j.centre,
                );
                b.obstacles.push((c.0 - 9.0, c.1 - 9.0, 18.0, 18.0));
            }
            JointKind::Prismatic => {
                let a = j.axis.normalize();
                let ua = unit(proj.dir(&a));
                let w = perp(ua);
                let lo_t = j.q.min(0.0) - 14.0 / s;
                let hi_t = j.q.max(0.0) + 26.0 / s;
                let r0 = sc(&(j.rail_start + a * lo_t));
                let r1 = sc(&(j.rail_start + a * hi_t));
                for o in [-5.0, 5.0] {
                    b.line(
                        1,
                        dp(&j.rail_start) - 1e-3,
                        add(r0, mul(w, o)),
                        add(r1, mul(w, o)),
                        1.5,
                        "#888888",
                    );
                }
                let (hl, hw) = (mul(ua, 15.0), mul(w, 9.0));
                let rect = vec![
                    add(add(c, hl), hw),
                    add(sub(c, hl), hw),
                    sub(sub(c, hl), hw),
                    sub(add(c, hl), hw),
                    add(add(c, hl), hw),
                ];
                b.push(
                    1,
                    depth,
                    Shape::Path {
                        points: rect,
                        width: 1.8,
                        color: LINK,
                        fill: Some("#eeeeee"),
                        dash: false,
                    },
                    "joint",
                );
                b.push_point(
                    1,
                    depth,
                    Shape::Circle {
                        c,
                        r: 2.0,
                        fill: LINK,
                        stroke: LINK,
                        width: 0.5,
                    },
                    "joint",
                    id,
                    j.centre,
                );
                b.obstacles.push((c.0 - 15.0, c.1 - 9.0, 30.0, 18.0));
            }
        }
    }

    // Centres of mass, with d_ci from the joint.
    for c in &g.coms {
        let p = sc(&c.position);
        b.push_point(
            1,
            dp(&c.position) + 2e-6,
            Shape::Circle {
                c: p,
                r: 4.5,
                fill: LINK,
                stroke: "#ffffff",
                width: 1.5,
            },
            "com",
            format!("com-{}", c.index),
            c.position,
        );
        b.obstacles.push((p.0 - 5.0, p.1 - 5.0, 10.0, 10.0));
        let f = sc(&c.from);
        let (anchor, toward) = if norm(sub(p, f)) > 8.0 {
            b.dimension(f, p, -13.0, DIM)
        } else {
            (p, (0.7, 0.7))
        };
        pending.push(PendingLabel {
            id: format!("label-dc{}", c.index),
            label: c.label.clone(),
            anchor,
            toward,
            color: DIM,
        });
    }

    // DH lengths a_i, d_i.
    for d in &g.dimensions {
        let (a, c) = (sc(&d.from), sc(&d.to));
        if norm(sub(c, a)) < 8.0 {
            continue;
        }
        let (anchor, toward) = b.dimension(a, c, 14.0, DIM);
        pending.push(PendingLabel {
            id: format!("label-{}", d.id),
            label: d.label.clone(),
            anchor,
            toward,
            color: DIM,
        });
    }

    // Joint variables: arcs from x_i at q_i = 0, slider lengths.
    for j in &g.joints {
        let c = sc(&j.centre);
        match j.kind {
            JointKind::Revolute => {
                let r = 30.0 / s;
                let a = j.axis.normalize();
                let other = a.cross(&j.reference);
                let at = |t: f64| sc(&(j.centre + (j.reference * t.cos() + other * t.sin()) * r));
                let tip = at(0.0);
                let dashed = add(c, mul(sub(tip, c), 1.5));
                b.push(
                    3,
                    0.0,
                    Shape::Line {
                        a: c,
                        b: dashed,
                        width: 1.0,
                        color: Q_COLOR,
                        dash: true,
                    },
                    "reference",
                );
                let mid = at(j.q / 2.0);
                if j.q.abs() > 0.05 {
                    let k = 32;
                    let arc: Vec<P2> = (0..=k).map(|m| at(j.q * m as f64 / k as f64)).collect();
                    let end = arc[k];
                    let before = arc[k - 2];
                    b.push(
                        3,
                        0.0,
                        Shape::Path {
                            points: arc[..k - 1].to_vec(),
                            width: 1.4,
                            color: Q_COLOR,
                            fill: None,
                            dash: false,
                        },
                        "arc",
                    );
                    b.arrow(3, before, end, Q_COLOR, "arc");
                }
                pending.push(PendingLabel {
                    id: format!("label-q{}", j.index),
                    label: j.label.clone(),
                    anchor: mid,
                    toward: unit(sub(mid, c)),
                    color: Q_COLOR,
                });
            }
            JointKind::Prismatic => {
                let a = j.axis.normalize();
                let start = sc(&(j.centre - a * j.q));
                let (anchor, toward) = if norm(sub(c, start)) > 6.0 {
                    b.dimension(start, c, 20.0, Q_COLOR)
                } else {
                    (c, (0.0, -1.0))
                };
                pending.push(PendingLabel {
                    id: format!("label-q{}", j.index),
                    label: j.label.clone(),
                    anchor,
                    toward,
                    color: Q_COLOR,
                });
            }
        }
    }

    // Frames: x_i and z_i arrows, or a marker for an axis along the line of sight.
    let len = (0.2 * ext * s).clamp(36.0, 60.0);
    for f in &g.frames {
        let o = sc(&f.origin);
        let o_id = format!("frame-{}", f.index);
        b.push_point(
            2,
            0.0,
            Shape::Circle {
                c: o,
                r: 1.5,
                fill: LINK,
                stroke: LINK,
                width: 0.5,
            },
            "frame",
            o_id,
            f.origin,
        );
        for (axis, name, color) in [(&f.z, "z", Z_COLOR), (&f.x, "x", X_COLOR)] {
            let d = proj.dir(axis);
            let label = Label::from_latex(&format!("{name}_{{{}}}", f.index));
            let id = format!("label-{name}{}", f.index);
            if norm(d) / s < 0.35 {
                // Along the line of sight: ⊙ (towards the viewer) or ⊗.
                let toward_viewer = axis.dot(&proj.view) > 0.0;
                b.push(
                    2,
                    0.0,
                    Shape::Circle {
                        c: o,
                        r: 4.0,
                        fill: "none",
                        stroke: color,
                        width: 1.3,
                    },
                    "axis-marker",
                );
                if toward_viewer {
                    b.push(
                        2,
                        0.0,
                        Shape::Circle {
                            c: o,
                            r: 1.4,
                            fill: color,
                            stroke: color,
                            width: 0.5,
                        },
                        "axis-marker",
                    );
                } else {
                    for (p, q) in [((-2.8, -2.8), (2.8, 2.8)), ((-2.8, 2.8), (2.8, -2.8))] {
                        b.push(
                            2,
                            0.0,
                            Shape::Line {
                                a: add(o, p),
                                b: add(o, q),
                                width: 1.2,
                                color,
                                dash: false,
                            },
                            "axis-marker",
                        );
                    }
                }
                pending.push(PendingLabel {
                    id,
                    label,
                    anchor: o,
                    toward: (-0.7, -0.7),
                    color,
                });
            } else {
                let tip = add(o, mul(d, len / s));
                b.arrow(2, o, tip, color, "axis");
                pending.push(PendingLabel {
                    id,
                    label,
                    anchor: tip,
                    toward: unit(d),
                    color,
                });
            }
        }
    }

    // Labels: greedy placement around each anchor.
    for p in pending {
        let (wem, hem) = p.label.size_em();
        let (lw, lh) = (wem * FONT_PX, hem * FONT_PX);
        let base_angle = p.toward.1.atan2(p.toward.0);
        let mut best: Option<((f64, f64, f64, f64), f64)> = None;
        // Rings of growing radius: the far ones are always free, so every label finds
        // a place over no other (the page grows to hold it).
        'search: for (ri, r) in [
            3.0, 8.0, 14.0, 22.0, 32.0, 44.0, 58.0, 80.0, 110.0, 150.0, 200.0, 270.0, 360.0,
        ]
        .iter()
        .enumerate()
        {
            for k in 0..16 {
                let step = (k + 1) / 2;
                let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                let ang = base_angle + sign * step as f64 * std::f64::consts::PI / 8.0;
                let (dx, dy) = (ang.cos(), ang.sin());
                let cx = p.anchor.0 + dx * (r + lw / 2.0);
                let cy = p.anchor.1 + dy * (r + lh / 2.0);
                let bx = (cx - lw / 2.0, cy - lh / 2.0, lw, lh);
                let hard = b.labels.iter().filter(|o| overlaps(bx, **o, 2.0)).count()
                    + b.obstacles
                        .iter()
                        .filter(|o| overlaps(bx, **o, 1.0))
                        .count();
                let soft = b
                    .segments
                    .iter()
                    .filter(|(a, c)| crosses(bx, *a, *c))
                    .count();
                let cost =
                    hard as f64 * 1000.0 + soft as f64 * 6.0 + ri as f64 * 2.0 + step as f64 * 0.5;
                if best.is_none_or(|(_, c)| cost < c) {
                    best = Some((bx, cost));
                }
                if hard == 0 && soft == 0 {
                    break 'search;
                }
            }
            // Past the near rings, the first place over no other label is taken.
            if ri >= 6 && best.is_some_and(|(_, c)| c < 1000.0) {
                break;
            }
        }
        let (bx, _) = best.expect("candidates were tried");
        b.labels.push(bx);
        b.items.push(Item {
            layer: 4,
            depth: 0.0,
            shape: Shape::Text {
                bbox: bx,
                label: p.label,
                color: p.color,
            },
            id: Some(p.id),
            model: None,
            class: "label",
        });
    }

    // Fit the page to everything drawn, labels included.
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (-f64::INFINITY, -f64::INFINITY),
    );
    let mut grow = |p: P2, r: f64| {
        lo = (lo.0.min(p.0 - r), lo.1.min(p.1 - r));
        hi = (hi.0.max(p.0 + r), hi.1.max(p.1 + r));
    };
    for it in &b.items {
        match &it.shape {
            Shape::Line { a, b, width, .. } => {
                grow(*a, width / 2.0);
                grow(*b, width / 2.0);
            }
            Shape::Path { points, width, .. } => points.iter().for_each(|p| grow(*p, width / 2.0)),
            Shape::Circle { c, r, width, .. } => grow(*c, r + width / 2.0),
            Shape::Text { bbox, .. } => {
                grow((bbox.0, bbox.1), 0.0);
                grow((bbox.0 + bbox.2, bbox.1 + bbox.3), 0.0);
            }
        }
    }
    let shift = (MARGIN - lo.0, MARGIN - lo.1);
    let mut items = b.items;
    for it in &mut items {
        translate(&mut it.shape, shift);
    }
    proj.ox += shift.0;
    proj.oy += shift.1;
    // Painter's order: layer, then depth (far first); stable for equal keys.
    items.sort_by(|a, b| {
        a.layer.cmp(&b.layer).then(
            a.depth
                .partial_cmp(&b.depth)
                .unwrap_or(std::cmp::Ordering::Equal),
        )
    });
    Scene {
        title: g.name.clone(),
        width: (hi.0 - lo.0 + 2.0 * MARGIN).ceil(),
        height: (hi.1 - lo.1 + 2.0 * MARGIN).ceil(),
        projection: proj,
        items,
        q: g.q.clone(),
    }
}

fn translate(s: &mut Shape, d: P2) {
    match s {
        Shape::Line { a, b, .. } => {
            *a = add(*a, d);
            *b = add(*b, d);
        }
        Shape::Path { points, .. } => points.iter_mut().for_each(|p| *p = add(*p, d)),
        Shape::Circle { c, .. } => *c = add(*c, d),
        Shape::Text { bbox, .. } => {
            bbox.0 += d.0;
            bbox.1 += d.1;
        }
    }
}

/// The convex hull of points (Andrew's monotone chain), closed.
fn convex_hull(points: &[P2]) -> Vec<P2> {
    let mut p: Vec<P2> = points.to_vec();
    p.sort_by(|a, b| {
        a.0.partial_cmp(&b.0)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
    });
    let cross = |o: P2, a: P2, b: P2| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut lower: Vec<P2> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<P2> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    if let Some(&f) = lower.first() {
        lower.push(f);
    }
    lower
}
