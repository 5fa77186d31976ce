//! PROLoop's native core: plain Rust with no FFI.
//!
//! Everything here is usable and tested without SWI-Prolog; the foreign
//! library in `native/prolog` only converts terms and maps errors.

pub mod cell;
pub mod kinematics;
