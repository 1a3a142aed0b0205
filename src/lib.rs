#![forbid(unsafe_code)]
//! dynbook: the Lagrangian dynamic model of robots as a verified teaching workbook.
//!
//! The modules are listed in pipeline order, the order of the course notes:
//!
//! 1. [`rigid_body`] — body inertia, the Euler matrix, Steiner and König;
//! 2. [`robot`] — the fixed model of a serial chain (robot files, URDF import);
//! 3. [`dynamics`] — numeric algorithms on a model (CRBA, RNEA, Christoffel symbols,
//!    gravity), and [`symbolic`] — exact trigonometric polynomials;
//! 4. [`lagrange`] — the exact Lagrangian model of a robot and its verification
//!    (data only, no layout); [`export`] prints it as verified C, Python, Rust or
//!    MATLAB/Octave code;
//! 5. [`page`] — the typed document model, its checks and its Markdown/LaTeX layout;
//! 6. the producers of pages: [`robot_page`], [`homework`], [`exercise`], and the
//!    workbook [`book`]; [`sim`] adds simulation figures;
//! 7. the command line (the `dynbook` binary, `src/cli/`).
//!
//! [`scalar`], [`number`] and [`fsutil`] are small shared utilities.

pub mod rigid_body;

pub mod robot;

pub mod dynamics;
pub mod symbolic;

pub mod export;
pub mod lagrange;
pub mod regressor;

pub mod page;

pub mod book;
pub mod draw;
pub mod exercise;
pub mod homework;
pub mod robot_page;
pub mod sim;

pub mod fsutil;
pub mod number;
pub mod scalar;
