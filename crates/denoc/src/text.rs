//! Text for people and for other programs: the one home of number formatting, XML escaping
//! and terminal-safe names, shared by the CLI, the report, the URDF writer and the analysis.
//!
//! Three number forms exist, each for one purpose:
//! * [`significant`]: a fixed number of significant digits, trailing zeros dropped, exponent
//!   form outside a range — tables for people (CLI: 6 digits; HTML report: 4 digits);
//! * [`round_trip`]: the shortest text that parses back to the same `f64` — files (TOML, URDF,
//!   JSON) that must reload exactly;
//! * the symbolic printer's exact rationals (`crate::symbolic`), which are not floats at all.

/// How [`significant`] writes a number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberStyle {
    /// Significant digits (1..=17).
    pub digits: usize,
    /// Magnitudes in `[fixed_min, fixed_max)` are written in fixed-point form, others in
    /// exponent form.
    pub fixed_min: f64,
    /// See `fixed_min`.
    pub fixed_max: f64,
}

impl NumberStyle {
    /// The CLI's tables: 6 significant digits, fixed-point in [1e-4, 1e6).
    pub const TERMINAL: NumberStyle = NumberStyle { digits: 6, fixed_min: 1e-4, fixed_max: 1e6 };
    /// The HTML report's tables and axis ticks: 4 significant digits, fixed-point in [1e-3, 1e5).
    pub const PAGE: NumberStyle = NumberStyle { digits: 4, fixed_min: 1e-3, fixed_max: 1e5 };
}

/// `x` with `style.digits` significant digits and no trailing zeros; `0` for ±0 (never `-0`);
/// `NaN`, `inf`, `-inf` for the non-finite values.
///
/// ```
/// use denoc::text::{significant, NumberStyle};
/// let t = NumberStyle::TERMINAL;
/// assert_eq!(significant(0.1 + 0.2, t), "0.3");
/// assert_eq!(significant(-0.0, t), "0");
/// assert_eq!(significant(123456789.0, t), "1.23457e8");
/// assert_eq!(significant(3.14159265, NumberStyle::PAGE), "3.142");
/// // the PUMA 560's link-2 mass (kg) as the CLI prints it
/// let puma = denoc::model::bundled("puma560").unwrap();
/// assert_eq!(significant(puma.links()[1].inertial.mass, t), "17.4");
/// ```
pub fn significant(x: f64, style: NumberStyle) -> String {
    fixed_point(x, style).unwrap_or_else(|| {
        if let Some(text) = non_finite(x) {
            return text;
        }
        let prec = style.digits.clamp(1, 17) - 1;
        let s = format!("{x:.prec$e}");
        match s.split_once('e') {
            Some((mantissa, exp)) if mantissa.contains('.') => {
                format!("{}e{exp}", mantissa.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    })
}

/// The fixed-point form of [`significant`]: `Some` for 0 and for magnitudes inside the style's
/// fixed range, `None` otherwise (the caller picks the exponent form, as [`significant`] does,
/// or its own, as the report's axis ticks do).
///
/// ```
/// use denoc::text::{fixed_point, NumberStyle};
/// assert_eq!(fixed_point(0.25, NumberStyle::PAGE).as_deref(), Some("0.25"));
/// assert_eq!(fixed_point(2.5e-5, NumberStyle::PAGE), None);
/// ```
pub fn fixed_point(x: f64, style: NumberStyle) -> Option<String> {
    if x == 0.0 {
        return Some("0".into());
    }
    let a = x.abs();
    if !(a.is_finite() && a >= style.fixed_min && a < style.fixed_max) {
        return None;
    }
    let digits = style.digits.clamp(1, 17) as i32;
    let decimals = (digits - 1 - a.log10().floor() as i32).clamp(0, 17) as usize;
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    // rounding can reach zero ("-0") only for a negative number: keep the sign off
    Some(if s == "-0" { "0".into() } else { s })
}

/// Relative size below which a figure is rounding noise: a value under `NOISE` times the
/// scale it is read against (the largest magnitude of its table column, a link's mass, a
/// step) is written as 0 ([`chop`]).
pub const NOISE: f64 = 1e-12;

/// `x`, or 0 when `|x|` is below [`NOISE`] × `scale` (rounding noise); `+0.0` for `-0.0`.
///
/// ```
/// use denoc::text::chop;
/// // the Fig. 3 arm's link masses: 1e-17 kg beside them is noise, 1 g is not
/// let fig3 = denoc::model::bundled("saha2006-fig3").unwrap();
/// let scale = fig3.links().iter().map(|l| l.inertial.mass).fold(0.0, f64::max);
/// assert_eq!(chop(1e-17, scale), 0.0);
/// assert_eq!(chop(1e-3, scale), 1e-3);
/// ```
pub fn chop(x: f64, scale: f64) -> f64 {
    if x.abs() < NOISE * scale.abs() {
        0.0
    } else {
        x + 0.0
    }
}

/// The largest magnitude of some figures (0 for none): the scale [`chop`] reads a table
/// column against. Non-finite values are left out.
///
/// ```
/// assert_eq!(denoc::text::column_scale([0.5, -2.0, f64::NAN]), 2.0);
/// ```
pub fn column_scale(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().filter(|x| x.is_finite()).fold(0.0, |m, x| m.max(x.abs()))
}

/// The shortest decimal text that parses back to exactly `x` (Rust's `{:?}` of `f64`), with
/// `-0` written as `0` and a trailing `.0` dropped. Not defined for non-finite `x` (returns
/// `NaN`/`inf`/`-inf`, which the caller must refuse or spell in its format's own way).
///
/// ```
/// use denoc::text::round_trip;
/// assert_eq!(round_trip(0.1), "0.1");
/// assert_eq!(round_trip(-0.0), "0");
/// assert_eq!(round_trip(2.0), "2");
/// assert_eq!(round_trip(1e-300).parse::<f64>().unwrap(), 1e-300);
/// ```
pub fn round_trip(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if let Some(text) = non_finite(x) {
        return text;
    }
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// `NaN`, `inf` or `-inf` for a non-finite `x`, `None` for a number.
fn non_finite(x: f64) -> Option<String> {
    match x {
        x if x.is_nan() => Some("NaN".into()),
        f64::INFINITY => Some("inf".into()),
        f64::NEG_INFINITY => Some("-inf".into()),
        _ => None,
    }
}

/// A memory size as people write it: `4G`, `500M`, `64K`, `1T` (powers of 1024), `512B` or a
/// plain number of bytes; a fraction is allowed (`1.5G`). The one parser of `--max-memory`
/// and of the Python package's `max_memory=`.
///
/// # Errors
/// [`crate::Error::InvalidOption`] (what `"memory size"`) for an unknown unit, a text that is
/// not a number, or a size below 1 byte or past 16 EiB.
///
/// ```
/// use denoc::text::parse_memory_size;
/// assert_eq!(parse_memory_size("4G").unwrap(), 4 << 30);
/// assert_eq!(parse_memory_size("500m").unwrap(), 500 << 20);
/// assert_eq!(parse_memory_size("1024").unwrap(), 1024);
/// assert!(parse_memory_size("12X").is_err() && parse_memory_size("0").is_err());
/// ```
pub fn parse_memory_size(text: &str) -> crate::Result<u64> {
    let refuse = |reason: String| crate::Error::InvalidOption {
        what: "memory size".to_string(),
        value: text.to_string(),
        reason,
    };
    let t = text.trim();
    let (digits, shift) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => {
            let shift = match c.to_ascii_uppercase() {
                'K' => 10,
                'M' => 20,
                'G' => 30,
                'T' => 40,
                'B' => 0,
                _ => return Err(refuse(format!("'{text}': the unit must be K, M, G or T (powers of 1024)"))),
            };
            (&t[..i], shift)
        }
        _ => (t, 0),
    };
    let value: f64 = digits.trim().parse().map_err(|_| refuse(format!("'{text}' is not a size such as 4G or 500M")))?;
    let bytes = value * (1u64 << shift) as f64;
    if !(bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(refuse(format!("'{text}' is not a size between 1 byte and 16 EiB")));
    }
    Ok(bytes as u64)
}

/// Text safe inside XML character data and attribute values (`& < > " '` as entities).
/// Characters XML 1.0 forbids (C0 controls other than tab, newline and carriage return) are
/// not representable at all: check names with [`control_character`] before writing them.
///
/// ```
/// use denoc::text::xml_escape;
/// assert_eq!(xml_escape(r#"a<b & "c"'"#), "a&lt;b &amp; &quot;c&quot;&apos;");
/// ```
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// The first control character of `text` (C0, DEL or C1), with its byte offset; names holding
/// one cannot be written to URDF and would corrupt a terminal.
///
/// ```
/// use denoc::text::control_character;
/// assert_eq!(control_character("link\u{1b}[2J"), Some((4, '\u{1b}')));
/// assert_eq!(control_character("shoulder_pan_joint"), None);
/// ```
pub fn control_character(text: &str) -> Option<(usize, char)> {
    text.char_indices().find(|(_, c)| c.is_control())
}

/// `text` with every control character written as a visible escape (`\u{1b}`, `\n`, ...), so a
/// name read from a file cannot move the cursor, clear the screen or forge a line of output.
/// Text without control characters is returned unchanged.
///
/// ```
/// use denoc::text::terminal_safe;
/// assert_eq!(terminal_safe("elbow"), "elbow");
/// assert_eq!(terminal_safe("a\nerror: forged"), "a\\nerror: forged");
/// assert_eq!(terminal_safe("x\u{1b}[31m"), "x\\u{1b}[31m");
/// ```
pub fn terminal_safe(text: &str) -> String {
    if control_character(text).is_none() {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// At most `max_chars` characters of `text`; a longer text is cut and ends with
/// `… (N more characters)`, so a message quoting user input stays a line long.
///
/// ```
/// use denoc::text::truncated;
/// assert_eq!(truncated("short", 10), "short");
/// assert_eq!(truncated("abcdefghij", 4), "abcd… (6 more characters)");
/// ```
pub fn truncated(text: &str, max_chars: usize) -> String {
    match text.char_indices().nth(max_chars) {
        None => text.to_string(),
        Some((cut, _)) => format!("{}… ({} more characters)", &text[..cut], text[cut..].chars().count()),
    }
}

/// Comma-separated finite numbers, `"0.1,-0.5, 2"` → `[0.1, -0.5, 2.0]`: the one reader of
/// the number lists of the command line and of the Python keyword arguments given as text.
/// The message of a refusal names the item.
///
/// ```
/// assert_eq!(denoc::text::parse_numbers("0.1,-0.5, 2").unwrap(), [0.1, -0.5, 2.0]);
/// assert!(denoc::text::parse_numbers("1,nan").is_err());
/// ```
pub fn parse_numbers(text: &str) -> Result<Vec<f64>, String> {
    if text.trim().is_empty() {
        return Err("no numbers given: write comma-separated values such as 0.1,-0.5".to_string());
    }
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            let x: f64 = item.parse().map_err(|_| {
                format!("value {} ('{item}') is not a number: write comma-separated values such as 0.1,-0.5", i + 1)
            })?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!("value {} ('{item}') is not a finite number", i + 1))
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_matches_the_earlier_cli_and_page_formatters() {
        let t = NumberStyle::TERMINAL;
        for (x, want) in
            [(1.0, "1"), (0.000123456, "0.000123456"), (1e-5, "1e-5"), (-2.5e6, "-2.5e6"), (999999.4, "999999")]
        {
            assert_eq!(significant(x, t), want, "{x}");
        }
        let p = NumberStyle::PAGE;
        for (x, want) in
            [(0.001, "0.001"), (12345.0, "12345"), (123456.0, "1.235e5"), (0.5, "0.5"), (-1.25e-4, "-1.25e-4")]
        {
            assert_eq!(significant(x, p), want, "{x}");
        }
        assert_eq!(significant(f64::NAN, t), "NaN");
        assert_eq!(significant(f64::NEG_INFINITY, t), "-inf");
    }

    #[test]
    fn no_negative_zero_from_rounding() {
        // -4e-18 at 17 decimals rounds to "-0.00000000000000000"
        assert_eq!(
            fixed_point(-4e-18, NumberStyle { digits: 1, fixed_min: 1e-30, fixed_max: 1.0 }).as_deref(),
            Some("0")
        );
        assert_eq!(
            fixed_point(-0.00001, NumberStyle { digits: 1, fixed_min: 1e-9, fixed_max: 1.0 }).as_deref(),
            Some("-0.00001")
        );
    }

    #[test]
    fn round_trip_parses_back_exactly() {
        for x in [0.1, 1.0 / 3.0, -7.25e-12, 6.02214076e23, f64::MIN_POSITIVE, f64::MAX] {
            assert_eq!(round_trip(x).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn truncation_counts_characters_not_bytes() {
        assert_eq!(truncated("ααααα", 2), "αα… (3 more characters)");
    }
}
