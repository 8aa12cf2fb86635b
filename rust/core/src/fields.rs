//! By-name access to a struct's numeric fields, the form vehicle dicts, TOML files and the
//! fit's calibration overrides use: one macro, so every such struct gets the same
//! accessors from one list of its fields, and a field may live in a component
//! (`drag_coefficient => road.drag_coefficient`) while its name stays flat.

use crate::error::Error;

/// A field reachable by name: an f64, or a bool stored as 1 or 0.
pub trait FieldValue {
    fn get(&self) -> f64;
    /// Sets the field to `x`; None when the field cannot hold it (a bool from other than 1 or 0).
    fn set(&mut self, x: f64) -> Option<()>;
}

impl FieldValue for f64 {
    fn get(&self) -> f64 {
        *self
    }
    fn set(&mut self, x: f64) -> Option<()> {
        *self = x;
        Some(())
    }
}

impl FieldValue for bool {
    fn get(&self) -> f64 {
        if *self { 1.0 } else { 0.0 }
    }
    fn set(&mut self, x: f64) -> Option<()> {
        if x == 1.0 || x == 0.0 {
            *self = x == 1.0;
            Some(())
        } else {
            None
        }
    }
}

/// The component of a field's path as `stringify!` writes it ("engine . idle_rpm" or
/// "engine.idle_rpm": "engine"; "mass_kg": "").
pub fn component(path: &'static str) -> &'static str {
    path.split_once('.').map_or("", |(component, _)| component.trim())
}

/// The error of a by-name field given a value it cannot hold.
pub fn not_a_bool(what: &str, name: &str, x: f64) -> Error {
    Error::arg(&format!("{what}.{name}"), x, "must be 1 (yes) or 0 (no)")
}

/// Generates `pub const $list: [&str; N]` (the field names, in order) and `$ty::field` /
/// `$ty::set_field` over the listed fields of `$ty` (`name` for `self.name`, or
/// `name => path.to.name` for a field of a component); `$what` names the struct in errors.
macro_rules! named_fields {
    ($ty:ident, $list:ident, $what:literal, [$($name:ident),* $(,)?]) => {
        named_fields!($ty, $list, $what, [$($name => $name),*]);
    };
    ($ty:ident, $list:ident, $what:literal, [$($name:ident => $($path:ident).+),* $(,)?]) => {
        #[doc = concat!("The numeric fields of [`", stringify!($ty), "`] reachable by name, in order.")]
        pub const $list: [&str; [$(stringify!($name)),*].len()] = [$(stringify!($name)),*];

        impl $ty {
            #[doc = concat!("The value of one of [`", stringify!($list), "`] (a bool as 1 or 0).")]
            pub fn field(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($name) => Some($crate::fields::FieldValue::get(&self.$($path).+)),)*
                    _ => None,
                }
            }

            #[doc = concat!("Where one of [`", stringify!($list), "`] lives: its component (\"engine\"), or \"\" for")]
            /// a field of the struct itself; None for an unknown name.
            pub fn component_of(name: &str) -> Option<&'static str> {
                match name {
                    $(stringify!($name) => Some($crate::fields::component(stringify!($($path).+))),)*
                    _ => None,
                }
            }

            #[doc = concat!("Sets one of [`", stringify!($list), "`]: Ok(false) for an unknown name, an error ")]
            /// for a value the field cannot hold (a bool from other than 1 or 0).
            pub fn set_field(&mut self, name: &str, x: f64) -> $crate::error::Result<bool> {
                let set = match name {
                    $(stringify!($name) => $crate::fields::FieldValue::set(&mut self.$($path).+, x),)*
                    _ => return Ok(false),
                };
                set.map(|()| true).ok_or_else(|| $crate::fields::not_a_bool($what, name, x))
            }
        }
    };
}
