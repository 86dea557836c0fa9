//! Degrees of freedom and their order (PHYSICS.md §1).

use std::fmt;

/// A generalized coordinate of the floating OWC.
///
/// The order of the variants is the order of every vector and matrix in owc:
/// surge ξ1 (m), heave ξ3 (m), pitch ξ5 (rad, right-handed about +y: positive pitch moves
/// +x points down), piston ξw (m, mean vertical displacement of the internal free surface, up).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Dof {
    /// Body surge ξ1, m.
    Surge,
    /// Body heave ξ3, m.
    Heave,
    /// Body pitch ξ5, rad.
    Pitch,
    /// Water-column piston ξw, m.
    Piston,
}

impl Dof {
    /// All degrees of freedom in canonical order.
    pub const ALL: [Dof; 4] = [Dof::Surge, Dof::Heave, Dof::Pitch, Dof::Piston];

    /// Lower-case name used in case files, tables and CSV columns.
    pub fn name(self) -> &'static str {
        match self {
            Dof::Surge => "surge",
            Dof::Heave => "heave",
            Dof::Pitch => "pitch",
            Dof::Piston => "piston",
        }
    }

    /// Parses a name written by [`Dof::name`].
    pub fn from_name(name: &str) -> Option<Dof> {
        Dof::ALL.into_iter().find(|d| d.name() == name)
    }

    /// Unit of the displacement: "m" or "rad".
    pub fn displacement_unit(self) -> &'static str {
        if self.is_rotation() {
            "rad"
        } else {
            "m"
        }
    }

    /// True for pitch.
    pub fn is_rotation(self) -> bool {
        self == Dof::Pitch
    }

    /// Index in the canonical order (surge 0 … piston 3).
    pub fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Dof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
