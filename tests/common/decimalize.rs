//! Old snapshots print every coefficient as a fraction; since issue 11 a coefficient
//! with a factor 5 in its reduced denominator (one that came from the robot file's
//! decimals) prints as a decimal. `decimalize` applies that rule to an old snapshot,
//! independently of the code under test (u128 arithmetic on the digits), so that the
//! snapshot tests still compare every other byte. `new_velocity_labels` renames the old
//! labels of the velocity terms the same way.

fn gcd(a: u128, b: u128) -> u128 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// `n/d` as a terminating decimal when the reduced denominator is `2^a 5^b`, `b ≥ 1`.
fn as_decimal(n: u128, d: u128) -> Option<String> {
    let g = gcd(n, d);
    let (n, d) = (n / g, d / g);
    let (mut rest, mut a, mut b) = (d, 0u32, 0u32);
    while rest % 2 == 0 {
        rest /= 2;
        a += 1;
    }
    while rest % 5 == 0 {
        rest /= 5;
        b += 1;
    }
    if b == 0 || rest != 1 {
        return None;
    }
    let k = a.max(b);
    let scaled = n
        .checked_mul(2u128.pow(k - a))?
        .checked_mul(5u128.pow(k - b))?;
    let digits = format!("{scaled:0>width$}", width = k as usize + 1);
    let (int, frac) = digits.split_at(digits.len() - k as usize);
    Some(format!("{int}.{frac}"))
}

/// A run of ASCII digits at the start of `s`, parsed.
fn digits(s: &str) -> Option<(u128, usize)> {
    let len = s.bytes().take_while(u8::is_ascii_digit).count();
    if len == 0 || len > 30 {
        return None;
    }
    Some((s[..len].parse().ok()?, len))
}

/// `\frac{n}{d}` (after its backslashes) at the start of `s`: the decimal and the length.
fn latex_fraction(s: &str) -> Option<(String, usize)> {
    let body = s.strip_prefix("frac{")?;
    let (n, ln) = digits(body)?;
    let tail = body[ln..].strip_prefix("}{")?;
    let (d, ld) = digits(tail)?;
    tail[ld..].strip_prefix('}')?;
    Some((as_decimal(n, d)?, 5 + ln + 2 + ld + 1))
}

/// `n/d` at the start of `s`, not followed by more of a name or number.
fn text_fraction(s: &str) -> Option<(String, usize)> {
    let (n, ln) = digits(s)?;
    let tail = s[ln..].strip_prefix('/')?;
    let (d, ld) = digits(tail)?;
    let next = tail.as_bytes().get(ld).copied();
    if matches!(next, Some(c) if c.is_ascii_alphanumeric() || c == b'.' || c == b'_') {
        return None;
    }
    Some((as_decimal(n, d)?, ln + 1 + ld))
}

/// Rewrites `\frac{n}{d}` (one or two backslashes, as in JSON) and `n/d` (plain text, not
/// inside a name such as `pi/2` or `q_1/2`) as decimals where the rule applies.
pub fn decimalize(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let b = s.as_bytes();
    let mut i = 0;
    while i < s.len() {
        let rest = &s[i..];
        let slashes = rest.bytes().take_while(|&c| c == b'\\').count();
        if (1..=2).contains(&slashes)
            && let Some((dec, len)) = latex_fraction(&rest[slashes..])
        {
            out.push_str(&dec);
            i += slashes + len;
            continue;
        }
        let after_name =
            i > 0 && (b[i - 1].is_ascii_alphanumeric() || b"_.^{/".contains(&b[i - 1]));
        if !after_name && let Some((dec, len)) = text_fraction(rest) {
            out.push_str(&dec);
            i += len;
            continue;
        }
        // Copy a whole run of digits (so `12/5` inside `312/5` is not rewritten), or one char.
        let run = rest.bytes().take_while(u8::is_ascii_digit).count().max(1);
        let run = rest.char_indices().nth(run).map_or(rest.len(), |(k, _)| k);
        out.push_str(&rest[..run]);
        i += run;
    }
    out
}

/// Issue 11: the velocity terms are labelled c_k(q, q̇) so that they never read like the
/// shorthand c_k = cos q_k; the old snapshot's labels are renamed so, before its formulas
/// are laid out, and every other byte is compared.
pub fn new_velocity_labels(s: &str) -> String {
    let mut s = s.replace(
        "c_k = \\sum_{i,j}\\left(",
        "c_k(q,\\dot q) = \\sum_{i,j}\\left(",
    );
    for k in 1..=9 {
        for (old, new) in [
            (
                format!("c_{k} = \\dot q^T C_{k} \\dot q"),
                format!("c_{k}(q,\\dot q) = \\dot q^T C_{k}(q) \\dot q"),
            ),
            (format!("c_{k} ="), format!("c_{k}(q,\\dot q) =")),
            (format!("c_{{{k}}} ="), format!("c_{{{k}}}(q,\\dot q) =")),
        ] {
            s = s.replace(&old, &new);
        }
    }
    s
}
