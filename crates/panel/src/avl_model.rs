//! An AVL file's whole model, as AVL builds it: the lattice of its surfaces in AVL's placement and
//! options ([`VlmOptions::avl`]) at a Mach number, with its bodies ([`crate::body`]).

use crate::error::Result;
use crate::vortex_lattice::{VlmOptions, VortexLattice};
use morph_geometry::{AvlGeometry, Reference};

/// The model of `geometry` with its moments about `reference`'s point at Mach `mach`
/// (Prandtl–Glauert as AVL applies it, [`VlmOptions::mach`]), its bodies beside its surfaces.
pub fn avl_model(geometry: &AvlGeometry, reference: Reference, mach: f64) -> Result<VortexLattice> {
    let options = VlmOptions::avl().with_mach(mach);
    if geometry.surfaces.is_empty() {
        return VortexLattice::of_bodies(&geometry.bodies, reference, options);
    }
    VortexLattice::new(geometry.lattice()?, reference, options)?.with_bodies(&geometry.bodies)
}
