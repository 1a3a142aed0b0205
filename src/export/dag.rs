//! A small expression DAG with hash-consing: every node is built once, so a value
//! that several outputs (or several functions) need is one node, computed once.

use std::collections::BTreeMap;

use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive};

/// Index of a node; a node only refers to nodes with smaller ids.
pub type NodeId = usize;

/// An input of the generated functions (0-based joint or parameter index).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Input {
    /// Joint position q_(i+1).
    Q(usize),
    /// Joint velocity q̇_(i+1).
    Qd(usize),
    /// Joint acceleration q̈_(i+1).
    Qdd(usize),
    /// Generalized force u_(i+1) (the argument of forward dynamics).
    Tau(usize),
    /// The k-th parameter of `--params`.
    Param(usize),
}

/// One node. Constants are stored by their bits so that nodes can be keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Node {
    Input(Input),
    Const(u64),
    Add(NodeId, NodeId),
    Sub(NodeId, NodeId),
    Mul(NodeId, NodeId),
    Div(NodeId, NodeId),
    Neg(NodeId),
    Sqrt(NodeId),
    Cos(NodeId),
    Sin(NodeId),
}

impl Node {
    /// The operands of the node.
    pub fn args(&self) -> Vec<NodeId> {
        match *self {
            Node::Input(_) | Node::Const(_) => vec![],
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
            Node::Neg(a) | Node::Sqrt(a) | Node::Cos(a) | Node::Sin(a) => vec![a],
        }
    }
}

/// Operation counts of a set of nodes (inputs and constants are free).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct OpCount {
    /// Additions, subtractions and negations.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions and square roots (forward dynamics only).
    pub div_sqrt: usize,
    /// Cosines and sines.
    pub trig: usize,
}

impl OpCount {
    /// All operations.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div_sqrt + self.trig
    }
}

/// A hash-consed expression DAG.
#[derive(Debug, Clone, Default)]
pub struct Dag {
    nodes: Vec<Node>,
    index: BTreeMap<Node, NodeId>,
}

impl Dag {
    pub fn new() -> Dag {
        Dag::default()
    }

    /// The nodes, in an order where operands come first.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The node `id`.
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id]
    }

    /// The value of a constant node.
    pub fn constant(&self, id: NodeId) -> Option<f64> {
        match self.nodes[id] {
            Node::Const(b) => Some(f64::from_bits(b)),
            _ => None,
        }
    }

    fn intern(&mut self, n: Node) -> NodeId {
        if let Some(&id) = self.index.get(&n) {
            return id;
        }
        let id = self.nodes.len();
        self.nodes.push(n);
        self.index.insert(n, id);
        id
    }

    pub fn input(&mut self, i: Input) -> NodeId {
        self.intern(Node::Input(i))
    }

    /// A constant (−0 is stored as 0).
    pub fn konst(&mut self, x: f64) -> NodeId {
        let x = if x == 0.0 { 0.0 } else { x };
        self.intern(Node::Const(x.to_bits()))
    }

    fn is_const(&self, a: NodeId, x: f64) -> bool {
        self.constant(a) == Some(x)
    }

    fn neg_of(&self, a: NodeId) -> Option<NodeId> {
        match self.nodes[a] {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }

    /// `a + b`, with `a + (−x)` written `a − x`.
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if self.is_const(a, 0.0) {
            return b;
        }
        if self.is_const(b, 0.0) {
            return a;
        }
        match (self.neg_of(a), self.neg_of(b)) {
            (Some(x), Some(y)) => {
                let s = self.add(x, y);
                self.neg(s)
            }
            (None, Some(y)) => self.sub(a, y),
            (Some(x), None) => self.sub(b, x),
            (None, None) => {
                let (a, b) = if a <= b { (a, b) } else { (b, a) };
                self.intern(Node::Add(a, b))
            }
        }
    }

    /// `a − b`.
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if self.is_const(b, 0.0) {
            return a;
        }
        if self.is_const(a, 0.0) {
            return self.neg(b);
        }
        if let Some(y) = self.neg_of(b) {
            return self.add(a, y);
        }
        self.intern(Node::Sub(a, b))
    }

    /// `−a` (constants are folded, `−(−x)` is `x`).
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.constant(a) {
            return self.konst(-x);
        }
        if let Some(x) = self.neg_of(a) {
            return x;
        }
        self.intern(Node::Neg(a))
    }

    /// `a · b`, with signs pulled out (`(−x) · y = −(x · y)`, a negative constant
    /// `−k · y = −(k · y)`), so that sums subtract instead of negating.
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if self.is_const(a, 1.0) {
            return b;
        }
        if self.is_const(b, 1.0) {
            return a;
        }
        if self.is_const(a, 0.0) || self.is_const(b, 0.0) {
            return self.konst(0.0);
        }
        if let (Some(x), Some(y)) = (self.constant(a), self.constant(b)) {
            return self.konst(x * y);
        }
        for (p, q) in [(a, b), (b, a)] {
            if let Some(x) = self.neg_of(p) {
                let m = self.mul(x, q);
                return self.neg(m);
            }
            if let Some(x) = self.constant(p)
                && x < 0.0
            {
                let k = self.konst(-x);
                let m = self.mul(k, q);
                return self.neg(m);
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.intern(Node::Div(a, b))
    }

    pub fn sqrt(&mut self, a: NodeId) -> NodeId {
        self.intern(Node::Sqrt(a))
    }

    pub fn cos(&mut self, a: NodeId) -> NodeId {
        self.intern(Node::Cos(a))
    }

    pub fn sin(&mut self, a: NodeId) -> NodeId {
        self.intern(Node::Sin(a))
    }

    /// Every node that `outputs` depend on (themselves included), in increasing id
    /// order, which is an order of evaluation.
    pub fn closure(&self, outputs: &[NodeId]) -> Vec<NodeId> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = outputs.to_vec();
        while let Some(id) = stack.pop() {
            if seen[id] {
                continue;
            }
            seen[id] = true;
            stack.extend(self.nodes[id].args());
        }
        (0..self.nodes.len()).filter(|&i| seen[i]).collect()
    }

    /// The operations needed to compute `outputs`, each shared node once.
    pub fn count(&self, outputs: &[NodeId]) -> OpCount {
        let mut c = OpCount::default();
        for id in self.closure(outputs) {
            match self.nodes[id] {
                Node::Input(_) | Node::Const(_) => {}
                Node::Add(..) | Node::Sub(..) | Node::Neg(_) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) | Node::Sqrt(_) => c.div_sqrt += 1,
                Node::Cos(_) | Node::Sin(_) => c.trig += 1,
            }
        }
        c
    }

    /// The value of every node, with the inputs read by `input` (evaluated in f64, in
    /// the order and with the operations the generated code uses).
    pub fn eval(&self, input: &dyn Fn(Input) -> f64) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let x = match *n {
                Node::Input(i) => input(i),
                Node::Const(b) => f64::from_bits(b),
                Node::Add(a, b) => v[a] + v[b],
                Node::Sub(a, b) => v[a] - v[b],
                Node::Mul(a, b) => v[a] * v[b],
                Node::Div(a, b) => v[a] / v[b],
                Node::Neg(a) => -v[a],
                Node::Sqrt(a) => v[a].sqrt(),
                Node::Cos(a) => v[a].cos(),
                Node::Sin(a) => v[a].sin(),
            };
            v.push(x);
        }
        v
    }

    /// Σ of the nodes (the constant 0 for the empty sum).
    pub fn sum(&mut self, items: &[NodeId]) -> NodeId {
        let mut acc = self.konst(0.0);
        for &x in items {
            acc = self.add(acc, x);
        }
        acc
    }
}

/// A polynomial in DAG nodes: terms (sorted factors `(node, exponent)`, coefficient),
/// sorted by monomial.
pub type Poly = Vec<(Vec<(NodeId, u32)>, BigRational)>;

/// Builds polynomials as DAG nodes by greedy multivariate Horner factoring: the node
/// that occurs in the most terms (those in `first` before any other) is factored out,
/// `P = x · P₁ + P₀`, and both parts are built the same way. Equal sub-polynomials
/// become the same node (a memo, plus the DAG's hash-consing), across all outputs.
pub struct Horner<'a> {
    pub dag: &'a mut Dag,
    /// Nodes factored out first when present (velocities, accelerations), so that
    /// `c` comes out as `Σ_i q̇_i Σ_j q̇_j P_ij(q)`.
    pub first: &'a [NodeId],
    memo: BTreeMap<Poly, NodeId>,
}

impl<'a> Horner<'a> {
    pub fn new(dag: &'a mut Dag, first: &'a [NodeId]) -> Horner<'a> {
        Horner {
            dag,
            first,
            memo: BTreeMap::new(),
        }
    }

    /// The node of the exact coefficient `c` (rounded to the nearest f64).
    fn coeff(&mut self, c: &BigRational) -> NodeId {
        let x = c.to_f64().unwrap_or(f64::NAN);
        self.dag.konst(x)
    }

    /// `c · Π x^e` as nodes: the factors multiplied in sorted order (shared prefixes
    /// are shared nodes), the coefficient last.
    fn term(&mut self, factors: &[(NodeId, u32)], c: &BigRational) -> NodeId {
        let mut acc = self.dag.konst(1.0);
        for &(x, e) in factors {
            for _ in 0..e {
                acc = self.dag.mul(acc, x);
            }
        }
        if c.is_one() {
            return acc;
        }
        if (-c).is_one() {
            return self.dag.neg(acc);
        }
        let k = self.coeff(&c.abs());
        let m = self.dag.mul(k, acc);
        if c.is_negative() { self.dag.neg(m) } else { m }
    }

    /// The node of the polynomial `p`.
    pub fn build(&mut self, p: &Poly) -> NodeId {
        if p.is_empty() {
            return self.dag.konst(0.0);
        }
        if let Some(&id) = self.memo.get(p) {
            return id;
        }
        let id = self.build_new(p);
        self.memo.insert(p.clone(), id);
        id
    }

    fn build_new(&mut self, p: &Poly) -> NodeId {
        if p.len() == 1 {
            return self.term(&p[0].0, &p[0].1);
        }
        let mut count: BTreeMap<NodeId, usize> = BTreeMap::new();
        for (m, _) in p {
            for &(x, _) in m {
                *count.entry(x).or_default() += 1;
            }
        }
        let pick = self
            .first
            .iter()
            .copied()
            .filter(|x| count.get(x).is_some_and(|&c| c >= 2))
            .max_by_key(|x| (count[x], std::cmp::Reverse(*x)))
            .or_else(|| {
                count
                    .iter()
                    .filter(|&(_, &c)| c >= 2)
                    .max_by_key(|&(x, &c)| (c, std::cmp::Reverse(*x)))
                    .map(|(&x, _)| x)
            });
        let Some(x) = pick else {
            // No node is shared by two terms: a sum, with terms of equal |coefficient|
            // grouped, k · (±a ± b ...), so that k is multiplied once.
            let mut groups: BTreeMap<BigRational, Vec<NodeId>> = BTreeMap::new();
            for (m, c) in p {
                let k = c.abs();
                let unit = if c.is_negative() {
                    -BigRational::one()
                } else {
                    BigRational::one()
                };
                let t = self.term(m, &unit);
                groups.entry(k).or_default().push(t);
            }
            let mut items = Vec::with_capacity(groups.len());
            for (k, terms) in groups {
                let s = self.dag.sum(&terms);
                let one = BigRational::one();
                items.push(if k == one {
                    s
                } else {
                    let kn = self.coeff(&k);
                    self.dag.mul(kn, s)
                });
            }
            return self.dag.sum(&items);
        };
        let (mut with, mut without): (Poly, Poly) = (Vec::new(), Vec::new());
        for (m, c) in p {
            match m.iter().position(|&(y, _)| y == x) {
                Some(k) => {
                    let mut m = m.clone();
                    if m[k].1 == 1 {
                        m.remove(k);
                    } else {
                        m[k].1 -= 1;
                    }
                    with.push((m, c.clone()));
                }
                None => without.push((m.clone(), c.clone())),
            }
        }
        with.sort();
        let inner = self.build(&with);
        let prod = self.dag.mul(x, inner);
        if without.is_empty() {
            return prod;
        }
        let rest = self.build(&without);
        self.dag.add(prod, rest)
    }
}
