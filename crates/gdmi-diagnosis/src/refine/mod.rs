//! Refinement of fault hypotheses on the plant: Levenberg–Marquardt on the noise-scaled
//! residual over each hypothesis's faulty causes, all hypotheses started, then the calls
//! left spent on whichever currently explains the symptoms best. Every point simulated
//! is first projected onto the feasible set (the ranges and any constraint rows, such as
//! a fault budget), and the fit moves to the projected point: steps, finite-difference
//! probes and starts alike stay feasible.
//!
//! Split by idea: [`residuals`] is what a fit sees of the plant (the noise-scaled
//! residual of a hypothesis's magnitudes, within the call budget); [`fit`] is the
//! Levenberg–Marquardt fit of one hypothesis and [`centre`] its move along a direction
//! the symptoms cannot see; [`screen`] predicts which neighbouring fault sets to try when
//! the best fit still misfits; [`allocate`] spreads the call budget over the hypotheses.
//! The numerics (the Marquardt step, bounded linear least squares, Broyden's update) are
//! gdmi-core's [`gdmi_core::numerics`], shared with `gdmi` and `dls`.

mod allocate;
mod centre;
mod fit;
mod residuals;
mod screen;

pub(crate) use allocate::refine;

/// How close to healthy a fit may bring a cause it holds faulty by default
/// ([`crate::SMALLEST_FAULT`], the spec's `diagnosis.smallest_fault`), as a fraction of
/// the way to the end of its range: small enough that a fault the data shows at any size is
/// fitted at that size (a fault is as small as its symptoms say, not the scenario
/// prior's 5 %), and above 0 so that a fault set stays itself (the set without the cause
/// is its own hypothesis).
///
/// It was the scenario prior's smallest magnitude (5 %) until issue 17: a detected fault
/// below that could not be fitted and came out as other causes, often a large pair along
/// a direction the symptoms cannot see (docs/diagnosis.md, "Small faults").
pub(crate) const FLOOR: f64 = 1e-4;
