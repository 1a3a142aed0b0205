//! The integration tests, one binary: each feature file below is a module (linking the
//! library and its dependencies once instead of once per file). Shared helpers live in
//! `tests/common/`.

#[path = "../common/mod.rs"]
mod common;

mod book;
mod book_paths;
mod class_grading;
mod cli;
mod cli_derive;
mod cli_exercise;
mod cli_robot;
mod cli_sim;
mod course;
mod display_memo;
mod documented_examples;
mod draw;
mod dynamics_identities;
mod eval_batch;
mod exact_overflow;
mod exercise_physics;
mod exercises;
mod export;
mod fuzz;
mod homework;
mod joint_transforms;
mod lagrange;
mod limits;
mod mutants_dynamics;
mod output_hygiene;
mod output_paths;
mod page_escaping;
mod page_snapshots;
mod practice;
mod properties_measures;
mod recipes;
mod recursive_coriolis;
mod regressor;
mod reliability;
mod rigid_body;
mod robot_model;
mod simulation;
mod symbolic;
mod urdf_inputs;
