//! Self-checking practice pages: the exercises of a sheet with an answer box per slot
//! (a grid of boxes for a matrix), checked in the reader's browser without a server.
//!
//! The page never holds a key formula. For a symbolic slot it embeds the key's values at
//! the [`grade::GRADE_POINTS`] random points of [`grade::sample_points`] (the points
//! `dynbook grade` uses), with the scale Σ|terms| of the key at each point;
//! `book/src/practice/practice.js` parses the student's expression with the grammar of
//! [`crate::symbolic::parse`], evaluates it at the same points and accepts it when
//! |answer − key| ≤ tolerance · scale at all of them: the rule of
//! [`grade::numerically_equal`]. A number slot embeds its value and tolerance (the
//! worked solution, behind "show solution", gives it anyway).
//!
//! Size: per point the configuration, velocity and parameter values, and per matrix
//! entry two numbers (value, scale): a 3×3 slot is about 2 KB.

use serde::Serialize;

use super::grade::{self, SamplePoint};
use super::{AnswerKind, Exercise, ExerciseError, KeySlot, Sheet};
use crate::page::prose::escape_html;
use crate::symbolic::parse;

/// Path of the checker script, relative to the book's `src` folder.
pub const SCRIPT: &str = "practice/practice.js";

/// The data of one slot embedded in the page (JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PracticeSlot {
    pub id: String,
    /// The type of the boxes ([`AnswerKind`]; `free` has none: a parametrization,
    /// checked by `dynbook grade` only).
    #[serde(rename = "type")]
    pub kind: AnswerKind,
    pub rows: usize,
    pub cols: usize,
    /// Relative tolerance (symbolic slots) or absolute tolerance (numbers).
    pub tol: f64,
    /// Parameters an answer may use.
    pub symbols: Vec<String>,
    pub dof: usize,
    /// The evaluation points (symbolic slots).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<SamplePoint>,
    /// Per entry (row-major), the key's value at each point.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<Vec<f64>>,
    /// Per entry, the scale of the key at each point (tolerance · scale is the bound).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scales: Vec<Vec<f64>>,
    /// The value of a number slot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// The options and the answer of a choice slot, the joints of a joint-set slot.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub options: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub answer: Option<String>,
}

/// The embedded data of one slot: the key evaluated at the grading points. A key entry
/// that does not parse, or does not evaluate to a finite value at a point, is an error
/// (a page that cannot check it must not be built).
pub fn slot_data(slot: &KeySlot) -> Result<PracticeSlot, ExerciseError> {
    let key_error = |detail: String| ExerciseError::Key {
        slot: slot.id.clone(),
        detail,
    };
    let mut d = PracticeSlot {
        id: slot.id.clone(),
        kind: slot.expected.kind(),
        rows: 1,
        cols: 1,
        tol: slot.tolerance,
        symbols: slot.symbols.clone(),
        dof: slot.dof,
        points: Vec::new(),
        values: Vec::new(),
        scales: Vec::new(),
        value: None,
        options: Vec::new(),
        answer: None,
    };
    let Some(texts) = slot.expected.practice_fill(slot, &mut d)? else {
        return Ok(d);
    };
    d.points = grade::sample_points(slot);
    for t in texts {
        let key = parse(t)
            .map_err(|e| key_error(format!("the key formula {t:?} does not parse: {e}")))?;
        let (mut vs, mut ss) = (Vec::new(), Vec::new());
        for sp in &d.points {
            let p = sp.point();
            let evaluated = key.eval(&p).and_then(|v| Ok((v, key.eval_magnitude(&p)?)));
            let (v, mut scale) = match evaluated {
                Ok((v, s)) if v.is_finite() && s.is_finite() => (v, s),
                Ok((v, _)) => {
                    return Err(key_error(format!(
                        "the key formula {t:?} is not finite ({v}) at a grading point"
                    )));
                }
                Err(e) => {
                    return Err(key_error(format!(
                        "the key formula {t:?} does not evaluate at a grading point: {e}"
                    )));
                }
            };
            if key.is_constant() {
                // As in grade::numerically_equal.
                scale = scale.max(1e-3);
            }
            // 10 significant digits: 1e-10 of the value, far below the 1e-6 tolerance.
            vs.push(grade::round_sig(v));
            ss.push(grade::round_sig(scale));
        }
        d.values.push(vs);
        d.scales.push(ss);
    }
    Ok(d)
}

/// The grammar shown above the answer boxes.
const GRAMMAR: &str = r#"<div class="dynbook-grammar">
<p><b>How to type an answer</b> (the plain-text syntax of <code>dynbook expr</code>): <code>+ - * / ^</code> and parentheses; <code>sin(q1+q2)</code>, <code>cos(q2)^2</code> (angles are whole multiples of the joint angles plus a multiple of <code>pi/2</code>); <code>q2</code> for q<sub>2</sub>, <code>qd2</code> for q̇<sub>2</sub>; parameters as on the sheet: <code>m2</code>, <code>a1</code>, <code>g0</code>, <code>d_c1</code> for d<sub>c1</sub>, <code>I_c1yy</code> for I<sub>c1,yy</sub>; division only by numbers (<code>1/2*m1</code>); decimals are read exactly. Write <code>2*m1</code>, not <code>2m1</code>. A formula is checked at random points against the key; a number is accepted within 0.1 % of the key (give 4 significant digits). yes/no boxes take <code>yes</code> or <code>no</code>, joint sets <code>q2, q3</code> or <code>none</code>. The boxes are checked in your browser, without a server: the page source holds what they are compared with (the key's values at the check points, and the yes/no and joint-set answers themselves), so try before you look, as with the solution.</p>
</div>
"#;

/// The HTML of the answer boxes of one slot (a single HTML block: no blank lines).
fn slot_html(slot: &KeySlot, d: &PracticeSlot, block: usize) -> String {
    let id = escape_html(&slot.id);
    let mut uses: Vec<String> = Vec::new();
    for i in 1..=slot.dof {
        uses.push(format!("q{i}"));
    }
    for i in 1..=slot.dof {
        uses.push(format!("qd{i}"));
    }
    uses.extend(slot.symbols.iter().cloned());
    let mut out = format!(
        "<div class=\"dynbook-slot\" data-practice=\"{block}\" data-slot=\"{id}\" data-verdict=\"missing\">\n<p><code>{id}</code>: {}",
        escape_html(&slot.prompt)
    );
    match d.kind {
        AnswerKind::Expr | AnswerKind::Matrix if !uses.is_empty() => out.push_str(&format!(
            " <small>(may use {})</small>",
            escape_html(&uses.join(", "))
        )),
        AnswerKind::Free => out.push_str(
            " <small>(its shape is yours to choose and any valid answer is correct, so this page cannot check it: write it in an answer file for <code>dynbook grade</code>, or compare with the solution)</small>",
        ),
        // `practice_fill` sets the value of every number slot.
        AnswerKind::Number => {
            if let Some(value) = d.value {
                out.push_str(&format!(
                    " <small>(a number, within {} of the key: 4 significant digits)</small>",
                    tolerance_label(slot.tolerance, value)
                ));
            }
        }
        AnswerKind::Expr
        | AnswerKind::Matrix
        | AnswerKind::Choice
        | AnswerKind::Joints => {}
    }
    out.push_str("</p>\n<table class=\"dynbook-grid\">\n");
    for r in 0..d.rows {
        out.push_str("<tr>");
        for c in 0..d.cols {
            out.push_str(&format!(
                "<td><input type=\"text\" spellcheck=\"false\" autocomplete=\"off\" data-r=\"{r}\" data-c=\"{c}\" aria-label=\"{id} entry ({},{})\"></td>",
                r + 1,
                c + 1
            ));
        }
        out.push_str("</tr>\n");
    }
    out.push_str(
        "</table>\n<div class=\"dynbook-preview\"></div>\n<p class=\"dynbook-verdict\" aria-live=\"polite\"></p>\n</div>\n",
    );
    out
}

/// The tolerance of a number slot as the reader sees it: relative to the key, rounded
/// to one significant digit in percent ("0.1 %"), so that it does not give the key away
/// (1e-3 × 1.433928125 printed in full is the key).
pub fn tolerance_label(tol: f64, value: f64) -> String {
    if value == 0.0 || !value.is_finite() || !tol.is_finite() {
        return format!("{:.0e}", tol);
    }
    let percent = 100.0 * tol / value.abs();
    let e = percent.log10().floor();
    let rounded = (percent / 10f64.powf(e)).round() * 10f64.powf(e);
    format!(
        "{} %",
        crate::number::format(rounded, crate::number::Style::RoundTrip)
    )
}

/// Styles of the practice widgets (inline, so the page needs no theme change).
const STYLE: &str = "<style>\n.dynbook-slot { margin: 0.8em 0; padding: 0.4em 0.8em; border-left: 4px solid #999; }\n.dynbook-slot[data-verdict=\"correct\"] { border-color: #2a2; }\n.dynbook-slot[data-verdict=\"wrong\"] { border-color: #c33; }\n.dynbook-slot[data-verdict=\"did-not-parse\"] { border-color: #c90; }\n.dynbook-grid input { font-family: monospace; min-width: 14em; }\n.dynbook-grid input.wrong { outline: 2px solid #c33; }\n.dynbook-grid input.did-not-parse { outline: 2px solid #c90; }\n.dynbook-grammar { font-size: 0.9em; border: 1px solid #ccc; padding: 0 0.8em; }\n</style>\n";

fn exercise_md(
    e: &Exercise,
    n: usize,
    block: usize,
    out: &mut String,
) -> Result<(), ExerciseError> {
    out.push_str(&format!(
        "## Exercise {n}: {} [{}]\n\n",
        e.title,
        e.kind.id()
    ));
    out.push_str(&super::render::statement_markdown(e)?);
    out.push_str("\n\n");
    for s in &e.slots {
        out.push_str(&slot_html(s, &slot_data(s)?, block));
        out.push('\n');
    }
    out.push_str("<details class=\"dynbook-solution\">\n<summary>Show solution</summary>\n\n");
    out.push_str(&super::render::solution_markdown(e)?);
    out.push_str("\n\n</details>\n\n");
    Ok(())
}

/// The practice page of a sheet as a Markdown fragment with HTML blocks: the grammar,
/// each exercise's statement, answer boxes and solution toggle, the embedded data and
/// the script tag (`root` is the relative path from the chapter to the book root, e.g.
/// `../`).
pub fn markdown(sheet: &Sheet, root: &str) -> Result<String, ExerciseError> {
    markdown_numbered(sheet, root, 0)
}

/// [`markdown`] for the `block`-th practice directive of a chapter (0 for the first):
/// its boxes and data carry `data-practice="block"` and the data element the id
/// `dynbook-practice-data` (first) or `dynbook-practice-data-<block>`, so two sheets
/// on one page never share an id (their slots are both called `e1-M`, ...).
pub fn markdown_numbered(sheet: &Sheet, root: &str, block: usize) -> Result<String, ExerciseError> {
    let mut out = String::from(STYLE);
    out.push('\n');
    out.push_str(GRAMMAR);
    out.push('\n');
    for (k, e) in sheet.exercises.iter().enumerate() {
        exercise_md(e, k + 1, block, &mut out)?;
    }
    let data = sheet
        .exercises
        .iter()
        .flat_map(|e| e.slots.iter().map(slot_data))
        .collect::<Result<Vec<PracticeSlot>, _>>()?;
    let id = if block == 0 {
        "dynbook-practice-data".to_owned()
    } else {
        format!("dynbook-practice-data-{block}")
    };
    out.push_str(&format!(
        "<script type=\"application/json\" class=\"dynbook-practice-data\" id=\"{id}\" data-practice=\"{block}\">{}</script>\n",
        json_for_script(&data)?
    ));
    out.push_str(&format!(
        "<script src=\"{}{SCRIPT}\"></script>\n",
        escape_html(root)
    ));
    Ok(out)
}

/// JSON safe inside a `<script>` element: `<`, `>` and `&` as `\u` escapes (so no
/// `</script>` can end it). [`slot_data`] refuses non-finite numbers, so none reaches
/// the JSON as null.
fn json_for_script<T: Serialize>(v: &T) -> Result<String, ExerciseError> {
    Ok(serde_json::to_string(v)
        .map_err(|e| ExerciseError::Key {
            slot: "practice page data".to_owned(),
            detail: format!("cannot be written as JSON: {e}"),
        })?
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026"))
}
