//! Byte offsets of a model file as line and column, and control characters by name, for the
//! loaders' messages.
//!
//! The index of line starts is built once per file (one pass), and each lookup is a binary
//! search, so a file with many links and joints costs O(n log n) to report on, not O(n²)
//! as a count of newlines per lookup would.

/// The start of every line of a text.
pub(crate) struct LineIndex {
    /// Byte offset of the first character of each line; `starts[0] == 0`.
    starts: Vec<usize>,
}

impl LineIndex {
    /// Index `text` (lines end at `\n`; a `\r` before it belongs to the line).
    pub(crate) fn new(text: &str) -> LineIndex {
        let starts = std::iter::once(0).chain(text.match_indices('\n').map(|(k, _)| k + 1)).collect();
        LineIndex { starts }
    }

    /// The 1-based line holding byte `offset` (offsets past the end are on the last line).
    pub(crate) fn line(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset)
    }

    /// The 1-based line and 1-based column (in characters) of byte `offset` of `text`, the
    /// text this index was built from.
    pub(crate) fn line_column(&self, text: &str, offset: usize) -> (usize, usize) {
        let offset = floor_char_boundary(text, offset.min(text.len()));
        let line = self.line(offset);
        let start = self.starts[line - 1].min(offset);
        (line, text[start..offset].chars().count() + 1)
    }
}

/// The largest char boundary of `text` at or below `offset`.
fn floor_char_boundary(text: &str, mut offset: usize) -> usize {
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

/// `U+001B (ESC)`-style name of a control character.
pub(crate) fn describe(c: char) -> String {
    const C0: [&str; 32] = [
        "NUL", "SOH", "STX", "ETX", "EOT", "ENQ", "ACK", "BEL", "BS", "TAB", "LF", "VT", "FF", "CR", "SO", "SI", "DLE",
        "DC1", "DC2", "DC3", "DC4", "NAK", "SYN", "ETB", "CAN", "EM", "SUB", "ESC", "FS", "GS", "RS", "US",
    ];
    let code = c as u32;
    match code {
        0..=31 => format!("U+{code:04X} ({})", C0[code as usize]),
        127 => "U+007F (DEL)".into(),
        _ => format!("U+{code:04X}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_agree_with_counting_newlines() {
        let text = "ab\ncdé\n\nxyz";
        let index = LineIndex::new(text);
        for offset in 0..=text.len() {
            let counted = text.as_bytes()[..offset].iter().filter(|&&b| b == b'\n').count() + 1;
            assert_eq!(index.line(offset), counted, "offset {offset}");
        }
        assert_eq!(index.line_column(text, 0), (1, 1));
        assert_eq!(index.line_column(text, 4), (2, 2));
        // the byte after 'é' (two bytes) is column 4 of line 2
        assert_eq!(index.line_column(text, 7), (2, 4));
        assert_eq!(index.line_column(text, 9), (4, 1));
    }
}
