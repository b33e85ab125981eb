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
//! the best fit still misfits, and every fault set's fit once it fits; [`allocate`]
//! spreads the call budget over the hypotheses.
//! The numerics (the Marquardt step, bounded linear least squares, Broyden's update) are
//! gdmi-core's [`gdmi_core::numerics`], shared with `gdmi` and `dls`.

mod allocate;
mod centre;
mod fit;
mod prior;
mod residuals;
mod screen;

pub(crate) use allocate::refine;
