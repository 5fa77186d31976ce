//! Reading and writing the terms of PROLoop's native predicates.
//!
//! The hot paths (a batch of thousands of poses) go through the plain
//! foreign language interface with term references reused across list
//! elements, so that converting a pose costs a handful of FLI calls and
//! no allocation on the Prolog stacks beyond the answer itself.

use std::os::raw::c_char;
use std::sync::OnceLock;
use swipl::fli::{self, atom_t, functor_t, term_t};
use swipl::prelude::*;

/// Why an argument was refused, with the offending (sub)term.
#[derive(Clone, Copy, Debug)]
pub enum Fault {
    Instantiation,
    NotNumber(term_t),
    NotInteger(term_t),
    /// A number that is NaN, infinite or too large for a float.
    NotFinite(term_t),
    NotList(term_t),
    /// The term is not of the expected shape; the atom names the domain.
    Malformed {
        domain: &'static str,
        culprit: term_t,
    },
}

/// Raises `fault` as an ISO error in `context`.
pub fn raise<C: QueryableContextType, R>(context: &Context<C>, fault: Fault) -> PrologResult<R> {
    let error = match fault {
        Fault::Instantiation => term! {context: error(instantiation_error, _)}?,
        Fault::NotNumber(culprit) => {
            let culprit = unsafe { context.wrap_term_ref(culprit) };
            term! {context: error(type_error(number, #&culprit), _)}?
        }
        Fault::NotInteger(culprit) => {
            let culprit = unsafe { context.wrap_term_ref(culprit) };
            term! {context: error(type_error(integer, #&culprit), _)}?
        }
        Fault::NotFinite(culprit) => {
            let culprit = unsafe { context.wrap_term_ref(culprit) };
            term! {context: error(domain_error(finite_float, #&culprit), _)}?
        }
        Fault::NotList(culprit) => {
            let culprit = unsafe { context.wrap_term_ref(culprit) };
            term! {context: error(type_error(list, #&culprit), _)}?
        }
        Fault::Malformed { domain, culprit } => {
            let culprit = unsafe { context.wrap_term_ref(culprit) };
            let domain = Atom::new(domain);
            term! {context: error(domain_error(#&domain, #&culprit), _)}?
        }
    };
    context.raise_exception(&error)
}

/// Raises `error(domain_error(Domain, Culprit), context(_, Message))`.
pub fn raise_domain_message<C: QueryableContextType, R>(
    context: &Context<C>,
    domain: &str,
    culprit: &Term,
    message: &str,
) -> PrologResult<R> {
    let domain = Atom::new(domain);
    let error = term! {context: error(domain_error(#&domain, #culprit), context(_, #message))}?;
    context.raise_exception(&error)
}

/// Raises `error(Formal, context(_, Message))`.
pub fn raise_message<C: QueryableContextType, R>(
    context: &Context<C>,
    formal: &Term,
    message: &str,
) -> PrologResult<R> {
    let error = term! {context: error(#formal, context(_, #message))}?;
    context.raise_exception(&error)
}

/// A functor created once per process; SWI-Prolog functors never move.
pub struct KnownFunctor {
    name: &'static str,
    arity: usize,
    handle: OnceLock<functor_t>,
}

impl KnownFunctor {
    pub const fn new(name: &'static str, arity: usize) -> Self {
        KnownFunctor {
            name,
            arity,
            handle: OnceLock::new(),
        }
    }

    pub fn get(&self) -> functor_t {
        *self
            .handle
            .get_or_init(|| unsafe { fli::PL_new_functor(new_atom(self.name), self.arity as _) })
    }
}

/// An atom created once per process and kept alive by that reference.
pub struct KnownAtom {
    name: &'static str,
    handle: OnceLock<atom_t>,
}

impl KnownAtom {
    pub const fn new(name: &'static str) -> Self {
        KnownAtom {
            name,
            handle: OnceLock::new(),
        }
    }

    pub fn get(&self) -> atom_t {
        *self.handle.get_or_init(|| unsafe { new_atom(self.name) })
    }
}

unsafe fn new_atom(name: &str) -> atom_t {
    fli::PL_new_atom_nchars(name.len(), name.as_ptr() as *const c_char)
}

/// Scratch term references for reading and writing compound terms of up to
/// `N` arguments; made once per foreign call and reused for every element.
pub struct Scratch<const N: usize> {
    argument: term_t,
    arguments: term_t,
    compound: term_t,
}

impl<const N: usize> Scratch<N> {
    /// Allocates the references in the current foreign frame.
    pub fn new() -> Self {
        unsafe {
            Scratch {
                argument: fli::PL_new_term_ref(),
                arguments: fli::PL_new_term_refs(N as _),
                compound: fli::PL_new_term_ref(),
            }
        }
    }

    /// Reads `term` as `Name(A1..AN)` with numeric arguments.
    pub fn read_numbers(&self, term: term_t, functor: &KnownFunctor, domain: &'static str) -> Result<[f64; N], Fault> {
        unsafe {
            if fli::PL_is_functor(term, functor.get()) == 0 {
                return Err(if fli::PL_is_variable(term) != 0 {
                    Fault::Instantiation
                } else {
                    Fault::Malformed { domain, culprit: term }
                });
            }
            let mut values = [0.0; N];
            for (index, value) in values.iter_mut().enumerate() {
                // The functor was checked above, so the unchecked accessor is safe.
                fli::_PL_get_arg_sz(index + 1, term, self.argument);
                if fli::PL_get_float(self.argument, value) == 0 {
                    return Err(if fli::PL_is_variable(self.argument) != 0 {
                        Fault::Instantiation
                    } else if fli::PL_is_integer(self.argument) != 0 {
                        // An integer beyond the range of a float.
                        Fault::NotFinite(fli::PL_copy_term_ref(self.argument))
                    } else {
                        Fault::NotNumber(fli::PL_copy_term_ref(self.argument))
                    });
                }
                if !value.is_finite() {
                    return Err(Fault::NotFinite(fli::PL_copy_term_ref(self.argument)));
                }
            }
            Ok(values)
        }
    }

    /// Unifies `term` with `Name(V1..VN)` of floats.
    pub fn unify_floats(&self, term: term_t, functor: &KnownFunctor, values: &[f64; N]) -> bool {
        unsafe {
            for (index, value) in values.iter().enumerate() {
                fli::PL_put_float(self.arguments + index, *value);
            }
            fli::PL_cons_functor_v(self.compound, functor.get(), self.arguments) != 0
                && fli::PL_unify(term, self.compound) != 0
        }
    }
}

/// Unifies `term` with `Name(V1..V5)` of floats in a single FLI call; the
/// pose and joint terms of a batch go through here.
pub fn unify_five_floats(term: term_t, functor: &KnownFunctor, values: &[f64; 5]) -> bool {
    let [a, b, c, d, e] = *values;
    let float = fli::PL_FLOAT as std::os::raw::c_int;
    unsafe {
        fli::PL_unify_term(
            term,
            fli::PL_FUNCTOR as std::os::raw::c_int,
            functor.get(),
            float,
            a,
            float,
            b,
            float,
            c,
            float,
            d,
            float,
            e,
        ) != 0
    }
}

/// Reads every element of the proper list `list` with `read`.
pub fn read_list<T>(list: term_t, mut read: impl FnMut(term_t) -> Result<T, Fault>) -> Result<Vec<T>, Fault> {
    unsafe {
        let mut length: usize = 0;
        match fli::PL_skip_list(list, 0, &mut length) as u32 {
            fli::PL_LIST => {}
            fli::PL_PARTIAL_LIST => return Err(Fault::Instantiation),
            _ => return Err(Fault::NotList(list)),
        }
        let mut items = Vec::with_capacity(length);
        let rest = fli::PL_copy_term_ref(list);
        let head = fli::PL_new_term_ref();
        while fli::PL_get_list(rest, head, rest) != 0 {
            items.push(read(head)?);
        }
        Ok(items)
    }
}

/// Unifies `list` with the list whose elements `write` unifies in turn;
/// false as soon as one unification fails.
pub fn unify_list<T>(list: term_t, items: &[T], mut write: impl FnMut(term_t, &T) -> bool) -> bool {
    unsafe {
        let rest = fli::PL_copy_term_ref(list);
        let head = fli::PL_new_term_ref();
        for item in items {
            if fli::PL_unify_list(rest, head, rest) == 0 || !write(head, item) {
                return false;
            }
        }
        fli::PL_unify_nil(rest) != 0
    }
}

/// Reads a number as a finite float: an integer beyond the range of a
/// float, NaN and the infinities are `NotFinite`.
pub fn read_float(term: term_t) -> Result<f64, Fault> {
    let mut value = 0.0;
    unsafe {
        if fli::PL_get_float(term, &mut value) == 0 {
            return Err(if fli::PL_is_variable(term) != 0 {
                Fault::Instantiation
            } else if fli::PL_is_integer(term) != 0 {
                Fault::NotFinite(term)
            } else {
                Fault::NotNumber(term)
            });
        }
    }
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Fault::NotFinite(term))
    }
}

/// Reads a non-negative integer that fits 64 bits; a larger one is
/// outside `domain`, whose check would refuse it anyway.
pub fn read_count(term: term_t, domain: &'static str) -> Result<u64, Fault> {
    let mut value = 0u64;
    unsafe {
        if fli::PL_get_uint64(term, &mut value) != 0 {
            return Ok(value);
        }
        Err(if fli::PL_is_variable(term) != 0 {
            Fault::Instantiation
        } else {
            Fault::Malformed { domain, culprit: term }
        })
    }
}

/// Reads an integer. One beyond 64 bits reads as `i64::MIN` or
/// `i64::MAX` by its sign, which every range check of a caller refuses;
/// the caller reports the term, not the number.
pub fn read_integer(term: term_t) -> Result<i64, Fault> {
    let mut value = 0i64;
    unsafe {
        if fli::PL_get_int64(term, &mut value) != 0 {
            return Ok(value);
        }
        if fli::PL_is_integer(term) != 0 {
            // Standard order compares integers by value.
            let zero = fli::PL_new_term_ref();
            fli::PL_put_int64(zero, 0);
            return Ok(if fli::PL_compare(term, zero) < 0 {
                i64::MIN
            } else {
                i64::MAX
            });
        }
        Err(if fli::PL_is_variable(term) != 0 {
            Fault::Instantiation
        } else {
            Fault::NotInteger(term)
        })
    }
}
