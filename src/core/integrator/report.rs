//! What an integrator reports about the work it prepared: figures for people, and the
//! stages it skipped with the reason, as values the session and the tests can read.

use std::fmt;

/// A stage that did not run because it could not change a pixel of this scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skip {
    /// The stage, e.g. "caustic map".
    pub stage: String,
    /// Why, e.g. "no specular surfaces".
    pub reason: String,
}

impl Skip {
    pub fn new(stage: impl Into<String>, reason: impl Into<String>) -> Skip {
        Skip { stage: stage.into(), reason: reason.into() }
    }
}

impl fmt::Display for Skip {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.stage, self.reason)
    }
}

/// An integrator's account of its preparation (photon counts, timings) and of its skips.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Lines of figures, e.g. photons emitted and stored, seconds per stage.
    pub figures: Vec<String>,
    pub skipped: Vec<Skip>,
}

impl Report {
    /// The report of an integrator that traces no photons.
    pub fn without_photons(integrator: &str) -> Report {
        Report {
            figures: Vec::new(),
            skipped: vec![Skip::new(
                "photon tracing",
                format!("the {integrator} integrator does not use photons"),
            )],
        }
    }

    /// Every line: the figures, then `skipped: stage (reason)` for each skip.
    pub fn lines(&self) -> Vec<String> {
        self.figures
            .iter()
            .cloned()
            .chain(self.skipped.iter().map(|s| format!("skipped: {s}")))
            .collect()
    }
}
