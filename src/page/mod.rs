//! The page layer: one typed document model for everything dynbook prints.
//!
//! Producers (the robot derivation, homework items, exercise sheets) build a [`Page`]
//! of plain data — prose, display math, tables, numbered steps, answer slots — together
//! with the [`Check`] records of what was verified before the page was built. They never
//! write Markdown or LaTeX layout themselves: [`render()`] lays a page out through the
//! tera templates in `templates/`, and [`tex`] is the only code that writes LaTeX
//! structure (matrices, aligned blocks, numbers, multiples of π, placeholders).
//!
//! Text is typed by where it comes from ([`Prose`]): math written by dynbook's own code
//! is kept as it is, while text from user files (robot names, homework statements) is
//! escaped per output format, and math inside it is accepted only when every command is
//! on a whitelist ([`prose::SAFE_COMMANDS`]).

pub mod check;
pub mod dh;
pub mod layout;
pub mod math;
pub mod prose;
pub mod render;
pub mod tex;

pub use check::{Check, CheckId, Comparison, Outcome, PageError};
pub use math::{Display, Math, Rel, Row};
pub use prose::{Inline, Prose};
pub use render::{Format, RenderError, render};

use serde::Serialize;

/// A numbered step: display math, why it holds, and the checks it passed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    pub math: Display,
    pub why: Prose,
    /// The checks shown under this step; each names a record of [`Page::checks`].
    pub checks: Vec<CheckId>,
}

/// A table of prose cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    pub header: Vec<Prose>,
    pub rows: Vec<Vec<Prose>>,
}

/// A place where a student writes an answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnswerSlot {
    /// What is asked, e.g. `m_{12}`.
    pub label: Prose,
    /// The solution, shown only on solution pages.
    pub solution: Option<Display>,
}

/// A block of a section.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Block {
    Prose {
        text: Prose,
    },
    Math {
        math: Display,
    },
    Table {
        table: Table,
    },
    Step {
        step: Step,
    },
    Answer {
        slot: AnswerSlot,
    },
    /// A bulleted list.
    List {
        items: Vec<Prose>,
    },
    /// The checks of [`Page::checks`] that cover the blocks before it (e.g. a key).
    Verified {
        checks: Vec<CheckId>,
    },
}

/// A titled group of blocks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    pub title: Prose,
    /// Optional paragraph before the blocks.
    pub intro: Option<Prose>,
    pub blocks: Vec<Block>,
}

/// A whole page.
#[derive(Debug, Clone, PartialEq)]
pub struct Page {
    /// A stable identifier (the homework id, `derive-<robot>`, ...).
    pub id: String,
    pub title: Prose,
    /// The problem statement; paragraphs separated by blank lines.
    pub statement: Prose,
    pub sections: Vec<Section>,
    /// Every check that passed before the page was built.
    pub checks: Vec<Check>,
    /// A closing remark on how the page was verified.
    pub note: Option<Prose>,
}

impl Page {
    /// Starts an empty page.
    pub fn new(id: &str, title: Prose, statement: Prose) -> Self {
        Page {
            id: id.to_owned(),
            title,
            statement,
            sections: Vec::new(),
            checks: Vec::new(),
            note: None,
        }
    }

    /// Opens a new section; following blocks go into it.
    pub fn section(&mut self, title: &str, intro: Option<&str>) -> &mut Self {
        self.sections.push(Section {
            title: Prose::trusted(title),
            intro: intro.map(Prose::trusted),
            blocks: Vec::new(),
        });
        self
    }

    /// Appends a block to the current section, opening an untitled one if there is none.
    pub fn push(&mut self, block: Block) {
        if self.sections.is_empty() {
            self.section("", None);
        }
        if let Some(last) = self.sections.last_mut() {
            last.blocks.push(block);
        }
    }

    /// Appends an unchecked step (a definition or an algebraic rewrite). `why` is
    /// dynbook's own prose, with inline math between `$` signs.
    pub fn step(&mut self, math: Display, why: impl AsRef<str>) {
        self.step_checked_by(math, why, Vec::new());
    }

    /// Appends a step shown with the checks `ids` (records already in [`Page::checks`]).
    pub fn step_checked_by(&mut self, math: Display, why: impl AsRef<str>, checks: Vec<CheckId>) {
        self.push(Block::Step {
            step: Step {
                math,
                why: Prose::trusted(why.as_ref()),
                checks,
            },
        });
    }

    /// Appends a step whose claim is verified here: `comparison` holds two independent
    /// computations of the same quantity. Fails, and adds nothing, when they disagree.
    pub fn checked_step(
        &mut self,
        math: Display,
        why: impl AsRef<str>,
        comparison: Comparison<'_>,
    ) -> Result<(), PageError> {
        let id = CheckId::Local(self.checks.len() as u32);
        let check = comparison.run(&self.id, id)?;
        self.checks.push(check);
        self.step_checked_by(math, why, vec![id]);
        Ok(())
    }

    /// The record of check `id`.
    pub fn check(&self, id: CheckId) -> Option<&Check> {
        self.checks.iter().find(|c| c.id == id)
    }

    /// The checks shown on the page, in the order they appear.
    pub fn shown_checks(&self) -> impl Iterator<Item = CheckId> + '_ {
        self.sections
            .iter()
            .flat_map(|s| s.blocks.iter())
            .flat_map(|b| match b {
                Block::Step { step } => step.checks.clone(),
                Block::Verified { checks } => checks.clone(),
                _ => Vec::new(),
            })
    }

    /// Whether a rounded value is shown on the page (in a display or an answer).
    pub fn rounded(&self) -> bool {
        self.sections
            .iter()
            .flat_map(|s| s.blocks.iter())
            .any(|b| match b {
                Block::Step { step } => step.math.rounded(),
                Block::Math { math } => math.rounded(),
                Block::Answer { slot } => slot.solution.as_ref().is_some_and(Display::rounded),
                _ => false,
            })
    }

    /// All steps, in order.
    pub fn steps(&self) -> impl Iterator<Item = &Step> {
        self.sections
            .iter()
            .flat_map(|s| s.blocks.iter())
            .filter_map(|b| match b {
                Block::Step { step } => Some(step),
                _ => None,
            })
    }
}
