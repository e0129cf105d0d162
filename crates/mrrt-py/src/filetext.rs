//! The text of a record file written straight from the core, spelled exactly as Python's
//! `json.dumps(value, separators=(",", ":"), allow_nan=False)` spells it: numbers as `repr`
//! writes them (`1e-05`, `1e+16`, `100.0`) and every character outside printable ASCII
//! escaped (`\u00e9`, a surrogate pair above U+FFFF). A file written by the core and one
//! written by Python from the values read back are then the same bytes, so that reading a
//! result and saving it again changes nothing, while a large record is never turned into
//! Python values to be saved.

use crate::errors::internal_error;
use pyo3::prelude::*;
use serde::Serialize;
use serde_json::ser::Formatter;
use std::io;

/// The compact JSON text of `value`, spelled as Python's `json.dumps` spells it.
pub(crate) fn file_text(value: &impl Serialize) -> PyResult<String> {
    let mut out = Vec::with_capacity(1 << 12);
    let mut ser = serde_json::Serializer::with_formatter(&mut out, PythonSpelling);
    value
        .serialize(&mut ser)
        .map_err(|e| internal_error(format!("a core value did not serialise: {e}")))?;
    // Only ASCII is written (everything else is escaped).
    String::from_utf8(out).map_err(|e| internal_error(format!("a record's text: {e}")))
}

/// serde_json's compact layout with Python's spelling of numbers and strings. serde_json
/// writes a non-finite number as `null` without asking the formatter.
struct PythonSpelling;

impl Formatter for PythonSpelling {
    fn write_f64<W: ?Sized + io::Write>(&mut self, writer: &mut W, value: f64) -> io::Result<()> {
        writer.write_all(python_float(&format!("{value:e}")).as_bytes())
    }

    fn write_f32<W: ?Sized + io::Write>(&mut self, writer: &mut W, value: f32) -> io::Result<()> {
        // The shortest digits of the f32, as Python prints the f64 parsed from them.
        writer.write_all(python_float(&format!("{value:e}")).as_bytes())
    }

    fn write_string_fragment<W: ?Sized + io::Write>(
        &mut self,
        writer: &mut W,
        fragment: &str,
    ) -> io::Result<()> {
        // serde_json has already escaped `"`, `\` and the control characters below U+0020.
        let mut plain = 0;
        for (i, c) in fragment.char_indices() {
            if (' '..='~').contains(&c) {
                continue;
            }
            writer.write_all(&fragment.as_bytes()[plain..i])?;
            let mut units = [0u16; 2];
            for unit in c.encode_utf16(&mut units) {
                write!(writer, "\\u{unit:04x}")?;
            }
            plain = i + c.len_utf8();
        }
        writer.write_all(&fragment.as_bytes()[plain..])
    }
}

/// Python's `repr` of a finite float from Rust's `{:e}` spelling of it (the same shortest
/// digits that round-trip, e.g. `7.0526e-5`, `-1e0`, `0e0`): positional when the decimal
/// exponent `d` of `0.digits x 10^d` is in -3..=16, scientific (`d.ddde-05`, two exponent
/// digits at least, a sign always) outside it; a whole number ends in `.0`.
fn python_float(rust: &str) -> String {
    let (sign, unsigned) = match rust.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", rust),
    };
    let (mantissa, exponent) = unsigned.split_once('e').unwrap_or((unsigned, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = format!("{whole}{fraction}");
    let leading = digits.len() - digits.trim_start_matches('0').len();
    let digits = digits.trim_start_matches('0').trim_end_matches('0');
    if digits.is_empty() {
        return format!("{sign}0.0");
    }
    // value = 0.digits x 10^point
    let point = whole.len() as i32 + exponent - leading as i32;
    let n = digits.len() as i32;
    let body = if !(-3..=16).contains(&point) {
        let (first, rest) = digits.split_at(1);
        let dot = if rest.is_empty() { "" } else { "." };
        let e = point - 1;
        let esign = if e < 0 { '-' } else { '+' };
        format!("{first}{dot}{rest}e{esign}{:02}", e.abs())
    } else if point <= 0 {
        format!("0.{}{digits}", "0".repeat((-point) as usize))
    } else if point < n {
        let (a, b) = digits.split_at(point as usize);
        format!("{a}.{b}")
    } else {
        format!("{digits}{}.0", "0".repeat((point - n) as usize))
    };
    format!("{sign}{body}")
}

/// The file text of plain Python values (lists, numbers, strings; a dict's keys come out
/// sorted), for the tests that compare it with `json.dumps`.
#[pyfunction]
#[pyo3(name = "_file_text")]
fn file_text_of(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let value: serde_json::Value = pythonize::depythonize(obj)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    file_text(&value)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(file_text_of, m)?)
}
