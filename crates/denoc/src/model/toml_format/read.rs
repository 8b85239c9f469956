//! Reading a model file: TOML syntax and types by serde ([`super::schema`]), then every check
//! of the format (units, forms, symbols, vector lengths, finite geometry) into a
//! [`Document`].

use super::document::{name_problem, DhParams, DocLink, DocSymbol, Document, Form, FrameParams, Param};
use super::schema::{DhToml, FileToml, LinkToml, Num, SNum, SVec, DATE_IS_NOT_A_NUMBER};
use crate::model::dh::DhConvention;
use crate::model::lines::{describe, LineIndex};
use crate::model::{Limits, MAX_LINKS, MAX_MODEL_BYTES};
use crate::spatial::{JointKind, Mat3, Vec3};
use crate::text::{control_character, terminal_safe, truncated};
use crate::{Error, Result};
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::ops::Range;
use toml::Spanned;

/// Gravity of a file without a `gravity` key (m/s², base frame).
const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Why a field cannot be a symbol (for the message).
#[derive(Clone, Copy)]
enum NoSymbol {
    /// DH `alpha`, `theta`, `origin.rpy`.
    Angle,
    /// The joint axis.
    Axis,
    /// Gravity, limits.
    Other,
}

/// The symbols met while reading, in order of first use.
#[derive(Default)]
struct Symbols {
    list: Vec<DocSymbol>,
    index: HashMap<String, usize>,
}

impl Symbols {
    /// The index of symbol `name`, registered on first use.
    fn use_name(&mut self, name: &str, at: String, line: usize) -> usize {
        if let Some(&k) = self.index.get(name) {
            self.list[k].uses.push(at);
            return k;
        }
        let k = self.list.len();
        self.list.push(DocSymbol { name: name.to_string(), default: None, uses: vec![at], line: Some(line) });
        self.index.insert(name.to_string(), k);
        k
    }
}

/// Longest text quoted from the file in a message (characters).
const QUOTE: usize = 120;
/// Longest message of the TOML deserializer passed on (characters).
const MESSAGE: usize = 300;

/// The key whose value starts at byte `start` (`mass` in `mass = 1979-05-27`, `xx` in
/// `inertia = { xx = ... }`), read back from the text before it on the same line.
fn key_before(text: &str, start: usize) -> Option<String> {
    let before = text.get(..start)?;
    let line = &before[before.rfind('\n').map_or(0, |k| k + 1)..];
    let line = line.trim_end().strip_suffix('=')?.trim_end();
    let key: String = line
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    (!key.is_empty()).then(|| truncated(&key, QUOTE))
}

/// The number literal around byte `at` (TOML points into it, not at its start), with the
/// byte where it starts.
fn number_at(text: &str, at: usize) -> (usize, &str) {
    let is_number = |c: char| c.is_ascii_digit() || matches!(c, 'e' | 'E' | '+' | '-' | '.' | '_');
    let at = at.min(text.len());
    if !text.is_char_boundary(at) {
        return (at, "");
    }
    let start = text[..at].char_indices().rev().take_while(|&(_, c)| is_number(c)).last().map_or(at, |(k, _)| k);
    let end = text[at..].find(|c: char| !is_number(c)).map_or(text.len(), |k| at + k);
    (start, &text[start..end])
}

/// Where a number sits, for messages: a link's field or a model-level field.
#[derive(Clone, Copy)]
struct At<'a> {
    link: Option<&'a str>,
    field: &'a str,
}

impl fmt::Display for At<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.link {
            Some(link) => write!(f, "link '{link}', field '{}'", self.field),
            None => write!(f, "field '{}'", self.field),
        }
    }
}

/// The text being parsed and its name, to turn byte spans into line numbers.
struct Ctx<'a> {
    text: &'a str,
    source: &'a str,
    lines: LineIndex,
}

impl Ctx<'_> {
    fn line_of(&self, offset: usize) -> usize {
        self.lines.line(offset)
    }

    fn err(&self, span: Option<Range<usize>>, message: String) -> Error {
        Error::Parse { file: self.source.to_string(), line: span.map(|s| self.line_of(s.start)), message }
    }

    /// A syntax or type error from the TOML deserializer, with its line and that line's text (cut to [`QUOTE`] characters, control characters escaped).
    fn toml_error(&self, e: &toml::de::Error) -> Error {
        let message = truncated(&e.message().trim().replace('\n', "; "), MESSAGE);
        let Some(span) = e.span() else { return self.err(None, message) };
        let line = self.line_of(span.start);
        let line_text = self.text.lines().nth(line - 1).unwrap_or("").trim();
        let value = self.text.get(span.clone()).unwrap_or("").trim();
        let (number_start, number) = number_at(self.text, span.start);
        let message = if message == DATE_IS_NOT_A_NUMBER || message.starts_with("invalid type: map") {
            match key_before(self.text, span.start) {
                Some(key) => format!("field '{key}': {value} is a date, and a date is not a number"),
                None => format!("{value} is a date, and a date is not a number"),
            }
        } else if number.parse::<f64>().is_ok_and(f64::is_infinite) && !number.to_ascii_lowercase().contains("inf") {
            let key = key_before(self.text, number_start).map(|k| format!("field '{k}': ")).unwrap_or_default();
            format!("{key}{} is out of range of f64 (magnitudes up to about 1.8e308)", truncated(number, QUOTE))
        } else {
            message
        };
        let message = if line_text.is_empty() {
            message
        } else {
            format!("{message} (in `{}`)", truncated(&terminal_safe(line_text), QUOTE))
        };
        Error::Parse { file: self.source.to_string(), line: Some(line), message }
    }

    /// A name from the file (model, base, link or joint): refused when it holds a control
    /// character, which no URDF reader accepts and which would corrupt a terminal.
    fn name(&self, name: &Spanned<String>, what: &str) -> Result<String> {
        let text = name.get_ref();
        if let Some((offset, c)) = control_character(text) {
            return Err(self.err(
                Some(name.span()),
                format!(
                    "{what} \"{}\" holds the control character {} at character {}: names must be printable text",
                    truncated(&terminal_safe(text), QUOTE),
                    describe(c),
                    text[..offset].chars().count() + 1
                ),
            ));
        }
        Ok(text.clone())
    }

    /// A number that may be non-finite (checked later by validation), in a field that cannot
    /// be a symbol; `why` says why not.
    fn num(&self, n: &SNum, at: At<'_>, why: NoSymbol) -> Result<f64> {
        match n.get_ref() {
            Num::Value(v) => self.in_range(*v, n.span(), at),
            Num::Symbol(s) => Err(self.string_error(n, s, at).unwrap_or_else(|| {
                let message = match why {
                    NoSymbol::Angle => format!(
                        "{at}: angles cannot be symbols (found the name \"{s}\"): give a number. A symbolic angle would enter as its cosine and sine, two parameters the analysis could not relate (cos² + sin² = 1), so exact zero tests would be lost; twists of 0 and ±90° are exact numbers"
                    ),
                    NoSymbol::Axis => format!(
                        "{at}: a joint axis cannot be symbolic (found the name \"{s}\"): give its direction as numbers"
                    ),
                    NoSymbol::Other => format!(
                        "{at} cannot be a symbol (found the name \"{s}\"): only DH lengths and offsets, frame origins and mass properties can; give a number"
                    ),
                };
                self.err(Some(n.span()), message)
            })),
        }
    }

    /// `v` as read at `span`, unless it is an infinity the file did not spell `inf`: the toml
    /// crate reads a literal beyond the range of `f64` (`-2.5e309`) as an infinity.
    fn in_range(&self, v: f64, span: Range<usize>, at: At<'_>) -> Result<f64> {
        let literal = self.text.get(span.clone()).unwrap_or("").trim();
        if v.is_infinite() && !literal.to_ascii_lowercase().contains("inf") {
            return Err(self.err(
                Some(span),
                format!("{at}: {} is out of range of f64 (magnitudes up to about 1.8e308)", truncated(literal, QUOTE)),
            ));
        }
        Ok(v)
    }

    /// The message for a quoted number (`mass = "4.8"`), if the string is one.
    fn string_error(&self, n: &SNum, s: &str, at: At<'_>) -> Option<Error> {
        s.trim().parse::<f64>().is_ok().then(|| {
            self.err(Some(n.span()), format!("{at}: \"{s}\" is a string, not a number: write it without the quotes"))
        })
    }

    /// A number or a symbol (registered in `symbols` on first use).
    fn param(&self, n: &SNum, at: At<'_>, symbols: &mut Symbols) -> Result<Param> {
        match n.get_ref() {
            Num::Value(v) => self.in_range(*v, n.span(), at).map(Param::Value),
            Num::Symbol(s) => {
                if let Some(e) = self.string_error(n, s, at) {
                    return Err(e);
                }
                if let Some(problem) = name_problem(s) {
                    return Err(self.err(Some(n.span()), format!("{at}: {problem}")));
                }
                Ok(Param::Symbol(symbols.use_name(s, at.to_string(), self.line_of(n.span().start))))
            }
        }
    }

    /// A number or symbol that, when a number, must be finite (geometry).
    fn finite_param(&self, n: &SNum, at: At<'_>, symbols: &mut Symbols) -> Result<Param> {
        let p = self.param(n, at, symbols)?;
        match p {
            Param::Value(v) if !v.is_finite() => {
                Err(self.err(Some(n.span()), format!("{at}: {v} is not a finite number")))
            }
            _ => Ok(p),
        }
    }

    /// A number that must be finite and cannot be a symbol (angles, axes).
    fn finite(&self, n: &SNum, at: At<'_>, why: NoSymbol) -> Result<f64> {
        let v = self.num(n, at, why)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(Some(n.span()), format!("{at}: {v} is not a finite number")))
        }
    }

    fn opt(&self, n: &Option<SNum>, at: At<'_>) -> Result<f64> {
        n.as_ref().map_or(Ok(0.0), |n| self.num(n, at, NoSymbol::Other))
    }

    fn opt_param(&self, n: &Option<SNum>, at: At<'_>, symbols: &mut Symbols) -> Result<Param> {
        n.as_ref().map_or(Ok(Param::Value(0.0)), |n| self.param(n, at, symbols))
    }

    /// The three entries of `[x, y, z]`, or an error naming the length found.
    fn three<'v>(&self, v: &'v SVec, at: At<'_>) -> Result<&'v [SNum]> {
        let items = v.get_ref();
        if items.len() != 3 {
            return Err(self.err(Some(v.span()), format!("{at}: expected 3 numbers [x, y, z], found {}", items.len())));
        }
        Ok(items)
    }

    /// A numeric 3-vector `[x, y, z]` (no symbols); with `finite`, NaN and infinities are errors.
    fn vec3(&self, v: &SVec, at: At<'_>, finite: bool, why: NoSymbol) -> Result<Vec3> {
        let mut out = [0.0; 3];
        for (o, n) in out.iter_mut().zip(self.three(v, at)?) {
            *o = if finite { self.finite(n, at, why)? } else { self.num(n, at, why)? };
        }
        Ok(Vec3::from_array(out))
    }

    /// A 3-vector of numbers or symbols; with `finite`, numbers must be finite.
    fn param3(&self, v: &SVec, at: At<'_>, finite: bool, symbols: &mut Symbols) -> Result<[Param; 3]> {
        let mut out = [Param::Value(0.0); 3];
        for (o, n) in out.iter_mut().zip(self.three(v, at)?) {
            *o = if finite { self.finite_param(n, at, symbols)? } else { self.param(n, at, symbols)? };
        }
        Ok(out)
    }

    /// Read the file into a [`Document`]: every check but the physics.
    fn read(&self, file: FileToml) -> Result<Document> {
        let Some(name) = &file.name else {
            return Err(self.err(None, "the model has no name: add `name = \"...\"` at the top of the file".into()));
        };
        let name = self.name(name, "field 'name': the model name")?;
        if file.link.len() as u64 > MAX_LINKS {
            return Err(Error::TooLarge {
                what: format!("{}: the [[link]] tables", self.source),
                size: file.link.len() as u64,
                limit: MAX_LINKS,
                unit: "links",
                hint: None,
            });
        }
        let model = At { link: None, field: "units" };
        if let Some(units) = &file.units {
            if !units.get_ref().eq_ignore_ascii_case("si") {
                return Err(self.err(
                    Some(units.span()),
                    format!(
                        "{model}: units '{}' are not supported: denoc model files are in SI units (lengths m, masses kg, inertias kg m^2); write units = \"SI\" and convert the numbers",
                        units.get_ref()
                    ),
                ));
            }
        }
        let degrees = match &file.angles {
            None => false,
            Some(a) => match a.get_ref().to_ascii_lowercase().as_str() {
                "rad" | "radian" | "radians" => false,
                "deg" | "degree" | "degrees" => true,
                other => {
                    return Err(self.err(
                        Some(a.span()),
                        format!("field 'angles': unknown angle unit '{other}': use \"rad\" (the default) or \"deg\""),
                    ))
                }
            },
        };
        let gravity = match &file.gravity {
            Some(g) => self.vec3(g, At { link: None, field: "gravity" }, false, NoSymbol::Other)?,
            None => Vec3::from_array(DEFAULT_GRAVITY),
        };
        if file.link.is_empty() {
            return Err(
                self.err(None, "the model has no [[link]] table: give one [[link]] per joint, base to tip".into())
            );
        }
        let (convention, com_from_proximal) = match &file.dh {
            None => (None, false),
            Some(dh) => (Some(self.convention(dh.get_ref())?), self.com_from(dh.get_ref())?),
        };
        let angle = |v: f64| if degrees { v.to_radians() } else { v };
        let mut symbols = Symbols::default();
        let mut links = Vec::with_capacity(file.link.len());
        let (mut dh_rows, mut frames) = (Vec::new(), Vec::new());
        for (i, spanned) in file.link.iter().enumerate() {
            let l = spanned.get_ref();
            let link = match &l.name {
                Some(n) => self.name(n, &format!("link {}, field 'name': the link name", i + 1))?,
                None => format!("link{}", i + 1),
            };
            let joint = match &l.joint {
                Some(n) => {
                    self.name(n, &format!("link '{}', field 'joint': the joint name", truncated(&link, QUOTE)))?
                }
                None => format!("joint{}", i + 1),
            };
            let at = |field| At { link: Some(&link), field };
            let kind = match l.kind.get_ref().to_ascii_lowercase().as_str() {
                "revolute" => JointKind::Revolute,
                "prismatic" => JointKind::Prismatic,
                other => {
                    return Err(self.err(
                        Some(l.kind.span()),
                        format!("link '{link}': unknown joint type '{other}': use \"revolute\" or \"prismatic\""),
                    ))
                }
            };
            self.check_form(spanned, &link, convention.is_some())?;
            // Geometry first, then mass properties: symbols are numbered in this order.
            if convention.is_some() {
                let angle_of = |n: &Option<SNum>, field| {
                    n.as_ref().map_or(Ok(0.0), |n| self.finite(n, at(field), NoSymbol::Angle)).map(angle)
                };
                let a = l.a.as_ref().map_or(Ok(Param::Value(0.0)), |n| self.finite_param(n, at("a"), &mut symbols))?;
                let alpha = angle_of(&l.alpha, "alpha")?;
                let d = l.d.as_ref().map_or(Ok(Param::Value(0.0)), |n| self.finite_param(n, at("d"), &mut symbols))?;
                let theta = angle_of(&l.theta, "theta")?;
                dh_rows.push(DhParams { a, alpha, d, theta });
            } else {
                let (mut xyz, mut rpy) = ([Param::Value(0.0); 3], [0.0; 3]);
                if let Some(o) = &l.origin {
                    let o = o.get_ref();
                    if let Some(v) = &o.xyz {
                        xyz = self.param3(v, at("origin.xyz"), true, &mut symbols)?;
                    }
                    if let Some(v) = &o.rpy {
                        rpy = self.vec3(v, at("origin.rpy"), true, NoSymbol::Angle)?.to_array().map(angle);
                    }
                }
                let axis = match &l.axis {
                    None => Vec3::unit_z(),
                    Some(v) => self.vec3(v, at("axis"), true, NoSymbol::Axis)?,
                };
                let [roll, pitch, yaw] = rpy;
                frames.push(FrameParams { xyz, rotation: Mat3::from_rpy(roll, pitch, yaw), axis });
            }
            let inertia = l.inertia.get_ref();
            let mass = self.param(&l.mass, at("mass"), &mut symbols)?;
            let com = self.param3(&l.com, at("com"), false, &mut symbols)?;
            let inertia = [
                self.param(&inertia.xx, at("inertia.xx"), &mut symbols)?,
                self.param(&inertia.yy, at("inertia.yy"), &mut symbols)?,
                self.param(&inertia.zz, at("inertia.zz"), &mut symbols)?,
                self.opt_param(&inertia.xy, at("inertia.xy"), &mut symbols)?,
                self.opt_param(&inertia.xz, at("inertia.xz"), &mut symbols)?,
                self.opt_param(&inertia.yz, at("inertia.yz"), &mut symbols)?,
            ];
            let limits = match &l.limits {
                None => None,
                Some(lim) => {
                    let lim = lim.get_ref();
                    // Positions and velocities of a revolute joint are angles.
                    let pos = |v: f64| if kind == JointKind::Revolute { angle(v) } else { v };
                    let limits = Limits {
                        lower: pos(self.num(&lim.lower, at("limits.lower"), NoSymbol::Other)?),
                        upper: pos(self.num(&lim.upper, at("limits.upper"), NoSymbol::Other)?),
                        velocity: pos(self.opt(&lim.velocity, at("limits.velocity"))?),
                        effort: self.opt(&lim.effort, at("limits.effort"))?,
                    };
                    for (field, v, n) in [
                        ("limits.velocity", limits.velocity, &lim.velocity),
                        ("limits.effort", limits.effort, &lim.effort),
                    ] {
                        if v < 0.0 {
                            return Err(self.err(
                                n.as_ref().map(Spanned::span),
                                format!("{}: {v} is negative: a limit of velocity or effort is a magnitude (0 or more; 0 means unknown)", at(field)),
                            ));
                        }
                    }
                    Some(limits)
                }
            };
            links.push(DocLink { name: link.clone(), joint, kind, mass, com, inertia, limits });
        }
        if let Some(table) = &file.symbols {
            self.defaults(table, &mut symbols)?;
        }
        let base = match &file.base {
            Some(b) => self.name(b, "field 'base': the base link name")?,
            None => "base".to_string(),
        };
        let form = match convention {
            Some(convention) => Form::Dh { convention, com_from_proximal, rows: dh_rows },
            None => Form::Frames(frames),
        };
        Ok(Document {
            name,
            source: self.source.to_string(),
            base,
            gravity,
            form,
            links,
            symbols: symbols.list,
            frames_dh: None,
        })
    }

    fn convention(&self, dh: &DhToml) -> Result<DhConvention> {
        let c = &dh.convention;
        match c.get_ref().to_ascii_lowercase().as_str() {
            "standard" | "distal" => Ok(DhConvention::Standard),
            "modified" | "proximal" | "craig" => Ok(DhConvention::Modified),
            other => Err(self.err(
                Some(c.span()),
                format!("[dh] convention '{other}' is unknown: use \"standard\" or \"modified\""),
            )),
        }
    }

    /// `com_from` of the `[dh]` table: whether mass centres are measured from the proximal
    /// joint axis (true) or from the origin of DH frame i (false, the default).
    fn com_from(&self, dh: &DhToml) -> Result<bool> {
        let Some(c) = &dh.com_from else { return Ok(false) };
        match c.get_ref().to_ascii_lowercase().as_str() {
            "frame" => Ok(false),
            "proximal" => Ok(true),
            other => Err(self.err(
                Some(c.span()),
                format!(
                    "[dh] com_from '{other}' is unknown: use \"frame\" (the default: mass centres from the origin of DH frame i) or \"proximal\" (from the proximal joint axis, in the axes of frame i)"
                ),
            )),
        }
    }

    /// The `[symbols]` table: a finite default value for symbols the links use.
    fn defaults(&self, table: &Spanned<BTreeMap<String, Spanned<toml::Value>>>, symbols: &mut Symbols) -> Result<()> {
        // file order, for the first error to be the first in the file
        let mut entries: Vec<_> = table.get_ref().iter().collect();
        entries.sort_by_key(|(_, v)| v.span().start);
        for (name, value) in entries {
            let span = Some(value.span());
            if let Some(problem) = name_problem(name) {
                return Err(self.err(span, format!("[symbols]: {problem}")));
            }
            let v = match value.get_ref() {
                toml::Value::Integer(i) => *i as f64,
                toml::Value::Float(f) => *f,
                other => {
                    return Err(self.err(
                        span,
                        format!("[symbols]: the default of '{name}' must be a number, found a {}", other.type_str()),
                    ))
                }
            };
            let v = self.in_range(v, value.span(), At { link: None, field: &format!("[symbols] {name}") })?;
            if !v.is_finite() {
                return Err(self.err(span, format!("[symbols]: the default of '{name}', {v}, is not a finite number")));
            }
            let Some(&k) = symbols.index.get(name.as_str()) else {
                return Err(self.err(
                    span,
                    format!(
                        "[symbols]: '{name}' is not used by any link: remove it, or write \"{name}\" in place of a number"
                    ),
                ));
            };
            symbols.list[k].default = Some(v);
        }
        Ok(())
    }

    /// A link must use the file's form: DH fields with `[dh]`, frame fields without it.
    fn check_form(&self, spanned: &Spanned<LinkToml>, link: &str, dh: bool) -> Result<()> {
        let l = spanned.get_ref();
        let dh_fields = [("a", &l.a), ("alpha", &l.alpha), ("d", &l.d), ("theta", &l.theta)];
        if dh {
            let frame_field = match (&l.origin, &l.axis) {
                (Some(o), _) => Some(("origin", o.span())),
                (None, Some(a)) => Some(("axis", a.span())),
                (None, None) => None,
            };
            if let Some((field, span)) = frame_field {
                return Err(self.err(
                    Some(span),
                    format!(
                        "link '{link}' has the frame field '{field}' but the file has a [dh] table: a file uses one form, either DH rows (a, alpha, d, theta) with [dh], or explicit frames (origin, axis) without [dh]"
                    ),
                ));
            }
        } else if let Some((field, n)) = dh_fields.iter().find_map(|(f, n)| n.as_ref().map(|n| (f, n))) {
            return Err(self.err(
                Some(n.span()),
                format!(
                    "link '{link}' has the DH field '{field}' but the file has no [dh] table: a file uses one form, either DH rows (a, alpha, d, theta) with [dh] (add `[dh]` and `convention = \"standard\"` or \"modified\"), or explicit frames (origin, axis) without [dh]"
                ),
            ));
        }
        Ok(())
    }
}

/// Read a model file into a [`Document`] (numbers still values or symbols).
pub(crate) fn parse_document(text: &str, source: &str) -> Result<Document> {
    if text.len() as u64 > MAX_MODEL_BYTES {
        return Err(Error::TooLarge {
            what: format!("{source}: the TOML text"),
            size: text.len() as u64,
            limit: MAX_MODEL_BYTES,
            unit: "bytes",
            hint: None,
        });
    }
    let ctx = Ctx { text, source, lines: LineIndex::new(text) };
    // TOML allows no control character but tab and newline (CR only before LF), anywhere:
    // the deserializer would point at the start of the string holding it
    let control = text.char_indices().find(|&(k, c)| {
        (c.is_ascii_control() && !matches!(c, '\t' | '\n' | '\r')) || (c == '\r' && !text[k..].starts_with("\r\n"))
    });
    if let Some((offset, c)) = control {
        let (line, column) = ctx.lines.line_column(text, offset);
        return Err(Error::Parse {
            file: source.to_string(),
            line: Some(line),
            message: format!("column {column}: the control character {} is not allowed in TOML", describe(c)),
        });
    }
    let file: FileToml = toml::from_str(text).map_err(|e| ctx.toml_error(&e))?;
    ctx.read(file)
}
