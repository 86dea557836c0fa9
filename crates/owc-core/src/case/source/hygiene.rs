//! The hygiene fields of `[hydrodynamics]` (`frequency_range_rad_s`, `irregular_frequencies`,
//! `repair`), checked into [`HygieneOptions`] for [`crate::hydro::hygiene::apply`].

use crate::case::checks::Checker;
use crate::case::file::HydrodynamicsSection;
use crate::error::{Number, Result};
use crate::hydro::hygiene::{HygieneOptions, IrregularFrequencies, Repair};

/// The hygiene fields given, by name.
pub(crate) fn hygiene_fields_given(hydro: &HydrodynamicsSection) -> Vec<&'static str> {
    [
        ("frequency_range_rad_s", hydro.frequency_range_rad_s.is_some()),
        ("irregular_frequencies", hydro.irregular_frequencies.is_some()),
        ("repair", hydro.repair.is_some()),
    ]
    .into_iter()
    .filter_map(|(name, given)| given.then_some(name))
    .collect()
}

impl Checker<'_> {
    /// The hygiene options of `[hydrodynamics]` (defaults: every frequency, refuse irregular
    /// frequencies, no repair), with the case's symmetry tolerance (relative).
    pub(crate) fn hygiene_options(
        &self,
        hydro: &HydrodynamicsSection,
        symmetry_tolerance: f64,
    ) -> Result<HygieneOptions> {
        let frequency_range_rad_s = hydro
            .frequency_range_rad_s
            .as_ref()
            .map(|range| self.frequency_range(range))
            .transpose()?;
        let irregular_frequencies = match hydro.irregular_frequencies.as_deref() {
            None => IrregularFrequencies::default(),
            Some(name) => IrregularFrequencies::from_name(name).ok_or_else(|| {
                self.invalid(
                    "hydrodynamics.irregular_frequencies",
                    format!(
                        "`{}` is not a handling of irregular frequencies; expected {}",
                        name.chars().take(40).collect::<String>(),
                        quoted(&IrregularFrequencies::NAMES)
                    ),
                )
            })?,
        };
        let repair = match hydro.repair.as_deref() {
            None => Repair::default(),
            Some(name) => Repair::from_name(name).ok_or_else(|| {
                self.invalid(
                    "hydrodynamics.repair",
                    format!(
                        "`{}` is not a repair; expected {}",
                        name.chars().take(40).collect::<String>(),
                        quoted(&Repair::NAMES)
                    ),
                )
            })?,
        };
        Ok(HygieneOptions {
            frequency_range_rad_s,
            irregular_frequencies,
            repair,
            definiteness_tolerance: symmetry_tolerance,
        })
    }

    /// `hydrodynamics.frequency_range_rad_s`: [lo, hi], finite, 0 ≤ lo < hi, rad/s.
    fn frequency_range(&self, range: &[f64]) -> Result<[f64; 2]> {
        let field = "hydrodynamics.frequency_range_rad_s";
        let [lo, hi] = self.array::<2>(field, range, "[lo, hi] in rad/s")?;
        if !(lo >= 0.0 && lo < hi) {
            return Err(self.invalid(
                field,
                format!(
                    "must be [lo, hi] with 0 ≤ lo < hi rad/s, got [{}, {}]",
                    Number(lo),
                    Number(hi)
                ),
            ));
        }
        Ok([lo, hi])
    }
}

fn quoted(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}
