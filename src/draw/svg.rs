//! The SVG of a scene: static, offline, every user string escaped. The points the
//! geometry test reads back carry `id` and `data-model="x y z"` (metres, W), the root
//! `data-projection` (e1, e2, scale, ox, oy) and every label its box `data-bbox`.

use std::fmt::Write as _;

use super::scene::{FONT_PX, Scene, Shape};

/// Escapes text for XML content and attribute values (the page's HTML escaping, which
/// covers XML's five special characters).
pub fn escape(s: &str) -> String {
    crate::page::prose::escape_html(s)
}

fn n(x: f64) -> String {
    let r = (x * 100.0).round() / 100.0;
    if r == 0.0 {
        "0".to_owned()
    } else {
        format!("{r}")
    }
}

/// The SVG document of a scene (`id_prefix` keeps ids unique when a page holds several
/// figures).
pub fn svg(scene: &Scene, id_prefix: &str) -> String {
    let p = &scene.projection;
    let mut out = String::new();
    let q: Vec<String> = scene.q.iter().map(|v| format!("{v}")).collect();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"dynbook-robot\" viewBox=\"0 0 {w} {h}\" \
         width=\"{w}\" height=\"{h}\" style=\"max-width:100%;height:auto\" role=\"img\" \
         font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"{FONT_PX}\" \
         data-id-prefix=\"{prefix}\" data-q=\"{q}\" data-view=\"{view}\" \
         data-projection=\"{e1x} {e1y} {e1z} {e2x} {e2y} {e2z} {s} {ox} {oy}\">",
        w = scene.width,
        h = scene.height,
        prefix = escape(id_prefix),
        q = q.join(" "),
        view = if p.planar { "plane" } else { "axonometric" },
        e1x = p.e1.x,
        e1y = p.e1.y,
        e1z = p.e1.z,
        e2x = p.e2.x,
        e2y = p.e2.y,
        e2z = p.e2.z,
        s = p.scale,
        ox = p.ox,
        oy = p.oy,
    );
    let _ = writeln!(
        out,
        "<title>{} at q = ({})</title>",
        escape(&scene.title),
        scene
            .q
            .iter()
            .map(|v| format!("{v:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for it in &scene.items {
        let mut attrs = format!(" class=\"{}\"", it.class);
        if let Some(id) = &it.id {
            let _ = write!(attrs, " id=\"{}{}\"", escape(id_prefix), escape(id));
        }
        if let Some(m) = &it.model {
            let _ = write!(attrs, " data-model=\"{} {} {}\"", m.x, m.y, m.z);
        }
        match &it.shape {
            Shape::Line {
                a,
                b,
                width,
                color,
                dash,
            } => {
                let _ = writeln!(
                    out,
                    "<line{attrs} x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{color}\" \
                     stroke-width=\"{width}\" stroke-linecap=\"round\"{}/>",
                    n(a.0),
                    n(a.1),
                    n(b.0),
                    n(b.1),
                    if *dash {
                        " stroke-dasharray=\"4 3\""
                    } else {
                        ""
                    }
                );
            }
            Shape::Path {
                points,
                width,
                color,
                fill,
                dash,
            } => {
                let pts: Vec<String> = points
                    .iter()
                    .map(|p| format!("{},{}", n(p.0), n(p.1)))
                    .collect();
                let tag = if fill.is_some() {
                    "polygon"
                } else {
                    "polyline"
                };
                let _ = writeln!(
                    out,
                    "<{tag}{attrs} points=\"{}\" fill=\"{}\" stroke=\"{color}\" \
                     stroke-width=\"{width}\" stroke-linejoin=\"round\"{}/>",
                    pts.join(" "),
                    fill.unwrap_or("none"),
                    if *dash {
                        " stroke-dasharray=\"4 3\""
                    } else {
                        ""
                    }
                );
            }
            Shape::Circle {
                c,
                r,
                fill,
                stroke,
                width,
            } => {
                let _ = writeln!(
                    out,
                    "<circle{attrs} cx=\"{}\" cy=\"{}\" r=\"{r}\" fill=\"{fill}\" \
                     stroke=\"{stroke}\" stroke-width=\"{width}\"/>",
                    n(c.0),
                    n(c.1)
                );
            }
            Shape::Text { bbox, label, color } => {
                let base = bbox.1 + 0.93 * FONT_PX;
                let _ = write!(
                    out,
                    "<text{attrs} x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"{color}\" \
                     stroke=\"#ffffff\" stroke-width=\"3\" stroke-linejoin=\"round\" \
                     paint-order=\"stroke\" \
                     data-bbox=\"{} {} {} {}\" data-latex=\"{}\">",
                    n(bbox.0 + bbox.2 / 2.0),
                    n(base),
                    n(bbox.0),
                    n(bbox.1),
                    n(bbox.2),
                    n(bbox.3),
                    escape(&label.latex)
                );
                let mut low = false;
                for (t, s) in &label.runs {
                    let dy = match (low, *s) {
                        (false, true) => " dy=\"4\" font-size=\"10\"",
                        (true, false) => " dy=\"-4\"",
                        (true, true) => " font-size=\"10\"",
                        _ => "",
                    };
                    low = *s;
                    let _ = write!(out, "<tspan{dy}>{}</tspan>", escape(t));
                }
                out.push_str("</text>\n");
            }
        }
    }
    out.push_str("</svg>\n");
    out
}
