//! The projection QP `min ½‖x − a‖²` over the box and the linear rows, with Clarabel.
//! One solver is built per projector and reused: only `q = −a` changes between calls.

use super::{FeasibleSet, LinearConstraint, ProjectionError};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};

pub(super) struct Qp {
    solver: DefaultSolver<f64>,
    q: Vec<f64>,
}

impl std::fmt::Debug for Qp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Qp").field("n", &self.q.len()).finish()
    }
}

impl Qp {
    pub(super) fn new(set: &FeasibleSet) -> Result<Self, ProjectionError> {
        let n = set.lo.len();
        let q = vec![0.0; n];
        let solver = build(&set.lo, &set.hi, &set.constraints, &q)?;
        Ok(Qp { solver, q })
    }

    /// Replaces `action` by the QP's solution for `a = action`.
    pub(super) fn project(&mut self, action: &mut [f64]) -> Result<(), ProjectionError> {
        for (q, a) in self.q.iter_mut().zip(action.iter()) {
            *q = -a;
        }
        self.solver
            .update_q(&self.q)
            .map_err(|e| ProjectionError(e.to_string()))?;
        self.solver.solve();
        let solution = &self.solver.solution;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved
                if solution.x.iter().all(|x| x.is_finite()) =>
            {
                action.copy_from_slice(&solution.x);
                Ok(())
            }
            status => Err(ProjectionError(format!(
                "the QP solver ended with {status:?}"
            ))),
        }
    }
}

/// Whether the box and `constraints` have a point in common.
pub(super) fn feasible(
    lo: &[f64],
    hi: &[f64],
    constraints: &[LinearConstraint],
) -> Result<bool, ProjectionError> {
    let q = vec![0.0; lo.len()];
    let mut solver = build(lo, hi, constraints, &q)?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(true),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(false),
        // A set on the edge of empty (a row that misses the box by 1e-7) can stall the
        // interior point: decide it by how far the rows must be relaxed instead.
        first => phase_one(lo, hi, constraints).map_err(|last| {
            ProjectionError(format!(
                "could not decide whether the rows can hold together within the action \
                 ranges (the solver ended with {first:?}, then {last}); check the rows for \
                 near-conflicts or badly scaled coefficients"
            ))
        }),
    }
}

/// Why phase one did not decide: its LP could not be set up, or did not solve.
#[derive(Debug)]
enum PhaseOneError {
    Build(String),
    Status(SolverStatus),
}

impl std::fmt::Display for PhaseOneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PhaseOneError::Build(e) => f.write_str(e),
            PhaseOneError::Status(s) => write!(f, "{s:?} on the relaxed rows"),
        }
    }
}

/// Phase one: the least slack `s ≥ 0` with every row relaxed by `s·(1 + |bound|)`
/// (`c·x − s(1+|max|) ≤ max`, …) and the box kept hard. The set is taken as not empty
/// when `s` is below the projector's own solver tolerance; an `Err` is the solver's
/// status when even this LP does not solve.
fn phase_one(
    lo: &[f64],
    hi: &[f64],
    constraints: &[LinearConstraint],
) -> Result<bool, PhaseOneError> {
    let n = lo.len();
    let s = n;
    let mut t = Triplets::default();
    for c in constraints {
        for (sign, bound) in [(1.0, c.max), (-1.0, c.min)] {
            if let Some(bound) = bound {
                let slack = (s, -(1.0 + bound.abs()));
                t.row(signed(c, sign).chain([slack]), sign * bound);
            }
        }
    }
    for j in 0..n {
        for (sign, bound) in [(1.0, hi[j]), (-1.0, lo[j])] {
            t.row([(j, sign)], sign * bound);
        }
    }
    t.row([(s, -1.0)], 0.0);
    let m = t.b.len();
    let a = CscMatrix::new_from_triplets(m, n + 1, t.rows, t.cols, t.vals);
    let p = CscMatrix::zeros((n + 1, n + 1));
    let mut q = vec![0.0; n + 1];
    q[s] = 1.0;
    let cones = [NonnegativeConeT(m)];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &t.b, &cones, settings)
        .map_err(|e| PhaseOneError::Build(e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved if solver.solution.x[s].is_finite() => {
            Ok(solver.solution.x[s] <= 1e-10)
        }
        status => Err(PhaseOneError::Status(status)),
    }
}

/// The solver for `min ½‖x‖² + qᵀx` over the box and the rows: equality rows in a zero
/// cone, then `c·x ≤ max`, `−c·x ≤ −min`, `x ≤ hi`, `−x ≤ −lo` in a nonnegative cone.
fn build(
    lo: &[f64],
    hi: &[f64],
    constraints: &[LinearConstraint],
    q: &[f64],
) -> Result<DefaultSolver<f64>, ProjectionError> {
    let n = lo.len();
    let mut t = Triplets::default();
    let mut zeros = 0;
    for c in constraints {
        if let (Some(min), Some(max)) = (c.min, c.max) {
            if min == max {
                t.row(signed(c, 1.0), max);
                zeros += 1;
            }
        }
    }
    for c in constraints {
        if c.min.is_some() && c.min == c.max {
            continue;
        }
        if let Some(max) = c.max {
            t.row(signed(c, 1.0), max);
        }
        if let Some(min) = c.min {
            t.row(signed(c, -1.0), -min);
        }
    }
    for j in 0..n {
        t.row([(j, 1.0)], hi[j]);
        t.row([(j, -1.0)], -lo[j]);
    }
    let m = t.b.len();
    let a = CscMatrix::new_from_triplets(m, n, t.rows, t.cols, t.vals);
    let p = CscMatrix::identity(n);
    let mut cones: Vec<SupportedConeT<f64>> = vec![];
    if zeros > 0 {
        cones.push(ZeroConeT(zeros));
    }
    cones.push(NonnegativeConeT(m - zeros));
    let settings = DefaultSettings {
        verbose: false,
        presolve_enable: false,
        // Tighter than the defaults: a projection is a point, not an objective value.
        tol_gap_abs: 1e-11,
        tol_gap_rel: 1e-11,
        tol_feas: 1e-11,
        tol_ktratio: 1e-9,
        ..DefaultSettings::default()
    };
    DefaultSolver::new(&p, q, &a, &t.b, &cones, settings)
        .map_err(|e| ProjectionError(e.to_string()))
}

/// The entries `(column, sign·coefficient)` of `c`'s row.
fn signed(c: &LinearConstraint, sign: f64) -> impl Iterator<Item = (usize, f64)> + '_ {
    c.coefficients
        .iter()
        .enumerate()
        .map(move |(j, &v)| (j, sign * v))
}

/// A sparse constraint matrix `A` by its triplets, and the right-hand side `b`, row by row.
#[derive(Default)]
struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
    b: Vec<f64>,
}

impl Triplets {
    /// Appends the row `entries · x` (`(column, value)`, zeros left out) with bound `bound`.
    fn row(&mut self, entries: impl IntoIterator<Item = (usize, f64)>, bound: f64) {
        let r = self.b.len();
        for (j, v) in entries {
            if v != 0.0 {
                self.rows.push(r);
                self.cols.push(j);
                self.vals.push(v);
            }
        }
        self.b.push(bound);
    }
}
