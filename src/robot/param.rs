//! Model parameters: a number (with its decimal text), a symbol, or a rational multiple of π.

use std::collections::BTreeMap;
use std::fmt;

/// One parameter of a robot model, as written in the robot file.
///
/// The symbolic side turns a [`Param::Number`] into an exact rational from its decimal
/// `text`, a [`Param::Symbol`] into a symbol and a [`Param::Pi`] into an exact multiple of π;
/// the numeric side resolves all three to `f64` (see [`Param::resolve`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    /// A number, with the decimal text it was written as (e.g. `"0.4"`, `"-2"`).
    Number { value: f64, text: String },
    /// A symbol such as `m2`, optionally negated (`-d_c1`).
    Symbol { name: String, negated: bool },
    /// The exact constant `num/den · π` (`pi/2` is `{ num: 1, den: 2 }`), `den > 0`.
    Pi { num: i64, den: i64 },
}

impl Param {
    /// The number `value`, with its shortest round-trip decimal text.
    pub fn number(value: f64) -> Param {
        Param::Number {
            value,
            text: format!("{value}"),
        }
    }

    /// Zero.
    pub fn zero() -> Param {
        Param::Number {
            value: 0.0,
            text: "0".into(),
        }
    }

    /// The symbol `name` (not negated).
    pub fn symbol(name: &str) -> Param {
        Param::Symbol {
            name: name.into(),
            negated: false,
        }
    }

    /// Parses the text form used in robot files: a decimal number, `pi`, `-pi/2`, `3*pi/4`,
    /// a symbol name (`m2`, `I_c2zz`) or a negated symbol (`-d_c1`).
    pub fn parse(text: &str) -> Result<Param, String> {
        let t = text.trim();
        if t.is_empty() {
            return Err("empty parameter".into());
        }
        if let Some(p) = parse_pi(t) {
            return Ok(p);
        }
        if looks_numeric(t) {
            if t.len() > MAX_NUMBER_CHARS {
                return Err(format!(
                    "a number of {} characters, more than the {MAX_NUMBER_CHARS} a robot parameter may have (17 significant digits are all an f64 holds)",
                    t.len()
                ));
            }
            return match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Param::Number {
                    value: v,
                    text: t.to_string(),
                }),
                Ok(_) => Err(format!("`{t}` is not a finite number")),
                Err(_) => Err(format!("`{t}` is not a number")),
            };
        }
        let (negated, name) = match t.strip_prefix('-') {
            Some(rest) => (true, rest.trim()),
            None => (false, t),
        };
        if is_identifier(name) && name != "pi" {
            return Ok(Param::Symbol {
                name: name.to_string(),
                negated,
            });
        }
        Err(format!(
            "`{t}` is not a number, a symbol name or a constant like `pi/2`"
        ))
    }

    /// The symbol this parameter refers to, if any.
    pub fn symbol_name(&self) -> Option<&str> {
        match self {
            Param::Symbol { name, .. } => Some(name),
            _ => None,
        }
    }

    /// The value, looking symbols up in `values`; `None` for a symbol without a value.
    pub fn resolve(&self, values: &BTreeMap<String, f64>) -> Option<f64> {
        match self {
            Param::Number { value, .. } => Some(*value),
            Param::Pi { num, den } => Some(*num as f64 * std::f64::consts::PI / *den as f64),
            Param::Symbol { name, negated } => {
                values.get(name).map(|v| if *negated { -v } else { *v })
            }
        }
    }

    /// The value if it needs no symbol table.
    pub fn constant(&self) -> Option<f64> {
        self.resolve(&BTreeMap::new())
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Param::Number { text, .. } => write!(f, "{text}"),
            Param::Symbol { name, negated } => {
                write!(f, "{}{name}", if *negated { "-" } else { "" })
            }
            Param::Pi { num, den } => {
                let sign = if *num < 0 { "-" } else { "" };
                let k = num.unsigned_abs();
                match (k, *den) {
                    (0, _) => write!(f, "0"),
                    (1, 1) => write!(f, "{sign}pi"),
                    (1, d) => write!(f, "{sign}pi/{d}"),
                    (k, 1) => write!(f, "{sign}{k}*pi"),
                    (k, d) => write!(f, "{sign}{k}*pi/{d}"),
                }
            }
        }
    }
}

/// Longest decimal text of a number in a robot file: room for 17 significant digits,
/// a sign, a point, leading zeros and an exponent. Every number becomes an exact
/// rational in the derivation, so a 5 000-digit decimal would make it crawl.
pub const MAX_NUMBER_CHARS: usize = 64;

fn looks_numeric(t: &str) -> bool {
    let body = t.strip_prefix(['-', '+']).unwrap_or(t);
    body.starts_with(|c: char| c.is_ascii_digit() || c == '.')
        || body.eq_ignore_ascii_case("nan")
        || body.eq_ignore_ascii_case("inf")
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 { a.abs() } else { gcd(b, a % b) }
}

/// `[-][K*]pi[/D]` with integers K, D > 0.
fn parse_pi(t: &str) -> Option<Param> {
    let compact: String = t.chars().filter(|c| !c.is_whitespace()).collect();
    let (neg, rest) = match compact.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, compact.as_str()),
    };
    let (numer, den) = match rest.split_once('/') {
        Some((n, d)) => (n, d.parse::<i64>().ok().filter(|d| *d > 0)?),
        None => (rest, 1),
    };
    let k = if numer == "pi" {
        1
    } else {
        numer.strip_suffix("*pi")?.parse::<i64>().ok()?
    };
    let num = if neg { -k } else { k };
    let g = gcd(num, den).max(1);
    Some(Param::Pi {
        num: num / g,
        den: den / g,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_all_forms() {
        assert_eq!(Param::parse("-pi/2"), Ok(Param::Pi { num: -1, den: 2 }));
        assert_eq!(Param::parse("2*pi/4"), Ok(Param::Pi { num: 1, den: 2 }));
        assert_eq!(Param::parse("pi"), Ok(Param::Pi { num: 1, den: 1 }));
        assert_eq!(
            Param::parse("-d_c1"),
            Ok(Param::Symbol {
                name: "d_c1".into(),
                negated: true
            })
        );
        assert_eq!(
            Param::parse("0.40"),
            Ok(Param::Number {
                value: 0.4,
                text: "0.40".into()
            })
        );
        assert!(Param::parse("nan").is_err());
        assert!(Param::parse("m 2").is_err());
        assert!(Param::parse("2x").is_err());
        assert_eq!(Param::parse("-pi/2").unwrap().to_string(), "-pi/2");
    }
}
