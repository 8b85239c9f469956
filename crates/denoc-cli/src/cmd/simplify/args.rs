//! The parsers of `simplify`'s own arguments (`--link`, `--com-box`, `--com-ellipsoid`,
//! `--max-added-mass`, `--weight`, `--joints`, `--elements`, `--lump`, `--lump-at`,
//! `--target`): plain functions from text, with no other state, so that `fuzz/` can run them
//! (its `simplify_args` target includes this file).

use denoc::design::SimplifyTarget;

/// A value for one link, 1-based, with the text it came from (for messages).
#[derive(Clone, Debug)]
pub struct PerLink<T> {
    pub(crate) link: usize,
    pub(crate) value: T,
    pub(crate) text: String,
}

/// The argument of `--link`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Freedom {
    /// Nothing may change.
    Fixed,
    /// Only added material.
    CounterMasses,
    /// These quantities may change (the others are held).
    Change {
        /// The mass.
        mass: bool,
        /// The mass centre.
        com: bool,
        /// The inertia about the mass centre.
        inertia: bool,
    },
}

/// The argument of `--max-added-mass`: one link (1-based) or every link.
#[derive(Clone, Debug)]
pub struct MaxAddedMass {
    pub(crate) link: Option<usize>,
    pub(crate) kg: f64,
    pub(crate) text: String,
}

/// The argument of `--joints`: ascending 1-based ranges, checked against the arm later.
#[derive(Clone, Debug)]
pub struct JointList {
    pub(crate) ranges: Vec<(usize, usize)>,
    pub(crate) text: String,
}

/// The argument of `--elements`: 1-based (row, column) pairs, checked against the arm later.
#[derive(Clone, Debug)]
pub struct ElementList {
    pub(crate) pairs: Vec<(usize, usize)>,
    pub(crate) text: String,
}

pub(crate) fn element_list(text: &str) -> Result<ElementList, String> {
    let mut pairs = Vec::new();
    for piece in text.split(',') {
        let Some((r, c)) = piece.split_once(':') else {
            return Err(format!("'{piece}' is not an element: write ROW:COL, e.g. 3:2"));
        };
        pairs.push((number(r, "joint")?, number(c, "joint")?));
    }
    Ok(ElementList { pairs, text: text.to_string() })
}

/// The argument of `--lump`: 1-based `first..=last`, `first >= 2`.
#[derive(Clone, Copy, Debug)]
pub struct LumpRange {
    pub(crate) first: usize,
    pub(crate) last: usize,
}

impl std::fmt::Display for LumpRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.first == self.last {
            write!(f, "{}", self.first)
        } else {
            write!(f, "{}-{}", self.first, self.last)
        }
    }
}

/// The argument of `--lump-at` (a newtype: clap reads `Option<Vec<_>>` as repeated values).
#[derive(Clone, Debug)]
pub struct LumpAt(pub(crate) Vec<f64>);

pub(crate) fn lump_at_arg(text: &str) -> Result<LumpAt, String> {
    crate::vector::parse(text).map(LumpAt)
}

pub(crate) fn target_arg(text: &str) -> Result<SimplifyTarget, String> {
    SimplifyTarget::parse(text).map_err(|e| e.to_string())
}

/// A joint or link number: 1-based.
pub(crate) fn number(piece: &str, what: &str) -> Result<usize, String> {
    let piece = piece.trim();
    match piece.parse::<usize>() {
        Ok(0) => Err(format!("{what} 0 does not exist: {what}s are numbered from 1")),
        Ok(k) => Ok(k),
        Err(_) => Err(format!("'{piece}' is not a {what} number (1 is the first {what})")),
    }
}

/// `a-b` or `a`, 1-based, ascending.
pub(crate) fn range(piece: &str, what: &str) -> Result<(usize, usize), String> {
    let piece = piece.trim();
    if piece.is_empty() {
        return Err(format!("an empty item: write {what} numbers such as 1-3 or 1,2,4"));
    }
    let (lo, hi) = match piece.split_once('-') {
        Some((a, b)) => (number(a, what)?, number(b, what)?),
        None => {
            let k = number(piece, what)?;
            (k, k)
        }
    };
    if lo > hi {
        return Err(format!("the range '{piece}' runs backwards: write {hi}-{lo}"));
    }
    Ok((lo, hi))
}

pub(crate) fn joint_list(text: &str) -> Result<JointList, String> {
    let ranges = text.split(',').map(|p| range(p, "joint")).collect::<Result<Vec<_>, _>>()?;
    Ok(JointList { ranges, text: text.to_string() })
}

pub(crate) fn lump_range(text: &str) -> Result<LumpRange, String> {
    let (first, last) = range(text, "joint")?;
    if first < 2 {
        return Err("joint 1 cannot be locked: the target needs at least one free joint, so start the range at 2 \
                    or later (e.g. 4-6 on a 6-joint arm)"
            .to_string());
    }
    Ok(LumpRange { first, last })
}

/// `K:REST` with K a 1-based link number.
pub(crate) fn link_and<'t>(text: &'t str, example: &str) -> Result<(usize, &'t str), String> {
    let Some((k, rest)) = text.split_once(':') else {
        return Err(format!("write the link number, a colon and the value, e.g. {example}"));
    };
    Ok((number(k, "link")?, rest))
}

/// Exactly `count` comma-separated finite numbers.
pub(crate) fn numbers(text: &str, count: usize, names: &str) -> Result<Vec<f64>, String> {
    let v = crate::vector::parse(text)?;
    if v.len() != count {
        return Err(format!("{} value(s) given, {count} needed: {names}", v.len()));
    }
    Ok(v)
}

pub(crate) fn link_arg(text: &str) -> Result<PerLink<Freedom>, String> {
    let (link, what) = link_and(text, "2:com,inertia")?;
    let value = match what.trim() {
        "fixed" => Freedom::Fixed,
        "counter-masses" => Freedom::CounterMasses,
        "any" => Freedom::Change { mass: true, com: true, inertia: true },
        list => {
            let (mut mass, mut com, mut inertia) = (false, false, false);
            for word in list.split(',').map(str::trim) {
                match word {
                    "mass" => mass = true,
                    "com" => com = true,
                    "inertia" => inertia = true,
                    other => {
                        return Err(format!(
                            "'{other}' is not something a link can change: write fixed, counter-masses, any, or a \
                             comma list of mass, com, inertia"
                        ))
                    }
                }
            }
            if com && !inertia {
                return Err(format!(
                    "'{what}' moves the mass centre of link {link} but holds its inertia about the mass centre, \
                     which is not a linear condition: add inertia ({link}:{what},inertia) or hold the mass centre"
                ));
            }
            Freedom::Change { mass, com, inertia }
        }
    };
    Ok(PerLink { link, value, text: text.to_string() })
}

pub(crate) fn com_box_arg(text: &str) -> Result<PerLink<[[f64; 2]; 3]>, String> {
    let (link, rest) = link_and(text, "2:-0.1,0.1,-0.05,0.05,0,0.3")?;
    let v = numbers(rest, 6, "XLO,XHI,YLO,YHI,ZLO,ZHI (m)")?;
    let value = [[v[0], v[1]], [v[2], v[3]], [v[4], v[5]]];
    Ok(PerLink { link, value, text: text.to_string() })
}

pub(crate) fn com_ellipsoid_arg(text: &str) -> Result<PerLink<[f64; 6]>, String> {
    let (link, rest) = link_and(text, "2:0.1,0,0,0.05,0.05,0.05")?;
    let v = numbers(rest, 6, "CX,CY,CZ,AX,AY,AZ (m)")?;
    Ok(PerLink { link, value: std::array::from_fn(|i| v[i]), text: text.to_string() })
}

/// A number (its range is the library's to check; the subcommand names the flag in the message).
pub(crate) fn number_of(text: &str) -> Result<f64, String> {
    let text = text.trim();
    text.parse::<f64>().map_err(|_| format!("'{text}' is not a number"))
}

pub(crate) fn max_added_mass_arg(text: &str) -> Result<MaxAddedMass, String> {
    let (link, kg) = match text.split_once(':') {
        Some(_) => {
            let (k, rest) = link_and(text, "2:0.5")?;
            (Some(k), rest)
        }
        None => (None, text),
    };
    Ok(MaxAddedMass { link, kg: number_of(kg)?, text: text.to_string() })
}

pub(crate) fn weight_arg(text: &str) -> Result<PerLink<f64>, String> {
    let (link, w) = link_and(text, "2:10")?;
    Ok(PerLink { link, value: number_of(w)?, text: text.to_string() })
}
