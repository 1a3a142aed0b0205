//! Randomized exercise sheets for instructors: seeded variants of the course notes'
//! exercises, with verified solution keys, answer checking ([`grade`]) and a Moodle
//! export ([`render::moodle_xml`]).
//!
//! A sheet is plain data ([`Sheet`]: exercises made of [`Block`]s and answer slots
//! [`KeySlot`]); [`render`] only lays it out. Every variant is drawn from one
//! `ChaCha8Rng` seeded with the sheet's seed, so a seed always gives the same files.
//! Degenerate variants (a constant M when the exercise asks about coupling, a zero c
//! when it asks for Christoffel symbols, a duplicate of an earlier exercise) are redrawn
//! with the same generator, a bounded number of times. Every key entry is re-verified
//! before it is written ([`verify`]): symbolic answers against the numeric algorithms
//! (CRBA, the Newton–Euler gravity pass, Christoffel symbols, the Coriolis vector) at
//! random points, rigid-body answers against exact Gauss quadrature of the defining
//! integrals. A failed verification is an error, never a sheet.

pub mod expected;
mod generate;
pub mod grade;
pub mod kinds;
pub mod practice;
pub mod render;
mod robot;
pub mod verify;

use serde::{Deserialize, Serialize};

pub use expected::{AnswerKind, Entry, Expected, NumericAnswer};
pub use generate::generate;
pub use grade::{GradeError, Report, SlotResult, grade};
pub use kinds::ExerciseKind;

/// Identifier of the key format written to `key.json`.
pub const KEY_FORMAT: &str = "dynbook-exercise-key/1";

/// Relative tolerance of the numeric comparison of symbolic answers: the grader evaluates
/// answer and key at random points and accepts a difference below this fraction of
/// `1 + Σ|terms|` of the key. Exact answers differ by rounding only (≈1e-14); 1e-6 also
/// accepts coefficients written as decimals rounded to 7 significant digits, and still
/// rejects any changed coefficient, sign or joint index (a change of at least ~1 %).
pub const SYMBOLIC_TOL: f64 = 1e-6;

/// Relative tolerance of numeric answers (0.1 %), also of matrices of numbers: students
/// evaluate by hand or with a calculator, so four significant digits are asked for
/// (rounding to 4 digits errs by at most 0.05 %; to 3 digits, by up to 0.5 %).
pub const NUMBER_REL_TOL: f64 = 1e-3;

/// The kinds of exercises: the registry of the built-in kinds. What a kind is (its id,
/// title, and how a variant is drawn and verified) lives in its own file under
/// `kinds/`, behind [`ExerciseKind`]; [`Kind::definition`] is the one place that maps a
/// variant to it. Serialized (in `key.json`) as its id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    PrimitiveInertia,
    Steiner,
    Koenig,
    InertiaMatrix,
    Christoffel,
    Gravity,
    Factorization,
    Structure,
    NumericInstance,
    Parametrization,
    /// The worked example of the "add an exercise kind" recipe (unit tests only).
    #[cfg(test)]
    Demo,
}

impl Kind {
    /// All kinds, in the order of the course notes.
    pub const ALL: [Kind; 10] = [
        Kind::PrimitiveInertia,
        Kind::Steiner,
        Kind::Koenig,
        Kind::InertiaMatrix,
        Kind::Christoffel,
        Kind::Gravity,
        Kind::Factorization,
        Kind::Structure,
        Kind::NumericInstance,
        Kind::Parametrization,
    ];

    /// The kinds a sheet without `--kinds` cycles through: every kind but
    /// `parametrization`, which is asked for by name (so the default sheets of a seed,
    /// and their snapshots, are those of the nine kinds before it).
    pub const DEFAULT: [Kind; 9] = [
        Kind::PrimitiveInertia,
        Kind::Steiner,
        Kind::Koenig,
        Kind::InertiaMatrix,
        Kind::Christoffel,
        Kind::Gravity,
        Kind::Factorization,
        Kind::Structure,
        Kind::NumericInstance,
    ];

    /// The definition of the kind (exhaustive: a new variant does not compile until its
    /// file is registered here).
    pub fn definition(self) -> &'static dyn ExerciseKind {
        match self {
            Kind::PrimitiveInertia => &kinds::primitive_inertia::PrimitiveInertia,
            Kind::Steiner => &kinds::steiner::Steiner,
            Kind::Koenig => &kinds::koenig::Koenig,
            Kind::InertiaMatrix => &kinds::inertia_matrix::InertiaMatrix,
            Kind::Christoffel => &kinds::christoffel::Christoffel,
            Kind::Gravity => &kinds::gravity::Gravity,
            Kind::Factorization => &kinds::factorization::Factorization,
            Kind::Structure => &kinds::structure::Structure,
            Kind::NumericInstance => &kinds::numeric_instance::NumericInstance,
            Kind::Parametrization => &kinds::parametrization::Parametrization,
            #[cfg(test)]
            Kind::Demo => &kinds::demo::Demo,
        }
    }

    /// The id used on the command line and in `key.json`.
    pub fn id(self) -> &'static str {
        self.definition().id()
    }

    /// One line describing the kind.
    pub fn description(self) -> &'static str {
        self.definition().description()
    }

    /// The kind with id `id`.
    pub fn from_id(id: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.id() == id)
    }
}

impl Serialize for Kind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.id())
    }
}

impl<'de> Deserialize<'de> for Kind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let id = String::deserialize(d)?;
        Kind::from_id(&id).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown exercise kind '{id}' (known: {})",
                Kind::ALL.map(Kind::id).join(", ")
            ))
        })
    }
}

/// Errors of the exercise generator.
#[derive(Debug, thiserror::Error)]
pub enum ExerciseError {
    // The fields of a sheet are named as in the library (`kinds`, `count`); the CLI
    // shows them as its flags ([`ExerciseError::flagged`]).
    #[error("kinds: unknown kind '{kind}' (known: {known})")]
    UnknownKind { kind: String, known: String },
    #[error("count: {count}: the count must be between 1 and {max}")]
    Count { count: usize, max: usize },
    #[error(
        "exercise {exercise} ({kind}): no non-degenerate variant found in {tries} draws: {reason}"
    )]
    Degenerate {
        exercise: String,
        kind: &'static str,
        tries: usize,
        reason: String,
    },
    #[error("exercise {exercise} ({kind}): key verification failed: {slot}: {detail}")]
    Verification {
        exercise: String,
        kind: &'static str,
        slot: String,
        detail: String,
    },
    #[error("exercise {exercise}: derivation failed: {source}")]
    Derive {
        exercise: String,
        #[source]
        source: crate::lagrange::DeriveError,
    },
    /// A key entry that cannot be written out as it is (a formula that does not parse
    /// back or evaluate, a number that is not finite): the key is refused, never
    /// written with a default in its place.
    #[error("answer key, slot {slot}: {detail}")]
    Key { slot: String, detail: String },
    #[error(transparent)]
    Render(#[from] crate::page::RenderError),
}

impl ExerciseError {
    /// The message with the field it names written as the command-line flag
    /// (`--kinds: unknown kind ...`); other errors as they are.
    pub fn flagged(&self) -> String {
        match self {
            ExerciseError::UnknownKind { .. } | ExerciseError::Count { .. } => {
                format!("--{self}")
            }
            other => other.to_string(),
        }
    }
}

/// A piece of an exercise text. Inline math is written `$...$` in the prose (valid in
/// Markdown and, after [`crate::page::Prose::to_tex`], in LaTeX).
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A paragraph of prose with inline math.
    Text(String),
    /// A displayed equation (LaTeX, without delimiters).
    Math(String),
    /// A table: header cells and rows, each cell prose with inline math.
    Table(Vec<String>, Vec<Vec<String>>),
}

/// One answer slot of the key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KeySlot {
    /// Stable id, e.g. `e3-M` (a TOML bare key).
    pub id: String,
    /// Kind of the exercise it belongs to (its id in `key.json`).
    pub kind: Kind,
    /// What is asked, in plain text.
    pub prompt: String,
    #[serde(flatten)]
    pub expected: Expected,
    /// Relative tolerance of the numeric comparison for symbolic slots
    /// ([`SYMBOLIC_TOL`]), absolute tolerance for numbers, 0 for choices.
    pub tolerance: f64,
    /// Parameters (symbols other than q, q̇) an answer may use.
    pub symbols: Vec<String>,
    /// Number of joints of the robot (0 for rigid-body exercises).
    pub dof: usize,
}

/// The key of a sheet (`key.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Key {
    pub format: String,
    pub seed: u64,
    pub slots: Vec<KeySlot>,
}

/// What an exercise is about.
#[derive(Debug, Clone, PartialEq)]
pub enum Subject {
    /// A rigid body (the rigid-body kinds).
    Body(crate::rigid_body::Body),
    /// A robot (its `[values]` are the sheet's values).
    Robot(crate::robot::Model),
    /// A robot evaluated at the configuration `q` and velocity `qd` of the statement.
    NumericInstance {
        robot: crate::robot::Model,
        q: Vec<f64>,
        qd: Vec<f64>,
    },
}

impl Subject {
    /// The robot of a robot exercise.
    pub fn robot(&self) -> Option<&crate::robot::Model> {
        match self {
            Subject::Body(_) => None,
            Subject::Robot(robot) | Subject::NumericInstance { robot, .. } => Some(robot),
        }
    }

    /// The body of a rigid-body exercise.
    pub fn body(&self) -> Option<&crate::rigid_body::Body> {
        match self {
            Subject::Body(body) => Some(body),
            Subject::Robot(_) | Subject::NumericInstance { .. } => None,
        }
    }
}

/// One exercise: statement, worked solution and answer slots.
#[derive(Debug, Clone, PartialEq)]
pub struct Exercise {
    /// `e1`, `e2`, ...
    pub id: String,
    pub kind: Kind,
    pub title: String,
    pub statement: Vec<Block>,
    pub solution: Vec<Block>,
    pub slots: Vec<KeySlot>,
    pub subject: Subject,
    /// The checks the key passed before the exercise was accepted, each with the id of
    /// the slot it covers (shown on the solutions, never on the students' sheet).
    pub checks: Vec<(String, crate::page::Check)>,
}

/// A generated, verified sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    pub seed: u64,
    pub exercises: Vec<Exercise>,
}

impl Sheet {
    /// The answer key of every slot, in sheet order.
    pub fn key(&self) -> Key {
        Key {
            format: KEY_FORMAT.to_owned(),
            seed: self.seed,
            slots: self
                .exercises
                .iter()
                .flat_map(|e| e.slots.iter().cloned())
                .collect(),
        }
    }
}

/// Parses a comma-separated list of kind ids.
pub fn parse_kinds(list: &str) -> Result<Vec<Kind>, ExerciseError> {
    list.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            Kind::from_id(s).ok_or_else(|| ExerciseError::UnknownKind {
                kind: s.to_owned(),
                known: Kind::ALL.map(Kind::id).join(", "),
            })
        })
        .collect()
}
