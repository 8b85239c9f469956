//! Where a URDF that urdf-rs refuses goes wrong.
//!
//! urdf-rs reports a bad number as "invalid float literal" and a missing attribute as
//! "missing field `ixy`", without saying where. When it refuses a file, this second,
//! checking read (quick-xml, with byte positions) looks for the first XML error, missing
//! required attribute or element, or unreadable number, and names its line, element,
//! attribute and the enclosing link or joint. It only explains: what is accepted is decided
//! by urdf-rs.

use crate::model::lines::LineIndex;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// What urdf-rs requires of one element, by its path below `<robot>` (`visual` and
/// `collision` both written as `shape`).
pub(super) struct Rule {
    path: &'static str,
    /// Attributes that must be present.
    required: &'static [&'static str],
    /// Numeric attributes and how many numbers each holds.
    pub(super) numbers: &'static [(&'static str, usize)],
    /// Child elements that must be present.
    children: &'static [&'static str],
}

const fn rule(
    path: &'static str,
    required: &'static [&'static str],
    numbers: &'static [(&'static str, usize)],
    children: &'static [&'static str],
) -> Rule {
    Rule { path, required, numbers, children }
}

const POSE: &[(&str, usize)] = &[("xyz", 3), ("rpy", 3)];
const INERTIA: &[&str] = &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];

/// The elements urdf-rs reads, with their required parts (from urdf-rs 0.9's data types).
const RULES: &[Rule] = &[
    rule("link", &["name"], &[], &[]),
    rule("link/inertial", &[], &[], &["mass", "inertia"]),
    rule("link/inertial/origin", &[], POSE, &[]),
    rule("link/inertial/mass", &["value"], &[("value", 1)], &[]),
    rule(
        "link/inertial/inertia",
        INERTIA,
        &[("ixx", 1), ("ixy", 1), ("ixz", 1), ("iyy", 1), ("iyz", 1), ("izz", 1)],
        &[],
    ),
    rule("link/shape", &[], &[], &["geometry"]),
    rule("link/shape/origin", &[], POSE, &[]),
    rule("link/shape/geometry/box", &["size"], &[("size", 3)], &[]),
    rule("link/shape/geometry/cylinder", &["radius", "length"], &[("radius", 1), ("length", 1)], &[]),
    rule("link/shape/geometry/capsule", &["radius", "length"], &[("radius", 1), ("length", 1)], &[]),
    rule("link/shape/geometry/sphere", &["radius"], &[("radius", 1)], &[]),
    rule("link/shape/geometry/mesh", &["filename"], &[("scale", 3)], &[]),
    rule("link/shape/material", &["name"], &[], &[]),
    rule("link/shape/material/color", &["rgba"], &[("rgba", 4)], &[]),
    rule("link/shape/material/texture", &["filename"], &[], &[]),
    rule("material", &["name"], &[], &[]),
    rule("material/color", &["rgba"], &[("rgba", 4)], &[]),
    rule("material/texture", &["filename"], &[], &[]),
    rule("joint", &["name", "type"], &[], &["parent", "child"]),
    rule("joint/origin", &[], POSE, &[]),
    rule("joint/parent", &["link"], &[], &[]),
    rule("joint/child", &["link"], &[], &[]),
    rule("joint/axis", &["xyz"], &[("xyz", 3)], &[]),
    rule("joint/limit", &[], &[("lower", 1), ("upper", 1), ("effort", 1), ("velocity", 1)], &[]),
    rule("joint/mimic", &["joint"], &[("multiplier", 1), ("offset", 1)], &[]),
    rule("joint/calibration", &[], &[("rising", 1), ("falling", 1)], &[]),
    rule("joint/dynamics", &[], &[("damping", 1), ("friction", 1)], &[]),
    rule(
        "joint/safety_controller",
        &["k_velocity"],
        &[("soft_lower_limit", 1), ("soft_upper_limit", 1), ("k_position", 1), ("k_velocity", 1)],
        &[],
    ),
];

const JOINT_TYPES: &[&str] = &["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical"];

/// One open element: its name, the line of its start tag, the name attribute of a link or
/// joint, and the child elements seen so far.
struct Open {
    name: String,
    line: usize,
    label: Option<String>,
    children: Vec<String>,
}

/// The first problem of `text` as (1-based line, message), or `None` when this check finds
/// nothing (the caller then reports urdf-rs's own message).
pub(super) fn diagnose(text: &str, lines: &LineIndex) -> Option<(usize, String)> {
    scan(text, lines).err()
}

/// Read `text` element by element; `Err` holds the first problem.
fn scan(text: &str, lines: &LineIndex) -> Result<(), (usize, String)> {
    let line_at = |pos: u64| lines.line(usize::try_from(pos).unwrap_or(usize::MAX));
    let mut reader = Reader::from_str(text);
    let mut stack: Vec<Open> = Vec::new();
    let mut seen_element = false;
    loop {
        let line = line_at(reader.buffer_position());
        let event = match reader.read_event() {
            Ok(e) => e,
            Err(e) => return Err((line_at(reader.error_position()), format!("the XML is not well-formed: {e}"))),
        };
        match event {
            Event::Start(tag) => {
                seen_element = true;
                let open = start(&reader, &tag, line, &stack)?;
                stack.push(open);
            }
            Event::Empty(tag) => {
                seen_element = true;
                let open = start(&reader, &tag, line, &stack)?;
                stack.push(open);
                end(&mut stack)?;
            }
            Event::End(_) => end(&mut stack)?,
            Event::Eof => {
                return match stack.last() {
                    Some(o) => Err((o.line, format!("element <{}> is never closed", o.name))),
                    None if !seen_element => Err((1, "no XML element found: the text is empty or not XML".into())),
                    None => Ok(()),
                };
            }
            _ => {}
        }
    }
}

/// Check a start tag against its rule; `Err` carries the problem found (so `?` stops the
/// scan with it), `Ok` the element to push.
fn start(reader: &Reader<&[u8]>, tag: &BytesStart<'_>, line: usize, stack: &[Open]) -> Result<Open, (usize, String)> {
    let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
    let mut attributes = Vec::new();
    for a in tag.attributes() {
        let a = a.map_err(|e| (line, format!("<{name}>: unreadable attribute: {e}")))?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let value = a
            .decode_and_unescape_value(reader.decoder())
            .map_err(|e| (line, format!("<{name} {key}>: unreadable value: {e}")))?
            .into_owned();
        attributes.push((key, value));
    }
    let get = |k: &str| attributes.iter().find(|(key, _)| key == k).map(|(_, v)| v.as_str());
    let label = if matches!(name.as_str(), "link" | "joint") { get("name").map(str::to_string) } else { None };
    let open = Open { name: name.clone(), line, label, children: Vec::new() };
    let Some(rule) = rule_for(stack, &name) else { return Ok(open) };
    let place = place(stack, &open);
    for required in rule.required {
        if get(required).is_none() {
            return Err((line, format!("{place}: <{name}> has no '{required}' attribute, which URDF requires here")));
        }
    }
    for &(key, count) in rule.numbers {
        if let Some(value) = get(key) {
            if let Some(problem) = number_problem(value, count) {
                return Err((line, format!("{place}: <{name} {key}=\"{value}\">: {problem}")));
            }
        }
    }
    if rule.path == "joint" {
        if let Some(t) = get("type").filter(|t| !JOINT_TYPES.contains(t)) {
            return Err((line, format!("{place}: unknown joint type '{t}': URDF knows {}", JOINT_TYPES.join(", "))));
        }
    }
    Ok(open)
}

/// Close the innermost element: check its required children, note it in its parent.
fn end(stack: &mut Vec<Open>) -> Result<(), (usize, String)> {
    let Some(open) = stack.pop() else { return Ok(()) };
    if let Some(rule) = rule_for(stack, &open.name) {
        for child in rule.children {
            if !open.children.iter().any(|c| c == child) {
                let place = place(stack, &open);
                return Err((
                    open.line,
                    format!("{place}: <{}> has no <{child}> element, which URDF requires", open.name),
                ));
            }
        }
    }
    if let Some(parent) = stack.last_mut() {
        parent.children.push(open.name);
    }
    Ok(())
}

/// The rule of element `name` opened inside `stack` (whose first entry is `<robot>`).
fn rule_for(stack: &[Open], name: &str) -> Option<&'static Rule> {
    if stack.is_empty() {
        return None;
    }
    rule_at(stack.iter().skip(1).map(|o| o.name.as_str()).chain(std::iter::once(name)))
}

/// The rule of the element at `path`, the element names below `<robot>` (outermost first).
pub(super) fn rule_at<'a>(path: impl Iterator<Item = &'a str>) -> Option<&'static Rule> {
    let shape = |n: &'a str| if n == "visual" || n == "collision" { "shape" } else { n };
    let path = path.map(shape).collect::<Vec<_>>().join("/");
    RULES.iter().find(|r| r.path == path)
}

/// "link 'x'" / "joint 'y'" for the link or joint holding `open`, else its element name.
fn place(stack: &[Open], open: &Open) -> String {
    stack
        .iter()
        .chain(std::iter::once(open))
        .find_map(|o| o.label.as_ref().map(|l| format!("{} '{l}'", o.name)))
        .unwrap_or_else(|| format!("<{}>", open.name))
}

/// Why `value` is not `count` numbers as urdf-rs reads them, if it is not.
fn number_problem(value: &str, count: usize) -> Option<String> {
    let tokens: Vec<&str> = if count == 1 { vec![value.trim()] } else { value.split_whitespace().collect() };
    if let Some(bad) = tokens.iter().find(|t| t.parse::<f64>().is_err()) {
        return Some(format!("'{bad}' is not a number"));
    }
    (tokens.len() != count).then(|| format!("expected {count} numbers, found {}", tokens.len()))
}
