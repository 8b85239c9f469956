//! Joint-space vectors on the command line: comma-separated finite numbers.

/// Parse `"0.1,-0.5, 2"` into numbers ([`denoc::text::parse_numbers`]). Used as a clap value
/// parser, so a bad vector is a usage error (exit 2) naming the option. The length is checked
/// against the model later.
pub use denoc::text::parse_numbers as parse;

#[cfg(test)]
mod tests {
    use super::parse;

    #[test]
    fn reads_numbers_with_spaces_and_signs() {
        assert_eq!(parse("0.1,-0.5, 2e-1 ,3").unwrap(), vec![0.1, -0.5, 0.2, 3.0]);
    }

    #[test]
    fn refuses_non_numbers_non_finite_and_empty() {
        assert!(parse("1,a").unwrap_err().contains("value 2 ('a')"));
        assert!(parse("1,nan").unwrap_err().contains("not a finite number"));
        assert!(parse("inf").unwrap_err().contains("value 1"));
        assert!(parse("1,,2").unwrap_err().contains("value 2"));
        assert!(parse("").is_err());
    }
}
