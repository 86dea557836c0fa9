//! NetCDF4 files (HDF5 underneath) read into owc's [`Dataset`], through the pure-Rust HDF5 crate
//! `hdf5-pure` (no C library).
//!
//! NetCDF4's data model over HDF5, as netCDF-C (behind xarray's `netcdf4` engine) writes it: each
//! variable is a dataset of the root group; each dimension is a dimension-scale dataset
//! (`CLASS = "DIMENSION_SCALE"`) with its id in `_Netcdf4Dimid`, and each variable lists its
//! dimension ids in `_Netcdf4Coordinates`; a one-dimensional variable that is its own dimension
//! scale is a coordinate. Strings are variable-length HDF5 strings. Groups below the root, user
//! types and compound values are not read.

use std::path::Path;

use hdf5_pure::{AttrValue, DType};

use super::netcdf::{parse_error, variable_error, Attribute, Dataset, Values, Variable};
use crate::error::{Error, Result};

/// The `NAME` netCDF-C gives a dimension that has no coordinate variable.
const DIMENSION_ONLY: &str = "This is a netCDF dimension but not a netCDF variable";

/// Parses a NetCDF4 file (its bytes); `origin` names it in messages.
pub fn parse_netcdf4(bytes: Vec<u8>, origin: &Path) -> Result<Dataset> {
    let file = hdf5_pure::File::from_bytes(bytes).map_err(|e| hdf5_error(origin, None, &e))?;
    let root = file.root();
    let names = root.datasets().map_err(|e| hdf5_error(origin, None, &e))?;
    struct Entry {
        name: String,
        dataset: hdf5_pure::Dataset,
        attributes: std::collections::HashMap<String, AttrValue>,
        shape: Vec<usize>,
    }
    let mut entries = Vec::with_capacity(names.len());
    for name in names {
        let dataset = root.dataset(&name).map_err(|e| hdf5_error(origin, Some(&name), &e))?;
        let attributes = dataset.attrs().map_err(|e| hdf5_error(origin, Some(&name), &e))?;
        let shape = dataset
            .shape()
            .map_err(|e| hdf5_error(origin, Some(&name), &e))?
            .into_iter()
            .map(|d| usize::try_from(d).unwrap_or(usize::MAX))
            .collect();
        entries.push(Entry {
            name,
            dataset,
            attributes,
            shape,
        });
    }
    // Dimension id → (name, length), from the dimension scales.
    let mut dimensions: Vec<(i64, String, usize)> = Vec::new();
    for e in &entries {
        if text_attribute(&e.attributes, "CLASS").as_deref() == Some("DIMENSION_SCALE") {
            if let Some(id) = integers(e.attributes.get("_Netcdf4Dimid")).and_then(|v| v.first().copied()) {
                dimensions.push((id, e.name.clone(), e.shape.first().copied().unwrap_or(0)));
            }
        }
    }
    let mut variables = Vec::with_capacity(entries.len());
    for e in &entries {
        let is_scale = text_attribute(&e.attributes, "CLASS").as_deref() == Some("DIMENSION_SCALE");
        if is_scale && text_attribute(&e.attributes, "NAME").is_some_and(|n| n.starts_with(DIMENSION_ONLY)) {
            continue;
        }
        let dimension_names: Vec<(String, usize)> = if e.shape.is_empty() {
            Vec::new()
        } else if let Some(ids) = integers(e.attributes.get("_Netcdf4Coordinates")) {
            if ids.len() != e.shape.len() {
                return Err(variable_error(
                    origin,
                    &e.name,
                    format!(
                        "_Netcdf4Coordinates lists {} dimensions for a rank of {}",
                        ids.len(),
                        e.shape.len()
                    ),
                ));
            }
            ids.iter()
                .zip(&e.shape)
                .map(|(id, &length)| {
                    dimensions
                        .iter()
                        .find(|d| d.0 == *id)
                        .map(|d| (d.1.clone(), length))
                        .ok_or_else(|| {
                            variable_error(
                                origin,
                                &e.name,
                                format!("names dimension id {id}, which no dimension scale has"),
                            )
                        })
                })
                .collect::<Result<_>>()?
        } else if is_scale && e.shape.len() == 1 {
            vec![(e.name.clone(), e.shape[0])]
        } else {
            return Err(variable_error(
                origin,
                &e.name,
                "has no `_Netcdf4Coordinates`, so its dimensions are unknown (a file not written by netCDF-C 4.x?); write it with xarray's netcdf4 engine, or as NetCDF3".into(),
            ));
        };
        let values = match e
            .dataset
            .dtype()
            .map_err(|err| hdf5_error(origin, Some(&e.name), &err))?
        {
            DType::VariableLengthString | DType::String => Values::Text(
                e.dataset
                    .read_string()
                    .map_err(|err| hdf5_error(origin, Some(&e.name), &err))?,
            ),
            _ => Values::Numbers(
                e.dataset
                    .read_f64()
                    .map_err(|err| variable_error(origin, &e.name, format!("cannot be read as numbers: {err}")))?,
            ),
        };
        let attributes = e
            .attributes
            .iter()
            .filter(|(k, _)| {
                !k.starts_with('_') && !matches!(k.as_str(), "CLASS" | "NAME" | "DIMENSION_LIST" | "REFERENCE_LIST")
            })
            .filter_map(|(k, v)| attribute(v).map(|a| (k.clone(), a)))
            .collect();
        variables.push(Variable {
            name: e.name.clone(),
            dimensions: dimension_names,
            values,
            attributes,
        });
    }
    let attributes = root
        .attrs()
        .map_err(|e| hdf5_error(origin, None, &e))?
        .iter()
        .filter(|(k, _)| !k.starts_with('_'))
        .filter_map(|(k, v)| attribute(v).map(|a| (k.clone(), a)))
        .collect();
    Ok(Dataset { variables, attributes })
}

/// An HDF5 fault, naming the dataset where known.
pub(crate) fn hdf5_error(origin: &Path, dataset: Option<&str>, error: &hdf5_pure::Error) -> Error {
    match dataset {
        Some(name) => variable_error(origin, name, format!("cannot be read as HDF5: {error}")),
        None => parse_error(origin, 0, format!("cannot be read as HDF5 (NetCDF4): {error}")),
    }
}

/// A text attribute's value.
pub(crate) fn text_attribute(attributes: &std::collections::HashMap<String, AttrValue>, name: &str) -> Option<String> {
    match attribute(attributes.get(name)?)? {
        Attribute::Text(t) => Some(t),
        Attribute::Numbers(_) => None,
    }
}

/// Whole numbers of an integer attribute.
fn integers(value: Option<&AttrValue>) -> Option<Vec<i64>> {
    Some(match value? {
        AttrValue::I32(v) => vec![i64::from(*v)],
        AttrValue::I32Array(v) => v.iter().map(|&x| i64::from(x)).collect(),
        AttrValue::I64(v) => vec![*v],
        AttrValue::I64Array(v) => v.clone(),
        AttrValue::U32(v) => vec![i64::from(*v)],
        AttrValue::U32Array(v) => v.iter().map(|&x| i64::from(x)).collect(),
        _ => return None,
    })
}

/// An HDF5 attribute as a NetCDF one (numbers as f64, strings as text); others are skipped.
fn attribute(value: &AttrValue) -> Option<Attribute> {
    let numbers = |v: Vec<f64>| Some(Attribute::Numbers(v));
    match value {
        AttrValue::F64(v) => numbers(vec![*v]),
        AttrValue::F64Array(v) => numbers(v.clone()),
        AttrValue::F32(v) => numbers(vec![f64::from(*v)]),
        AttrValue::F32Array(v) => numbers(v.iter().map(|&x| f64::from(x)).collect()),
        AttrValue::I32(v) => numbers(vec![f64::from(*v)]),
        AttrValue::I32Array(v) => numbers(v.iter().map(|&x| f64::from(x)).collect()),
        AttrValue::I64(v) => numbers(vec![*v as f64]),
        AttrValue::I64Array(v) => numbers(v.iter().map(|&x| x as f64).collect()),
        AttrValue::String(s) | AttrValue::AsciiString(s) => Some(Attribute::Text(s.clone())),
        AttrValue::StringSized { value, .. } => Some(Attribute::Text(value.clone())),
        AttrValue::AsciiStringSized { value, .. } => Some(Attribute::Text(value.clone())),
        AttrValue::StringArray(v) if v.len() == 1 => Some(Attribute::Text(v[0].clone())),
        AttrValue::VarLenString(s) => Some(Attribute::Text(s.clone())),
        AttrValue::VarLenStringArray(v) | AttrValue::AsciiStringArray(v) if v.len() == 1 => {
            Some(Attribute::Text(v[0].clone()))
        }
        _ => None,
    }
}
