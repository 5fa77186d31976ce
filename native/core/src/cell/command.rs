//! The Movemaster command language: one command per string, a two-letter
//! mnemonic followed by comma-separated arguments, e.g. `MP 300,0,50,-90,0`.
//!
//! Mnemonics are case-insensitive, blanks around arguments are ignored, and
//! numbers may be written `+5`, `.5` or `-90.0` as the real controller's
//! replies are.

use super::description::MAX_MAGNITUDE;
use crate::kinematics::Pose;
use std::fmt;

/// Position registers are numbered 1..=629, as on the RV-M1.
pub const MAX_POSITION: u16 = 629;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grip {
    Open,
    Closed,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// `NT`: drive to the mechanical origin.
    Nest,
    /// `OG`: move to the origin position.
    Origin,
    /// `MO n[,O|C]`: joint-interpolated move to position n.
    MoveTo { position: u16, grip: Option<Grip> },
    /// `MP x,y,z[,p[,r]]`: joint-interpolated move to a pose.
    MovePose(Pose),
    /// `MJ w,s,e,p,r`: turn each joint by a relative angle.
    MoveJoints([f64; 5]),
    /// `MS n[,k][,O|C]`: straight-line move to position n.
    MoveStraight {
        position: u16,
        points: u32,
        grip: Option<Grip>,
    },
    /// `DW dx,dy,dz`: straight-line move by an increment.
    Draw([f64; 3]),
    /// `PD n,x,y,z[,p[,r]]`: define position n.
    Define { position: u16, pose: Pose },
    /// `HE n`: store the current pose as position n.
    Here(u16),
    /// `SP s[,H|L]`: speed level 0..9.
    Speed(u8),
    /// `GO`, `GC`.
    Gripper(Grip),
    /// `WH`: reply the current pose.
    Where,
    /// `ER`: reply the error state.
    ErrorRead,
    /// `RS`: clear the error state.
    Reset,
    /// `TI t`: wait t tenths of a second.
    Timer(u32),
}

/// Why a string is no command.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError(pub String);

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ParseError {}

fn error<T>(message: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError(message.into()))
}

pub fn parse(text: &str) -> Result<Command, ParseError> {
    let text = text.trim();
    let split = text.char_indices().nth(2).map_or(text.len(), |(index, _)| index);
    let (mnemonic, rest) = text.split_at(split);
    let mnemonic = mnemonic.to_ascii_uppercase();
    let rest = rest.trim();
    let arguments: Vec<&str> = if rest.is_empty() {
        Vec::new()
    } else {
        rest.split(',').map(str::trim).collect()
    };
    let arguments = Arguments {
        mnemonic: &mnemonic,
        items: &arguments,
    };
    match mnemonic.as_str() {
        "NT" => arguments.none(Command::Nest),
        "OG" => arguments.none(Command::Origin),
        "GO" => arguments.none(Command::Gripper(Grip::Open)),
        "GC" => arguments.none(Command::Gripper(Grip::Closed)),
        "WH" => arguments.none(Command::Where),
        "ER" => arguments.none(Command::ErrorRead),
        "RS" => arguments.none(Command::Reset),
        "MO" => {
            arguments.count(1, 2)?;
            Ok(Command::MoveTo {
                position: arguments.position(0)?,
                grip: arguments.grip(1)?,
            })
        }
        "MP" => {
            arguments.count(3, 5)?;
            Ok(Command::MovePose(arguments.pose(0)?))
        }
        "MJ" => {
            arguments.count(5, 5)?;
            let mut angles = [0.0; 5];
            for (index, angle) in angles.iter_mut().enumerate() {
                *angle = arguments.number(index)?;
            }
            Ok(Command::MoveJoints(angles))
        }
        "MS" => {
            arguments.count(1, 3)?;
            let position = arguments.position(0)?;
            let (points, grip) = match arguments.items.len() {
                1 => (0, None),
                2 => match arguments.grip(1) {
                    Ok(grip @ Some(_)) => (0, grip),
                    _ => (arguments.integer(1, 0, 99)?, None),
                },
                _ => (arguments.integer(1, 0, 99)?, arguments.grip(2)?),
            };
            Ok(Command::MoveStraight { position, points, grip })
        }
        "DW" => {
            arguments.count(3, 3)?;
            Ok(Command::Draw([
                arguments.number(0)?,
                arguments.number(1)?,
                arguments.number(2)?,
            ]))
        }
        "PD" => {
            arguments.count(4, 6)?;
            Ok(Command::Define {
                position: arguments.position(0)?,
                pose: arguments.pose(1)?,
            })
        }
        "HE" => {
            arguments.count(1, 1)?;
            Ok(Command::Here(arguments.position(0)?))
        }
        "SP" => {
            arguments.count(1, 2)?;
            let level = arguments.integer(0, 0, 9)? as u8;
            match arguments.items.get(1).map(|a| a.to_ascii_uppercase()) {
                None => {}
                Some(acceleration) if acceleration == "H" || acceleration == "L" => {}
                Some(other) => return error(format!("SP: acceleration must be H or L, not {other:?}")),
            }
            Ok(Command::Speed(level))
        }
        "TI" => {
            arguments.count(1, 1)?;
            Ok(Command::Timer(arguments.integer(0, 0, 32767)?))
        }
        _ => error(format!("unknown command {text:?}")),
    }
}

struct Arguments<'a> {
    mnemonic: &'a str,
    items: &'a [&'a str],
}

impl Arguments<'_> {
    fn none(&self, command: Command) -> Result<Command, ParseError> {
        self.count(0, 0).map(|()| command)
    }

    fn count(&self, min: usize, max: usize) -> Result<(), ParseError> {
        let n = self.items.len();
        if n < min || n > max {
            let wanted = if min == max {
                format!("{min}")
            } else {
                format!("{min} to {max}")
            };
            return error(format!("{} takes {wanted} arguments, got {n}", self.mnemonic));
        }
        Ok(())
    }

    fn number(&self, index: usize) -> Result<f64, ParseError> {
        let item = self.items[index];
        match item.parse::<f64>() {
            Ok(value) if value.abs() <= MAX_MAGNITUDE && !item.is_empty() => Ok(value),
            _ => error(format!(
                "{}: {item:?} is not a number within ±{MAX_MAGNITUDE}",
                self.mnemonic
            )),
        }
    }

    fn integer(&self, index: usize, min: u32, max: u32) -> Result<u32, ParseError> {
        let item = self.items[index];
        match item.parse::<u32>() {
            Ok(value) if (min..=max).contains(&value) => Ok(value),
            _ => error(format!("{}: {item:?} is not an integer in {min}..{max}", self.mnemonic)),
        }
    }

    fn position(&self, index: usize) -> Result<u16, ParseError> {
        self.integer(index, 1, MAX_POSITION as u32).map(|n| n as u16)
    }

    fn grip(&self, index: usize) -> Result<Option<Grip>, ParseError> {
        match self.items.get(index).map(|a| a.to_ascii_uppercase()).as_deref() {
            None => Ok(None),
            Some("O") => Ok(Some(Grip::Open)),
            Some("C") => Ok(Some(Grip::Closed)),
            Some(other) => error(format!(
                "{}: gripper state must be O or C, not {other:?}",
                self.mnemonic
            )),
        }
    }

    /// x, y, z and optional pitch and roll (0 when left out) from `start`.
    fn pose(&self, start: usize) -> Result<Pose, ParseError> {
        let optional = |index: usize| {
            if index < self.items.len() {
                self.number(index)
            } else {
                Ok(0.0)
            }
        };
        Ok(Pose::new(
            self.number(start)?,
            self.number(start + 1)?,
            self.number(start + 2)?,
            optional(start + 3)?,
            optional(start + 4)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_subset() {
        assert_eq!(parse("NT"), Ok(Command::Nest));
        assert_eq!(parse(" og "), Ok(Command::Origin));
        assert_eq!(
            parse("MO 12,C"),
            Ok(Command::MoveTo {
                position: 12,
                grip: Some(Grip::Closed)
            })
        );
        assert_eq!(
            parse("MO 3"),
            Ok(Command::MoveTo {
                position: 3,
                grip: None
            })
        );
        assert_eq!(
            parse("MP 300, 0, 50, -90, 0"),
            Ok(Command::MovePose(Pose::new(300.0, 0.0, 50.0, -90.0, 0.0)))
        );
        assert_eq!(
            parse("MP +300,.5,50"),
            Ok(Command::MovePose(Pose::new(300.0, 0.5, 50.0, 0.0, 0.0)))
        );
        assert_eq!(
            parse("MJ 10,0,0,0,-5"),
            Ok(Command::MoveJoints([10.0, 0.0, 0.0, 0.0, -5.0]))
        );
        assert_eq!(
            parse("MS 4"),
            Ok(Command::MoveStraight {
                position: 4,
                points: 0,
                grip: None
            })
        );
        assert_eq!(
            parse("MS 4,O"),
            Ok(Command::MoveStraight {
                position: 4,
                points: 0,
                grip: Some(Grip::Open)
            })
        );
        assert_eq!(
            parse("MS 4,9,C"),
            Ok(Command::MoveStraight {
                position: 4,
                points: 9,
                grip: Some(Grip::Closed)
            })
        );
        assert_eq!(parse("DW 0,0,-20"), Ok(Command::Draw([0.0, 0.0, -20.0])));
        assert_eq!(
            parse("PD 5,1,2,3"),
            Ok(Command::Define {
                position: 5,
                pose: Pose::new(1.0, 2.0, 3.0, 0.0, 0.0)
            })
        );
        assert_eq!(parse("HE 629"), Ok(Command::Here(629)));
        assert_eq!(parse("SP 9,H"), Ok(Command::Speed(9)));
        assert_eq!(parse("GO"), Ok(Command::Gripper(Grip::Open)));
        assert_eq!(parse("GC"), Ok(Command::Gripper(Grip::Closed)));
        assert_eq!(parse("WH"), Ok(Command::Where));
        assert_eq!(parse("ER"), Ok(Command::ErrorRead));
        assert_eq!(parse("RS"), Ok(Command::Reset));
        assert_eq!(parse("TI 15"), Ok(Command::Timer(15)));
        assert_eq!(parse("SP5"), Ok(Command::Speed(5)));
    }

    #[test]
    fn refuses_malformed_strings() {
        for bad in [
            "",
            "X",
            "XX",
            "MP",
            "MP 1,2",
            "MP 1,2,3,4,5,6",
            "MP a,b,c",
            "MP 1,,3",
            "MP nan,0,0",
            "MP inf,0,0",
            "MO 0",
            "MO 630",
            "MO 1,X",
            "SP 10",
            "SP -1",
            "SP 3,Q",
            "TI -1",
            "WH 1",
            "HE",
            "PD 1,2,3",
            "MJ 1,2,3,4",
            "MS 2,100",
            "DW 1,2",
            "ÄÖ",
            "M",
            "mp 1,2,3,4,5,",
        ] {
            assert!(parse(bad).is_err(), "{bad:?} was accepted");
        }
    }
}
