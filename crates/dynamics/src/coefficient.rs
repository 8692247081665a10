//! Typed names of aerodynamic coefficients: which load, per which variable, so tables, databases
//! and models agree on what a number is without comparing strings on the evaluation path.
//!
//! A coefficient's text name is the load's symbol and the variable's suffix: `CL0`, `CL_alpha`,
//! `Cm_q`, `Cn_beta`, `Cl_delta_aileron` (controls by their channel name), and `S_ref`, `c_ref`,
//! `b_ref` for the reference quantities. Rates are per the non-dimensional rates
//! $\hat p = p_s b/2V$, $\hat q = q\bar c/2V$, $\hat r = r_s b/2V$, the roll and yaw rates about the
//! stability axes as AVL takes them; angles and deflections per radian. The loads are in AVL's
//! convention ([`Load`]).

use std::fmt;

/// One of the six load coefficients, in AVL's and the stability-derivative literature's
/// convention: every one in stability axes (the body axes turned by α about y), the drag along
/// stability x, the side force along the body y axis, the lift along stability z, and the roll,
/// pitch and yaw moments about them ([`crate::aero::loads_from_coefficients`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Load {
    /// $C_L$, `CL`.
    Lift,
    /// $C_D$, `CD`: the force along stability x (at a sideslip, not the force along the wind).
    Drag,
    /// $C_Y$, `CY`: the force along the body y axis (AVL's `CY`, a textbook's stability-axis
    /// $C_Y$), not the wind-axis crosswind force.
    Side,
    /// $C_l$, `Cl`.
    Roll,
    /// $C_m$, `Cm`.
    Pitch,
    /// $C_n$, `Cn`.
    Yaw,
}

impl Load {
    /// The six, in the order of the model's output $[C_L, C_D, C_Y, C_l, C_m, C_n]$.
    pub const ALL: [Load; 6] = [Load::Lift, Load::Drag, Load::Side, Load::Roll, Load::Pitch, Load::Yaw];

    /// The symbol: `CL`, `CD`, `CY`, `Cl`, `Cm`, `Cn`.
    pub fn symbol(self) -> &'static str {
        match self {
            Load::Lift => "CL",
            Load::Drag => "CD",
            Load::Side => "CY",
            Load::Roll => "Cl",
            Load::Pitch => "Cm",
            Load::Yaw => "Cn",
        }
    }

    /// The position in [`Load::ALL`].
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a coefficient is taken per: the constant part, or the derivative with respect to a flow
/// angle, a non-dimensional rate or a control.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Variable {
    /// The value with every variable zero, suffix `0`.
    Constant,
    /// Per radian of angle of attack, `_alpha`.
    Alpha,
    /// Per radian of sideslip, `_beta`.
    Beta,
    /// Per $\hat p$, `_p`.
    RollRate,
    /// Per $\hat q$, `_q`.
    PitchRate,
    /// Per $\hat r$, `_r`.
    YawRate,
    /// Per radian of the control with this index in the table's (or model's) control list,
    /// `_delta_<name>`.
    Control(usize),
}

impl Variable {
    /// The suffix of a coefficient's name, with the control list for [`Variable::Control`].
    fn suffix<S: AsRef<str>>(self, controls: &[S]) -> String {
        match self {
            Variable::Constant => "0".into(),
            Variable::Alpha => "_alpha".into(),
            Variable::Beta => "_beta".into(),
            Variable::RollRate => "_p".into(),
            Variable::PitchRate => "_q".into(),
            Variable::YawRate => "_r".into(),
            Variable::Control(k) => match controls.get(k) {
                Some(name) => format!("_delta_{}", name.as_ref()),
                None => format!("_delta_#{k}"),
            },
        }
    }
}

/// A table's identity: a load coefficient per a variable, or a reference quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Coefficient {
    /// A load coefficient, or its derivative.
    Load {
        /// The load.
        load: Load,
        /// Per what.
        per: Variable,
    },
    /// Reference area $S$, m², `S_ref`.
    ReferenceArea,
    /// Reference chord $\bar c$, m, `c_ref`.
    ReferenceChord,
    /// Reference span $b$, m, `b_ref`.
    ReferenceSpan,
}

impl Coefficient {
    /// The coefficient of `load` per `per`.
    #[inline]
    pub const fn of(load: Load, per: Variable) -> Self {
        Coefficient::Load { load, per }
    }

    /// Its text name, with the control list the indices of [`Variable::Control`] refer to.
    pub fn name<S: AsRef<str>>(&self, controls: &[S]) -> String {
        match self {
            Coefficient::Load { load, per } => format!("{}{}", load.symbol(), per.suffix(controls)),
            Coefficient::ReferenceArea => "S_ref".into(),
            Coefficient::ReferenceChord => "c_ref".into(),
            Coefficient::ReferenceSpan => "b_ref".into(),
        }
    }

    /// The coefficient a text name names, its control looked up in `controls`; `None` for a name
    /// that is not one ([`Coefficient::name`] is its inverse).
    pub fn parse<S: AsRef<str>>(name: &str, controls: &[S]) -> Option<Self> {
        match name {
            "S_ref" => return Some(Coefficient::ReferenceArea),
            "c_ref" => return Some(Coefficient::ReferenceChord),
            "b_ref" => return Some(Coefficient::ReferenceSpan),
            _ => {}
        }
        let load = Load::ALL.into_iter().find(|l| name.starts_with(l.symbol()))?;
        let per = match &name[2..] {
            "0" => Variable::Constant,
            "_alpha" => Variable::Alpha,
            "_beta" => Variable::Beta,
            "_p" => Variable::RollRate,
            "_q" => Variable::PitchRate,
            "_r" => Variable::YawRate,
            rest => {
                let control = rest.strip_prefix("_delta_")?;
                Variable::Control(controls.iter().position(|c| c.as_ref() == control)?)
            }
        };
        Some(Coefficient::of(load, per))
    }

    /// The control a name like `CL_delta_flap` refers to (`flap`), if it names a control derivative.
    pub fn control_in(name: &str) -> Option<&str> {
        Load::ALL.into_iter().find(|l| name.starts_with(l.symbol()))?;
        name.get(2..)?.strip_prefix("_delta_")
    }
}

impl fmt::Display for Coefficient {
    /// The name, controls shown by index (`CL_delta_#0`): a table knows their names
    /// ([`crate::table::CoefficientTables::name`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name::<&str>(&[]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let controls = ["elevator", "aileron"];
        let all = Load::ALL.into_iter().flat_map(|load| {
            [
                Variable::Constant,
                Variable::Alpha,
                Variable::Beta,
                Variable::RollRate,
                Variable::PitchRate,
                Variable::YawRate,
                Variable::Control(0),
                Variable::Control(1),
            ]
            .map(|per| Coefficient::of(load, per))
        });
        for c in all.chain([Coefficient::ReferenceArea, Coefficient::ReferenceChord, Coefficient::ReferenceSpan]) {
            assert_eq!(Coefficient::parse(&c.name(&controls), &controls), Some(c), "{}", c.name(&controls));
        }
        assert_eq!(Coefficient::of(Load::Pitch, Variable::PitchRate).name(&controls), "Cm_q");
        assert_eq!(Coefficient::of(Load::Roll, Variable::Control(1)).name(&controls), "Cl_delta_aileron");
        assert_eq!(Coefficient::parse("Cl_delta_rudder", &controls), None);
        assert_eq!(Coefficient::parse("CLX", &controls), None);
        assert_eq!(Coefficient::parse("", &controls), None);
        assert_eq!(Coefficient::control_in("Cn_delta_rudder"), Some("rudder"));
        assert_eq!(Coefficient::control_in("Cn_beta"), None);
    }
}
