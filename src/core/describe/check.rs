//! The checks every value passes by its spec's type and range; the first problem found is
//! returned with its key path, in the words the scene format's errors have always used.

use super::spec::{ParamType, Range, Spec};
use super::value::Value;
use super::{KeyError, KeyPath};

type R<T> = Result<T, KeyError>;

/// Every number of `v` finite.
pub fn finite<const N: usize, T: Into<f64> + Copy>(v: [T; N], path: &KeyPath) -> R<()> {
    if v.iter().all(|x| (*x).into().is_finite()) {
        Ok(())
    } else {
        Err(KeyError::new(path.clone(), "must be finite (no NaN or infinity)"))
    }
}

/// Finite and not negative.
pub fn colour(v: [f32; 3], path: &KeyPath) -> R<()> {
    finite(v, path)?;
    if v.iter().any(|&x| x < 0.0) {
        return Err(KeyError::new(path.clone(), format!("colour must not be negative, got {v:?}")));
    }
    Ok(())
}

fn float(x: f32, range: Range, key: &str, path: &KeyPath) -> R<()> {
    let fail = |m: String| Err(KeyError::new(path.clone(), m));
    match range {
        Range::Finite if !x.is_finite() => fail("must be finite (no NaN or infinity)".into()),
        Range::Positive if !(x.is_finite() && x > 0.0) => {
            fail(format!("{key} must be positive and finite, got {x}"))
        }
        Range::NonNegative if !(x.is_finite() && x >= 0.0) => {
            fail(format!("must be finite and not negative, got {x}"))
        }
        Range::AboveUpTo(lo, hi) if !(x > lo && x <= hi) => {
            fail(format!("must be in ({lo}, {hi}], got {x}"))
        }
        _ => Ok(()),
    }
}

/// Checks `v` against `spec`; `path` is the value's own key.
pub fn check_value(spec: &Spec, v: &Value, path: &KeyPath) -> R<()> {
    if let Some(check) = spec.check {
        check(v).map_err(|m| KeyError::new(path.clone(), m))?;
    }
    match (spec.ty, v) {
        (ParamType::Float(range), Value::Float(x)) => float(*x, range, spec.key, path),
        (ParamType::Int { min, max }, Value::Int(x)) => {
            if *x < min {
                Err(KeyError::new(path.clone(), format!("must be at least {min}")))
            } else if *x > max {
                Err(KeyError::new(path.clone(), format!("must be at most {max}, got {x}")))
            } else {
                Ok(())
            }
        }
        (ParamType::Color | ParamType::Radiance, Value::Triple(c)) => colour(*c, path),
        (ParamType::Point, Value::Triple(p)) => finite(*p, path),
        (ParamType::Direction, Value::Triple(d)) => {
            finite(*d, path)?;
            if d.iter().all(|x| *x == 0.0) {
                return Err(KeyError::new(path.clone(), format!("{} must not be zero", spec.key)));
            }
            Ok(())
        }
        (ParamType::File, Value::File(f)) => match f {
            Some(s) if s.trim().is_empty() => Err(KeyError::new(path.clone(), "empty file name")),
            None if spec.required => Err(KeyError::new(path.clone(), "empty file name")),
            _ => Ok(()),
        },
        (ParamType::Coefficients, Value::Coefficients(c)) => {
            if c.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(KeyError::new(path.clone(), "coefficients must be finite"))
            }
        }
        (ParamType::Clip, Value::Clip(Some([min, max]))) => {
            finite(*min, &path.key("min"))?;
            finite(*max, &path.key("max"))?;
            if (0..3).any(|k| min[k] > max[k]) {
                return Err(KeyError::new(
                    path.clone(),
                    format!("clip min {min:?} exceeds max {max:?}"),
                ));
            }
            Ok(())
        }
        (_, Value::Unset) if !spec.required => Ok(()),
        (ParamType::Bool, Value::Bool(_))
        | (ParamType::Choice(_), Value::Choice(_))
        | (ParamType::Clip, Value::Clip(None)) => Ok(()),
        (_, v) => Err(KeyError::new(path.clone(), format!("a value of the wrong type: {v:?}"))),
    }
}
