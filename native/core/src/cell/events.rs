//! What happened in the cell and when (simulated seconds since opening).

use super::reader::ReadResult;
use std::fmt::Write;

#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// An arm's controller began a command that takes time.
    Started {
        arm: String,
        command: String,
    },
    /// A command is done; `reply` is its reply line.
    Finished {
        arm: String,
        command: String,
        reply: String,
    },
    /// The controller set an error state or ignored the command.
    Refused {
        arm: String,
        command: String,
        code: u8,
        reason: String,
    },
    /// A motion was cut short (collision, interruption or closing the cell).
    Stopped {
        arm: String,
        command: String,
    },
    /// Two bodies began to touch; each is `device` or `arm/link`.
    Collision {
        first: String,
        second: String,
        at: [f64; 3],
    },
    Gripped {
        arm: String,
        workpiece: String,
    },
    Released {
        arm: String,
        workpiece: String,
    },
    Read {
        reader: String,
        result: ReadResult,
    },
    Added {
        workpiece: String,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    pub time: f64,
    pub kind: EventKind,
}

/// `text` as a JSON string literal.
pub fn json_string(text: &str) -> String {
    let mut quoted = String::with_capacity(text.len() + 2);
    quoted.push('"');
    for c in text.chars() {
        match c {
            '"' => quoted.push_str("\\\""),
            '\\' => quoted.push_str("\\\\"),
            '\n' => quoted.push_str("\\n"),
            '\r' => quoted.push_str("\\r"),
            '\t' => quoted.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(quoted, "\\u{:04x}", c as u32);
            }
            c => quoted.push(c),
        }
    }
    quoted.push('"');
    quoted
}

impl EventKind {
    /// The event's name, as in the trace and the Prolog terms.
    pub fn name(&self) -> &'static str {
        match self {
            EventKind::Started { .. } => "started",
            EventKind::Finished { .. } => "finished",
            EventKind::Refused { .. } => "refused",
            EventKind::Stopped { .. } => "stopped",
            EventKind::Collision { .. } => "collision",
            EventKind::Gripped { .. } => "gripped",
            EventKind::Released { .. } => "released",
            EventKind::Read { .. } => "read",
            EventKind::Added { .. } => "added",
        }
    }
}

impl Event {
    /// One line of the JSON-lines trace, without the newline.
    pub fn json_line(&self) -> String {
        let field = |name: &str, value: &str| format!(",{}:{}", json_string(name), json_string(value));
        let mut line = format!(
            "{{\"time\":{:.3},\"event\":{}",
            self.time,
            json_string(self.kind.name())
        );
        match &self.kind {
            EventKind::Started { arm, command } | EventKind::Stopped { arm, command } => {
                line += &field("arm", arm);
                line += &field("command", command);
            }
            EventKind::Finished { arm, command, reply } => {
                line += &field("arm", arm);
                line += &field("command", command);
                line += &field("reply", reply);
            }
            EventKind::Refused {
                arm,
                command,
                code,
                reason,
            } => {
                line += &field("arm", arm);
                line += &field("command", command);
                let _ = write!(line, ",\"code\":{code}");
                line += &field("reason", reason);
            }
            EventKind::Collision { first, second, at } => {
                line += &field("first", first);
                line += &field("second", second);
                let _ = write!(line, ",\"at\":[{:.1},{:.1},{:.1}]", at[0], at[1], at[2]);
            }
            EventKind::Gripped { arm, workpiece } | EventKind::Released { arm, workpiece } => {
                line += &field("arm", arm);
                line += &field("workpiece", workpiece);
            }
            EventKind::Read { reader, result } => {
                line += &field("reader", reader);
                match result {
                    ReadResult::Code(code) => line += &field("code", code),
                    ReadResult::ReadError { code, message } | ReadResult::SystemError { code, message } => {
                        line += &field("error", result.kind_name());
                        let _ = write!(line, ",\"code\":{code}");
                        line += &field("message", message);
                    }
                }
            }
            EventKind::Added { workpiece } => line += &field("workpiece", workpiece),
        }
        line.push('}');
        line
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_strings_are_escaped() {
        assert_eq!(json_string("a\"b\\c\n\u{1}"), "\"a\\\"b\\\\c\\n\\u0001\"");
    }

    #[test]
    fn json_line_carries_the_fields() {
        let event = Event {
            time: 1.5,
            kind: EventKind::Finished {
                arm: "arm1".into(),
                command: "WH".into(),
                reply: "1.0,2.0,3.0,4.0,5.0".into(),
            },
        };
        assert_eq!(
            event.json_line(),
            "{\"time\":1.500,\"event\":\"finished\",\"arm\":\"arm1\",\"command\":\"WH\",\"reply\":\"1.0,2.0,3.0,4.0,5.0\"}"
        );
    }
}
