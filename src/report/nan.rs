//! serde for number sequences that use NaN for "no value". JSON has no NaN: serde_json writes
//! it as `null` and then refuses to read `null` back as a number, so these write NaN (and any
//! non-finite value) as `null` and read `null` as NaN.

use serde::{Deserialize, Deserializer, Serializer};

fn opt(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// For `Vec<f64>` fields: `#[serde(with = "nan::seq")]`.
pub(crate) mod seq {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| opt(*x)))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<Option<f64>>::deserialize(d)?
            .into_iter()
            .map(|x| x.unwrap_or(f64::NAN))
            .collect())
    }
}

/// For `Vec<Vec<f64>>` fields: `#[serde(with = "nan::grid")]`.
pub(crate) mod grid {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &[Vec<f64>], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(
            v.iter()
                .map(|row| row.iter().map(|x| opt(*x)).collect::<Vec<_>>()),
        )
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vec<f64>>, D::Error> {
        let rows = Vec::<Vec<Option<f64>>>::deserialize(d)?;
        Ok(rows
            .into_iter()
            .map(|r| r.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
            .collect())
    }
}
