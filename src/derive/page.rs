//! The derivation as a page (plain data for the templates).

use super::Derived;
use crate::derivation::Derivation;
use crate::robot::Model;

/// Lays out a derived model as a [`Derivation`].
pub fn derivation(_model: &Model, _d: &Derived) -> Derivation {
    todo!()
}
