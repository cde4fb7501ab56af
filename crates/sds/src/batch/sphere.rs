//! Specialised slice kernels for the plain sphere/hemisphere <-> disc mappings (north pole at
//! the centre, no rotation): a branch-free main pass that the compiler vectorises, then the rare
//! points it flags (poles, huge longitudes, non-finite input) through the generic code.
//! `None` where a mapping has no specialised kernel: the caller runs the generic loop.

use super::LengthMismatch;
use crate::mapping::Mapping;

/// Forward on f64 slices, where specialised; `None` otherwise.
pub(super) fn forward_f64(_m: &Mapping, _a: &[f64], _b: &[f64], _oa: &mut [f64], _ob: &mut [f64], _degrees: bool) -> Option<Result<(), LengthMismatch>> {
    None
}

/// Inverse on f64 slices, where specialised; `None` otherwise.
pub(super) fn inverse_f64(_m: &Mapping, _a: &[f64], _b: &[f64], _oa: &mut [f64], _ob: &mut [f64], _degrees: bool) -> Option<Result<(), LengthMismatch>> {
    None
}
