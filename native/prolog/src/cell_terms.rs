//! The terms of the cell: description items and reader faults read into
//! the core's types, and every answer built as a Prolog term, all through
//! the foreign language interface.
//!
//! Reading checks only the shape of a term (its functor, its options, that
//! a figure is a number); what the values may be is the core's to say, in
//! [`Description::push`] and [`Faults`]. Lengths and times in answers are
//! rounded to the micrometre and the microsecond.

use crate::terms::{raise, raise_domain_message, read_list, Fault, KnownFunctor};
use proloop_core::cell::description::{
    check_name, ArmSpec, ConveyorSpec, Corners, Description, DescriptionError, DescriptionErrorKind, FixtureKind,
    FixtureSpec, Item, PlaceSpec, ReaderSpec, RegionSpec, WorkpieceSpec,
};
use proloop_core::cell::events::{Event, EventKind};
use proloop_core::cell::reader::{Faults, ReadResult, ScriptedRead};
use proloop_core::cell::{ArmState, Grip, WorkpieceState};
use std::os::raw::c_char;
use std::path::PathBuf;
use swipl::fli::{self, term_t};
use swipl::prelude::*;

macro_rules! functors {
    ($($id:ident = $name:literal / $arity:literal),* $(,)?) => {
        $(static $id: KnownFunctor = KnownFunctor::new($name, $arity);)*
    };
}

functors! {
    EVENT = "event" / 2, STARTED = "started" / 2, FINISHED = "finished" / 3, REFUSED = "refused" / 4,
    STOPPED = "stopped" / 2, COLLISION = "collision" / 3, GRIPPED = "gripped" / 2, RELEASED = "released" / 2,
    READ = "read" / 2, ADDED = "added" / 1, DISCARDED = "discarded" / 1, SLASH = "/" / 2,
    POINT = "point" / 3, CODE = "code" / 1, READ_ERROR = "read_error" / 2, SYSTEM_ERROR = "system_error" / 2,
    WORKPIECE = "workpiece" / 4, CARRIED_BY = "carried_by" / 1, JOINTS = "joints" / 5, POSE = "pose" / 5,
    GRIPPER = "gripper" / 1, ERROR = "error" / 1, SPEED = "speed" / 1, BUSY = "busy" / 1,
    ARM_ITEM = "arm" / 2, WORKPIECE_ITEM = "workpiece" / 2, CONVEYOR_ITEM = "conveyor" / 2,
    TABLE_ITEM = "table" / 2, BIN_ITEM = "bin" / 2, MAGAZINE_ITEM = "magazine" / 2, READER_ITEM = "reader" / 2,
    REGION_ITEM = "region" / 2, PLACE_ITEM = "place" / 2, BASE = "base" / 3, YAW = "yaw" / 1, URDF = "urdf" / 1,
    AT = "at" / 3, SIZE = "size" / 3, MASS = "mass" / 1, BARCODE = "barcode" / 1, FROM = "from" / 2,
    TO = "to" / 2, HEIGHT = "height" / 1, WIDTH = "width" / 1, FIELD = "field" / 1, BOX = "box" / 6,
}

// Reading.

/// The name and arity of a compound or atom.
fn name_arity(term: term_t) -> Option<(String, usize)> {
    let mut name = 0;
    let mut arity = 0;
    unsafe {
        if fli::PL_get_name_arity_sz(term, &mut name, &mut arity) == 0 {
            return None;
        }
        let mut length = 0;
        let chars = fli::PL_atom_nchars(name, &mut length);
        if chars.is_null() {
            // A wide atom: no name of ours.
            return Some((String::new(), arity));
        }
        let bytes = std::slice::from_raw_parts(chars as *const u8, length);
        Some((String::from_utf8_lossy(bytes).into_owned(), arity))
    }
}

fn is_var(term: term_t) -> bool {
    unsafe { fli::PL_is_variable(term) != 0 }
}

/// Argument `index` (from 1) of a compound, in a new reference.
fn arg(term: term_t, index: usize) -> term_t {
    unsafe {
        let argument = fli::PL_new_term_ref();
        fli::PL_get_arg_sz(index, term, argument);
        argument
    }
}

/// The text of an atom, or with `flags` of other atomic terms, as UTF-8.
fn text(term: term_t, flags: u32) -> Option<String> {
    let mut length = 0;
    let mut chars: *mut c_char = std::ptr::null_mut();
    unsafe {
        if fli::PL_get_nchars(term, &mut length, &mut chars, flags | fli::REP_UTF8 | fli::BUF_STACK) == 0 {
            return None;
        }
        let bytes = std::slice::from_raw_parts(chars as *const u8, length);
        Some(String::from_utf8_lossy(bytes).into_owned())
    }
}

/// A number as a float; an integer too large for one is the infinity of
/// its sign, for the core to refuse.
fn number(term: term_t) -> Option<f64> {
    let mut value = 0.0;
    unsafe {
        if fli::PL_is_number(term) == 0 {
            return None;
        }
        if fli::PL_get_float(term, &mut value) != 0 {
            return Some(value);
        }
        let zero = fli::PL_new_term_ref();
        fli::PL_put_int64(zero, 0);
        Some(if fli::PL_compare(term, zero) < 0 {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        })
    }
}

/// The numeric arguments of `Name(A1, .., AN)`.
fn numbers<const N: usize>(term: term_t, name: &str) -> Option<[f64; N]> {
    let (functor, arity) = name_arity(term)?;
    if functor != name || arity != N {
        return None;
    }
    let mut values = [0.0; N];
    for (index, value) in values.iter_mut().enumerate() {
        *value = number(arg(term, index + 1))?;
    }
    Some(values)
}

fn corners(term: term_t) -> Option<Corners> {
    let [x1, y1, z1, x2, y2, z2] = numbers::<6>(term, "box")?;
    Some([[x1, y1, z1], [x2, y2, z2]])
}

/// The elements of a proper list, each in a reference of its own.
fn elements(list: term_t) -> Option<Vec<term_t>> {
    read_list(list, |element| Ok(unsafe { fli::PL_copy_term_ref(element) })).ok()
}

/// The options of an item, last first: an option given twice counts as
/// the first time, as option/2 reads it.
fn options(list: term_t) -> Option<impl Iterator<Item = (String, usize, term_t)>> {
    let options = elements(list)?
        .into_iter()
        .map(|option| name_arity(option).map(|(name, arity)| (name, arity, option)))
        .collect::<Option<Vec<_>>>()?;
    Some(options.into_iter().rev())
}

/// An item as read, before its URDF file (a term) is found.
fn read_spec(kind: &str, name: String, spec: term_t) -> Option<(Item, Option<term_t>)> {
    let fixture = |name, kind| {
        Some(Item::Fixture(FixtureSpec {
            name,
            kind,
            corners: corners(spec)?,
        }))
    };
    let item = match kind {
        "arm" => {
            let mut arm = ArmSpec::new(name);
            let mut urdf = None;
            for (option, arity, term) in options(spec)? {
                match (option.as_str(), arity) {
                    ("base", 3) => arm.base = numbers(term, "base")?,
                    ("yaw", 1) => arm.yaw = number(arg(term, 1))?,
                    ("model", 1) if text(arg(term, 1), fli::CVT_ATOM).as_deref() == Some("rv_m1") => {}
                    ("urdf", 1) if unsafe { fli::PL_is_atomic(arg(term, 1)) != 0 } => urdf = Some(arg(term, 1)),
                    _ => return None,
                }
            }
            return Some((Item::Arm(arm), urdf));
        }
        "workpiece" => {
            // The defaults, and the barcode the name, unless given.
            let mut workpiece = WorkpieceSpec::new(name, [0.0; 3]);
            let mut placed = false;
            for (option, arity, term) in options(spec)? {
                match (option.as_str(), arity) {
                    ("at", 3) => (workpiece.at, placed) = (numbers(term, "at")?, true),
                    ("size", 3) => workpiece.size = numbers(term, "size")?,
                    ("mass", 1) => workpiece.mass = number(arg(term, 1))?,
                    ("barcode", 1) => workpiece.barcode = text(arg(term, 1), fli::CVT_ATOMIC)?,
                    _ => return None,
                }
            }
            placed.then_some(Item::Workpiece(workpiece))?
        }
        "conveyor" => {
            let mut conveyor = ConveyorSpec::new(name, [0.0; 2], [0.0; 2]);
            let mut ends = [false; 2];
            for (option, arity, term) in options(spec)? {
                match (option.as_str(), arity) {
                    ("from", 2) => (conveyor.from, ends[0]) = (numbers(term, "from")?, true),
                    ("to", 2) => (conveyor.to, ends[1]) = (numbers(term, "to")?, true),
                    ("height", 1) => conveyor.height = number(arg(term, 1))?,
                    ("width", 1) => conveyor.width = number(arg(term, 1))?,
                    ("speed", 1) => conveyor.speed = number(arg(term, 1))?,
                    _ => return None,
                }
            }
            (ends == [true; 2]).then_some(Item::Conveyor(conveyor))?
        }
        "reader" => {
            let mut field = None;
            for (option, arity, term) in options(spec)? {
                match (option.as_str(), arity) {
                    ("field", 1) => field = Some(corners(arg(term, 1))?),
                    _ => return None,
                }
            }
            Item::Reader(ReaderSpec { name, field: field? })
        }
        "table" => fixture(name, FixtureKind::Table)?,
        "bin" => fixture(name, FixtureKind::Bin)?,
        "magazine" => fixture(name, FixtureKind::Magazine)?,
        "region" => Item::Region(RegionSpec {
            name,
            corners: corners(spec)?,
        }),
        "place" => Item::Place(PlaceSpec {
            name,
            at: numbers(spec, "point")?,
        }),
        _ => return None,
    };
    Some((item, None))
}

const KINDS: [&str; 9] = [
    "arm",
    "workpiece",
    "conveyor",
    "table",
    "bin",
    "magazine",
    "reader",
    "region",
    "place",
];

/// Reads one description term. A URDF file is found as
/// `absolute_file_name(File, Path, [access(read)])` finds it, with its
/// errors.
pub fn read_item<C: QueryableContextType>(context: &Context<C>, item: term_t) -> PrologResult<Item> {
    let malformed = || {
        raise(
            context,
            Fault::Malformed {
                domain: "cell_item",
                culprit: item,
            },
        )
    };
    let Some((kind, arity)) = name_arity(item) else {
        return if is_var(item) {
            raise(context, Fault::Instantiation)
        } else {
            malformed()
        };
    };
    if arity != 2 || !KINDS.contains(&kind.as_str()) {
        return malformed();
    }
    let name_term = arg(item, 1);
    if is_var(name_term) {
        return raise(context, Fault::Instantiation);
    }
    let Some(name) = text(name_term, fli::CVT_ATOM) else {
        let culprit = unsafe { context.wrap_term_ref(name_term) };
        let error = term! {context: error(type_error(atom, #&culprit), _)}?;
        return context.raise_exception(&error);
    };
    let Some((mut item_read, urdf)) = read_spec(&kind, name.clone(), arg(item, 2)) else {
        // A bad name is reported before what follows it.
        if let Err(reason) = check_name(&name) {
            let culprit = unsafe { context.wrap_term_ref(name_term) };
            return raise_domain_message(context, "cell_device_name", &culprit, &reason);
        }
        return malformed();
    };
    if let (Item::Arm(arm), Some(file)) = (&mut item_read, urdf) {
        arm.urdf = Some(find_file(context, file)?);
    }
    Ok(item_read)
}

fn find_file<C: QueryableContextType>(context: &Context<C>, file: term_t) -> PrologResult<PathBuf> {
    let file = unsafe { context.wrap_term_ref(file) };
    let path = context.new_term_ref();
    let options = term! {context: [access(read)]}?;
    context.call_once(pred! {absolute_file_name/3}, [&file, &path, &options])?;
    match text(path.term_ptr(), fli::CVT_ATOM | fli::CVT_STRING) {
        Some(path) => Ok(PathBuf::from(path)),
        None => raise(context, Fault::Instantiation),
    }
}

/// Raises the error of an item the core refused, read from `item`.
pub fn raise_refused<C: QueryableContextType, R>(
    context: &Context<C>,
    error: &DescriptionError,
    item: term_t,
) -> PrologResult<R> {
    let message = error.to_string();
    let item_term = unsafe { context.wrap_term_ref(item) };
    match error.kind {
        DescriptionErrorKind::BadName | DescriptionErrorKind::NameTaken => {
            let name = unsafe { context.wrap_term_ref(arg(item, 1)) };
            raise_domain_message(context, "cell_device_name", &name, &message)
        }
        DescriptionErrorKind::Malformed => raise_domain_message(context, "cell_item", &item_term, &message),
        DescriptionErrorKind::OutOfRange => raise_domain_message(context, "cell_description", &item_term, &message),
    }
}

/// Reads a list of description terms into a description, with the term
/// of each item.
pub fn read_description<C: QueryableContextType>(
    context: &Context<C>,
    list: term_t,
) -> PrologResult<(Description, Vec<term_t>)> {
    let terms = read_list(list, |element| Ok(unsafe { fli::PL_copy_term_ref(element) }))
        .or_else(|fault| raise(context, fault))?;
    let mut description = Description::new();
    for &term in &terms {
        let item = read_item(context, term)?;
        if let Err(error) = description.push(item) {
            return raise_refused(context, &error, term);
        }
    }
    Ok((description, terms))
}

/// Reads `none`, probability(ReadError, SystemError) or script(Reads).
pub fn read_faults<C: QueryableContextType>(context: &Context<C>, term: term_t) -> PrologResult<Faults> {
    if is_var(term) {
        return raise(context, Fault::Instantiation);
    }
    let culprit = unsafe { context.wrap_term_ref(term) };
    let malformed = || {
        raise(
            context,
            Fault::Malformed {
                domain: "reader_faults",
                culprit: term,
            },
        )
    };
    let faults = match name_arity(term) {
        Some((name, 0)) if name == "none" => Ok(Faults::none()),
        Some((name, 2)) if name == "probability" => match (number(arg(term, 1)), number(arg(term, 2))) {
            (Some(read_error), Some(system_error)) => Faults::probability(read_error, system_error),
            _ => return malformed(),
        },
        Some((name, 1)) if name == "script" => match elements(arg(term, 1)).and_then(|reads| scripted(&reads)) {
            Some(reads) => Faults::script(reads),
            None => return malformed(),
        },
        _ => return malformed(),
    };
    faults.or_else(|reason| raise_domain_message(context, "reader_faults", &culprit, &reason))
}

fn scripted(reads: &[term_t]) -> Option<Vec<ScriptedRead>> {
    reads
        .iter()
        .map(|&read| {
            let (name, arity) = name_arity(read)?;
            let code = || {
                let mut code = 0i64;
                let ok = unsafe { fli::PL_get_int64(arg(read, 1), &mut code) != 0 };
                // A code beyond a byte is no known code: the core says so.
                ok.then(|| u8::try_from(code).unwrap_or(0))
            };
            match (name.as_str(), arity) {
                ("normal", 0) => Some(ScriptedRead::Normal),
                ("read_error", 1) => code().map(ScriptedRead::ReadError),
                ("system_error", 1) => code().map(ScriptedRead::SystemError),
                _ => None,
            }
        })
        .collect()
}

// Writing.

/// A term to build.
pub enum Out<'a> {
    Atom(&'a str),
    Text(&'a str),
    Float(f64),
    Int(i64),
    Compound(&'static KnownFunctor, Vec<Out<'a>>),
    List(Vec<Out<'a>>),
}

pub use proloop_core::cell::rounded;

/// Puts UTF-8 `text` into `term` as an atom or a string (`kind`).
unsafe fn put_chars(term: term_t, kind: u32, text: &str) -> bool {
    fli::PL_put_chars(
        term,
        (kind | fli::REP_UTF8) as _,
        text.len(),
        text.as_ptr() as *const c_char,
    ) != 0
}

/// Puts `out` into the fresh reference `term`; false if Prolog refused
/// (an exception is then pending).
fn put(term: term_t, out: &Out) -> bool {
    unsafe {
        match out {
            Out::Atom(text) => put_chars(term, fli::PL_ATOM, text),
            Out::Text(text) => put_chars(term, fli::PL_STRING, text),
            Out::Float(value) => fli::PL_put_float(term, *value) != 0,
            Out::Int(value) => fli::PL_put_int64(term, *value) != 0,
            Out::Compound(functor, arguments) => {
                let first = fli::PL_new_term_refs(arguments.len() as _);
                arguments
                    .iter()
                    .enumerate()
                    .all(|(index, argument)| put(first + index, argument))
                    && fli::PL_cons_functor_v(term, functor.get(), first) != 0
            }
            Out::List(elements) => put_list(term, elements.iter(), |head, element| put(head, element)),
        }
    }
}

/// Puts the list of `items`, each put by `put_item` in a foreign frame of
/// its own, so that a long list holds no more term references than a
/// short one.
fn put_list<T>(
    list: term_t,
    items: impl DoubleEndedIterator<Item = T>,
    mut put_item: impl FnMut(term_t, T) -> bool,
) -> bool {
    unsafe {
        if fli::PL_put_nil(list) == 0 {
            return false;
        }
        for item in items.rev() {
            let frame = fli::PL_open_foreign_frame();
            let head = fli::PL_new_term_ref();
            let done = put_item(head, item) && fli::PL_cons_list(list, head, list) != 0;
            fli::PL_close_foreign_frame(frame);
            if !done {
                return false;
            }
        }
        true
    }
}

/// Unifies `term` with `out`.
pub fn unify<C: QueryableContextType>(context: &Context<C>, term: &Term, out: &Out) -> PrologResult<()> {
    let built = context.new_term_ref();
    if !put(built.term_ptr(), out) {
        return Err(PrologError::Exception);
    }
    term.unify(&built)
}

/// Unifies `term` with the list of `items`, each built by `write`.
pub fn unify_list<'a, C: QueryableContextType, T>(
    context: &Context<C>,
    term: &Term,
    items: impl DoubleEndedIterator<Item = T>,
    write: impl Fn(T) -> Out<'a>,
) -> PrologResult<()> {
    let built = context.new_term_ref();
    if !put_list(built.term_ptr(), items, |head, item| put(head, &write(item))) {
        return Err(PrologError::Exception);
    }
    term.unify(&built)
}

fn compound<'a>(functor: &'static KnownFunctor, arguments: impl IntoIterator<Item = Out<'a>>) -> Out<'a> {
    Out::Compound(functor, arguments.into_iter().collect())
}

fn floats<'a>(functor: &'static KnownFunctor, values: &[f64]) -> Out<'a> {
    compound(functor, values.iter().map(|v| Out::Float(*v)))
}

fn point<'a>(p: &[f64; 3]) -> Out<'a> {
    floats(&POINT, &p.map(rounded))
}

/// `arm/link` for a link of an arm, the device name otherwise.
fn body(name: &str) -> Out<'_> {
    match name.split_once('/') {
        Some((device, part)) => compound(&SLASH, [Out::Atom(device), Out::Atom(part)]),
        None => Out::Atom(name),
    }
}

pub fn read_result(result: &ReadResult) -> Out<'_> {
    match result {
        ReadResult::Code(code) => compound(&CODE, [Out::Atom(code)]),
        ReadResult::ReadError { code, message } => {
            compound(&READ_ERROR, [Out::Int(i64::from(*code)), Out::Text(message)])
        }
        ReadResult::SystemError { code, message } => {
            compound(&SYSTEM_ERROR, [Out::Int(i64::from(*code)), Out::Text(message)])
        }
    }
}

pub fn event(event: &Event) -> Out<'_> {
    let what = match &event.kind {
        EventKind::Started { arm, command } => compound(&STARTED, [Out::Atom(arm), Out::Text(command)]),
        EventKind::Finished { arm, command, reply } => {
            compound(&FINISHED, [Out::Atom(arm), Out::Text(command), Out::Text(reply)])
        }
        EventKind::Refused {
            arm,
            command,
            code,
            reason,
        } => compound(
            &REFUSED,
            [
                Out::Atom(arm),
                Out::Text(command),
                Out::Int(i64::from(*code)),
                Out::Text(reason),
            ],
        ),
        EventKind::Stopped { arm, command } => compound(&STOPPED, [Out::Atom(arm), Out::Text(command)]),
        EventKind::Collision { first, second, at } => compound(&COLLISION, [body(first), body(second), point(at)]),
        EventKind::Gripped { arm, workpiece } => compound(&GRIPPED, [Out::Atom(arm), Out::Atom(workpiece)]),
        EventKind::Released { arm, workpiece } => compound(&RELEASED, [Out::Atom(arm), Out::Atom(workpiece)]),
        EventKind::Read { reader, result } => compound(&READ, [Out::Atom(reader), read_result(result)]),
        EventKind::Added { workpiece } => compound(&ADDED, [Out::Atom(workpiece)]),
    };
    compound(&EVENT, [Out::Float(rounded(event.time)), what])
}

/// The event that stands for `count` events the log no longer keeps.
pub fn discarded<'a>(time: f64, count: u64) -> Out<'a> {
    let count = i64::try_from(count).unwrap_or(i64::MAX);
    compound(
        &EVENT,
        [Out::Float(rounded(time)), compound(&DISCARDED, [Out::Int(count)])],
    )
}

pub fn workpiece<'a>(state: &'a WorkpieceState, arms: &[&'a str]) -> Out<'a> {
    let holder = match state.carried_by.and_then(|arm| arms.get(arm)) {
        Some(arm) => compound(&CARRIED_BY, [Out::Atom(arm)]),
        None => Out::Atom("free"),
    };
    compound(
        &WORKPIECE,
        [
            Out::Atom(&state.name),
            Out::Atom(&state.barcode),
            point(&state.at),
            holder,
        ],
    )
}

/// [joints(..), pose(..), gripper(G), error(E), speed(S), busy(B)].
pub fn arm_state<'a>(state: &ArmState) -> Out<'a> {
    let pose = state.pose;
    let gripper = match state.gripper {
        Grip::Open => "open",
        Grip::Closed => "closed",
    };
    Out::List(vec![
        floats(&JOINTS, &state.joints.map(rounded)),
        floats(&POSE, &[pose.x, pose.y, pose.z, pose.pitch, pose.roll].map(rounded)),
        compound(&GRIPPER, [Out::Atom(gripper)]),
        compound(&ERROR, [Out::Int(i64::from(state.error))]),
        compound(&SPEED, [Out::Int(i64::from(state.speed))]),
        compound(&BUSY, [Out::Atom(if state.busy { "true" } else { "false" })]),
    ])
}

fn corners_out<'a>([a, b]: &Corners) -> Out<'a> {
    floats(&BOX, &[a[0], a[1], a[2], b[0], b[1], b[2]])
}

/// `Functor(Name, Second)`, the shape of every description term.
fn named<'a>(functor: &'static KnownFunctor, name: &'a str, second: Out<'a>) -> Out<'a> {
    compound(functor, [Out::Atom(name), second])
}

/// The options `Name(Figures..)` of a description term, in this order.
fn figure_options<'a>(options: &[(&'static KnownFunctor, &[f64])]) -> Vec<Out<'a>> {
    options
        .iter()
        .map(|(functor, values)| floats(functor, values))
        .collect()
}

/// The description term of an item, every option given with its value.
pub fn item(item: &Item) -> Out<'_> {
    match item {
        Item::Arm(spec) => {
            let mut listed = figure_options(&[(&BASE, &spec.base), (&YAW, &[spec.yaw])]);
            if let Some(path) = spec.urdf.as_ref().and_then(|path| path.to_str()) {
                listed.push(compound(&URDF, [Out::Atom(path)]));
            }
            named(&ARM_ITEM, &spec.name, Out::List(listed))
        }
        Item::Workpiece(spec) => {
            let mut listed = figure_options(&[(&AT, &spec.at), (&SIZE, &spec.size), (&MASS, &[spec.mass])]);
            listed.push(compound(&BARCODE, [Out::Atom(&spec.barcode)]));
            named(&WORKPIECE_ITEM, &spec.name, Out::List(listed))
        }
        Item::Conveyor(spec) => {
            let figures: [(&'static KnownFunctor, &[f64]); 5] = [
                (&FROM, &spec.from),
                (&TO, &spec.to),
                (&HEIGHT, &[spec.height]),
                (&WIDTH, &[spec.width]),
                (&SPEED, &[spec.speed]),
            ];
            named(&CONVEYOR_ITEM, &spec.name, Out::List(figure_options(&figures)))
        }
        Item::Fixture(spec) => {
            let functor = match spec.kind {
                FixtureKind::Table => &TABLE_ITEM,
                FixtureKind::Bin => &BIN_ITEM,
                FixtureKind::Magazine => &MAGAZINE_ITEM,
            };
            named(functor, &spec.name, corners_out(&spec.corners))
        }
        Item::Reader(spec) => {
            let field = compound(&FIELD, [corners_out(&spec.field)]);
            named(&READER_ITEM, &spec.name, Out::List(vec![field]))
        }
        Item::Region(spec) => named(&REGION_ITEM, &spec.name, corners_out(&spec.corners)),
        Item::Place(spec) => named(&PLACE_ITEM, &spec.name, floats(&POINT, &spec.at)),
    }
}
