//! Generators shared by the targets: numbers that hit edge cases often, and JSON mutations.

use arbitrary::{Result, Unstructured};
use serde_json::Value;

/// Values that break naive numeric code.
const SPECIAL: [f64; 14] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    f64::MIN_POSITIVE,
    f64::MAX,
    f64::MIN,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Any `f64`, finite or not; mostly small multiples of ½ so that duplicates, collinear and
/// coincident points are common.
pub(crate) fn number(u: &mut Unstructured<'_>) -> Result<f64> {
    Ok(match u.int_in_range(0u8..=15)? {
        0..=8 => f64::from(u.int_in_range(-8i8..=8)?) * 0.5,
        9..=11 => f64::from(u.int_in_range(-100_000i32..=100_000)?) * 1e-3,
        12 | 13 => *u.choose(&SPECIAL)?,
        _ => u.arbitrary()?,
    })
}

/// A finite `f64` from [`number`] (non-finite values become 0).
pub(crate) fn finite(u: &mut Unstructured<'_>) -> Result<f64> {
    let v = number(u)?;
    Ok(if v.is_finite() { v } else { 0.0 })
}

/// `n` vectors of length `dim`, each of another length with probability 1/16.
pub(crate) fn points(
    u: &mut Unstructured<'_>,
    n: usize,
    dim: usize,
    value: fn(&mut Unstructured<'_>) -> Result<f64>,
) -> Result<Vec<Vec<f64>>> {
    (0..n)
        .map(|_| {
            let d = if u.ratio(1, 16)? {
                u.int_in_range(0..=dim + 1)?
            } else {
                dim
            };
            (0..d).map(|_| value(u)).collect()
        })
        .collect()
}

/// A JSON number (non-finite values, which JSON cannot hold, become `null`).
pub(crate) fn json_number(u: &mut Unstructured<'_>) -> Result<Value> {
    Ok(serde_json::Number::from_f64(number(u)?).map_or(Value::Null, Value::Number))
}

/// A small JSON value of any type, biased to what the formats hold.
fn json_leaf(u: &mut Unstructured<'_>) -> Result<Value> {
    Ok(match u.int_in_range(0u8..=9)? {
        0 => Value::Null,
        1 => Value::Bool(u.arbitrary()?),
        2 => json_number(u)?,
        3 => Value::from(u.int_in_range(0u64..=70)?),
        4 => Value::from(u.arbitrary::<u64>()?),
        5 => Value::from(u.arbitrary::<i64>()?),
        6 => Value::String(
            (*u.choose(&["", "x", "exsets-model", "ConvexHull", "Support", "Linear"])?).to_owned(),
        ),
        7 => Value::Array(Vec::new()),
        8 => Value::Object(serde_json::Map::new()),
        _ => Value::Array(vec![json_number(u)?, json_number(u)?]),
    })
}

/// Changes `value` at one place: walks down a random path, then replaces, removes, duplicates
/// or truncates what it finds there.
pub(crate) fn mutate(u: &mut Unstructured<'_>, value: &mut Value) -> Result<()> {
    let stop = u.ratio(1, 5)?;
    match value {
        Value::Object(map) if !map.is_empty() && !stop => {
            let keys: Vec<String> = map.keys().cloned().collect();
            let key = u.choose(&keys)?.clone();
            if u.ratio(1, 8)? {
                map.remove(&key);
                return Ok(());
            }
            return match map.get_mut(&key) {
                Some(next) => mutate(u, next),
                None => Ok(()),
            };
        }
        Value::Array(items) if !items.is_empty() && !stop => {
            let i = u.choose_index(items.len())?;
            match u.int_in_range(0u8..=15)? {
                0 => {
                    items.remove(i);
                }
                1 => {
                    let copy = items[i].clone();
                    items.push(copy);
                }
                2 => items.truncate(i),
                _ => return mutate(u, &mut items[i]),
            }
            return Ok(());
        }
        _ => {}
    }
    // Mostly a nearby number of the same kind, so that the file stays plausible.
    *value = match value {
        Value::Number(n) if !u.ratio(1, 4)? => {
            if n.is_u64() {
                Value::from(u.int_in_range(0u64..=70)?)
            } else {
                json_number(u)?
            }
        }
        _ => json_leaf(u)?,
    };
    Ok(())
}

/// The text of a file: either the input's own bytes (when they are UTF-8 and the first byte
/// says so), or `generated` serialized and maybe cut or spliced.
pub(crate) fn file_text(
    u: &mut Unstructured<'_>,
    generated: impl FnOnce(&mut Unstructured<'_>) -> Result<Value>,
) -> Result<Option<String>> {
    if u.ratio(1, 4)? {
        let rest = u.bytes(u.len())?;
        return Ok(std::str::from_utf8(rest).ok().map(str::to_owned));
    }
    let mut text = generated(u)?.to_string();
    match u.int_in_range(0u8..=15)? {
        0 => {
            let cut = u.int_in_range(0..=text.len())?;
            text.truncate(text.floor_char_boundary(cut));
        }
        1 => {
            let at = text.floor_char_boundary(u.int_in_range(0..=text.len())?);
            let piece = *u.choose(&[
                "1e999", "-1e999", "NaN", "\"", "]", "}", ",", "-0", "1e-400",
            ])?;
            text.insert_str(at, piece);
        }
        _ => {}
    }
    Ok(Some(text))
}
