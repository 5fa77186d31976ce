//! Cell answers written as Prolog term text, read back on the Prolog side
//! with `term_string/2`: events and workpiece lists are built in one pass
//! here instead of one foreign call per argument.

use proloop_core::cell::events::{Event, EventKind};
use proloop_core::cell::reader::ReadResult;
use proloop_core::cell::WorkpieceState;
use std::fmt::Write;

/// `text` as a quoted Prolog atom.
pub fn atom(text: &str) -> String {
    quoted(text, '\'')
}

/// `text` as a Prolog string literal.
pub fn string(text: &str) -> String {
    quoted(text, '"')
}

fn quoted(text: &str, quote: char) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push(quote);
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c == quote => {
                out.push('\\');
                out.push(c);
            }
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\x{:x}\\", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push(quote);
    out
}

/// A float Prolog reads as a float, rounded to a microsecond or micrometre.
/// NaN and infinities are written in SWI-Prolog's float syntax, so that
/// they read back as floats and never as a variable or an atom.
pub fn number(value: f64) -> String {
    if value.is_nan() {
        return "1.5NaN".to_string();
    }
    if value.is_infinite() {
        return if value > 0.0 { "1.0Inf" } else { "-1.0Inf" }.to_string();
    }
    // Rounding figures beyond a billion would only overflow.
    let rounded = if value.abs() < 1e9 {
        (value * 1e6).round() / 1e6 + 0.0
    } else {
        value
    };
    format!("{rounded:?}")
}

/// `arm/link` for a link of an arm, the device name otherwise.
fn body(name: &str) -> String {
    match name.split_once('/') {
        Some((device, part)) => format!("{}/{}", atom(device), atom(part)),
        None => atom(name),
    }
}

fn point(p: &[f64; 3]) -> String {
    format!("point({},{},{})", number(p[0]), number(p[1]), number(p[2]))
}

pub fn read_result(result: &ReadResult) -> String {
    match result {
        ReadResult::Code(code) => format!("code({})", atom(code)),
        ReadResult::ReadError { code, message } => format!("read_error({code},{})", string(message)),
        ReadResult::SystemError { code, message } => format!("system_error({code},{})", string(message)),
    }
}

pub fn event(event: &Event) -> String {
    let what = match &event.kind {
        EventKind::Started { arm, command } => format!("started({},{})", atom(arm), string(command)),
        EventKind::Finished { arm, command, reply } => {
            format!("finished({},{},{})", atom(arm), string(command), string(reply))
        }
        EventKind::Refused {
            arm,
            command,
            code,
            reason,
        } => {
            format!("refused({},{},{code},{})", atom(arm), string(command), string(reason))
        }
        EventKind::Stopped { arm, command } => format!("stopped({},{})", atom(arm), string(command)),
        EventKind::Collision { first, second, at } => {
            format!("collision({},{},{})", body(first), body(second), point(at))
        }
        EventKind::Gripped { arm, workpiece } => format!("gripped({},{})", atom(arm), atom(workpiece)),
        EventKind::Released { arm, workpiece } => format!("released({},{})", atom(arm), atom(workpiece)),
        EventKind::Read { reader, result } => format!("read({},{})", atom(reader), read_result(result)),
        EventKind::Added { workpiece } => format!("added({})", atom(workpiece)),
    };
    format!("event({},{what})", number(event.time))
}

/// The event that stands for `count` events the log no longer keeps.
pub fn discarded(time: f64, count: u64) -> String {
    format!("event({},discarded({count}))", number(time))
}

pub fn list<T>(items: &[T], write: impl Fn(&T) -> String) -> String {
    let parts: Vec<String> = items.iter().map(write).collect();
    format!("[{}]", parts.join(","))
}

pub fn workpiece(state: &WorkpieceState, arms: &[&str]) -> String {
    let holder = match state.carried_by.and_then(|arm| arms.get(arm)) {
        Some(arm) => format!("carried_by({})", atom(arm)),
        None => "free".to_string(),
    };
    format!(
        "workpiece({},{},{},{holder})",
        atom(&state.name),
        atom(&state.barcode),
        point(&state.at)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_escapes_what_prolog_needs() {
        assert_eq!(atom("it's"), "'it\\'s'");
        assert_eq!(string("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
        assert_eq!(string("\u{1}"), "\"\\x1\\\"");
    }

    #[test]
    fn numbers_are_floats() {
        assert_eq!(number(0.30000000000000004), "0.3");
        assert_eq!(number(2.0), "2.0");
        assert_eq!(number(-0.0000001), "0.0");
        assert_eq!(number(f64::NAN), "1.5NaN");
        assert_eq!(number(f64::NEG_INFINITY), "-1.0Inf");
        assert_eq!(number(1.0e300), "1e300");
    }

    #[test]
    fn collision_bodies_are_arm_link_pairs() {
        let event = Event {
            time: 1.5,
            kind: EventKind::Collision {
                first: "arm1/hand".into(),
                second: "table1".into(),
                at: [1.0, 2.0, 3.0],
            },
        };
        assert_eq!(
            super::event(&event),
            "event(1.5,collision('arm1'/'hand','table1',point(1.0,2.0,3.0)))"
        );
    }
}
