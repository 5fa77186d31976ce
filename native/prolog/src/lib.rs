//! The SWI-Prolog foreign library `proloop_native`.
//!
//! It holds no logic of its own: each predicate reads its arguments into
//! `proloop-core` types, calls the core, and writes the answer back, turning
//! bad input into ISO error terms. Prolog loads it through
//! `library(proloop/native)`, which registers the predicates in module
//! `proloop_native`.

mod cell;
mod cell_terms;
mod ivars;
mod kinematics;
mod mailbox;
mod net;
mod network;
mod rvm1;
mod shards;
mod terms;

/// Entry point called by SWI-Prolog when the library is loaded.
#[no_mangle]
pub extern "C" fn install() {
    kinematics::register();
    mailbox::register();
    rvm1::register();
    cell::register();
    network::register();
    net::register();
    ivars::register();
}
