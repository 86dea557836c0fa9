//! The registry of the wave inputs that are case sections of their own (`[record]`): one line
//! each in the `registered!` list below, from which the case layer reads everything it needs of
//! them — their checked settings ([`WaveInputSettings`], read as `case.record` through `Deref`),
//! their checks (run in [`super::checked`] after the built-in sections, in the list's order), the
//! files their sections name ([`super::inputs::case_input_files`]) and their sections and
//! scaling rules (`owc scale`, [`crate::scaling::sections`] and [`crate::scaling::rules`]). Each
//! one implements `WaveInputSection` ([`super::checks`]) in its own file (`case/checks/record.rs`); its section's
//! mirror is the case file's field of the same name ([`super::file::CaseFile`], one line: serde
//! needs the named field there, and `#[serde(flatten)]` would lose the line numbers and field
//! lists of the TOML errors).
//!
//! The regular waves (`[waves]`) and the sea states (`[sea_state]`, `[power_matrix]`,
//! `[scatter]`) are the case's built-in wave inputs, not registered here: the frequency domain
//! sweeps the first, and the spectral solve, the annual energy, the irregular runs, the time
//! domain's radiation choice and the work estimate read the second, so their checks come before
//! the time domain's.

use super::checks::{Checker, WaveInputContext, WaveInputSection};
use super::file::CaseFile;
use crate::error::Result;
use crate::froude::Rule;

/// Defines, from the list of registered wave inputs (`name: registration => settings`, the name
/// being both the case file's section and the settings' field), [`WaveInputSettings`] and the
/// functions that go over every registered input.
macro_rules! registered {
    ($($(#[$doc:meta])* $name:ident: $input:ty => $settings:ty,)*) => {
        /// The checked settings of the registered wave inputs, each `None` when the case lacks
        /// its section; read as fields of the case (`case.record`) through `Deref`.
        #[derive(Debug, Clone, Default)]
        pub struct WaveInputSettings {
            $($(#[$doc])* pub $name: Option<$settings>,)*
        }

        /// Checks every registered wave input the case file has, in the list's order.
        pub(crate) fn check(check: &Checker<'_>, file: &CaseFile, context: &WaveInputContext<'_>) -> Result<WaveInputSettings> {
            Ok(WaveInputSettings {
                $($name: file
                    .$name
                    .as_ref()
                    .map(|section| <$input as WaveInputSection>::check(check, section, context))
                    .transpose()?,)*
            })
        }

        /// The files the registered wave inputs' sections name, as written, in the list's order.
        pub(crate) fn input_files(file: &CaseFile) -> Vec<&str> {
            let mut names = Vec::new();
            $(if let Some(section) = &file.$name {
                names.extend(<$input as WaveInputSection>::input_files(section));
            })*
            names
        }

        /// The sections of the registered wave inputs, in the list's order.
        pub(crate) fn sections() -> Vec<&'static str> {
            let mut sections = Vec::new();
            $(sections.extend_from_slice(<$input as WaveInputSection>::SECTIONS);)*
            sections
        }

        /// The scaling rules of the registered wave inputs' keys, in the list's order.
        pub(crate) fn scaling_rules() -> Vec<(&'static str, Rule)> {
            let mut rules = Vec::new();
            $(rules.extend_from_slice(<$input as WaveInputSection>::SCALING);)*
            rules
        }
    };
}

registered! {
    /// The measured record driving a time-domain run (`[record]`), read and checked.
    record: super::checks::record::Record => crate::waves::record::RecordSettings,
}
