//! Attributes of the HDF5 files: written once or overwritten in place (idempotent), strings
//! ASCII when they are (UTF-8 otherwise), many at once with one name scan, and the numeric
//! ones of a batch (`/summary`: ~15 000 at 200 observed points) by raw library calls on one
//! shared scalar dataspace.

use ::hdf5::types::{VarLenAscii, VarLenUnicode};
use ::hdf5::{Datatype, H5Type, Location};

use super::super::{to_ascii, AttrValue};

/// Overwrite-or-create a scalar attribute `name` of `loc` holding `value`.
pub(super) fn put_scalar_attr<T: H5Type>(
    loc: &Location,
    name: &str,
    value: &T,
) -> ::hdf5::Result<()> {
    let dtype = Datatype::from_type::<T>()?;
    if loc.attr_names()?.iter().any(|n| n == name) {
        let attr = loc.attr(name)?;
        if attr.is_scalar() && attr.dtype()? == dtype {
            return attr.as_writer().write_scalar(value);
        }
        loc.delete_attr(name)?;
    }
    loc.new_attr::<T>()
        .shape(())
        .create(name)?
        .as_writer()
        .write_scalar(value)
}

/// An ASCII variable-length string, `s` transliterated if needed.
pub(super) fn ascii(s: &str) -> VarLenAscii {
    let t = to_ascii(s);
    // `to_ascii` returns NUL-free ASCII, which `from_ascii` accepts.
    VarLenAscii::from_ascii(&t).unwrap_or_default()
}

/// Write `value` as attribute `name` of `loc` (strings ASCII when they are, UTF-8 otherwise).
pub(super) fn put_attr(loc: &Location, name: &str, value: &AttrValue) -> ::hdf5::Result<()> {
    match value {
        AttrValue::Str(s) if s.is_ascii() && !s.contains('\0') => {
            put_scalar_attr(loc, name, &ascii(s))
        }
        AttrValue::Str(s) => {
            let u = s.replace('\0', " ");
            let v: VarLenUnicode = u.parse().map_err(|e| ::hdf5::Error::from(format!("{e}")))?;
            put_scalar_attr(loc, name, &v)
        }
        AttrValue::F64(v) => put_scalar_attr(loc, name, v),
        AttrValue::U64(v) => put_scalar_attr(loc, name, v),
        AttrValue::Bool(v) => put_scalar_attr(loc, name, v),
    }
}

/// Write `attrs` as attributes of `loc`: the names present are read once (not once per
/// attribute), so that writing many attributes takes time linear in their number.
pub(super) fn put_attrs(
    loc: &Location,
    attrs: &[(String, AttrValue)],
) -> Result<(), (String, ::hdf5::Error)> {
    let present: std::collections::HashSet<String> = loc
        .attr_names()
        .map_err(|e| (String::new(), e))?
        .into_iter()
        .collect();
    let mut numeric = Vec::new();
    for (name, value) in attrs {
        let r = match value {
            _ if present.contains(name) => put_attr(loc, name, value),
            AttrValue::F64(v) => {
                numeric.push((name.as_str(), Numeric::F64(*v)));
                Ok(())
            }
            AttrValue::U64(v) => {
                numeric.push((name.as_str(), Numeric::U64(*v)));
                Ok(())
            }
            _ => new_attr(loc, name, value),
        };
        r.map_err(|e| (name.clone(), e))?;
    }
    new_numeric_attrs(loc, &numeric)
}

/// Create the scalar numeric attributes `(name, value)` of `loc`, known not to exist, with
/// raw library calls sharing one scalar dataspace (the high-level builder copies a datatype,
/// a dataspace and a property list per attribute: a third of the time of the 15 000
/// `/summary` attributes of 200 observed points, which a signal waits for).
fn new_numeric_attrs(
    loc: &Location,
    attrs: &[(&str, Numeric)],
) -> Result<(), (String, ::hdf5::Error)> {
    use hdf5_sys::{h5a, h5p::H5P_DEFAULT, h5s, h5t};
    ::hdf5::sync::sync(|| {
        // SAFETY: every id passed is open (the location is, the dataspace and attributes are
        // created here and closed once); the values are read from live locals of the type the
        // memory datatype names; the library lock is held.
        unsafe {
            let space = h5s::H5Screate(h5s::H5S_class_t::H5S_SCALAR);
            if space < 0 {
                return Err((
                    String::new(),
                    ::hdf5::Error::from("create a scalar dataspace"),
                ));
            }
            let mut result = Ok(());
            for (name, value) in attrs {
                let failed = |what: &str| (name.to_string(), ::hdf5::Error::from(what.to_owned()));
                let Ok(cname) = std::ffi::CString::new(*name) else {
                    result = Err(failed("an attribute name holds a NUL byte"));
                    break;
                };
                let (file_type, mem_type, ptr) = match value {
                    Numeric::F64(v) => (
                        *h5t::H5T_IEEE_F64LE,
                        *h5t::H5T_NATIVE_DOUBLE,
                        std::ptr::from_ref(v).cast::<std::ffi::c_void>(),
                    ),
                    Numeric::U64(v) => (
                        *h5t::H5T_STD_U64LE,
                        *h5t::H5T_NATIVE_ULLONG,
                        std::ptr::from_ref(v).cast::<std::ffi::c_void>(),
                    ),
                };
                let attr = h5a::H5Acreate2(
                    loc.id(),
                    cname.as_ptr(),
                    file_type,
                    space,
                    H5P_DEFAULT,
                    H5P_DEFAULT,
                );
                if attr < 0 {
                    result = Err(failed("create the attribute"));
                    break;
                }
                let written = h5a::H5Awrite(attr, mem_type, ptr);
                let closed = h5a::H5Aclose(attr);
                if written < 0 || closed < 0 {
                    result = Err(failed("write the attribute"));
                    break;
                }
            }
            h5s::H5Sclose(space);
            result
        }
    })
}

/// A scalar numeric attribute value for [`new_numeric_attrs`].
enum Numeric {
    F64(f64),
    U64(u64),
}

/// Create attribute `name` of `loc`, known not to exist, holding `value`.
pub(super) fn new_attr(loc: &Location, name: &str, value: &AttrValue) -> ::hdf5::Result<()> {
    fn create<T: H5Type>(loc: &Location, name: &str, v: &T) -> ::hdf5::Result<()> {
        loc.new_attr::<T>()
            .shape(())
            .create(name)?
            .as_writer()
            .write_scalar(v)
    }
    match value {
        AttrValue::Str(s) if s.is_ascii() && !s.contains('\0') => create(loc, name, &ascii(s)),
        AttrValue::Str(s) => {
            let u = s.replace('\0', " ");
            let v: VarLenUnicode = u.parse().map_err(|e| ::hdf5::Error::from(format!("{e}")))?;
            create(loc, name, &v)
        }
        AttrValue::F64(v) => create(loc, name, v),
        AttrValue::U64(v) => create(loc, name, v),
        AttrValue::Bool(v) => create(loc, name, v),
    }
}

/// The bytes `attrs` can take in dense attribute storage (generous: name, value, heap and
/// index records).
pub(super) fn attrs_bytes(attrs: &[(String, AttrValue)]) -> u64 {
    attrs
        .iter()
        .map(|(n, v)| {
            let value = match v {
                AttrValue::Str(s) => 2 * s.len() as u64 + 16,
                _ => 8,
            };
            2 * n.len() as u64 + value + 192
        })
        .sum::<u64>()
        + 16 * 1024
}
