//! Turning a command's result struct into its JSON answer, refusing non-finite numbers.
//!
//! JSON has no NaN or infinity (serde_json writes them as `null`, indistinguishable from an
//! absent value), so an answer with a non-finite number would silently lie. Every answer is
//! first walked as a typed value tree (serde-value keeps `f64`s as they are), and the first
//! non-finite number found is reported with its path as [`CliError::NonFinite`].

use crate::error::CliError;
use serde::Serialize;
use serde_value::Value;

/// The JSON answer of `result`, or [`CliError::NonFinite`] naming the first non-finite number.
pub fn answer<T: Serialize>(result: &T) -> Result<serde_json::Value, CliError> {
    let tree = serde_value::to_value(result).map_err(|e| CliError::Usage(e.to_string()))?;
    if let Some(field) = non_finite(&tree, "") {
        return Err(CliError::NonFinite { field });
    }
    Ok(serde_json::to_value(result)?)
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// The path of the first non-finite float in `v`.
fn non_finite(v: &Value, path: &str) -> Option<String> {
    match v {
        Value::F64(x) if !x.is_finite() => Some(if path.is_empty() {
            "value".into()
        } else {
            path.into()
        }),
        Value::F32(x) if !x.is_finite() => Some(path.into()),
        Value::Option(Some(b)) | Value::Newtype(b) => non_finite(b, path),
        Value::Seq(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| non_finite(x, &format!("{path}[{i}]"))),
        Value::Map(m) => m.iter().find_map(|(k, x)| {
            let key = match k {
                Value::String(s) => s.clone(),
                other => format!("{other:?}"),
            };
            non_finite(x, &join(path, &key))
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        a: f64,
        b: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        name: &'static str,
        list: Vec<Inner>,
    }

    #[test]
    fn names_the_first_non_finite_number() {
        let ok = Outer {
            name: "x",
            list: vec![Inner { a: 1.0, b: None }],
        };
        assert_eq!(answer(&ok).unwrap()["list"][0]["a"], 1.0);
        let bad = Outer {
            name: "x",
            list: vec![
                Inner { a: 1.0, b: None },
                Inner {
                    a: 2.0,
                    b: Some(f64::NAN),
                },
            ],
        };
        match answer(&bad) {
            Err(CliError::NonFinite { field }) => assert_eq!(field, "list[1].b"),
            other => panic!("{other:?}"),
        }
    }
}
