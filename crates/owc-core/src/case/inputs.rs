//! The files a case reads, and whether two paths name the same file: what a command that writes
//! files checks first, so that no output replaces one of its inputs.
//!
//! [`case_input_files`] lists every file a case file names, resolved against the case file as the
//! checks resolve them: the case itself, `hydrodynamics.table`, the WAMIT or Nemoh files of
//! `hydrodynamics.files`, `sea_state.spectrum_file`, `scatter.file`, `validation.file`, the files
//! of the registered wave inputs ([`super::wave_inputs`]: `record.file` and its `validation`
//! series) and the turbine's curve files. The
//! [`CheckedCase`](super::CheckedCase) keeps the list in
//! [`CaseSettings::input_files`](super::CaseSettings::input_files).

use std::fs;
use std::path::{Component, Path, PathBuf};

use super::file::CaseFile;
use super::wave_inputs;
use crate::hydro::nemoh::NemohFiles;
use crate::hydro::wamit::WamitFiles;

/// Every file the case file `path` (parsed as `file`) names, the case first, each resolved
/// against the case file's folder; optional BEM files (`.hst`, `.out`, `KH.dat`) where they
/// exist, both `.3` and `.2` when WAMIT's excitation could be either.
pub fn case_input_files(file: &CaseFile, path: &Path) -> Vec<PathBuf> {
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut files = vec![path.to_path_buf()];
    let hydro = &file.hydrodynamics;
    if let Some(table) = &hydro.table {
        files.push(folder.join(table));
    }
    if let Some(bem) = &hydro.files {
        let location = folder.join(bem);
        match hydro.format.as_deref() {
            Some("nemoh") => {
                let nemoh = NemohFiles::from_directory(&location);
                files.extend([nemoh.radiation, nemoh.excitation]);
                files.extend(nemoh.hydrostatics);
            }
            // One file: Capytaine's NetCDF, BEMIO's .h5, AQWA's .AH1 or .LIS (the one read).
            Some("capytaine" | "bemio") => files.push(location),
            Some("aqwa") => {
                use crate::hydro::aqwa::{run_file, AqwaTables};
                let tables = match hydro.aqwa_tables.as_deref() {
                    Some("listing") => Some(AqwaTables::Listing),
                    Some("database") => Some(AqwaTables::Database),
                    _ => None,
                };
                files.push(run_file(&location, tables));
            }
            _ => {
                let wamit = WamitFiles::from_stem(&location);
                let haskind = wamit.radiation.with_extension("2");
                let diffraction = wamit.radiation.with_extension("3");
                files.extend([wamit.radiation, diffraction, haskind]);
                files.extend(wamit.hydrostatics);
                files.extend(wamit.report);
            }
        }
    }
    let named = [
        file.sea_state.as_ref().and_then(|s| s.spectrum_file.as_deref()),
        file.scatter.as_ref().map(|s| s.file.as_str()),
        file.validation.as_ref().map(|v| v.file.as_str()),
    ];
    let device = [
        file.pto.as_ref().and_then(|p| p.curve_file()),
        file.pto.as_ref().and_then(|p| p.generator_efficiency_file()),
    ];
    let named = named
        .into_iter()
        .flatten()
        .chain(wave_inputs::input_files(file))
        .chain(device.into_iter().flatten());
    files.extend(named.map(|name| folder.join(name)));
    files
}

/// The absolute path `path` resolves to: its deepest existing ancestor with every link resolved
/// ([`fs::canonicalize`]), then the rest of the path as written, `.` dropped and `..` taken
/// lexically (as creating the missing folders would take it). `None` when not even the working
/// directory can be resolved.
pub fn resolve(path: &Path) -> Option<PathBuf> {
    let mut rest = Vec::new();
    let mut existing = path;
    loop {
        if existing.as_os_str().is_empty() {
            existing = Path::new(".");
        }
        if let Ok(resolved) = fs::canonicalize(existing) {
            let mut resolved = resolved;
            for component in rest.into_iter().rev() {
                match component {
                    Component::ParentDir => {
                        resolved.pop();
                    }
                    Component::Normal(name) => resolved.push(name),
                    _ => {}
                }
            }
            return Some(resolved);
        }
        let component = existing.components().next_back()?;
        rest.push(component);
        existing = existing.parent()?;
    }
}

/// Whether `a` and `b` name the same file: the same resolved path ([`resolve`]: through links,
/// `..`, and for a file not yet written through its folder), or, on Unix, the same device and
/// inode (a hard link).
pub fn same_file(a: &Path, b: &Path) -> bool {
    if let (Some(a), Some(b)) = (resolve(a), resolve(b)) {
        if a == b {
            return true;
        }
    }
    same_inode(a, b)
}

#[cfg(unix)]
fn same_inode(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (fs::metadata(a), fs::metadata(b)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_inode(_: &Path, _: &Path) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_through_a_link_or_dots_is_the_same_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let case = dir.path().join("case.toml");
        fs::write(&case, "x").expect("write");
        assert!(same_file(&case, &dir.path().join("sub/../case.toml")));
        assert!(same_file(&case, &dir.path().join("./case.toml")));
        assert!(!same_file(&case, &dir.path().join("other.toml")));
        #[cfg(unix)]
        {
            let folder_link = dir.path().join("link");
            std::os::unix::fs::symlink(dir.path(), &folder_link).expect("symlink");
            assert!(
                same_file(&case, &folder_link.join("case.toml")),
                "through a linked folder"
            );
            let file_link = dir.path().join("case_link.toml");
            std::os::unix::fs::symlink(&case, &file_link).expect("symlink");
            assert!(same_file(&case, &file_link));
            let hard = dir.path().join("hard.toml");
            fs::hard_link(&case, &hard).expect("hard link");
            assert!(same_file(&case, &hard));
        }
    }

    #[test]
    fn a_not_yet_written_file_resolves_through_its_folder() {
        let dir = tempfile::tempdir().expect("tempdir");
        let resolved = resolve(&dir.path().join("new/deeper/../file.csv")).expect("resolves");
        let root = fs::canonicalize(dir.path()).expect("canonical");
        assert_eq!(resolved, root.join("new/file.csv"));
    }

    #[test]
    fn every_file_the_case_names_is_listed_beside_the_case() {
        let text = r#"
[environment]
water_depth_m = 1.0
[waves]
height_m = 0.1
reference_width_m = 1.0
periods_s = [1.0]
[hydrodynamics]
format = "wamit"
files = "bem/run"
[body]
mass_kg = 1.0
centre_of_gravity_m = [0.0, 0.0]
pitch_inertia_kg_m2 = 1.0
[sea_state]
spectrum = "file"
spectrum_file = "s.csv"
[scatter]
file = "site/scatter.csv"
[validation]
file = "points.csv"
source = "basin tests"
"#;
        let path = Path::new("cases/c.toml");
        let file = super::super::file::parse_case_file(text, path).expect("parses");
        let files = case_input_files(&file, path);
        let expected: Vec<PathBuf> = [
            "cases/c.toml",
            "cases/bem/run.1",
            "cases/bem/run.3",
            "cases/bem/run.2",
            "cases/s.csv",
            "cases/site/scatter.csv",
            "cases/points.csv",
        ]
        .iter()
        .map(PathBuf::from)
        .collect();
        assert_eq!(files, expected);
    }
}
