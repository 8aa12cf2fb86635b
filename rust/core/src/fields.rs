//! By-name access to a struct's f64 fields, the form vehicle dicts, TOML files and the
//! fit's calibration overrides use: one macro, so every such struct gets the same
//! accessors from one list of its fields.

/// Generates `pub const $list: [&str; N]` (the field names, in order) and `$ty::field` /
/// `$ty::set_field` over the listed f64 fields of `$ty`.
macro_rules! named_fields {
    ($ty:ident, $list:ident, [$($name:ident),* $(,)?]) => {
        #[doc = concat!("The f64 fields of [`", stringify!($ty), "`] reachable by name, in order.")]
        pub const $list: [&str; [$(stringify!($name)),*].len()] = [$(stringify!($name)),*];

        impl $ty {
            #[doc = concat!("The value of one of [`", stringify!($list), "`].")]
            pub fn field(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($name) => Some(self.$name),)*
                    _ => None,
                }
            }

            #[doc = concat!("Sets one of [`", stringify!($list), "`]; false for an unknown name.")]
            pub fn set_field(&mut self, name: &str, x: f64) -> bool {
                match name {
                    $(stringify!($name) => self.$name = x,)*
                    _ => return false,
                }
                true
            }
        }
    };
}
