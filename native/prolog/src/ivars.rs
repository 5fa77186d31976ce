//! Instance variables of PROLoop objects (`library(proloop/objects)`).
//!
//! The variables of each instance live in one store, found by the
//! instance's name in a process-wide map (`crate::shards`): the variable
//! names in the order of declaration and a value for each. Every thread
//! sees the same store, so a write is a swap of one value under the lock
//! of the store's shard, not the replacement of a clause. Atoms and 64-bit
//! integers are kept as they are; any other value as a record, a copy of
//! the term off the stacks, which a read copies back. A write makes its
//! record before it takes the lock and frees the old value after, so the
//! lock is held for the swap only, and a value that cannot be stored
//! changes nothing.
//!
//! Destroying the instance removes its store: its values go at once, and
//! a later object of the same name starts from its class's defaults. The
//! predicates run on every message, so they read their arguments with the
//! plain foreign interface and make a context only to raise an error.

use crate::shards::ShardedMap;
use crate::terms::{raise, unify_list, Fault, KnownFunctor};
use std::collections::hash_map::Entry;
use std::os::raw::c_int;
use swipl::context::{prolog_catch_unwind, unmanaged_engine_context};
use swipl::fli::{self, atom_t, record_t, term_t};
use swipl::init::register_foreign_in_module;
use swipl::prelude::{term, PrologResult};

/// One value: an atom or an integer of 64 bits as itself, anything else
/// recorded.
enum Stored {
    /// A registered atom: the store keeps it alive.
    Atom(atom_t),
    Integer(i64),
    Term(record_t),
}

// Atom handles and records are process-wide: any thread may read or free
// them.
unsafe impl Send for Stored {}

impl Stored {
    /// The value of `term`. No instance variable holds a cyclic term.
    unsafe fn from_term(term: term_t) -> Result<Stored, Refusal> {
        let mut atom: atom_t = 0;
        let mut integer: i64 = 0;
        if fli::PL_get_atom(term, &mut atom) != 0 {
            fli::PL_register_atom(atom);
            Ok(Stored::Atom(atom))
        } else if fli::PL_is_integer(term) != 0 && fli::PL_get_int64(term, &mut integer) != 0 {
            Ok(Stored::Integer(integer))
        } else if fli::PL_is_acyclic(term) == 0 {
            Err(Refusal::Cyclic)
        } else {
            let record = fli::PL_record(term);
            if record.is_null() {
                Err(Refusal::NoMemory)
            } else {
                Ok(Stored::Term(record))
            }
        }
    }

    /// Unifies `term` with a copy of the value.
    unsafe fn unify(&self, term: term_t) -> bool {
        match *self {
            Stored::Atom(atom) => fli::PL_unify_atom(term, atom) != 0,
            Stored::Integer(integer) => fli::PL_unify_int64(term, integer) != 0,
            Stored::Term(record) => {
                let copy = fli::PL_new_term_ref();
                fli::PL_recorded(record, copy) != 0 && fli::PL_unify(term, copy) != 0
            }
        }
    }
}

impl Drop for Stored {
    fn drop(&mut self) {
        unsafe {
            match *self {
                Stored::Atom(atom) => fli::PL_unregister_atom(atom),
                Stored::Integer(_) => {}
                Stored::Term(record) => fli::PL_erase(record),
            }
        }
    }
}

/// The variables of one instance.
struct Variables {
    /// The instance's name, a registered atom: the store keeps it alive.
    instance: atom_t,
    /// Name (a registered atom) and value, in the order of declaration.
    entries: Vec<(atom_t, Stored)>,
}

unsafe impl Send for Variables {}

impl Variables {
    unsafe fn new(instance: atom_t) -> Variables {
        fli::PL_register_atom(instance);
        Variables {
            instance,
            entries: Vec::new(),
        }
    }

    fn value(&mut self, name: atom_t) -> Option<&mut Stored> {
        self.entries
            .iter_mut()
            .find_map(|(known, value)| (*known == name).then_some(value))
    }

    /// Adds variable `name` with `value`.
    unsafe fn push(&mut self, name: atom_t, value: Stored) {
        fli::PL_register_atom(name);
        self.entries.push((name, value));
    }
}

impl Drop for Variables {
    fn drop(&mut self) {
        unsafe {
            for &(name, _) in &self.entries {
                fli::PL_unregister_atom(name);
            }
            fli::PL_unregister_atom(self.instance);
        }
    }
}

/// The stores of the live instances, by the atom of the instance's name.
static STORES: ShardedMap<Variables> = ShardedMap::new();

static EQUALS: KnownFunctor = KnownFunctor::new("=", 2);

/// Why a store or a value was refused.
enum Refusal {
    Fault(Fault),
    Cyclic,
    /// No memory for the copy of a value.
    NoMemory,
    /// An instance name that is not an atom.
    NotName(term_t),
    /// The instance of that name has a store already.
    Taken(term_t),
}

impl From<Fault> for Refusal {
    fn from(fault: Fault) -> Refusal {
        Refusal::Fault(fault)
    }
}

/// Raises `refusal` as an ISO error; false, for the trampoline to return.
unsafe fn raise_refusal(refusal: Refusal) -> bool {
    let context = unmanaged_engine_context();
    let _raised: PrologResult<()> = match refusal {
        Refusal::Fault(fault) => raise(&context, fault),
        // As assert/1 has it.
        Refusal::Cyclic => term! {context: error(representation_error(cyclic_term), _)}
            .and_then(|error| context.raise_exception(&error)),
        Refusal::NoMemory => term! {context: error(resource_error(memory), _)}
            .and_then(|error| context.raise_exception(&error)),
        Refusal::NotName(culprit) => {
            let culprit = context.wrap_term_ref(culprit);
            term! {context: error(type_error(object_name, #&culprit), _)}.and_then(|error| context.raise_exception(&error))
        }
        Refusal::Taken(instance) => {
            let instance = context.wrap_term_ref(instance);
            term! {context: error(permission_error(create, object, #&instance), _)}
                .and_then(|error| context.raise_exception(&error))
        }
    };
    false
}

/// The atom of `term`, if it is one.
unsafe fn read_atom(term: term_t) -> Option<atom_t> {
    let mut atom: atom_t = 0;
    (fli::PL_get_atom(term, &mut atom) != 0).then_some(atom)
}

/// The instance name in `term`: an atom.
unsafe fn read_instance(term: term_t) -> Result<atom_t, Refusal> {
    read_atom(term).ok_or_else(|| {
        if fli::PL_is_variable(term) != 0 {
            Refusal::Fault(Fault::Instantiation)
        } else {
            Refusal::NotName(term)
        }
    })
}

/// Reads the proper list of `Name = Default`, Name an atom, into the
/// store of `instance`.
unsafe fn read_variables(instance: atom_t, list: term_t) -> Result<Variables, Refusal> {
    let mut variables = Variables::new(instance);
    let (rest, pair, name_term, default) = (
        fli::PL_copy_term_ref(list),
        fli::PL_new_term_ref(),
        fli::PL_new_term_ref(),
        fli::PL_new_term_ref(),
    );
    while fli::PL_get_list(rest, pair, rest) != 0 {
        let malformed = Fault::Malformed {
            domain: "instance_variable_declaration",
            culprit: pair,
        };
        if fli::PL_is_functor(pair, EQUALS.get()) == 0
            || fli::PL_get_arg(1, pair, name_term) == 0
            || fli::PL_get_arg(2, pair, default) == 0
        {
            return Err(malformed.into());
        }
        let Some(name) = read_atom(name_term) else {
            return Err(malformed.into());
        };
        let value = Stored::from_term(default)?;
        variables.push(name, value);
    }
    if fli::PL_get_nil(rest) == 0 {
        return Err(if fli::PL_is_variable(rest) != 0 {
            Fault::Instantiation
        } else {
            Fault::NotList(list)
        }
        .into());
    }
    Ok(variables)
}

fn key(instance: atom_t) -> u64 {
    instance as u64
}

/// ivar_store_native(+Instance, +Declarations).
unsafe fn ivar_store(arguments: term_t) -> Result<bool, Refusal> {
    let (instance_term, declarations) = (arguments, arguments + 1);
    let instance = read_instance(instance_term)?;
    let variables = read_variables(instance, declarations)?;
    match STORES.lock(key(instance)).entry(key(instance)) {
        Entry::Occupied(_) => Err(Refusal::Taken(instance_term)),
        Entry::Vacant(place) => {
            place.insert(variables);
            Ok(true)
        }
    }
}

/// ivar_get_native(+Instance, +Name, -Value): fails when the instance has
/// no store or its store no variable Name.
unsafe fn ivar_get(arguments: term_t) -> Result<bool, Refusal> {
    let (instance_term, name_term, value_term) = (arguments, arguments + 1, arguments + 2);
    let (Some(instance), Some(name)) = (read_atom(instance_term), read_atom(name_term)) else {
        return Ok(false);
    };
    let mut shard = STORES.lock(key(instance));
    Ok(match shard.get_mut(&key(instance)).and_then(|variables| variables.value(name)) {
        Some(value) => value.unify(value_term),
        None => false,
    })
}

/// ivar_set_native(+Instance, +Name, +Value): fails when the instance has
/// no store, its store no variable Name, or Value is cyclic; the caller
/// tells which, and says so with the receiver in the error's context.
unsafe fn ivar_set(arguments: term_t) -> Result<bool, Refusal> {
    let (instance_term, name_term, value_term) = (arguments, arguments + 1, arguments + 2);
    let (Some(instance), Some(name)) = (read_atom(instance_term), read_atom(name_term)) else {
        return Ok(false);
    };
    let mut value = match Stored::from_term(value_term) {
        Ok(value) => value,
        Err(Refusal::Cyclic) => return Ok(false),
        Err(refusal) => return Err(refusal),
    };
    let kept = {
        let mut shard = STORES.lock(key(instance));
        match shard.get_mut(&key(instance)).and_then(|variables| variables.value(name)) {
            Some(old) => {
                std::mem::swap(old, &mut value);
                true
            }
            None => false,
        }
    };
    // `value` is now the old value, or the new one when it was not kept;
    // either way it is freed here, outside the lock.
    drop(value);
    Ok(kept)
}

/// ivar_values_native(+Instance, -Pairs): `Name = Value` for every
/// variable, in the order of declaration; fails when the instance has no
/// store.
unsafe fn ivar_values(arguments: term_t) -> Result<bool, Refusal> {
    let (instance_term, pairs_term) = (arguments, arguments + 1);
    let Some(instance) = read_atom(instance_term) else {
        return Ok(false);
    };
    let mut shard = STORES.lock(key(instance));
    Ok(match shard.get_mut(&key(instance)) {
        None => false,
        Some(variables) => {
            let (name_term, value_term) = (fli::PL_new_term_ref(), fli::PL_new_term_ref());
            unify_list(pairs_term, &variables.entries, |head, (name, value)| {
                fli::PL_unify_functor(head, EQUALS.get()) != 0
                    && fli::PL_get_arg(1, head, name_term) != 0
                    && fli::PL_get_arg(2, head, value_term) != 0
                    && fli::PL_unify_atom(name_term, *name) != 0
                    && value.unify(value_term)
            })
        }
    })
}

/// ivar_close_native(+Instance): removes the store, if there is one.
unsafe fn ivar_close(arguments: term_t) -> Result<bool, Refusal> {
    let instance = read_instance(arguments)?;
    let removed = STORES.lock(key(instance)).remove(&key(instance));
    drop(removed);
    Ok(true)
}

/// Runs a predicate body: its answer, or false with its error raised. No
/// panic is expected; one would be raised as a Prolog exception.
unsafe fn run(body: impl FnOnce() -> Result<bool, Refusal> + std::panic::UnwindSafe) -> isize {
    match prolog_catch_unwind(body) {
        Ok(Ok(answer)) => isize::from(answer),
        Ok(Err(refusal)) => isize::from(raise_refusal(refusal)),
        Err(_) => 0,
    }
}

unsafe extern "C" fn ivar_store_trampoline(arguments: term_t, _arity: c_int, _control: fli::control_t) -> isize {
    run(|| ivar_store(arguments))
}

unsafe extern "C" fn ivar_get_trampoline(arguments: term_t, _arity: c_int, _control: fli::control_t) -> isize {
    run(|| ivar_get(arguments))
}

unsafe extern "C" fn ivar_set_trampoline(arguments: term_t, _arity: c_int, _control: fli::control_t) -> isize {
    run(|| ivar_set(arguments))
}

unsafe extern "C" fn ivar_values_trampoline(arguments: term_t, _arity: c_int, _control: fli::control_t) -> isize {
    run(|| ivar_values(arguments))
}

unsafe extern "C" fn ivar_close_trampoline(arguments: term_t, _arity: c_int, _control: fli::control_t) -> isize {
    run(|| ivar_close(arguments))
}

/// Registers a semidet predicate whose trampoline reads its arguments
/// itself, without the context the `predicates!` wrappers make.
fn register_plain(
    name: &str,
    arity: u16,
    trampoline: unsafe extern "C" fn(term_t, c_int, fli::control_t) -> isize,
) {
    // Safe: each trampoline reads exactly `arity` arguments, runs on the
    // calling engine and never unwinds into Prolog.
    unsafe {
        register_foreign_in_module(None, name, arity, true, None, trampoline);
    }
}

pub fn register() {
    register_plain("ivar_store_native", 2, ivar_store_trampoline);
    register_plain("ivar_get_native", 3, ivar_get_trampoline);
    register_plain("ivar_set_native", 3, ivar_set_trampoline);
    register_plain("ivar_values_native", 2, ivar_values_trampoline);
    register_plain("ivar_close_native", 1, ivar_close_trampoline);
}
