//! The range checks every part of a scene description uses: finite numbers, colours in a range,
//! indices of refraction, unit intervals. Each failure names the scene file and the field.

use super::desc::V3;
use super::SceneError;

/// The result of a check: the first problem found.
pub type Checked = Result<(), SceneError>;

/// `(x, y, z)` the way the file writes it.
pub fn fmt_v3(v: V3) -> String {
    format!("({:?}, {:?}, {:?})", v[0], v[1], v[2])
}

/// Checks values of the scene file `file`; every method takes the full name of the field it checks,
/// e.g. `materials["glass"].ior`.
#[derive(Clone, Copy, Debug)]
pub struct Check<'a> {
    file: &'a str,
}

impl<'a> Check<'a> {
    /// Checks for the scene named `file` in messages.
    pub fn new(file: &'a str) -> Self {
        Self { file }
    }

    /// The scene file named in messages.
    pub fn file(&self) -> &'a str {
        self.file
    }

    /// The error for `field`: `message` says what is wrong, with the value found.
    pub fn err(&self, field: &str, message: String) -> Checked {
        Err(SceneError::invalid(self.file, field, message))
    }

    /// Finite in f64 and still finite once rounded to f32.
    pub fn num(&self, field: &str, x: f64) -> Checked {
        if x.is_finite() && (x as f32).is_finite() {
            Ok(())
        } else {
            self.err(field, format!("must be a finite number, got {x:?}"))
        }
    }

    /// Every component finite in f64 and in f32.
    pub fn v3(&self, field: &str, v: V3) -> Checked {
        if v.iter().all(|x| x.is_finite() && (*x as f32).is_finite()) {
            Ok(())
        } else {
            self.err(field, format!("must be finite, got {}", fmt_v3(v)))
        }
    }

    /// Every component finite and in [lo, hi].
    pub fn rgb(&self, field: &str, v: V3, lo: f64, hi: f64) -> Checked {
        self.v3(field, v)?;
        if let Some(x) = v.iter().find(|x| **x < lo) {
            return self.err(field, format!("must be >= {lo:?} in every channel, got {} ({x:?} < {lo:?})", fmt_v3(v)));
        }
        if let Some(x) = v.iter().find(|x| **x > hi) {
            return self.err(field, format!("must be <= {hi:?} in every channel, got {} ({x:?} > {hi:?})", fmt_v3(v)));
        }
        Ok(())
    }

    /// A colour channel-wise in [0, 1].
    pub fn reflectance(&self, field: &str, v: V3) -> Checked {
        self.rgb(field, v, 0.0, 1.0)
    }

    /// Emitted radiance or intensity: finite and >= 0.
    pub fn emission(&self, field: &str, v: V3) -> Checked {
        self.rgb(field, v, 0.0, f64::INFINITY)
    }

    /// An index of refraction: finite and > 0.
    pub fn ior(&self, field: &str, ior: f64) -> Checked {
        self.num(field, ior)?;
        if ior > 0.0 {
            Ok(())
        } else {
            self.err(field, format!("must be > 0, got {ior:?}"))
        }
    }

    /// A number in [0, 1].
    pub fn unit(&self, field: &str, x: f64) -> Checked {
        self.num(field, x)?;
        if (0.0..=1.0).contains(&x) {
            Ok(())
        } else {
            self.err(field, format!("must be in [0, 1], got {x:?}"))
        }
    }
}
