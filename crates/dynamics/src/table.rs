//! Coefficient tables over a rectangular grid of any number of morph parameters (none to
//! [`MAX_PARAMETERS`]), with multilinear interpolation: exact at the nodes, continuous between them,
//! exact for functions linear in each parameter; outside the grid an error, or a clamp when the
//! caller asks for one.
//!
//! Tables are keyed by [`Coefficient`]; the control derivatives' indices refer to the tables'
//! control list ([`CoefficientTables::controls`]). Values are stored row-major: the last axis
//! varies fastest.

use crate::coefficient::Coefficient;
use crate::error::{DynamicsError, Result};
use crate::morph::{MorphState, MAX_PARAMETERS};
use std::collections::BTreeMap;

/// What a lookup outside the grid does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Bounds {
    /// Return [`DynamicsError::OutsideTable`].
    #[default]
    Error,
    /// Use the nearest point of the grid.
    Clamp,
}

/// One axis of a grid: a named morph parameter and its strictly increasing values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    name: String,
    values: Vec<f64>,
    /// The step when the values are uniform (indexed directly), found once.
    step: Option<f64>,
}

impl Axis {
    /// An axis of two or more strictly increasing finite values.
    pub fn new(name: &str, values: Vec<f64>) -> Result<Self> {
        if values.len() < 2
            || values.len() > u32::MAX as usize
            || values.windows(2).any(|w| !(w[1] > w[0]))
            || values.iter().any(|v| !v.is_finite())
        {
            return Err(DynamicsError::TableGrid { axis: name.to_string() });
        }
        let step = uniform_step(&values);
        Ok(Self { name: name.to_string(), values, step })
    }

    /// The parameter's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The error for a value outside the axis.
    #[cold]
    fn outside(&self, x: f64) -> DynamicsError {
        let (min, max) = (self.values[0], self.values[self.values.len() - 1]);
        DynamicsError::OutsideTable { name: self.name.clone(), value: x, min, max }
    }

    /// The cell holding `x` and the fraction across it.
    #[inline]
    /// The weights of the nodes in the C¹ cubic Hermite interpolant at `x`: on the cell holding
    /// `x`, the Hermite cubic through its two nodes' values with each node's slope the central
    /// difference of its neighbours (at an end, the slope of the parabola through the last three
    /// nodes; on a two-node axis, the straight line). Exact for quadratics on a uniform axis; up to
    /// four nodes, their weights summing to one.
    fn hermite(&self, x: f64, bounds: Bounds) -> Result<Vec<(usize, f64)>> {
        let (i, t) = self.locate(x, bounds)?;
        let g = &self.values;
        let n = g.len();
        // A node's slope as a combination of node values.
        let slope = |j: usize| -> Vec<(usize, f64)> {
            if n == 2 {
                let d = g[1] - g[0];
                vec![(0, -1.0 / d), (1, 1.0 / d)]
            } else if j == 0 {
                let (a, b) = (g[1] - g[0], g[2] - g[1]);
                vec![(0, -(2.0 * a + b) / (a * (a + b))), (1, (a + b) / (a * b)), (2, -a / (b * (a + b)))]
            } else if j == n - 1 {
                let (a, b) = (g[n - 2] - g[n - 3], g[n - 1] - g[n - 2]);
                vec![(n - 3, b / (a * (a + b))), (n - 2, -(a + b) / (a * b)), (n - 1, (a + 2.0 * b) / (b * (a + b)))]
            } else {
                let d = g[j + 1] - g[j - 1];
                vec![(j - 1, -1.0 / d), (j + 1, 1.0 / d)]
            }
        };
        let h = g[i + 1] - g[i];
        let (t2, t3) = (t * t, t * t * t);
        let mut out = vec![(i, 2.0 * t3 - 3.0 * t2 + 1.0), (i + 1, 3.0 * t2 - 2.0 * t3)];
        for (j, basis) in [(i, t3 - 2.0 * t2 + t), (i + 1, t3 - t2)] {
            if basis != 0.0 {
                for (k, c) in slope(j) {
                    match out.iter_mut().find(|(m, _)| *m == k) {
                        Some(slot) => slot.1 += h * basis * c,
                        None => out.push((k, h * basis * c)),
                    }
                }
            }
        }
        out.retain(|(_, w)| *w != 0.0);
        Ok(out)
    }

    fn locate(&self, x: f64, bounds: Bounds) -> Result<(usize, f64)> {
        let grid = &self.values;
        let (lo, hi) = (grid[0], grid[grid.len() - 1]);
        let tolerance = 1e-12 * (hi - lo);
        let x = if x.is_nan() {
            return Err(self.outside(x));
        } else if x < lo - tolerance || x > hi + tolerance {
            match bounds {
                Bounds::Error => return Err(self.outside(x)),
                Bounds::Clamp => x.clamp(lo, hi),
            }
        } else {
            x.clamp(lo, hi)
        };
        // A uniform grid is indexed directly; others by bisection.
        let last = grid.len() - 2;
        Ok(match self.step {
            Some(step) => {
                let u = (x - lo) / step;
                // u lies in [0, len - 1]: the 32-bit conversion is exact and cheaper.
                let i = (u as u32 as usize).min(last);
                (i, u - i as f64)
            }
            None => {
                let i = (grid.partition_point(|&g| g <= x).max(1) - 1).min(last);
                (i, (x - grid[i]) / (grid[i + 1] - grid[i]))
            }
        })
    }
}

/// A rectangular grid over one to [`MAX_PARAMETERS`] axes, its nodes numbered row-major (the last
/// axis fastest): what tables, and anything else laid over the morph space, interpolate on.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    axes: Vec<Axis>,
    /// The offset of one step along each axis in the node numbering.
    strides: Vec<usize>,
}

impl Grid {
    /// The grid of `axes` (at most [`MAX_PARAMETERS`] of them; none for an aircraft that does not
    /// morph, whose one node holds its constant coefficients).
    pub fn new(axes: Vec<Axis>) -> Result<Self> {
        if axes.len() > MAX_PARAMETERS {
            return Err(DynamicsError::TableGrid { axis: format!("list ({} axes, at most 8)", axes.len()) });
        }
        let mut strides = vec![1; axes.len()];
        for k in (1..axes.len()).rev() {
            strides[k - 1] = strides[k] * axes[k].values.len();
        }
        Ok(Self { axes, strides })
    }

    /// The two-parameter grid of the thesis: `sweep` (rad) × `span` (change, fraction).
    pub fn sweep_span(sweep: Vec<f64>, span: Vec<f64>) -> Result<Self> {
        Self::new(vec![Axis::new("sweep", sweep)?, Axis::new("span", span)?])
    }

    /// The axes.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The number of nodes.
    pub fn node_count(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// The number of a node from its per-axis indices; `None` outside the grid.
    pub fn node(&self, indices: &[usize]) -> Option<usize> {
        if indices.len() != self.axes.len() || indices.iter().zip(&self.axes).any(|(&i, a)| i >= a.values.len()) {
            return None;
        }
        Some(indices.iter().zip(&self.strides).map(|(i, s)| i * s).sum())
    }

    /// The node at these axis values (each within a millionth of a grid step of a grid value).
    pub fn nearest_node(&self, values: &[f64]) -> Option<usize> {
        if values.len() != self.axes.len() {
            return None;
        }
        let mut node = 0;
        for ((axis, stride), x) in self.axes.iter().zip(&self.strides).zip(values) {
            let step = axis.values.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
            let i = axis.values.iter().position(|v| (v - x).abs() <= 1e-6 * step)?;
            node += i * stride;
        }
        Some(node)
    }

    /// The morph state of every node, in node order.
    pub fn node_states(&self) -> Vec<MorphState> {
        (0..self.node_count())
            .map(|n| {
                let mut values = [0.0; MAX_PARAMETERS];
                for (v, (a, s)) in values.iter_mut().zip(self.axes.iter().zip(&self.strides)) {
                    *v = a.values[(n / s) % a.values.len()];
                }
                MorphState::new(&values[..self.axes.len()]).expect("a grid has at most MAX_PARAMETERS axes")
            })
            .collect()
    }

    /// The cell holding a morph state, which must have one value per axis.
    #[inline]
    pub fn cell(&self, morph: &MorphState, bounds: Bounds) -> Result<Cell> {
        if morph.len() != self.axes.len() {
            return Err(DynamicsError::MorphDimension { expected: self.axes.len(), found: morph.len() });
        }
        let mut cell = Cell { base: 0, active: 0, strides: [0; MAX_PARAMETERS], fractions: [0.0; MAX_PARAMETERS] };
        for ((axis, &stride), &x) in self.axes.iter().zip(&self.strides).zip(morph.values()) {
            let (mut i, mut t) = axis.locate(x, bounds)?;
            if t >= 1.0 {
                // On the cell's far node (the grid's last): that node, with weight one.
                (i, t) = (i + 1, 0.0);
            }
            cell.base += i * stride;
            // An axis the point sits on a node of adds nothing but a factor of one.
            if t != 0.0 {
                cell.strides[cell.active] = stride;
                cell.fractions[cell.active] = t;
                cell.active += 1;
            }
        }
        Ok(cell)
    }
}

impl Grid {
    /// The nodes and weights of the smooth (C¹, tensor-product cubic Hermite) interpolant at a
    /// morph state ([`Axis`]'s Hermite weights on each axis, multiplied): for quantities whose
    /// optimum over the shape must not sit at the nodes, as a multilinear interpolant's kinks make
    /// it. Up to 4ⁿ nodes for n axes.
    pub fn smooth_weights(&self, morph: &MorphState, bounds: Bounds) -> Result<Vec<(usize, f64)>> {
        if morph.len() != self.axes.len() {
            return Err(DynamicsError::MorphDimension { expected: self.axes.len(), found: morph.len() });
        }
        let mut out = vec![(0usize, 1.0f64)];
        for ((axis, &stride), &x) in self.axes.iter().zip(&self.strides).zip(morph.values()) {
            let w = axis.hermite(x, bounds)?;
            out = out.iter().flat_map(|&(n, a)| w.iter().map(move |&(k, b)| (n + k * stride, a * b))).collect();
        }
        Ok(out)
    }
}

/// Tables on one grid, keyed by coefficient and kept sorted by key.
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientTables {
    grid: Grid,
    controls: Vec<String>,
    keys: Vec<Coefficient>,
    data: Vec<Vec<f64>>,
}

/// Where a point lies in a grid: the first node of its cell and, for each axis the point is not
/// on a node of, the step to the next node and the fraction across; found once and used for every
/// table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    base: usize,
    active: usize,
    strides: [usize; MAX_PARAMETERS],
    fractions: [f64; MAX_PARAMETERS],
}

impl Cell {
    /// The node the point is on, when it is on one (every axis on a node).
    #[inline]
    pub fn node(&self) -> Option<usize> {
        (self.active == 0).then_some(self.base)
    }

    /// The nodes the point's value is made of, with their multilinear weights, the first axis's bit
    /// the most significant (the order of a nested loop over the axes).
    #[inline]
    pub fn corners(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let m = self.active;
        (0..1usize << m).map(move |c| {
            let (mut node, mut weight) = (self.base, 1.0);
            for k in 0..m {
                if c >> (m - 1 - k) & 1 == 1 {
                    node += self.strides[k];
                    weight *= self.fractions[k];
                } else {
                    weight *= 1.0 - self.fractions[k];
                }
            }
            (node, weight)
        })
    }
}

/// Several tables stored node by node, so one cell interpolates them all in one pass
/// ([`CoefficientTables::pack`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Packed {
    width: usize,
    nodes: Vec<f64>,
}

impl Packed {
    /// The number of values per node.
    #[inline]
    pub fn width(&self) -> usize {
        self.width
    }

    /// The values of node `n` (of the grid they were packed on), for packs of exactly `N` values.
    #[inline]
    pub fn node<const N: usize>(&self, n: usize) -> &[f64; N] {
        self.nodes[n * self.width..].first_chunk::<N>().expect("N is the width and the node is of the grid")
    }

    /// The packed values interpolated in `cell`, for packs of exactly `N` values (`N` the width).
    #[inline]
    pub fn at<const N: usize>(&self, cell: &Cell) -> [f64; N] {
        let node = |n: usize| self.node::<N>(n);
        let mut corners = cell.corners();
        // A cell always has one corner; it sets the sum (as adding to zero would), the others add.
        let (first, w) = corners.next().unwrap_or((0, 1.0));
        let mut out = node(first).map(|v| w * v);
        for (n, w) in corners {
            for (o, v) in out.iter_mut().zip(node(n)) {
                *o += w * v;
            }
        }
        out
    }

    /// The packed values weighted by `weights` (node, weight) — [`Grid::smooth_weights`]' — for
    /// packs of exactly `N` values.
    #[inline]
    pub fn weighted<const N: usize>(&self, weights: &[(usize, f64)]) -> [f64; N] {
        let mut out = [0.0; N];
        for &(n, w) in weights {
            for (o, v) in out.iter_mut().zip(self.node::<N>(n)) {
                *o += w * v;
            }
        }
        out
    }
}

impl CoefficientTables {
    /// Empty tables on `grid`, with no controls.
    pub fn new(grid: Grid) -> Self {
        Self { grid, controls: Vec::new(), keys: Vec::new(), data: Vec::new() }
    }

    /// The same tables with the control list the control derivatives refer to.
    pub fn with_controls(mut self, controls: Vec<String>) -> Result<Self> {
        if let Some(k) = self.keys.iter().find_map(|key| control_of(key).filter(|&k| k >= controls.len())) {
            return Err(DynamicsError::MissingTable { name: format!("control #{k} of a table") });
        }
        self.controls = controls;
        Ok(self)
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The grid's axes.
    pub fn axes(&self) -> &[Axis] {
        &self.grid.axes
    }

    /// The control names [`crate::coefficient::Variable::Control`] indices refer to.
    pub fn controls(&self) -> &[String] {
        &self.controls
    }

    /// The number of grid nodes.
    pub fn node_count(&self) -> usize {
        self.grid.node_count()
    }

    /// Adds (or replaces) a table, row-major over the axes (last fastest).
    pub fn insert(&mut self, key: Coefficient, values: Vec<f64>) -> Result<()> {
        if values.len() != self.node_count() || values.iter().any(|v| !v.is_finite()) {
            return Err(DynamicsError::TableValues {
                name: self.name(&key),
                expected: self.node_count(),
                found: values.len(),
                non_finite: values.iter().filter(|v| !v.is_finite()).count(),
            });
        }
        if let Some(k) = control_of(&key).filter(|&k| k >= self.controls.len()) {
            return Err(DynamicsError::MissingTable { name: format!("control #{k} for {}", self.name(&key)) });
        }
        match self.keys.binary_search(&key) {
            Ok(k) => self.data[k] = values,
            Err(k) => {
                self.keys.insert(k, key);
                self.data.insert(k, values);
            }
        }
        Ok(())
    }

    /// The same grid and controls with only the tables of `keys` (each must be there).
    pub fn select(&self, keys: &[Coefficient]) -> Result<Self> {
        let mut out = Self::new(self.grid.clone()).with_controls(self.controls.clone())?;
        for key in keys {
            let values = self.values(key).ok_or_else(|| DynamicsError::MissingTable { name: self.name(key) })?;
            out.insert(*key, values.to_vec())?;
        }
        Ok(out)
    }

    /// The coefficients tabulated.
    pub fn keys(&self) -> &[Coefficient] {
        &self.keys
    }

    /// A coefficient's name with this table's control names.
    pub fn name(&self, key: &Coefficient) -> String {
        key.name(&self.controls)
    }

    /// The coefficient a name names, with this table's control names.
    pub fn key(&self, name: &str) -> Option<Coefficient> {
        Coefficient::parse(name, &self.controls)
    }

    /// Whether a table of that coefficient exists.
    pub fn has(&self, key: &Coefficient) -> bool {
        self.index(key).is_some()
    }

    /// The position of a coefficient's table, for [`Self::value`].
    pub fn index(&self, key: &Coefficient) -> Option<usize> {
        self.keys.binary_search(key).ok()
    }

    /// The value at the node with these per-axis indices.
    pub fn node(&self, key: &Coefficient, indices: &[usize]) -> Option<f64> {
        self.data[self.index(key)?].get(self.grid.node(indices)?).copied()
    }

    /// A table's values, row-major.
    pub fn values(&self, key: &Coefficient) -> Option<&[f64]> {
        Some(&self.data[self.index(key)?])
    }

    /// The interpolated value of a coefficient's table at a morph state.
    pub fn at(&self, key: &Coefficient, morph: &MorphState, bounds: Bounds) -> Result<f64> {
        let k = self.index(key).ok_or_else(|| DynamicsError::MissingTable { name: self.name(key) })?;
        Ok(self.value(k, &self.cell(morph, bounds)?))
    }

    /// The morph state of every node, row-major (the order of a table's values).
    pub fn node_states(&self) -> Vec<MorphState> {
        self.grid.node_states()
    }

    /// The tables `keys` packed node by node, the constant `defaults[k]` standing in at every node
    /// where `keys[k]` is `None` or names no table.
    pub fn pack(&self, keys: &[Option<Coefficient>], defaults: &[f64]) -> Packed {
        let columns: Vec<Option<usize>> = keys.iter().map(|key| key.and_then(|key| self.index(&key))).collect();
        let nodes = (0..self.node_count())
            .flat_map(|node| columns.iter().zip(defaults).map(move |(c, d)| c.map_or(*d, |c| self.data[c][node])))
            .collect();
        Packed { width: keys.len(), nodes }
    }

    /// The cell holding a morph state, which must have one value per axis.
    #[inline]
    pub fn cell(&self, morph: &MorphState, bounds: Bounds) -> Result<Cell> {
        self.grid.cell(morph, bounds)
    }

    /// Multilinear interpolation of table `index` in `cell`.
    pub fn value(&self, index: usize, cell: &Cell) -> f64 {
        let values = &self.data[index];
        cell.corners().map(|(k, w)| w * values[k]).sum()
    }

    /// Reads the thesis's CSV layout: `coefficient,sweep_deg,span_0pct,…,span_100pct` after `#`
    /// comment lines; sweep in degrees and span change in percent become radians and fractions, on
    /// the axes `sweep` and `span`. Control derivatives name their control (`CL_delta_elevator`),
    /// and the controls are listed in the order they first appear.
    pub fn from_thesis_csv(text: &str) -> Result<Self> {
        let csv = |line: usize, problem: &'static str| DynamicsError::TableCsv { line, problem };
        let mut lines = data_lines(text);
        let (header_line, header) = lines.next().ok_or(csv(0, "no header"))?;
        let span: Vec<f64> = header
            .split(',')
            .skip(2)
            .map(|h| h.trim().trim_start_matches("span_").trim_end_matches("pct").parse::<f64>().map(|p| p / 100.0))
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| csv(header_line, "the header's span columns must read span_<percent>pct"))?;
        // Per coefficient: the line it first appears on, and its (sweep, values) rows.
        type Rows = (usize, Vec<(f64, Vec<f64>)>);
        let mut rows: BTreeMap<String, Rows> = BTreeMap::new();
        let mut controls: Vec<String> = Vec::new();
        for (number, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let parse = |c: &str| c.parse::<f64>().map_err(|_| csv(number, "a cell is not a number"));
            if cells.len() != span.len() + 2 {
                return Err(csv(number, "the row's cell count differs from the header's"));
            }
            if let Some(control) = Coefficient::control_in(cells[0]) {
                if !controls.iter().any(|c| c == control) {
                    controls.push(control.to_string());
                }
            }
            let values = cells[2..].iter().map(|c| parse(c)).collect::<Result<Vec<f64>>>()?;
            rows.entry(cells[0].to_string())
                .or_insert((number, Vec::new()))
                .1
                .push((parse(cells[1])?.to_radians(), values));
        }
        let sweep: Vec<f64> =
            rows.values().next().map(|(_, r)| r.iter().map(|(s, _)| *s).collect()).unwrap_or_default();
        let mut tables = Self::new(Grid::sweep_span(sweep.clone(), span)?).with_controls(controls)?;
        for (name, (line, r)) in rows {
            if r.iter().map(|(s, _)| *s).collect::<Vec<_>>() != sweep {
                return Err(DynamicsError::TableGrid { axis: "sweep (the same for every table)".into() });
            }
            let key = tables.key(&name).ok_or(csv(line, "the first cell names no coefficient"))?;
            tables.insert(key, r.into_iter().flat_map(|(_, v)| v).collect())?;
        }
        Ok(tables)
    }

    /// Two-parameter tables in the layout [`Self::from_thesis_csv`] reads (first axis in degrees,
    /// second in percent), after `#`-prefixed `header` lines that say where the numbers come from;
    /// an error for tables of another dimension.
    pub fn to_thesis_csv(&self, header: &str) -> Result<String> {
        let [sweep, span] = self.axes() else {
            return Err(DynamicsError::MorphDimension { expected: 2, found: self.axes().len() });
        };
        let mut s: String = header.lines().map(|l| format!("# {l}\n")).collect();
        s.push_str("coefficient,sweep_deg");
        for v in &span.values {
            s.push_str(&format!(",span_{:.0}pct", v * 100.0));
        }
        s.push('\n');
        let n = span.values.len();
        for (key, values) in self.keys.iter().zip(&self.data) {
            let name = self.name(key);
            for (i, v) in sweep.values.iter().enumerate() {
                s.push_str(&format!("{name},{:.6}", v.to_degrees()));
                for value in &values[i * n..(i + 1) * n] {
                    s.push_str(&format!(",{value:.9e}"));
                }
                s.push('\n');
            }
        }
        Ok(s)
    }

    /// The tables in long form, any number of axes: after `#`-prefixed `header` lines, a header
    /// `coefficient,<axis names>,value` and one row per coefficient and node, the axis values as
    /// stored (radians, fractions), the controls named in the coefficients.
    pub fn to_csv(&self, header: &str) -> String {
        let mut s: String = header.lines().map(|l| format!("# {l}\n")).collect();
        s.push_str("coefficient");
        for a in self.axes() {
            s.push_str(&format!(",{}", a.name));
        }
        s.push_str(",value\n");
        let states = self.node_states();
        for (key, values) in self.keys.iter().zip(&self.data) {
            let name = self.name(key);
            for (state, v) in states.iter().zip(values) {
                s.push_str(&name);
                for x in state.values() {
                    s.push_str(&format!(",{x:.12e}"));
                }
                s.push_str(&format!(",{v:.12e}\n"));
            }
        }
        s
    }

    /// Reads [`Self::to_csv`]'s form on the grid `grid` (whose axes the header must name in
    /// order) with the control list `controls`: every coefficient it names, at every node.
    pub fn from_csv(text: &str, grid: Grid, controls: Vec<String>) -> Result<Self> {
        let csv = |line: usize, problem: &'static str| DynamicsError::TableCsv { line, problem };
        let mut lines = data_lines(text);
        let (header_line, header) = lines.next().ok_or(csv(0, "no header"))?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let n = grid.axes.len();
        if names.len() != n + 2 || names[1..=n].iter().zip(&grid.axes).any(|(h, a)| *h != a.name) {
            return Err(csv(header_line, "the header must read coefficient,<the grid's axes>,value"));
        }
        let mut tables = Self::new(grid).with_controls(controls)?;
        let mut columns: BTreeMap<Coefficient, (Vec<f64>, usize)> = BTreeMap::new();
        for (number, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != n + 2 {
                return Err(csv(number, "the row's cell count differs from the header's"));
            }
            let key = tables.key(cells[0]).ok_or(csv(number, "the first cell names no coefficient"))?;
            let numbers = cells[1..].iter().map(|c| c.parse::<f64>()).collect::<std::result::Result<Vec<f64>, _>>();
            let numbers = numbers.map_err(|_| csv(number, "a cell is not a number"))?;
            let node =
                tables.grid.nearest_node(&numbers[..n]).ok_or(csv(number, "the point is no node of the grid"))?;
            let (values, count) = columns.entry(key).or_insert_with(|| (vec![f64::NAN; tables.node_count()], 0));
            if !values[node].is_nan() {
                return Err(csv(number, "a node given twice"));
            }
            values[node] = numbers[n];
            *count += 1;
        }
        for (key, (values, _)) in columns {
            tables.insert(key, values)?;
        }
        Ok(tables)
    }
}

/// The lines of a CSV text that hold data (not `#` comments, not blank), numbered from 1.
fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim_start().starts_with('#') && !l.trim().is_empty())
}

/// The control index of a control derivative's key.
fn control_of(key: &Coefficient) -> Option<usize> {
    match key {
        Coefficient::Load { per: crate::coefficient::Variable::Control(k), .. } => Some(*k),
        _ => None,
    }
}

/// The step of a uniform grid, `None` for a non-uniform one.
fn uniform_step(grid: &[f64]) -> Option<f64> {
    let step = (grid[grid.len() - 1] - grid[0]) / (grid.len() - 1) as f64;
    grid.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-9 * step).then_some(step)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coefficient::{Load, Variable};
    use approx::assert_relative_eq;

    const CL_ALPHA: Coefficient = Coefficient::of(Load::Lift, Variable::Alpha);
    const CM_Q: Coefficient = Coefficient::of(Load::Pitch, Variable::PitchRate);
    const F: Coefficient = Coefficient::of(Load::Lift, Variable::Constant);

    fn two(x: f64, y: f64) -> MorphState {
        MorphState::from([x, y])
    }

    /// The smooth weights reproduce a quadratic on a uniform axis and a bilinear form across two,
    /// hold the node values on the nodes, sum to one, and have a slope continuous across a node.
    #[test]
    fn smooth_weights_are_exact_for_quadratics_and_c1() {
        let grid = Grid::new(vec![
            Axis::new("a", vec![0.0, 0.5, 1.0, 1.5]).unwrap(),
            Axis::new("b", vec![-1.0, 1.0]).unwrap(),
        ])
        .unwrap();
        let f = |a: f64, b: f64| 1.0 + 2.0 * a - 3.0 * a * a + 0.5 * b + 0.25 * a * b;
        let nodes: Vec<f64> = grid.node_states().iter().map(|s| f(s.values()[0], s.values()[1])).collect();
        let at = |a: f64, b: f64| -> f64 {
            let w = grid.smooth_weights(&two(a, b), Bounds::Error).unwrap();
            assert_relative_eq!(w.iter().map(|x| x.1).sum::<f64>(), 1.0, epsilon = 1e-12);
            w.iter().map(|&(n, x)| x * nodes[n]).sum()
        };
        for (a, b) in [(0.0, -1.0), (0.2, 0.3), (0.75, -0.6), (1.3, 1.0), (1.5, 0.1)] {
            assert_relative_eq!(at(a, b), f(a, b), epsilon = 1e-12);
        }
        // C¹ for data that is no quadratic: the slope's two one-sided limits at a node agree.
        let g: Vec<f64> = grid.node_states().iter().map(|s| (3.0 * s.values()[0]).sin()).collect();
        let smooth = |a: f64| -> f64 {
            grid.smooth_weights(&two(a, 0.0), Bounds::Error).unwrap().iter().map(|&(n, x)| x * g[n]).sum()
        };
        let h = 1e-6;
        let (left, right) = ((smooth(0.5) - smooth(0.5 - h)) / h, (smooth(0.5 + h) - smooth(0.5)) / h);
        assert_relative_eq!(left, right, epsilon = 1e-4);
        assert!(grid.smooth_weights(&two(2.0, 0.0), Bounds::Error).is_err());
    }

    /// The thesis's SURFACES tables, the built-in aircraft's.
    fn surfaces() -> CoefficientTables {
        CoefficientTables::from_thesis_csv(include_str!("../data/thesis_surfaces_tables.csv")).unwrap()
    }

    #[test]
    fn thesis_tables_are_exact_at_nodes() {
        let t = surfaces();
        assert_eq!(t.axes()[0].values().len(), 7);
        assert_eq!(t.axes()[1].values().len(), 11);
        // Table 2.3: C_Lα = 3.962 at the baseline, 3.641 at 30° and full span.
        assert_relative_eq!(t.at(&CL_ALPHA, &two(0.0, 0.0), Bounds::Error).unwrap(), 3.962);
        assert_relative_eq!(
            t.at(&CL_ALPHA, &two(30f64.to_radians(), 1.0), Bounds::Error).unwrap(),
            3.641,
            epsilon = 1e-12
        );
        assert_eq!(t.keys().len(), 8);
        assert_eq!(t.controls(), &["elevator".to_string()]);
        assert!(t.has(&Coefficient::of(Load::Pitch, Variable::Control(0))));
    }

    #[test]
    fn non_uniform_grids_are_searched() {
        let mut t = CoefficientTables::new(Grid::sweep_span(vec![0.0, 0.1, 1.0], vec![0.0, 2.0]).unwrap());
        // f(x, y) = 3x + y, linear, so bilinear interpolation reproduces it in every cell.
        t.insert(F, vec![0.0, 2.0, 0.3, 2.3, 3.0, 5.0]).unwrap();
        for x in [0.05, 0.1, 0.4, 0.99] {
            assert_relative_eq!(t.at(&F, &two(x, 0.5), Bounds::Error).unwrap(), 3.0 * x + 0.5, epsilon = 1e-14);
        }
    }

    #[test]
    fn packed_tables_match_each_table_and_default_the_absent() {
        let t = surfaces();
        let absent = Coefficient::of(Load::Yaw, Variable::Beta);
        let packed = t.pack(&[Some(CL_ALPHA), Some(absent), Some(CM_Q)], &[0.0, 0.25, 0.0]);
        let m = two(12f64.to_radians(), 0.37);
        let values: [f64; 3] = packed.at(&t.cell(&m, Bounds::Error).unwrap());
        assert_relative_eq!(values[0], t.at(&CL_ALPHA, &m, Bounds::Error).unwrap(), epsilon = 1e-15);
        assert_relative_eq!(values[1], 0.25, epsilon = 1e-15);
        assert_relative_eq!(values[2], t.at(&CM_Q, &m, Bounds::Error).unwrap(), epsilon = 1e-14);
    }

    #[test]
    fn csv_round_trip() {
        let t = surfaces();
        let back = CoefficientTables::from_thesis_csv(&t.to_thesis_csv("round trip").unwrap()).unwrap();
        assert_eq!(back.keys(), t.keys());
        for key in t.keys() {
            for (a, b) in back.values(key).unwrap().iter().zip(t.values(key).unwrap()) {
                assert_relative_eq!(a, b, max_relative = 1e-9);
            }
        }
        assert_relative_eq!(back.axes()[0].values()[6], t.axes()[0].values()[6], max_relative = 1e-9);
    }

    #[test]
    fn bilinear_between_nodes_and_errors_outside() {
        let mut t = CoefficientTables::new(Grid::sweep_span(vec![0.0, 1.0], vec![0.0, 2.0]).unwrap());
        t.insert(F, vec![1.0, 3.0, 5.0, 11.0]).unwrap();
        // f(x, y) = 1 + y + 4x + 2xy: bilinear, so reproduced exactly.
        assert_relative_eq!(t.at(&F, &two(0.25, 0.5), Bounds::Error).unwrap(), 1.0 + 0.5 + 1.0 + 0.25, epsilon = 1e-14);
        assert!(matches!(t.at(&F, &two(1.5, 0.5), Bounds::Error), Err(DynamicsError::OutsideTable { .. })));
        assert_relative_eq!(
            t.at(&F, &two(1.5, 0.5), Bounds::Clamp).unwrap(),
            t.at(&F, &two(1.0, 0.5), Bounds::Error).unwrap()
        );
        assert!(t.at(&F, &two(f64::NAN, 0.5), Bounds::Clamp).is_err());
        assert!(t.at(&CL_ALPHA, &two(0.5, 0.5), Bounds::Error).is_err());
        assert!(matches!(
            t.at(&F, &MorphState::from([0.5]), Bounds::Error),
            Err(DynamicsError::MorphDimension { expected: 2, found: 1 })
        ));
        assert!(Grid::sweep_span(vec![0.0], vec![0.0, 1.0]).is_err());
        assert!(t.insert(F, vec![1.0]).is_err());
        assert!(t.insert(Coefficient::of(Load::Lift, Variable::Control(0)), vec![0.0; 4]).is_err());
    }

    #[test]
    fn trilinear_reproduces_a_function_linear_in_each_parameter() {
        let axes = vec![
            Axis::new("a", vec![0.0, 1.0, 3.0]).unwrap(),
            Axis::new("b", vec![-1.0, 1.0]).unwrap(),
            Axis::new("c", vec![0.0, 0.5, 1.0, 1.5]).unwrap(),
        ];
        let mut t = CoefficientTables::new(Grid::new(axes).unwrap());
        let f = |s: &MorphState| 1.0 + 2.0 * s[0] - s[1] + 0.5 * s[2] + s[0] * s[1] * s[2];
        let values = t.node_states().iter().map(f).collect();
        t.insert(F, values).unwrap();
        assert_eq!(t.node(&F, &[2, 1, 3]), Some(f(&MorphState::from([3.0, 1.0, 1.5]))));
        for p in [[0.3, -0.2, 0.7], [2.9, 0.99, 1.2], [1.0, 0.0, 0.25], [3.0, 1.0, 1.5]] {
            let m = MorphState::from(p);
            assert_relative_eq!(t.at(&F, &m, Bounds::Error).unwrap(), f(&m), epsilon = 1e-13);
        }
    }
}
