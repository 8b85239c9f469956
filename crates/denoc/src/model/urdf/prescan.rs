//! The bounds and checks a URDF passes before urdf-rs reads it.
//!
//! urdf-rs parses with two recursive XML readers: an element nested 32 000 deep overflows the
//! stack (an abort no caller can catch) and the time grows with the square of the depth.
//! This pass reads the text once with quick-xml's (non-recursive) reader and refuses, with
//! the size and the limit, a file that is too big, nested too deep, or holds too many
//! elements, links or joints; it also refuses what urdf-rs would accept or report at the
//! wrong place: a root element other than `<robot>`, control characters (in the text, where
//! XML forbids them, and in names), numbers out of the range of `f64`. On the way it notes
//! the line of every link and joint, so messages name lines without searching the text.

use super::diagnose::rule_at;
use crate::model::lines::{describe, LineIndex};
use crate::model::{MAX_LINKS, MAX_MODEL_BYTES};
use crate::text::{control_character, terminal_safe, truncated};
use crate::{Error, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::HashMap;

/// Deepest element nesting accepted. A URDF needs 5 levels (`robot/link/visual/geometry/mesh`);
/// the recursive readers behind urdf-rs need about 1 kB of stack per level.
pub const MAX_DEPTH: u64 = 256;
/// Most XML elements accepted (urdf-rs reads about 10⁵ elements a second in a debug build).
pub const MAX_ELEMENTS: u64 = 1_000_000;

/// Longest name or value quoted in a message (characters).
pub(super) const QUOTE: usize = 80;

/// The lines of the links and joints, by name, in file order (a name used twice has two).
#[derive(Default)]
pub(super) struct Outline {
    pub(super) links: HashMap<String, Vec<usize>>,
    pub(super) joints: HashMap<String, Vec<usize>>,
    /// Byte offsets just after `<limit` of the joint limits without a `velocity`.
    velocity_missing: Vec<usize>,
}

impl Outline {
    /// The first line of `<tag name="name">` (`tag` is `link` or `joint`).
    pub(super) fn line(&self, tag: &str, name: &str) -> Option<usize> {
        self.lines(tag, name).first().copied()
    }

    /// `text` with `velocity="0"` (unknown, as in [`crate::model::Limits`]) added to every
    /// `<limit>` without one, which urdf-rs would refuse: denoc writes only the limits it
    /// knows, so it reads such limits back. Lines and the other text are unchanged.
    pub(super) fn with_default_velocity<'t>(&self, text: &'t str) -> std::borrow::Cow<'t, str> {
        if self.velocity_missing.is_empty() {
            return text.into();
        }
        let mut out = String::with_capacity(text.len() + 13 * self.velocity_missing.len());
        let mut from = 0;
        for &at in &self.velocity_missing {
            out.push_str(&text[from..at]);
            out.push_str(" velocity=\"0\"");
            from = at;
        }
        out.push_str(&text[from..]);
        out.into()
    }

    /// Every line of `<tag name="name">`.
    pub(super) fn lines(&self, tag: &str, name: &str) -> &[usize] {
        let map = if tag == "link" { &self.links } else { &self.joints };
        map.get(name).map_or(&[], Vec::as_slice)
    }
}

/// Check `text` (see the module documentation).
///
/// # Errors
/// [`Error::TooLarge`] for the size, depth and counts; [`Error::Parse`] with the line for
/// the rest, malformed XML included.
pub(super) fn prescan(text: &str, lines: &LineIndex, source: &str) -> Result<Outline> {
    let too_large = |what: String, size: u64, limit: u64, unit: &'static str| Error::TooLarge {
        what: format!("{source}: {what}"),
        size,
        limit,
        unit,
        hint: None,
    };
    let bytes = text.len() as u64;
    if bytes > MAX_MODEL_BYTES {
        return Err(too_large("the URDF text".into(), bytes, MAX_MODEL_BYTES, "bytes"));
    }
    let parse = |offset: usize, message: String| {
        let (line, column) = lines.line_column(text, offset);
        Error::Parse { file: source.to_string(), line: Some(line), message: format!("column {column}: {message}") }
    };
    if let Some((offset, c)) = text.char_indices().find(|&(_, c)| c < ' ' && !matches!(c, '\t' | '\n' | '\r')) {
        return Err(parse(offset, format!("the control character {} is not allowed in XML", describe(c))));
    }

    let mut outline = Outline::default();
    let mut reader = Reader::from_str(text);
    let mut path: Vec<String> = Vec::new();
    // "link 'a'": the link or joint being read, for messages about its elements
    let mut owner: Option<String> = None;
    let (mut depth_max, mut deepest_at, mut elements, mut links, mut joints) = (0u64, 0usize, 0u64, 0u64, 0u64);
    loop {
        let at = usize::try_from(reader.buffer_position()).unwrap_or(text.len());
        // Malformed XML is refused here: past an error the recursive readers might still
        // descend into what this pass has not bounded.
        let event = match reader.read_event() {
            Ok(event) => event,
            Err(e) => {
                let at = usize::try_from(reader.error_position()).unwrap_or(text.len());
                let message = truncated(&format!("the XML is not well-formed: {e}"), 300);
                return Err(Error::Parse { file: source.to_string(), line: Some(lines.line(at)), message });
            }
        };
        let (tag, empty) = match &event {
            Event::Start(tag) => (tag, false),
            Event::Empty(tag) => (tag, true),
            Event::End(_) => {
                path.pop();
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        elements += 1;
        let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
        let depth = path.len() as u64 + 1;
        if depth > depth_max {
            (depth_max, deepest_at) = (depth, at);
        }
        if path.is_empty() && name != "robot" {
            return Err(parse(
                at,
                format!("the root element is <{}>: a URDF's root element is <robot>", truncated(&name, QUOTE)),
            ));
        }
        // Past the depth limit only the counting goes on (for the message), no checks.
        if depth <= MAX_DEPTH {
            if depth == 2 && name == "link" {
                links += 1;
            }
            if depth == 2 && name == "joint" {
                joints += 1;
            }
            if depth == 3
                && name == "limit"
                && path[1] == "joint"
                && !has_attribute(tag, b"velocity")
                && text[at..].starts_with("<limit")
            {
                outline.velocity_missing.push(at + "<limit".len());
            }
            let label = check_attributes(&reader, tag, &name, &path).map_err(|m| match (&owner, depth) {
                (Some(owner), 3..) => parse(at, format!("{owner}: {m}")),
                _ => parse(at, m),
            })?;
            if depth == 2 {
                owner = label.as_ref().map(|l| format!("{name} '{}'", truncated(l, QUOTE)));
            }
            let map = if name == "link" { &mut outline.links } else { &mut outline.joints };
            if let (2, Some(label)) = (depth, label) {
                map.entry(label).or_default().push(lines.line(at));
            }
        }
        if !empty {
            path.push(name);
        }
    }
    if depth_max > MAX_DEPTH {
        let line = lines.line(deepest_at);
        return Err(too_large(format!("element nesting (deepest at line {line})"), depth_max, MAX_DEPTH, "levels"));
    }
    if elements > MAX_ELEMENTS {
        return Err(too_large("the URDF".into(), elements, MAX_ELEMENTS, "XML elements"));
    }
    if links > MAX_LINKS {
        return Err(too_large("the URDF".into(), links, MAX_LINKS, "links"));
    }
    if joints > MAX_LINKS {
        return Err(too_large("the URDF".into(), joints, MAX_LINKS, "joints"));
    }
    Ok(outline)
}

/// Whether the start tag has attribute `key`.
fn has_attribute(tag: &BytesStart<'_>, key: &[u8]) -> bool {
    tag.attributes().flatten().any(|a| a.key.as_ref() == key)
}

/// Check the attributes of element `name` (inside `path`): names without control
/// characters, numbers within the range of `f64`. Returns the `name` attribute of the element
/// when it is a `link` or `joint`.
fn check_attributes(
    reader: &Reader<&[u8]>,
    tag: &BytesStart<'_>,
    name: &str,
    path: &[String],
) -> std::result::Result<Option<String>, String> {
    let rule = if path.is_empty() { None } else { rule_at(path.iter().skip(1).map(String::as_str).chain([name])) };
    let mut label = None;
    for a in tag.attributes() {
        // unreadable attributes and values are reported by urdf-rs and the diagnosis
        let Ok(a) = a else { continue };
        let Ok(value) = a.decode_and_unescape_value(reader.decoder()) else { continue };
        let key = String::from_utf8_lossy(a.key.as_ref());
        let element =
            || format!("<{} {}=\"{}\">", truncated(name, QUOTE), key, truncated(&terminal_safe(&value), QUOTE));
        if matches!(key.as_ref(), "name" | "link" | "joint") {
            if let Some((offset, c)) = control_character(&value) {
                return Err(format!(
                    "{}: the {key} holds the control character {} at character {}: names must be printable text",
                    element(),
                    describe(c),
                    value[..offset].chars().count() + 1
                ));
            }
            if key == "name" && matches!(name, "link" | "joint") {
                label = Some(value.to_string());
            }
        }
        let numeric = rule.is_some_and(|r| r.numbers.iter().any(|(k, _)| *k == key));
        if numeric {
            if let Some(t) = value.split_whitespace().find(|t| out_of_range(t)) {
                return Err(format!(
                    "{}: {} is out of range of f64 (magnitudes up to about 1.8e308)",
                    element(),
                    truncated(t, QUOTE)
                ));
            }
        }
    }
    Ok(label)
}

/// A decimal literal whose value overflows `f64` (parsed as ±∞ without spelling `inf`).
pub(crate) fn out_of_range(token: &str) -> bool {
    token.parse::<f64>().is_ok_and(f64::is_infinite) && !token.to_ascii_lowercase().contains("inf")
}
