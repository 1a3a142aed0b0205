//! Default values of the simulation and learning fields, shared by the CLI flags
//! (`dynbook simulate`, `inverse`, `learn`) and the book directives, so the two cannot
//! drift apart. Validation lives with the constructors ([`step_count`](super::step_count),
//! [`Desired`](super::Desired), [`LearningOptions::new`](super::LearningOptions::new)).

/// Requested integration step T_s, s (field `dt`).
pub const DT: f64 = 1e-3;
/// Simulated time of a direct-dynamics run, s (field `t` of `simulate`).
pub const SIMULATE_DURATION: f64 = 5.0;
/// Length of a desired motion, s (field `t` of `inverse` and `learn`).
pub const MOTION_DURATION: f64 = 2.0;
/// Amplitude of each joint of the sine motion, rad or m (field `amplitude`).
pub const SINE_AMPLITUDE: f64 = 0.5;
/// Frequency of the sine motion, Hz (field `frequency`).
pub const SINE_FREQUENCY: f64 = 0.5;
/// Number of learning trials K (field `trials`).
pub const TRIALS: usize = 10;
/// Learning gains KP,KD (field `gains`), as written on the command line.
pub const LEARNING_GAINS: &str = "100,20";
/// Sampling time T_c of the learning, s (field `tc`).
pub const SAMPLE_TIME: f64 = 1e-2;
