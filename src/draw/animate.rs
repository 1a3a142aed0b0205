//! An arm moving along a trajectory: an SVG whose links, joints and centres of mass are
//! SMIL animations of their positions at the sampled configurations (each frame the
//! geometry of [`super::geometry::geometry`], projected once for all frames), with a
//! play/pause button and a time slider driven by a few lines of inline script. Offline:
//! no remote resource.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use nalgebra::Vector3;

use super::geometry::{Geometry, extent, geometry};
use super::scene::{LINK, P2, Projection, projection};
use super::svg::escape;
use super::{DrawError, notation};
use crate::robot::{JointKind, Model};

/// Most frames an animation holds: the trajectory is sampled evenly down to this many
/// (a 5 s simulation at 1 ms steps has 5001 states; 200 frames play smoothly and keep
/// the SVG under a few hundred kilobytes for a 7-joint arm).
pub const MAX_FRAMES: usize = 200;

const W: f64 = 420.0;
const H: f64 = 320.0;
const BAR: f64 = 36.0;

fn n(x: f64) -> String {
    let r = (x * 100.0).round() / 100.0;
    if r == 0.0 {
        "0".to_owned()
    } else {
        format!("{r}")
    }
}

/// The animated SVG of `model` (symbols resolved with `overrides`) through the
/// configurations `qs` at the times `times` (same length, increasing), ids prefixed with
/// `id`. Errors: a configuration of the wrong length or with a non-finite entry.
pub fn animated_svg(
    model: &Model,
    overrides: &BTreeMap<String, f64>,
    times: &[f64],
    qs: &[Vec<f64>],
    id: &str,
) -> Result<String, DrawError> {
    let numeric = super::resolve(model, overrides)?;
    for q in qs {
        super::check_configuration(model, &numeric, q)?;
    }
    let count = qs.len().min(times.len());
    let picks: Vec<usize> = if count <= MAX_FRAMES {
        (0..count).collect()
    } else {
        (0..MAX_FRAMES)
            .map(|k| k * (count - 1) / (MAX_FRAMES - 1))
            .collect()
    };
    let notation = notation(model);
    let frames: Vec<Geometry> = picks
        .iter()
        .map(|&k| geometry(model, &numeric, &qs[k], &notation))
        .collect();
    let Some(first) = frames.first() else {
        return Ok(String::new());
    };
    let mut proj: Projection = projection(first);
    // One scale for the whole motion.
    let all: Vec<Vector3<f64>> = frames
        .iter()
        .flat_map(|g| {
            g.links
                .iter()
                .flatten()
                .copied()
                .chain(g.coms.iter().map(|c| c.position))
                .chain(g.joints.iter().map(|j| j.centre))
        })
        .collect();
    let ext = extent(&all);
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (-f64::INFINITY, -f64::INFINITY),
    );
    for p in &all {
        let s = proj.screen(p);
        lo = (lo.0.min(s.0), lo.1.min(s.1));
        hi = (hi.0.max(s.0), hi.1.max(s.1));
    }
    let (w, h) = ((hi.0 - lo.0).max(0.25 * ext), (hi.1 - lo.1).max(0.25 * ext));
    proj.scale = ((W - 40.0) / w).min((H - 60.0) / h);
    proj.ox = (W - proj.scale * (lo.0 + hi.0)) / 2.0;
    proj.oy = (H - 24.0 - proj.scale * (lo.1 + hi.1)) / 2.0;
    let sc = |p: &Vector3<f64>| -> P2 { proj.screen(p) };
    let t0 = times[picks[0]];
    let duration = (times[picks[picks.len() - 1]] - t0).max(1e-3);
    let key_times: Vec<String> = picks
        .iter()
        .map(|&k| format!("{:.4}", ((times[k] - t0) / duration).clamp(0.0, 1.0)))
        .collect();
    // keyTimes must start at 0 and end at 1.
    let mut key_times = key_times;
    if let Some(f) = key_times.first_mut() {
        *f = "0".into();
    }
    if let Some(l) = key_times.last_mut() {
        *l = "1".into();
    }
    let key_times = key_times.join(";");
    let dur = format!("{duration}s");
    let anim = |attr: &str, values: Vec<String>| -> String {
        format!(
            "<animate attributeName=\"{attr}\" dur=\"{dur}\" repeatCount=\"indefinite\" \
             calcMode=\"linear\" keyTimes=\"{key_times}\" values=\"{}\"/>",
            values.join(";")
        )
    };
    let height = H + BAR;
    let mut out = String::new();
    let id = escape(id);
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{id}\" class=\"dynbook-animation\" \
         viewBox=\"0 0 {W} {height}\" width=\"{W}\" height=\"{height}\" \
         style=\"max-width:100%;height:auto\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" \
         font-size=\"13\" data-frames=\"{}\" data-duration=\"{duration}\" \
         data-projection=\"{} {} {} {} {} {} {} {} {}\">",
        picks.len(),
        proj.e1.x,
        proj.e1.y,
        proj.e1.z,
        proj.e2.x,
        proj.e2.y,
        proj.e2.z,
        proj.scale,
        proj.ox,
        proj.oy
    );
    let _ = writeln!(
        out,
        "<title>{} moving over {} s</title>",
        escape(&first.name),
        n(duration)
    );
    // The ground under the base.
    let base = sc(&first.frames[0].origin);
    let gy = base.1 + 14.0;
    let _ = writeln!(
        out,
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{LINK}\" stroke-width=\"2\"/>",
        n(base.0 - 28.0),
        n(gy),
        n(base.0 + 28.0),
        n(gy)
    );
    for k in 0..7 {
        let x = base.0 - 25.0 + 8.0 * k as f64;
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{LINK}\" stroke-width=\"1\"/>",
            n(x),
            n(gy),
            n(x - 6.0),
            n(gy + 6.0)
        );
    }
    let _ = writeln!(
        out,
        "<polyline points=\"{},{} {},{} {},{}\" fill=\"none\" stroke=\"{LINK}\" stroke-width=\"1.5\"/>",
        n(base.0 - 8.0),
        n(gy),
        n(base.0),
        n(base.1),
        n(base.0 + 8.0),
        n(gy)
    );
    // Links (the number of points of a link's polyline is the same in every frame).
    for i in 0..first.links.len() {
        let values: Vec<String> = frames
            .iter()
            .map(|g| {
                // As many points as in the first frame (a CoM that is on its link by
                // rounding in one frame only must not change the count).
                let want = first.links[i].len();
                let pts = &g.links[i];
                (0..want)
                    .map(|k| pts.get(k).or(pts.last()).copied().unwrap_or_default())
                    .map(|p| {
                        let s = sc(&p);
                        format!("{},{}", n(s.0), n(s.1))
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .collect();
        if first.links[i].len() < 2 {
            continue;
        }
        let width = if i == 0 { 4 } else { 6 };
        if !proj.planar {
            let _ = writeln!(
                out,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"#ffffff\" stroke-width=\"{}\" \
                 stroke-linecap=\"round\" stroke-linejoin=\"round\">{}</polyline>",
                values[0],
                width + 5,
                anim("points", values.clone())
            );
        }
        let _ = writeln!(
            out,
            "<polyline id=\"{id}-link-{i}\" points=\"{}\" fill=\"none\" stroke=\"{LINK}\" \
             stroke-width=\"{width}\" stroke-linecap=\"round\" stroke-linejoin=\"round\">{}</polyline>",
            values[0],
            anim("points", values.clone())
        );
    }
    // Joints and centres of mass.
    let circle = |out: &mut String,
                  name: String,
                  pts: Vec<P2>,
                  r: f64,
                  fill: &str,
                  stroke: &str| {
        let xs: Vec<String> = pts.iter().map(|p| n(p.0)).collect();
        let ys: Vec<String> = pts.iter().map(|p| n(p.1)).collect();
        let _ = writeln!(
            out,
            "<circle id=\"{id}-{name}\" cx=\"{}\" cy=\"{}\" r=\"{r}\" fill=\"{fill}\" stroke=\"{stroke}\" \
             stroke-width=\"1.8\">{}{}</circle>",
            xs[0],
            ys[0],
            anim("cx", xs.clone()),
            anim("cy", ys.clone())
        );
    };
    for (k, j) in first.joints.iter().enumerate() {
        let pts: Vec<P2> = frames.iter().map(|g| sc(&g.joints[k].centre)).collect();
        let (r, fill) = match j.kind {
            JointKind::Revolute => (6.0, "#ffffff"),
            JointKind::Prismatic => (5.0, "#eeeeee"),
        };
        circle(&mut out, format!("joint-{}", j.index), pts, r, fill, LINK);
    }
    for (k, c) in first.coms.iter().enumerate() {
        let pts: Vec<P2> = frames.iter().map(|g| sc(&g.coms[k].position)).collect();
        circle(
            &mut out,
            format!("com-{}", c.index),
            pts,
            4.0,
            LINK,
            "#ffffff",
        );
    }
    // Controls: play/pause, and a time slider whose knob moves with the animation.
    let (x0, x1, y) = (96.0, W - 16.0, H + BAR / 2.0);
    let _ = writeln!(
        out,
        "<g id=\"{id}-play\" style=\"cursor:pointer\"><rect x=\"8\" y=\"{}\" width=\"76\" height=\"24\" \
         rx=\"4\" fill=\"#f2f2f2\" stroke=\"#888888\"/><text x=\"46\" y=\"{}\" text-anchor=\"middle\">\
         play/pause</text></g>",
        n(y - 12.0),
        n(y + 4.5)
    );
    let _ = writeln!(
        out,
        "<rect id=\"{id}-track\" x=\"{x0}\" y=\"{}\" width=\"{}\" height=\"12\" rx=\"6\" fill=\"#e6e6e6\" \
         stroke=\"#aaaaaa\" style=\"cursor:pointer\"/>",
        n(y - 6.0),
        n(x1 - x0)
    );
    let _ = writeln!(
        out,
        "<circle cx=\"{x0}\" cy=\"{}\" r=\"8\" fill=\"#1a7f37\" pointer-events=\"none\">\
         <animate attributeName=\"cx\" from=\"{x0}\" to=\"{x1}\" dur=\"{dur}\" repeatCount=\"indefinite\"/></circle>",
        n(y)
    );
    let _ = writeln!(
        out,
        "<script><![CDATA[(function(){{var s=document.getElementById('{id}');\
         var T={duration};\
         document.getElementById('{id}-play').addEventListener('click',function(){{\
         if(s.animationsPaused()){{s.unpauseAnimations();}}else{{s.pauseAnimations();}}}});\
         var tr=document.getElementById('{id}-track');\
         tr.addEventListener('click',function(e){{var r=tr.getBoundingClientRect();\
         var f=Math.min(1,Math.max(0,(e.clientX-r.left)/r.width));s.setCurrentTime(f*T);}});\
         }})();]]></script>"
    );
    out.push_str("</svg>\n");
    Ok(out)
}
