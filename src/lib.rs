#![forbid(unsafe_code)]
//! dynbook: the Lagrangian dynamic model of robots as a verified teaching workbook.
//!
//! The library is organised the way the course notes are: rigid bodies first
//! ([`rigid_body`]), then exact symbolic algebra ([`symbolic`]), robot models
//! ([`robot`]) and their numeric dynamics ([`dynamics`]), and finally the
//! generators that turn verified derivations into pages ([`derivation`],
//! [`homework`], [`book`]).

pub mod book;
pub mod derivation;
pub mod derive;
pub mod dynamics;
pub mod exercise;
pub mod fsutil;
pub mod homework;
pub mod render;
pub mod rigid_body;
pub mod robot;
pub mod scalar;
pub mod sim;
pub mod symbolic;
