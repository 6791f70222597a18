//! How users spell the readers' options (units, column conventions, a bag's clock):
//! `FromStr` for each, the messages naming what is expected.

use crate::{AccelUnit, BagTime, Convention, GyroUnit, TimeUnit};
use std::str::FromStr;

impl FromStr for AccelUnit {
    type Err = String;
    /// `mps2` (also `m/s^2`, `m/s2`, `si`) or `g`, any case.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "mps2" | "m/s^2" | "m/s2" | "si" => Ok(AccelUnit::MetersPerSecond2),
            "g" => Ok(AccelUnit::G),
            _ => Err(format!("'{s}': expected mps2 or g")),
        }
    }
}

impl FromStr for GyroUnit {
    type Err = String;
    /// `rad` (also `rad/s`, `radps`) or `deg` (also `deg/s`, `degps`, `dps`), any case.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "rad" | "rad/s" | "radps" => Ok(GyroUnit::RadPerSecond),
            "deg" | "deg/s" | "degps" | "dps" => Ok(GyroUnit::DegPerSecond),
            _ => Err(format!("'{s}': expected rad or deg")),
        }
    }
}

impl FromStr for Convention {
    type Err = String;
    /// `auto`, `footmark` (also `plain`) or `gaitmap`, any case.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "auto" => Ok(Convention::Auto),
            "footmark" | "plain" => Ok(Convention::Footmark),
            "gaitmap" => Ok(Convention::Gaitmap),
            _ => Err(format!("'{s}': expected auto, footmark or gaitmap")),
        }
    }
}

impl FromStr for BagTime {
    type Err = String;
    /// `stamp` (header.stamp) or `log` (the recorder's log time).
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "stamp" => Ok(BagTime::Stamp),
            "log" => Ok(BagTime::Log),
            _ => Err(format!("'{s}': expected stamp or log")),
        }
    }
}

impl FromStr for TimeUnit {
    type Err = String;
    /// `s`, `ms`, `us` or `ns`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "s" => Ok(TimeUnit::Seconds),
            "ms" => Ok(TimeUnit::Milliseconds),
            "us" => Ok(TimeUnit::Microseconds),
            "ns" => Ok(TimeUnit::Nanoseconds),
            _ => Err(format!("'{s}': expected s, ms, us or ns")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_parse_and_name_what_is_expected() {
        assert_eq!(
            "M/S^2".parse::<AccelUnit>(),
            Ok(AccelUnit::MetersPerSecond2)
        );
        assert_eq!("dps".parse::<GyroUnit>(), Ok(GyroUnit::DegPerSecond));
        assert_eq!("plain".parse::<Convention>(), Ok(Convention::Footmark));
        assert_eq!("log".parse::<BagTime>(), Ok(BagTime::Log));
        assert_eq!("us".parse::<TimeUnit>(), Ok(TimeUnit::Microseconds));
        assert_eq!(
            "kg".parse::<AccelUnit>().unwrap_err(),
            "'kg': expected mps2 or g"
        );
        assert_eq!(
            "x".parse::<TimeUnit>().unwrap_err(),
            "'x': expected s, ms, us or ns"
        );
    }
}
