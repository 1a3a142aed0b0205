//! Structural facts (course notes Q1–Q5).
