//! Computed section polars for an aircraft definition's surfaces ([`PolarModel::Computed`]): each
//! surface's section at a shape solved by the viscous section solver ([`crate::section`]) at the
//! Reynolds numbers its polar model names, tabulated ([`PolarTable`]) and given to its sections,
//! so that the lattice's strips take their profile drag at their own lift coefficient and
//! Reynolds number ([`morph_geometry::StripPolar`]).
//!
//! A table holds each Reynolds number's attached points: the valid points (attached to the
//! trailing edge, converged) about the minimum drag, out to the first separated point or the
//! first at which the lift stops rising, a point that did not converge left out (the table
//! interpolates across it from its neighbours, a degree or two apart); beyond them the drag rises
//! as AVL's typed polars do beyond stall. Polars are cached per
//! section shape and Reynolds number for the life of the process ([`shared_cache`]), so a
//! database whose shapes share a section solves it once.

use crate::error::{PanelError, Result};
use crate::section::{Limit, Polar, PolarCache, SectionOptions};
use morph_dynamics_core::atmosphere::isa;
use morph_geometry::definition::{AircraftDefinition, PolarModel};
use morph_geometry::{Aircraft, Airfoil, PolarCurve, PolarTable, SectionPolar};
use nalgebra::Vector3;
use std::sync::{Arc, Mutex, OnceLock};

/// The thinnest section a computed polar takes, as a fraction of the chord: a thinner one (a flat
/// plate, which the lattice models as a camber line) has no surface for a boundary layer.
pub const MIN_THICKNESS: f64 = 0.01;

/// The angles of attack of a computed polar: −8° to 16° by 1°.
pub fn alphas() -> Vec<f64> {
    (-8..=16).map(|d| f64::from(d).to_radians()).collect()
}

/// The process's polar cache, shared by every database and lattice built here.
pub fn shared_cache() -> &'static PolarCache {
    static CACHE: OnceLock<PolarCache> = OnceLock::new();
    CACHE.get_or_init(PolarCache::new)
}

/// The attached points of a polar (in increasing angle) as a table curve: from the valid point
/// of least drag outward in angle, each way up to the first separated point or the first valid
/// one whose lift does not carry on rising, skipping points that did not converge. `None` with
/// fewer than two.
pub fn attached_curve(polar: &Polar) -> Option<PolarCurve> {
    let p = &polar.points;
    let best = (0..p.len()).filter(|&i| p[i].valid).min_by(|&a, &b| p[a].cd.total_cmp(&p[b].cd))?;
    let walk = |indices: &mut dyn Iterator<Item = usize>, rising: f64| {
        let mut kept = Vec::new();
        let mut last = p[best].cl;
        for i in indices {
            match p[i].limit {
                Some(Limit::NotConverged) => continue,
                Some(Limit::Separation { .. }) => break,
                None if (p[i].cl - last) * rising > 0.0 => {
                    last = p[i].cl;
                    kept.push([p[i].cl, p[i].cd]);
                }
                None => break,
            }
        }
        kept
    };
    let mut below = walk(&mut (0..best).rev(), -1.0);
    below.reverse();
    let above = walk(&mut (best + 1..p.len()), 1.0);
    let points: Vec<[f64; 2]> = below.into_iter().chain([[p[best].cl, p[best].cd]]).chain(above).collect();
    (points.len() >= 2).then_some(PolarCurve { reynolds: polar.reynolds, points })
}

/// The polars of `airfoil` at each Reynolds number in `reynolds`, with transition criterion `ncrit`,
/// at [`alphas`], from `cache`.
pub fn polars(airfoil: &Airfoil, ncrit: f64, reynolds: &[f64], cache: &PolarCache) -> Result<Vec<Arc<Polar>>> {
    if airfoil.max_thickness() < MIN_THICKNESS {
        return Err(PanelError::Section(format!(
            "a computed polar needs a section at least {:.0} % thick; this one is {:.2} %",
            100.0 * MIN_THICKNESS,
            100.0 * airfoil.max_thickness()
        )));
    }
    let alphas = alphas();
    reynolds
        .iter()
        .map(|&re| cache.polar(airfoil, SectionOptions::at_reynolds(re).with_ncrit(ncrit), &alphas))
        .collect()
}

/// The table of the attached parts of `polars` (a Reynolds number without two attached points is
/// left out); an error when none has them.
pub fn table(polars: &[Arc<Polar>]) -> Result<PolarTable> {
    let curves: Vec<PolarCurve> = polars.iter().filter_map(|p| attached_curve(p)).collect();
    PolarTable::new(curves).ok_or_else(|| {
        PanelError::Section("no Reynolds number of the polar has two attached points in rising lift".into())
    })
}

/// The cruise chord Reynolds number of a surface of `geometry`, on its mean geometric chord (area
/// over span) at the definition's cruise speed and altitude.
pub fn cruise_reynolds(definition: &AircraftDefinition, wing: &morph_geometry::Wing) -> Result<f64> {
    let air = isa(definition.cruise.altitude)?;
    Ok(air.density * definition.cruise.speed * wing.area() / wing.span() / air.viscosity)
}

/// Each of the definition's surfaces' computed polars at the shape of `geometry` (`None` for a
/// surface whose polar model is not [`PolarModel::Computed`]), in the order of the surfaces.
pub fn surface_polars(
    definition: &AircraftDefinition,
    geometry: &Aircraft,
    cache: &PolarCache,
) -> Result<Vec<Option<Vec<Arc<Polar>>>>> {
    definition
        .surfaces
        .iter()
        .zip(&geometry.surfaces)
        .map(|(s, g)| match &s.polar {
            Some(PolarModel::Computed { computed }) => {
                let airfoil = &g.wing.sections()[0].airfoil;
                let reynolds = computed.reynolds_at(cruise_reynolds(definition, &g.wing)?);
                polars(airfoil, computed.ncrit, &reynolds, cache)
                    .map(Some)
                    .map_err(|e| PanelError::Section(format!("surface {}: {e}", s.name)))
            }
            _ => Ok(None),
        })
        .collect()
}

/// The table of `polars`, one shared value per set of polars for the life of the process, so
/// that shapes with the same section share their table (the drag tables blend strips of one
/// table once).
fn shared_table(polars: &[Arc<Polar>]) -> Result<Arc<PolarTable>> {
    /// Each set of polars (by identity) with its table.
    type Tables = Mutex<Vec<(Vec<Arc<Polar>>, Arc<PolarTable>)>>;
    static TABLES: OnceLock<Tables> = OnceLock::new();
    let tables = TABLES.get_or_init(Default::default);
    let poisoned = || PanelError::Section("the polar tables' cache is poisoned".into());
    let found = tables.lock().map_err(|_| poisoned())?.iter().find_map(|(key, t)| {
        (key.len() == polars.len() && key.iter().zip(polars).all(|(a, b)| Arc::ptr_eq(a, b))).then(|| t.clone())
    });
    if let Some(t) = found {
        return Ok(t);
    }
    let t = Arc::new(table(polars)?);
    tables.lock().map_err(|_| poisoned())?.push((polars.to_vec(), t.clone()));
    Ok(t)
}

/// The definition's geometry at parameter values `p` about `reference_point`
/// ([`AircraftDefinition::geometry`]) with each computed polar's table given to its surface's
/// sections.
pub fn geometry(definition: &AircraftDefinition, p: &[f64], reference_point: Vector3<f64>) -> Result<Aircraft> {
    let mut geometry = definition.geometry(p, reference_point)?;
    let polars = surface_polars(definition, &geometry, shared_cache())?;
    for (surface, polars) in geometry.surfaces.iter_mut().zip(polars) {
        if let Some(polars) = polars {
            let t = shared_table(&polars)
                .map_err(|e| PanelError::Section(format!("surface {}: {e}", surface.wing.name)))?;
            surface.wing = surface.wing.clone().with_polar(Some(SectionPolar::Table(t)));
        }
    }
    Ok(geometry)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::section::PolarPoint;

    fn point(alpha: f64, cl: f64, cd: f64, limit: Option<Limit>) -> PolarPoint {
        PolarPoint {
            alpha,
            cl,
            cd,
            cm: 0.0,
            x_transition_upper: 0.5,
            x_transition_lower: 0.5,
            valid: limit.is_none(),
            limit,
        }
    }

    /// The attached run stops at a separated point and where the lift stops rising (stall), and
    /// passes over a point that did not converge.
    #[test]
    fn the_attached_run_about_the_drag_minimum() {
        let separated = Some(Limit::Separation { upper: false, x: 0.5 });
        let polar = Polar {
            reynolds: 1e6,
            ncrit: 9.0,
            points: vec![
                point(-4.0, -0.4, 0.01, None),
                point(-3.0, -0.2, 0.02, separated),
                point(-2.0, 0.0, 0.009, None),
                point(0.0, 0.2, 0.006, None),
                point(1.0, 0.3, 0.5, Some(Limit::NotConverged)),
                point(2.0, 0.4, 0.007, None),
                point(4.0, 0.6, 0.009, None),
                point(6.0, 0.55, 0.02, None),
                point(7.0, 0.8, 0.02, None),
            ],
        };
        let c = attached_curve(&polar).unwrap();
        assert_eq!(c.points, vec![[0.0, 0.009], [0.2, 0.006], [0.4, 0.007], [0.6, 0.009]]);
        let lone = Polar { points: vec![point(0.0, 0.2, 0.006, None), point(1.0, 0.3, 0.01, separated)], ..polar };
        assert!(attached_curve(&lone).is_none());
    }

    /// A flat plate has no computed polar.
    #[test]
    fn a_flat_plate_is_refused() {
        let plate = Airfoil::default();
        assert!(matches!(polars(&plate, 9.0, &[1e5], &PolarCache::new()), Err(PanelError::Section(_))));
    }
}
