//! Helpers shared by the feature modules of `tests/suite/`.

pub mod decimalize;
pub mod derive_strategies;
pub mod latex;
pub mod proptest_config;
pub mod relayout;
pub mod rigid_strategies;
pub mod robot_strategies;
pub mod symbolic_strategies;
pub mod terminal;
pub mod workbook;
