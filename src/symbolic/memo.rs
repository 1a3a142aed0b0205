//! A map keyed by exact values that hashes each value once.
//!
//! [`Expr`]'s `Hash` is basis-independent and so costs about one evaluation of the value
//! per call (see its implementation). A `HashMap<Expr, V>` hashes a key on every lookup,
//! on every insertion and again for every key each time the table grows. [`ExprMap`]
//! takes the hash from the caller ([`ExprMap::hash_of`], computed once per value) and
//! keys its buckets by it; within a bucket values are told apart by `==`, the exact
//! equality, so a hit always belongs to an equal value.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};

use super::Expr;

/// Values of type `V` by exact value (see the [module documentation](self)).
#[derive(Debug)]
pub struct ExprMap<V> {
    buckets: HashMap<u64, Vec<(Expr, V)>>,
    len: usize,
}

impl<V> Default for ExprMap<V> {
    fn default() -> Self {
        ExprMap {
            buckets: HashMap::new(),
            len: 0,
        }
    }
}

impl<V> ExprMap<V> {
    /// An empty map.
    pub fn new() -> Self {
        Self::default()
    }

    /// The hash of `e` used as its key: the same for equal values (in any angle
    /// basis), fixed for a run (a fixed-key hasher).
    pub fn hash_of(e: &Expr) -> u64 {
        let mut h = std::hash::DefaultHasher::new();
        e.hash(&mut h);
        h.finish()
    }

    /// The value stored for a value equal to `e`, whose [`ExprMap::hash_of`] is `hash`.
    pub fn get(&self, hash: u64, e: &Expr) -> Option<&V> {
        self.buckets
            .get(&hash)?
            .iter()
            .find(|(k, _)| k == e)
            .map(|(_, v)| v)
    }

    /// Stores `v` for `e` (hash `hash`), replacing the value of an equal key.
    pub fn insert(&mut self, hash: u64, e: Expr, v: V) {
        let bucket = self.buckets.entry(hash).or_default();
        match bucket.iter_mut().find(|(k, _)| *k == e) {
            Some(slot) => slot.1 = v,
            None => {
                bucket.push((e, v));
                self.len += 1;
            }
        }
    }

    /// The number of values stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
