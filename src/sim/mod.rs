//! Direct and inverse dynamics over time (course notes, "Direct dynamics" and "Inverse
//! dynamics"): numerical integration of `M(q) q̈ + c(q, q̇) + g(q) = u + f_nc(q, q̇)` with a
//! simulation step `T_s ≤ T_c`, the analytic inverse dynamics `u_d = M q̈_d + c + g − f_nc`
//! along a smooth desired motion, and the iterative learning of the nominal torques
//! `u_k(t) → u_d(t)` by repeated trials.
//!
//! * [`Plant`]: what a robot model must offer to be simulated (forward and inverse
//!   dynamics, energies, gravity, non-conservative forces such as viscous friction);
//!   [`RobotPlant`] adapts a [`NumericModel`](crate::dynamics::NumericModel);
//!   [`analytic`] holds two closed-form plants from the course notes (the actuated
//!   pendulum and the planar RR arm).
//! * [`simulate`] with [`Integrator::Rk4`] or [`Integrator::SemiImplicitEuler`] under a
//!   [`Torque`] law, giving a [`Trajectory`] with the energies `T`, `U`, `E = T + U`.
//! * [`Desired`] motions (quintic rest-to-rest, sine), [`inverse_dynamics`] along them.
//! * [`learn`]: iterative learning control with a PD-type update
//!   `u_{k+1} = u_k + K_P e_k + K_D ė_k`.
//! * [`parse_numbers`]: the one parser of comma-separated number lists (CLI and book).
//! * [`TimeSeries`]: sampled signals with linear interpolation and deterministic CSV.
//! * [`plot`]: deterministic SVG line charts (plotters).

pub mod analytic;
pub mod defaults;
mod desired;
mod error;
pub mod figures;
mod integrate;
mod inverse;
mod learning;
mod parse;
mod plant;
pub mod plot;
mod robot_plant;
mod series;

pub use desired::Desired;
pub use error::SimError;
pub use integrate::{Integrator, SimOptions, Stepper, Torque, Trajectory, simulate, step_count};
pub use inverse::{TrackingError, inverse_dynamics, tracking_error};
pub use learning::{LearningOptions, LearningReport, MAX_TRIALS, Trial, learn};
pub use parse::{NumberListError, parse_numbers};
pub use plant::{Energy, Plant};
pub use robot_plant::RobotPlant;
pub use series::{TimeSeries, format_number};
