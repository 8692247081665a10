//! The native half of the Python package `morph_dynamics`: the library's calls with NumPy arrays in
//! and out, and its errors as the exception `MorphError` (a `ValueError`). The package's Python
//! half (`python/morph_dynamics/`) gives the documented API on top of these.

use morph_cli::avl::AvlArgs;
use morph_dynamics::control::feedback::StateFeedback;
use morph_dynamics::control::level::{level_flight, LevelFlight};
use morph_dynamics::control::lqr::lqr as lqr_design;
use morph_dynamics::control::place::{place as place_poles, Method as PlaceMethod};
use morph_dynamics::control::trim::{TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::dynamics::aircraft::Aircraft as Flight;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::scenario::{fly, Scenario};
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::nalgebra::{DMatrix, DVector};
use morph_dynamics::panel::flight::database::{self, DatabaseOptions, Method};
use morph_dynamics::panel::flight::shard_file::ShardFile;
use morph_dynamics::Complex;
use numpy::ndarray::{Array1, Array2, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

create_exception!(morph_dynamics, MorphError, PyValueError, "Bad input to morph-dynamics, with the library's message.");

fn err(e: impl std::fmt::Display) -> PyErr {
    MorphError::new_err(e.to_string())
}

/// `"vlm"` or `"panel"`, as the command line's `--method` takes it.
fn method_arg(name: &str) -> PyResult<morph_cli::MethodArg> {
    name.parse().map_err(err)
}

fn method(name: &str) -> PyResult<Method> {
    method_arg(name).map(Method::from)
}

fn matrix(a: &PyReadonlyArray2<'_, f64>) -> DMatrix<f64> {
    let a = a.as_array();
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[[i, j]])
}

fn array2<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// `morph avl`'s JSON of an AVL file at α and β (degrees) by `method` ("vlm" or "panel").
#[pyfunction]
fn avl_case_json(py: Python<'_>, path: &str, alpha: f64, beta: f64, method: &str) -> PyResult<String> {
    let args = AvlArgs { alpha, beta, method: method_arg(method)?, ..AvlArgs::file(path) };
    py.detach(|| morph_cli::avl::case(&args)).map_err(err)
}

/// A section's polar at `alphas` (rad): the NACA 4-digit `naca` or the coordinate file text
/// `dat`, at Reynolds number `re` and transition criterion `ncrit`. Returns the columns alpha
/// (rad), cl, cd, cm, x_tr_upper, x_tr_lower and valid.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn section_polar(
    py: Python<'_>,
    naca: Option<&str>,
    dat: Option<&str>,
    re: f64,
    ncrit: f64,
    alphas: Vec<f64>,
) -> PyResult<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<bool>)> {
    use morph_dynamics::geometry::{Airfoil, CoordinateAirfoil, Naca4};
    use morph_dynamics::panel::section::{Section, SectionOptions};
    let airfoil = match (naca, dat) {
        (Some(code), None) => Airfoil::Naca4(Naca4::parse(code).map_err(err)?),
        (None, Some(text)) => Airfoil::Coordinates(CoordinateAirfoil::parse_dat(text).map_err(err)?),
        _ => return Err(err("give naca or a coordinate file, not both")),
    };
    if let Some(a) = alphas.iter().find(|a| !(a.is_finite() && a.abs() < std::f64::consts::FRAC_PI_2)) {
        return Err(err(format!("angle of attack {a} rad: finite and within ±90°")));
    }
    let section = Section::new(&airfoil, SectionOptions::at_reynolds(re).with_ncrit(ncrit)).map_err(err)?;
    let polar = py.detach(|| section.sweep(&alphas));
    let column = |f: fn(&morph_dynamics::panel::section::PolarPoint) -> f64| polar.points.iter().map(f).collect();
    Ok((
        column(|p| p.alpha),
        column(|p| p.cl),
        column(|p| p.cd),
        column(|p| p.cm),
        column(|p| p.x_transition_upper),
        column(|p| p.x_transition_lower),
        polar.points.iter().map(|p| p.valid).collect(),
    ))
}

/// The whole database file merged from shard files' texts.
#[pyfunction]
fn merge_shards(py: Python<'_>, texts: Vec<String>) -> PyResult<String> {
    py.detach(|| {
        let files = texts.iter().map(|t| ShardFile::parse(t)).collect::<Result<Vec<_>, _>>()?;
        ShardFile::merge(&files).map(|f| f.to_text())
    })
    .map_err(err)
}

/// The LQR gain K (u = −Kx), the Riccati solution P and the closed-loop eigenvalues.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn lqr<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
    r: PyReadonlyArray2<'py, f64>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Vec<Complex<f64>>)> {
    let design = lqr_design(&matrix(&a), &matrix(&b), &matrix(&q), &matrix(&r)).map_err(err)?;
    Ok((array2(py, &design.gain), array2(py, &design.p), design.closed_loop))
}

/// The single-input gain row K (u = −Kx) placing the eigenvalues of A − bK, and those eigenvalues.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn place<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    poles: Vec<Complex<f64>>,
    method: &str,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Vec<Complex<f64>>)> {
    let method = match method {
        "bass-gura" => PlaceMethod::BassGura,
        "ackermann" => PlaceMethod::Ackermann,
        other => return Err(err(format!("method {other:?}: \"bass-gura\" or \"ackermann\""))),
    };
    let b = DVector::from_iterator(b.as_array().len(), b.as_array().iter().copied());
    let p = place_poles(&matrix(&a), &b, &poles, method).map_err(err)?;
    Ok((Array1::from_iter(p.gain.iter().copied()).into_pyarray(py), p.closed_loop))
}

/// A database's grid axes and coefficients, by name.
type Arrays<'py> = (Vec<(String, Bound<'py, PyArray1<f64>>)>, Vec<(String, Bound<'py, PyArrayDyn<f64>>)>);

fn arrays<'py>(py: Python<'py>, tables: &morph_dynamics::dynamics::table::CoefficientTables) -> PyResult<Arrays<'py>> {
    let axes = tables
        .axes()
        .iter()
        .map(|a| (a.name().to_string(), Array1::from_vec(a.values().to_vec()).into_pyarray(py)))
        .collect();
    let shape: Vec<usize> = tables.axes().iter().map(|a| a.values().len()).collect();
    let mut coefficients = Vec::new();
    for key in tables.keys() {
        let values = tables.values(key).unwrap_or_default().to_vec();
        let array = ArrayD::from_shape_vec(IxDyn(&shape), values).map_err(err)?;
        coefficients.push((tables.name(key), array.into_pyarray(py)));
    }
    Ok((axes, coefficients))
}

/// A trimmed flight condition: the shape, the trim and the linear model about it.
#[pyclass(frozen, module = "morph_dynamics._native")]
struct Trim {
    morph: Vec<(String, f64)>,
    speed: f64,
    altitude: f64,
    flight: LevelFlight,
}

#[pymethods]
impl Trim {
    /// The morph parameters' values of the shape, by name.
    #[getter]
    fn morph(&self) -> Vec<(String, f64)> {
        self.morph.clone()
    }
    /// Airspeed, m/s.
    #[getter]
    fn speed(&self) -> f64 {
        self.speed
    }
    /// Altitude, m.
    #[getter]
    fn altitude(&self) -> f64 {
        self.altitude
    }
    /// Angle of attack, rad.
    #[getter]
    fn alpha(&self) -> f64 {
        self.flight.trim.alpha
    }
    /// Pitch angle, rad.
    #[getter]
    fn theta(&self) -> f64 {
        self.flight.trim.theta
    }
    /// Bank angle, rad (zero but for an asymmetric shape).
    #[getter]
    fn bank(&self) -> f64 {
        self.flight.trim.state[6]
    }
    /// The controls: elevator, aileron and rudder in rad, throttle 0 … 1.
    #[getter]
    fn controls(&self) -> Vec<(String, f64)> {
        let c = self.flight.trim.controls;
        [("elevator", c.elevator), ("throttle", c.throttle), ("aileron", c.aileron), ("rudder", c.rudder)]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect()
    }
    /// The state (u, v, w, p, q, r, φ, θ, ψ, x, y, h): m/s, rad/s, rad, m.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from_iter(self.flight.trim.state.iter().copied()).into_pyarray(py)
    }
    fn __repr__(&self) -> String {
        format!("Trim({})", self.flight.trim)
    }
}

/// An aircraft file with its database, built on first use.
#[pyclass(frozen, module = "morph_dynamics._native")]
struct Aircraft {
    definition: AircraftDefinition,
    tables: Mutex<Option<(Method, Arc<TableAero>)>>,
}

impl Aircraft {
    fn build(&self, py: Python<'_>, method: Method, progress: Option<Py<PyAny>>) -> PyResult<Arc<TableAero>> {
        let def = &self.definition;
        let aero = py.detach(|| {
            let report = |done: usize, total: usize| {
                if let Some(f) = &progress {
                    Python::attach(|py| {
                        // A progress callback that raises is the user's to see, not a reason to stop.
                        if let Err(e) = f.call1(py, (done, total)) {
                            e.print(py);
                        }
                    });
                }
            };
            let grid = database::grid(def)?;
            let options = DatabaseOptions::default().with_method(method);
            let tables = database::build(def, &grid, &options, &report)?;
            TableAero::from_definition(def, tables).map_err(morph_dynamics::panel::PanelError::from)
        });
        let aero = Arc::new(aero.map_err(err)?);
        *self.tables.lock().map_err(err)? = Some((method, aero.clone()));
        Ok(aero)
    }

    /// The tables last built, or the vortex lattice's.
    fn aero(&self, py: Python<'_>) -> PyResult<Arc<TableAero>> {
        let cached = self.tables.lock().map_err(err)?.as_ref().map(|(_, a)| a.clone());
        match cached {
            Some(a) => Ok(a),
            None => self.build(py, Method::VortexLattice, None),
        }
    }

    fn flight_at(&self, py: Python<'_>, morph: &[(String, f64)]) -> PyResult<Flight<TableAero>> {
        let values: Vec<(&str, f64)> = morph.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        definition::aircraft_at(&self.definition, &values, (*self.aero(py)?).clone()).map_err(err)
    }

    /// The morph values by name, every parameter (the defaults where not given).
    fn shape(&self, morph: Option<Vec<(String, f64)>>) -> PyResult<Vec<(String, f64)>> {
        let given = morph.unwrap_or_default();
        let values: Vec<(&str, f64)> = given.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let state = definition::morph_state(&self.definition, &values).map_err(err)?;
        Ok(self.definition.parameter_names().into_iter().zip(state.values().iter().copied()).collect())
    }
}

#[pymethods]
impl Aircraft {
    /// An aircraft from the text of its JSON file.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let definition = AircraftDefinition::from_json(text).map_err(err)?;
        definition.validate().map_err(err)?;
        Ok(Self { definition, tables: Mutex::new(None) })
    }

    /// The built-in default aircraft (the variable-sweep, variable-span MAV).
    #[staticmethod]
    fn thesis_mav() -> Self {
        Self { definition: AircraftDefinition::thesis_mav(), tables: Mutex::new(None) }
    }

    /// The aircraft's file, as JSON.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.definition).map_err(err)
    }

    /// The file's warnings (an axis it does not vary, a mass outside the body, …).
    fn warnings(&self) -> PyResult<Vec<String>> {
        Ok(self.definition.warnings().map_err(err)?.iter().map(|w| w.to_string()).collect())
    }

    /// The database: `(axes, coefficients)`, each a list of `(name, array)`; each coefficient's
    /// array shaped by the grid (one axis a morph parameter, in order).
    #[allow(clippy::type_complexity)]
    fn database<'py>(&self, py: Python<'py>, method: &str, progress: Option<Py<PyAny>>) -> PyResult<Arrays<'py>> {
        let aero = self.build(py, self::method(method)?, progress)?;
        arrays(py, aero.tables())
    }

    /// The database of a whole database file's text (`morph database`'s, or merged shards'),
    /// refused if it is of another aircraft; later trims and flights use it.
    fn use_database<'py>(&self, py: Python<'py>, text: &str) -> PyResult<Arrays<'py>> {
        let file = ShardFile::parse(text).map_err(err)?;
        let tables = file.tables(&self.definition).map_err(err)?;
        let aero = Arc::new(TableAero::from_definition(&self.definition, tables).map_err(err)?);
        let method = if file.options.contains("(panel,") { Method::Panel } else { Method::VortexLattice };
        *self.tables.lock().map_err(err)? = Some((method, aero.clone()));
        arrays(py, aero.tables())
    }

    /// Shard `index` of `count` of the database, as the text of its file (`morph database`'s).
    fn database_shard(&self, py: Python<'_>, index: usize, count: usize, method: &str) -> PyResult<String> {
        let options = DatabaseOptions::default().with_method(self::method(method)?);
        py.detach(|| ShardFile::build(&self.definition, &options, (index, count), &|_, _| {}))
            .map(|f| f.to_text())
            .map_err(err)
    }

    /// Level flight at `speed` (m/s) and `altitude` (m) in the shape `morph` (values by name; the
    /// defaults for the rest), every control trimmed.
    fn trim(&self, py: Python<'_>, speed: f64, altitude: f64, morph: Option<Vec<(String, f64)>>) -> PyResult<Trim> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(err(format!("speed {speed}: a finite, positive airspeed in m/s")));
        }
        if !altitude.is_finite() {
            return Err(err(format!("altitude {altitude}: a finite altitude in m")));
        }
        let morph = self.shape(morph)?;
        let aircraft = self.flight_at(py, &morph)?;
        let target = TrimTarget { airspeed: speed, altitude, flight_path_angle: 0.0, time: 0.0 };
        let flight = py.detach(|| level_flight(&aircraft, &target, &TrimBounds::default(), None)).map_err(err)?;
        Ok(Trim { morph, speed, altitude, flight })
    }

    /// The linear model about a trim (the one its trim made): `(A, B, states, inputs)`.
    #[allow(clippy::type_complexity)]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        trim: &Trim,
    ) -> (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Vec<String>, Vec<String>) {
        let model = &trim.flight.state_space;
        (array2(py, &model.a), array2(py, &model.b), model.states.clone(), model.inputs.clone())
    }

    /// The modes about a trim: `(name, eigenvalue, natural frequency, damping ratio, period,
    /// time to half or double)` each, both members of a complex pair.
    #[allow(clippy::type_complexity)]
    fn modes(&self, trim: &Trim) -> Vec<(String, Complex<f64>, f64, f64, Option<f64>, Option<f64>)> {
        let mut out = Vec::new();
        for m in &trim.flight.modes {
            for z in m.roots() {
                out.push((
                    m.kind.name().to_string(),
                    z,
                    m.natural_frequency,
                    m.damping_ratio,
                    m.period,
                    m.time_to_half_or_double,
                ));
            }
        }
        out
    }

    /// Flies `duration` s from `trim` with the morph `schedule` (per parameter: `(name, profile,
    /// from, to, start, end)`, constant at the trim's value where not given) and the controls held
    /// at the trim's, or under `u = u_trim − K (x − x_trim)` with `gain` K (4 × 8, on
    /// [`morph_dynamics::control::level::STATES`]); fixed-step RK4 of `step` s, recorded every
    /// `record_every` steps. Returns the channels' names and a row a sample.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        trim: &Trim,
        duration: f64,
        schedule: Vec<(String, String, f64, f64, f64, f64)>,
        gain: Option<PyReadonlyArray2<'py, f64>>,
        step: f64,
        record_every: usize,
    ) -> PyResult<(Vec<String>, Bound<'py, PyArray2<f64>>)> {
        let names = self.definition.parameter_names();
        if let Some((unknown, ..)) = schedule.iter().find(|s| !names.contains(&s.0)) {
            return Err(err(format!("no morph parameter {unknown:?} (the aircraft's: {})", names.join(", "))));
        }
        let schedules = trim
            .morph
            .iter()
            .map(|(name, value)| match schedule.iter().find(|s| &s.0 == name) {
                None => Schedule::constant(*value),
                Some((_, kind, from, ..)) if kind == "constant" => Schedule::constant(*from),
                Some((_, profile, from, to, start, end)) => {
                    let profile = match profile.as_str() {
                        "linear" => Profile::Linear,
                        "smoothstep" => Profile::Smoothstep,
                        "quintic" => Profile::Quintic,
                        "cosine" => Profile::Cosine,
                        other => {
                            return Err(morph_dynamics::dynamics::DynamicsError::OutOfRange {
                                name: "profile",
                                value: f64::NAN,
                                valid: if other.is_empty() {
                                    "a profile name"
                                } else {
                                    "linear, smoothstep, quintic or cosine"
                                },
                            })
                        }
                    };
                    Schedule::transition(*from, *to, *start, *end, profile)
                }
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(err)?;
        let aero = (*self.aero(py)?).clone();
        let aircraft =
            definition::aircraft(&self.definition, Morphing::new(&schedules).map_err(err)?, aero).map_err(err)?;
        if !(duration.is_finite() && duration > 0.0 && step.is_finite() && step > 0.0 && record_every > 0) {
            return Err(err("duration and step must be finite and positive, record_every at least 1"));
        }
        let scenario = Scenario { duration, step, record_every, ..Scenario::default() };
        let t = &trim.flight.trim;
        let history = match gain {
            None => py.detach(|| fly(&aircraft, &t.state, &|_, _| Ok(t.controls), &scenario, &names)),
            Some(k) => {
                let law = StateFeedback::new(&trim.flight.state_space, &matrix(&k), t).map_err(err)?;
                py.detach(|| fly(&aircraft, &t.state, &law.law(), &scenario, &names))
            }
        }
        .map_err(err)?;
        let rows = history.rows.len();
        let columns = history.channels.len();
        let data = Array2::from_shape_fn((rows, columns), |(i, j)| history.rows[i][j]);
        Ok((history.channels, data.into_pyarray(py)))
    }
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MorphError", m.py().get_type::<MorphError>())?;
    m.add_class::<Aircraft>()?;
    m.add_class::<Trim>()?;
    m.add_function(wrap_pyfunction!(avl_case_json, m)?)?;
    m.add_function(wrap_pyfunction!(merge_shards, m)?)?;
    m.add_function(wrap_pyfunction!(section_polar, m)?)?;
    m.add_function(wrap_pyfunction!(lqr, m)?)?;
    m.add_function(wrap_pyfunction!(place, m)?)?;
    let states: Vec<&str> = morph_dynamics::control::level::STATES.to_vec();
    m.add("STATES", states)?;
    m.add("INPUTS", morph_dynamics::control::six_dof::INPUTS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
