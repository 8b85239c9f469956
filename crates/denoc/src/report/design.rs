//! The redesign a comparison report is about ([`DesignSection`]): its parts, its material,
//! the tolerance asked for, its price, and the trade-off curve of the same request
//! ([`crate::design::simplify::pareto()`]) — what `denoc simplify --report` puts on the page.

use crate::design::simplify::{pareto, Pareto};
use crate::design::{Redesign, SimplifyRequest};
use crate::Robot;

/// What a report shows of a redesign beyond the two arms: the redesign itself (its arm,
/// parts, material, price and verified variation: [`Redesign`]), the tolerance asked for and
/// the trade-off curve.
#[derive(Clone, Debug)]
pub struct DesignSection {
    /// The redesign; its arm is the report's second arm and its price the one shown (not
    /// computed again).
    pub design: Redesign,
    /// The GIM variation asked for (relative), `None` for exact constancy.
    pub tolerance: Option<f64>,
    /// The trade-off curve of the same request, or the sentence saying why there is none (a
    /// target that is not a constant GIM, an arm too large for near-constant targets).
    pub curve: std::result::Result<Pareto, String>,
}

impl DesignSection {
    /// The section of `design`, made by `request` (whose tolerance it records), with `curve`
    /// ([`trade_off`] of the same request, or a curve computed already).
    pub fn new(design: &Redesign, request: &SimplifyRequest, curve: std::result::Result<Pareto, String>) -> Self {
        DesignSection { design: design.clone(), tolerance: request.tolerance, curve }
    }
}

/// The trade-off curve of `request` on `original` for a report: [`pareto()`], or why there is
/// none, as one sentence (the error's message).
///
/// ```
/// use denoc::design::{SimplifyRequest, SimplifyTarget};
/// use denoc::report::trade_off;
/// let fig3 = denoc::model::bundled("saha2006-fig3").unwrap();
/// assert_eq!(trade_off(&fig3, &SimplifyRequest::new(SimplifyTarget::CONSTANT)).unwrap().points.len(), 8);
/// let why = trade_off(&fig3, &SimplifyRequest::new(SimplifyTarget::BALANCED)).unwrap_err();
/// assert!(why.contains("not for the balanced target"), "{why}");
/// ```
pub fn trade_off(original: &Robot, request: &SimplifyRequest) -> std::result::Result<Pareto, String> {
    pareto(original, request).map_err(|e| e.to_string())
}
