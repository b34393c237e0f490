//! Numbers and counts as a reader wants them: rounded to a few significant digits
//! (`1.63 s`, never `1.6300000000000001 s`), and counts with their noun in the right
//! number (`1 agent`, `2 agents`).

/// `x` rounded to `digits` significant digits (at least 1), trailing zeros dropped:
/// plain notation for magnitudes in `[10⁻³, 10⁶)`, `1.23e-5` / `4.5e7` notation
/// outside it; `0`, `inf`, `-inf` and `NaN` as such.
///
/// # Examples
/// ```
/// use formation_sim::number::rounded;
/// assert_eq!(rounded(1.630_000_000_000_000_1, 4), "1.63");
/// assert_eq!(rounded(23.144_3, 3), "23.1");
/// assert_eq!(rounded(0.000_012_345, 3), "1.23e-5");
/// assert_eq!(rounded(2.5e7, 3), "2.5e7");
/// assert_eq!(rounded(-0.25, 3), "-0.25");
/// assert_eq!(rounded(1000.0, 3), "1000");
/// ```
pub fn rounded(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs();
    if (1e-3..1e6).contains(&magnitude) {
        // Round in scientific notation first, so that the digit count is exact.
        let scientific = format!("{:.*e}", digits - 1, x);
        let value: f64 = scientific.parse().unwrap_or(x);
        #[allow(clippy::cast_possible_truncation)] // |log10| < 7 here
        let exponent = value.abs().log10().floor() as i64;
        let decimals =
            usize::try_from(i64::try_from(digits).unwrap_or(1) - 1 - exponent).unwrap_or(0);
        trim(&format!("{value:.decimals$}"))
    } else {
        let scientific = format!("{:.*e}", digits - 1, x);
        match scientific.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa)),
            None => scientific,
        }
    }
}

/// Drops the trailing zeros of a decimal fraction (and its point if nothing is left).
fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s.to_owned()
    }
}

/// `n` and its noun in the right number: `count(1, "agent")` is `1 agent`,
/// `count(2, "agent")` is `2 agents` (the plural by an `s`).
///
/// # Examples
/// ```
/// use formation_sim::number::count;
/// assert_eq!(count(1_u32, "agent"), "1 agent");
/// assert_eq!(count(0_u32, "edge"), "0 edges");
/// assert_eq!(count(13_u64, "agent"), "13 agents");
/// ```
pub fn count(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_the_digits_asked_for() {
        assert_eq!(rounded(0.1 + 0.2, 6), "0.3");
        assert_eq!(rounded(9.9996, 4), "10");
        assert_eq!(rounded(0.001, 3), "0.001");
        assert_eq!(rounded(0.000_999_9, 3), "1e-3");
        assert_eq!(rounded(123_456.7, 3), "123000");
        assert_eq!(rounded(1_234_567.0, 3), "1.23e6");
        assert_eq!(rounded(f64::NAN, 3), "NaN");
        assert_eq!(rounded(f64::INFINITY, 3), "inf");
        assert_eq!(rounded(-3.0e-9, 2), "-3e-9");
        assert_eq!(rounded(5.0, 1), "5");
    }
}
