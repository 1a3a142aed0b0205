//! The LaTeX of a scene, for the PDF: the shapes as PDF drawing operators in a
//! `\pdfliteral` (pdfTeX's primitive: no package needed, and pdflatex is the compiler of
//! every dynbook document), the labels as math set by LaTeX at the same places as in
//! the SVG, so the PDF figure is the SVG figure with the document's own fonts.

use std::fmt::Write as _;

use super::scene::{Scene, Shape};
use crate::symbolic::GREEK;

/// Largest width of the figure in the PDF, bp (the column of an A4 page with 2.5 cm
/// margins is 453 bp).
const MAX_WIDTH_BP: f64 = 430.0;

fn rgb(hex: &str) -> Option<(f64, f64, f64)> {
    let h = hex.strip_prefix('#')?;
    let v = u32::from_str_radix(h, 16).ok()?;
    Some((
        ((v >> 16) & 255) as f64 / 255.0,
        ((v >> 8) & 255) as f64 / 255.0,
        (v & 255) as f64 / 255.0,
    ))
}

fn f(x: f64) -> String {
    let r = (x * 100.0).round() / 100.0;
    if r == 0.0 {
        "0".to_owned()
    } else {
        format!("{r}")
    }
}

/// The math of a label from its runs, every character whitelisted (letters, digits,
/// `=`, `.`, `,`, `-`, spaces, Greek letters back to their commands).
pub fn label_math(label: &super::Label) -> String {
    let mut out = String::new();
    for (text, sub) in &label.runs {
        let mut t = String::new();
        for c in text.chars() {
            match c {
                c if c.is_ascii_alphanumeric() => t.push(c),
                '=' | '.' | ',' | '-' => t.push(c),
                ' ' => t.push_str("\\ "),
                c => match greek_name(c) {
                    Some(name) => {
                        let _ = write!(t, "\\{name} ");
                    }
                    None => t.push('?'),
                },
            }
        }
        if *sub {
            let _ = write!(out, "_{{{t}}}");
        } else {
            out.push_str(&t);
        }
    }
    out
}

fn greek_name(c: char) -> Option<&'static str> {
    GREEK.iter().copied().find(|name| {
        super::label::Label::from_latex(&format!("\\{name}"))
            .runs
            .first()
            .is_some_and(|(t, _)| t.chars().eq(std::iter::once(c)))
    })
}

/// A `center` block with the figure as a `picture` (unit 1 bp).
pub fn tex(scene: &Scene) -> String {
    let k = (MAX_WIDTH_BP / scene.width).min(0.75);
    let (w, h) = (scene.width * k, scene.height * k);
    let pt = |p: (f64, f64)| format!("{} {}", f(p.0 * k), f((scene.height - p.1) * k));
    let mut ops = String::from("q 1 J 1 j ");
    let mut labels = String::new();
    for it in &scene.items {
        match &it.shape {
            Shape::Line {
                a,
                b,
                width,
                color,
                dash,
            } => {
                let (r, g, bl) = rgb(color).unwrap_or((0.0, 0.0, 0.0));
                let _ = write!(
                    ops,
                    "{} w {} {} {} RG {}{} m {} l S {}",
                    f(width * k),
                    f(r),
                    f(g),
                    f(bl),
                    if *dash { "[3 2] 0 d " } else { "" },
                    pt(*a),
                    pt(*b),
                    if *dash { "[] 0 d " } else { "" }
                );
            }
            Shape::Path {
                points,
                width,
                color,
                fill,
                dash,
            } => {
                let Some(first) = points.first() else {
                    continue;
                };
                let (r, g, bl) = rgb(color).unwrap_or((0.0, 0.0, 0.0));
                let _ = write!(
                    ops,
                    "{} w {} {} {} RG {}{} m ",
                    f(width * k),
                    f(r),
                    f(g),
                    f(bl),
                    if *dash { "[3 2] 0 d " } else { "" },
                    pt(*first)
                );
                for p in &points[1..] {
                    let _ = write!(ops, "{} l ", pt(*p));
                }
                match fill.and_then(rgb) {
                    Some((fr, fg, fb)) => {
                        let _ = write!(ops, "{} {} {} rg h B ", f(fr), f(fg), f(fb));
                    }
                    None => ops.push_str("S "),
                }
                if *dash {
                    ops.push_str("[] 0 d ");
                }
            }
            Shape::Circle {
                c,
                r,
                fill,
                stroke,
                width,
            } => {
                let (sr, sg, sb) = rgb(stroke).unwrap_or((0.0, 0.0, 0.0));
                let (x, y, rr) = (c.0 * k, (scene.height - c.1) * k, r * k);
                let m = 0.552_284_75 * rr;
                let _ = write!(
                    ops,
                    "{} w {} {} {} RG {} {} m {} {} {} {} {} {} c {} {} {} {} {} {} c \
                     {} {} {} {} {} {} c {} {} {} {} {} {} c h ",
                    f(width * k),
                    f(sr),
                    f(sg),
                    f(sb),
                    f(x + rr),
                    f(y),
                    f(x + rr),
                    f(y + m),
                    f(x + m),
                    f(y + rr),
                    f(x),
                    f(y + rr),
                    f(x - m),
                    f(y + rr),
                    f(x - rr),
                    f(y + m),
                    f(x - rr),
                    f(y),
                    f(x - rr),
                    f(y - m),
                    f(x - m),
                    f(y - rr),
                    f(x),
                    f(y - rr),
                    f(x + m),
                    f(y - rr),
                    f(x + rr),
                    f(y - m),
                    f(x + rr),
                    f(y)
                );
                match rgb(fill) {
                    Some((fr, fg, fb)) => {
                        let _ = write!(ops, "{} {} {} rg B ", f(fr), f(fg), f(fb));
                    }
                    None => ops.push_str("S "),
                }
            }
            Shape::Text { bbox, label, color } => {
                let (r, g, b) = rgb(color).unwrap_or((0.0, 0.0, 0.0));
                let centre = (bbox.0 + bbox.2 / 2.0, bbox.1 + bbox.3 / 2.0);
                let _ = writeln!(
                    labels,
                    "\\put({}){{\\makebox(0,0){{\\pdfliteral{{{} {} {} rg}}\\small${}$\\pdfliteral{{0 g}}}}}}",
                    pt(centre).replace(' ', ","),
                    f(r),
                    f(g),
                    f(b),
                    label_math(label)
                );
            }
        }
    }
    ops.push('Q');
    format!(
        "\\begin{{center}}\n\\setlength{{\\unitlength}}{{1bp}}%\n\\begin{{picture}}({},{})\n\
         \\put(0,0){{\\pdfliteral{{{ops}}}}}\n{labels}\\end{{picture}}\n\\end{{center}}\n",
        f(w),
        f(h)
    )
}
