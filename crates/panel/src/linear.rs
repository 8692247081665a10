//! Dense LU factorisation (faer) reused for many right-hand sides.
//!
//! A large system is factorised in single precision and each solve refined in double precision
//! (mixed-precision iterative refinement: Wilkinson's scheme, as in LAPACK's `dsgesv`): the f32 LU
//! costs about half the f64 one, and each refinement step, a residual in f64 and a correction
//! through the f32 factors, divides the error by about κ(A)·2⁻²⁴, so two or three steps reach the
//! f64 LU's own answer. Where the f32 factors are too poor for that (a nearly singular system,
//! refinement that stalls) the f64 LU is made and used instead.

use crate::error::{PanelError, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::linalg::solvers::{PartialPivLu, SolveCore};
use faer::perm::PermRef;
use faer::{Conj, Mat, MatMut};
use std::sync::OnceLock;

/// The default limit on the memory of a solver's dense matrices: 4 GiB (raise it in the solver's
/// options); the machine's own memory caps it.
pub const DEFAULT_MEMORY_LIMIT: u64 = 4 << 30;

/// Systems of at least this many unknowns are factorised in single precision and refined in
/// double; smaller ones in double (below it the f32 LU saves little and refinement costs more).
pub const MIXED_PRECISION_FROM: usize = 400;

/// Refinement stops when what is left of every column's error is below this fraction of the
/// column: the last correction itself, or that correction times the steps' measured contraction
/// ρ/(1 − ρ) (each step divides the error by at least two, or refinement is abandoned); far below
/// the 1e-10 the solvers promise.
const REFINED: f64 = 1e-12;

/// At most this many refinement steps before falling back to the f64 LU.
const MAX_REFINEMENTS: usize = 10;

/// The f32 factors' smallest pivot against their largest below which the f64 LU is used at once.
const F32_PIVOT_RATIO: f64 = 1e-5;

/// Refuses a dense system of `unknowns` whose `matrices` n × n matrices of f64 would need more
/// memory than `limit` or than the machine has, before anything is allocated.
pub fn check_memory(unknowns: usize, matrices: f64, limit: u64) -> Result<()> {
    let bytes = matrices * 8.0 * (unknowns as f64).powi(2);
    let limit = machine_memory().map_or(limit, |m| m.min(limit));
    if bytes > limit as f64 {
        return Err(PanelError::TooLarge { unknowns, bytes: bytes as u64, limit });
    }
    Ok(())
}

/// The machine's memory in bytes, where the system tells it (`/proc/meminfo` on Linux), read once.
fn machine_memory() -> Option<u64> {
    static MEMORY: OnceLock<Option<u64>> = OnceLock::new();
    *MEMORY.get_or_init(|| {
        let text = std::fs::read_to_string("/proc/meminfo").ok()?;
        let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kib * 1024)
    })
}

/// The precision a system is factorised in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// f64 factors.
    Double,
    /// f32 factors, each solve refined to the f64 answer.
    Mixed,
}

/// An LU factorisation with partial pivoting of a square influence matrix (see the [module](self)).
#[derive(Debug)]
pub struct DenseLu {
    factors: Factors,
}

#[derive(Debug)]
enum Factors {
    Double(PartialPivLu<f64>),
    Mixed(Box<Mixed>),
}

/// The matrix kept for the residuals, its f32 factors, and its f64 factors once needed.
#[derive(Debug)]
struct Mixed {
    matrix: Mat<f64>,
    single: SingleLu,
    /// Made the first time refinement stalls.
    double: OnceLock<PartialPivLu<f64>>,
}

impl DenseLu {
    /// Factorises `matrix`, in mixed precision from [`MIXED_PRECISION_FROM`] unknowns; a relative
    /// pivot below 1e-13 means a singular system.
    pub fn new(matrix: Mat<f64>) -> Result<Self> {
        let precision = if matrix.nrows() >= MIXED_PRECISION_FROM { Precision::Mixed } else { Precision::Double };
        Self::with_precision(matrix, precision)
    }

    /// Factorises `matrix` in the given precision (mixed falls back to double where the f32 factors'
    /// pivots are too small to refine from).
    pub fn with_precision(matrix: Mat<f64>, precision: Precision) -> Result<Self> {
        if precision == Precision::Mixed {
            let single = SingleLu::new(&matrix);
            let (smallest, largest) = pivot_range(single.lu.diagonal().column_vector().iter().map(|d| d.abs()));
            if smallest.is_finite() && smallest > F32_PIVOT_RATIO * largest {
                return Ok(Self {
                    factors: Factors::Mixed(Box::new(Mixed { matrix, single, double: OnceLock::new() })),
                });
            }
        }
        let lu = double(&matrix)?;
        Ok(Self { factors: Factors::Double(lu) })
    }

    /// The precision of the factors.
    pub fn precision(&self) -> Precision {
        match self.factors {
            Factors::Double(_) => Precision::Double,
            Factors::Mixed(_) => Precision::Mixed,
        }
    }

    /// Solves in place for every column of `rhs`.
    pub fn solve_in_place(&self, rhs: &mut Mat<f64>) {
        match &self.factors {
            Factors::Double(lu) => lu.solve_in_place_with_conj(Conj::No, rhs.as_mut()),
            Factors::Mixed(mixed) => {
                let Mixed { matrix, single, double: fallback } = mixed.as_ref();
                if !refine(matrix, single, rhs) {
                    // The matrix passed the f64 check's pivot test in f32 with margin: its f64
                    // factors exist.
                    let lu = fallback.get_or_init(|| matrix.partial_piv_lu());
                    lu.solve_in_place_with_conj(Conj::No, rhs.as_mut());
                }
            }
        }
    }
}

/// The smallest pivot of a column update's capacitance matrix, against its largest, below which
/// [`DenseLu::solve_updated`] declines.
const UPDATE_PIVOT_RATIO: f64 = 1e-8;

impl DenseLu {
    /// Solves in place $(A + \Delta C\,E^\mathsf T)\,x = b$ for the one column of `rhs`, where
    /// $A$ is the factorised matrix and $\Delta C$ (`change`, n × m) the change of its columns
    /// `columns` (the Woodbury identity): $x = y - Z\,(I + E^\mathsf T Z)^{-1} E^\mathsf T y$ with
    /// $y = A^{-1} b$, $Z = A^{-1}\Delta C$. Cost: m + 1 solves and an m × m LU, against a new
    /// n × n factorisation. False (`rhs` untouched) where the capacitance matrix
    /// $I + E^\mathsf T Z$ is near singular (refactorise then).
    pub fn solve_updated(&self, change: &Mat<f64>, columns: &[usize], rhs: &mut Mat<f64>) -> bool {
        let (n, m, k) = (rhs.nrows(), columns.len(), rhs.ncols());
        // Z and y in one solve: [ΔC | b] (one pass of the factors, one refinement loop).
        let mut zy = Mat::<f64>::from_fn(n, m + k, |i, c| if c < m { change[(i, c)] } else { rhs[(i, c - m)] });
        self.solve_in_place(&mut zy);
        let (z, y) = (zy.subcols(0, m), zy.subcols(m, k));
        let capacitance = Mat::<f64>::from_fn(m, m, |a, b| z[(columns[a], b)] + if a == b { 1.0 } else { 0.0 });
        let factors = capacitance.partial_piv_lu();
        let (smallest, largest) = pivot_range(factors.U().diagonal().column_vector().iter().map(|d| d.abs()));
        if !(smallest.is_finite() && smallest > UPDATE_PIVOT_RATIO * largest) {
            return false;
        }
        let mut t = Mat::<f64>::from_fn(m, k, |a, c| y[(columns[a], c)]);
        factors.solve_in_place_with_conj(Conj::No, t.as_mut());
        *rhs = y - z * &t;
        true
    }
}

/// The f64 LU of `matrix`, refused where it is singular.
fn double(matrix: &Mat<f64>) -> Result<PartialPivLu<f64>> {
    let lu = matrix.partial_piv_lu();
    let (smallest, largest) = pivot_range(lu.U().diagonal().column_vector().iter().map(|d| d.abs()));
    if matrix.nrows() > 0 && (smallest.is_nan() || smallest <= 1e-13 * largest) {
        return Err(PanelError::Singular { pivot: if largest > 0.0 { smallest / largest } else { 0.0 } });
    }
    Ok(lu)
}

/// The smallest and largest of the pivots' magnitudes (NaN where one is).
fn pivot_range<T: Into<f64> + Copy>(pivots: impl Iterator<Item = T>) -> (f64, f64) {
    let (mut smallest, mut largest) = (f64::INFINITY, 0.0f64);
    for d in pivots {
        let d: f64 = d.into();
        smallest = if d.is_nan() { f64::NAN } else { smallest.min(d) };
        largest = largest.max(d);
    }
    (smallest, largest)
}

/// The f32 LU of a matrix made in place, its L (unit, strictly below the diagonal) and U (on and
/// above it) in one matrix as LAPACK keeps them: the f32 copy is the only one made.
#[derive(Debug)]
struct SingleLu {
    lu: Mat<f32>,
    forward: Vec<usize>,
    backward: Vec<usize>,
}

impl SingleLu {
    fn new(matrix: &Mat<f64>) -> Self {
        let n = matrix.nrows();
        let mut lu = Mat::<f32>::from_fn(n, n, |i, j| matrix[(i, j)] as f32);
        let (mut forward, mut backward) = (vec![0; n], vec![0; n]);
        let par = faer::get_global_parallelism();
        let scratch = factor::lu_in_place_scratch::<usize, f32>(n, n, par, Default::default());
        factor::lu_in_place(
            lu.as_mut(),
            &mut forward,
            &mut backward,
            par,
            MemStack::new(&mut MemBuffer::new(scratch)),
            Default::default(),
        );
        Self { lu, forward, backward }
    }

    fn solve_in_place(&self, rhs: MatMut<'_, f32>) {
        let (n, k, par) = (self.lu.nrows(), rhs.ncols(), faer::get_global_parallelism());
        let perm = PermRef::new_checked(&self.forward, &self.backward, n);
        let scratch = solve::solve_in_place_scratch::<usize, f32>(n, k, par);
        let (l, u) = (self.lu.as_ref(), self.lu.as_ref());
        solve::solve_in_place_with_conj(l, u, perm, Conj::No, rhs, par, MemStack::new(&mut MemBuffer::new(scratch)));
    }
}

/// Solves `matrix · x = rhs` in place by the f32 factors and f64 refinement; false (`rhs`
/// untouched) where refinement stalls.
fn refine(matrix: &Mat<f64>, single: &SingleLu, rhs: &mut Mat<f64>) -> bool {
    let (n, k) = (rhs.nrows(), rhs.ncols());
    let through_single = |r: &Mat<f64>| -> Mat<f64> {
        let mut r32 = Mat::<f32>::from_fn(n, k, |i, j| r[(i, j)] as f32);
        single.solve_in_place(r32.as_mut());
        Mat::from_fn(n, k, |i, j| r32[(i, j)] as f64)
    };
    let largest = |m: &Mat<f64>, j: usize| (0..n).fold(0.0f64, |a, i| a.max(m[(i, j)].abs()));
    let mut x = through_single(rhs);
    let mut last = f64::INFINITY;
    for _ in 0..MAX_REFINEMENTS {
        let residual = &*rhs - matrix * &x;
        let correction = through_single(&residual);
        x += &correction;
        // The worst column's correction relative to that column.
        let worst = (0..k).fold(0.0f64, |w, j| {
            let size = largest(&x, j);
            w.max(if size > 0.0 { largest(&correction, j) / size } else { 0.0 })
        });
        if worst <= REFINED {
            rhs.copy_from(&x);
            return true;
        }
        if !worst.is_finite() || worst > 0.5 * last {
            return false;
        }
        // The steps contract the error by ρ = worst / last (at most ½ here), so what is left after
        // this correction is below ρ/(1 − ρ) of it: done when that is below the target (typically
        // after the second step, whose correction is ~1e-10 with ρ ~ 1e-5).
        let rho = worst / last;
        if last.is_finite() && worst * rho / (1.0 - rho) <= REFINED {
            rhs.copy_from(&x);
            return true;
        }
        last = worst;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_column_update_solves_the_changed_system() {
        for n in [60, MIXED_PRECISION_FROM + 10] {
            let a = influence_like(n);
            let columns = [3, 17, n - 1];
            let change = Mat::from_fn(n, 3, |i, k| 0.2 * ((i + 7 * k) as f64 * 0.3).sin());
            let mut changed = a.clone();
            for (k, &j) in columns.iter().enumerate() {
                for i in 0..n {
                    changed[(i, j)] += change[(i, k)];
                }
            }
            let b = Mat::from_fn(n, 2, |i, c| (i as f64 * 0.11 + c as f64).cos());
            let mut x = b.clone();
            assert!(DenseLu::new(a).unwrap().solve_updated(&change, &columns, &mut x));
            let r = &b - &changed * &x;
            assert!((0..n).all(|i| r[(i, 0)].abs() < 1e-12 && r[(i, 1)].abs() < 1e-12));
        }
    }

    /// A nonsymmetric, diagonally heavy matrix like an influence matrix's.
    fn influence_like(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            let d = i as f64 - j as f64;
            if i == j {
                -3.0 - (i as f64).sin()
            } else {
                1.0 / (1.0 + d.abs()) + 0.3 * (0.7 * d).sin() / (1.0 + d * d)
            }
        })
    }

    #[test]
    fn mixed_precision_gives_the_double_precision_answer() {
        let n = MIXED_PRECISION_FROM + 37;
        let a = influence_like(n);
        let b = Mat::from_fn(n, 3, |i, j| ((i * (j + 1)) as f64 * 0.37).cos() + j as f64);
        let mixed = DenseLu::new(a.clone()).unwrap();
        assert_eq!(mixed.precision(), Precision::Mixed);
        let exact = DenseLu::with_precision(a.clone(), Precision::Double).unwrap();
        let (mut x, mut y) = (b.clone(), b.clone());
        mixed.solve_in_place(&mut x);
        exact.solve_in_place(&mut y);
        for j in 0..3 {
            let size = (0..n).fold(0.0f64, |m, i| m.max(y[(i, j)].abs()));
            for i in 0..n {
                assert_relative_eq!(x[(i, j)], y[(i, j)], epsilon = 1e-13 * size);
            }
        }
        // And the residual is the f64 solve's.
        let r = &b - &a * &x;
        assert!((0..n).all(|i| r[(i, 0)].abs() < 1e-12));
    }

    #[test]
    fn a_system_too_poor_for_single_precision_is_solved_in_double() {
        // Rank one short in f32's eyes, well posed in f64's.
        let n = MIXED_PRECISION_FROM;
        let mut a = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 });
        for j in 0..n {
            a[(1, j)] = a[(0, j)] + 1e-9 * (j as f64 + 1.0);
        }
        let lu = DenseLu::new(a.clone()).unwrap();
        assert_eq!(lu.precision(), Precision::Double);
        let mut x = Mat::from_fn(n, 1, |i, _| i as f64);
        lu.solve_in_place(&mut x);
        let r = &Mat::from_fn(n, 1, |i, _| i as f64) - &a * &x;
        assert!((0..n).all(|i| r[(i, 0)].abs() < 1e-6));
    }

    #[test]
    fn a_singular_system_is_refused_in_either_precision() {
        let n = MIXED_PRECISION_FROM;
        let mut a = influence_like(n);
        for j in 0..n {
            a[(5, j)] = a[(3, j)];
        }
        assert!(matches!(DenseLu::new(a.clone()), Err(PanelError::Singular { .. })));
        assert!(matches!(DenseLu::with_precision(a, Precision::Double), Err(PanelError::Singular { .. })));
    }
}
